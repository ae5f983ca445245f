// Whole-file reads with a size limit, and writes that never leave a partial
// file: the bytes go to a temporary file in the same directory, are flushed,
// and the temporary is renamed over the target. A group of files (an
// artifact and its manifest) is staged whole before the first rename.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "formats/error.h"
#include "formats/smb.h"

namespace formats {

std::vector<uint8_t> read_file_bytes(const std::string& path, uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FormatError("file-read", path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError("file-read", path, std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  std::streamoff size = in.tellg();
  if (size < 0) throw FormatError("file-read", path, "cannot determine the file size");
  if (uint64_t(size) > max_bytes)
    throw FormatError("limit-exceeded", path, "the file is " + std::to_string(size) + " bytes; the limit is " +
                                                  std::to_string(max_bytes));
  in.seekg(0);
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (size && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw FormatError("file-read", path, "read failed");
  return bytes;
}

namespace {

// The temporary a write to `path` goes through, beside it (a rename within
// one directory cannot cross file systems).
std::string temporary_of(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

// Writes `bytes` to the temporary `tmp` and flushes it to the disk; on
// failure removes it and throws file-write naming `path`. `unchanged` ends
// the messages: what the failure left as it was.
void write_temporary(const std::string& tmp, const std::string& path, std::span<const uint8_t> bytes,
                     const char* unchanged) {
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw FormatError("file-write", path, std::string("cannot create a file here: ") + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw FormatError("file-write", path, std::string("write failed: ") + std::strerror(err) + "; " + unchanged);
    }
    done += size_t(n);
  }
  bool synced = ::fsync(fd) == 0;
  int sync_err = errno;
  bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    int err = synced ? errno : sync_err;
    ::unlink(tmp.c_str());
    throw FormatError("file-write", path, std::string("flush failed: ") + std::strerror(err) + "; " + unchanged);
  }
}

}  // namespace

void write_file_atomic(const std::string& path, std::span<const uint8_t> bytes) {
  std::string tmp = temporary_of(path);
  write_temporary(tmp, path, bytes, "the previous file, if any, is unchanged");
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    ::unlink(tmp.c_str());
    throw FormatError("file-write", path, std::string("rename failed: ") + std::strerror(err));
  }
}

void write_files_atomic(std::span<const FileToWrite> files) {
  // A destination that is a directory would make its rename fail after the
  // files before it were already replaced: refuse it before writing anything.
  // Two entries for one file would share a temporary: refuse them too.
  std::vector<std::filesystem::path> seen;
  for (const FileToWrite& f : files) {
    struct stat st;
    if (::stat(f.path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw FormatError("file-write", f.path, "is a directory; give the path of a file (nothing was written)");
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(f.path, ec).lexically_normal();
    for (const auto& q : seen)
      if (q == p)
        throw FormatError("file-write", f.path,
                          "is to be written twice in one step; give each file its own path (nothing was written)");
    seen.push_back(p);
  }
  std::vector<std::string> staged;  // the temporaries written so far, in the order of `files`
  try {
    for (const FileToWrite& f : files) {
      std::string tmp = temporary_of(f.path);
      write_temporary(tmp, f.path, f.bytes, "nothing was replaced");
      staged.push_back(tmp);
    }
  } catch (...) {
    for (const std::string& tmp : staged) ::unlink(tmp.c_str());
    throw;
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (::rename(staged[i].c_str(), files[i].path.c_str()) == 0) continue;
    int err = errno;
    for (size_t j = i; j < staged.size(); ++j) ::unlink(staged[j].c_str());
    std::string replaced;
    for (size_t j = 0; j < i; ++j) replaced += (replaced.empty() ? "" : ", ") + files[j].path;
    throw FormatError("file-write", files[i].path,
                      std::string("rename failed: ") + std::strerror(err) +
                          (replaced.empty() ? std::string("; nothing was replaced")
                                            : "; " + replaced + " already replaced, so the files written together " +
                                                  "no longer match: fix the cause and write them again"));
  }
}

}  // namespace formats
