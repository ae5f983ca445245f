// Whole-file reads with a size limit, and writes that never leave a partial
// file: the bytes go to a temporary file in the same directory, are flushed,
// and the temporary is renamed over the target. A group of files (an
// artifact and its manifest) is staged whole before the first rename.
#include "formats/file_io.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "formats/error.h"
#include "formats/smb.h"

namespace formats {

// ---------------------------------------------------------------- reading

InputFile::InputFile(InputFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), size_(other.size_) {
  other.fd_ = -1;
}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    size_ = other.size_;
    other.fd_ = -1;
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

// What a file that is not a regular file is, for the message.
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// pread until n bytes or the end of the file; returns the count read.
size_t pread_full(int fd, uint8_t* dst, size_t n, uint64_t offset, const std::string& path) {
  size_t done = 0;
  while (done < n) {
    ssize_t r = ::pread(fd, dst + done, n - done, off_t(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw FormatError("file-read", path, std::string("read failed: ") + std::strerror(errno));
    if (r == 0) break;
    done += size_t(r);
  }
  return done;
}

}  // namespace

InputFile open_input_file(const std::string& path, uint64_t max_bytes, std::string_view limit) {
  // O_NONBLOCK: opening a FIFO with no writer returns at once instead of
  // waiting for one; the descriptor is checked before anything is read.
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    int err = errno;
    if (err == ENXIO)  // a socket, or a device with nothing behind it
      throw FormatError("file-not-regular", path, "is not a regular file; give the path of a file");
    throw FormatError("file-read", path, std::string("cannot open: ") + std::strerror(err));
  }
  InputFile file(path, fd, 0);
  struct stat st;
  if (::fstat(fd, &st) != 0)
    throw FormatError("file-read", path, std::string("cannot examine the file: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw FormatError("file-not-regular", path,
                      std::string("is ") + file_kind(st.st_mode) +
                          ", not a regular file; only regular files are read (give the path of a file)");
  uint64_t size = uint64_t(st.st_size);
  if (size > max_bytes)
    throw FormatError("limit-exceeded", path,
                      "the file is " + std::to_string(size) + " bytes; the limit is " + std::to_string(max_bytes) +
                          (limit.empty() ? std::string() : "; raise " + std::string(limit) + " to read it"));
  // Regular files never block; clear O_NONBLOCK for the readers that use the
  // descriptor directly (OpenImageIO through a FILE*).
  int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  file.size_ = size;
  return file;
}

std::vector<uint8_t> InputFile::read_all() {
  std::vector<uint8_t> bytes(static_cast<size_t>(size_));
  size_t got = pread_full(fd_, bytes.data(), bytes.size(), 0, path_);
  uint8_t extra;
  if (got != bytes.size() || pread_full(fd_, &extra, 1, size_, path_) != 0)
    throw FormatError("file-read", path_, "the file changed size while it was read; read it again when it is complete");
  return bytes;
}

std::vector<uint8_t> InputFile::read_prefix(size_t n) {
  std::vector<uint8_t> bytes(std::min<uint64_t>(n, size_));
  bytes.resize(pread_full(fd_, bytes.data(), bytes.size(), 0, path_));
  return bytes;
}

std::vector<uint8_t> read_file_bytes(const std::string& path, uint64_t max_bytes) {
  return open_input_file(path, max_bytes).read_all();
}

// ---------------------------------------------------------------- writing

TemporaryFile create_temporary_beside(const std::string& target) {
  namespace fs = std::filesystem;
  const fs::path t(target);
  const fs::path dir = t.parent_path();
  for (int attempt = 0; attempt < 16; ++attempt) {
    uint8_t r[12];
    size_t got = 0;
    while (got < sizeof r) {
      ssize_t n = ::getrandom(r + got, sizeof r - got, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw FormatError("file-write", target, std::string("no random name: ") + std::strerror(errno));
      got += size_t(n);
    }
    static const char hex[] = "0123456789abcdef";
    std::string tag;
    for (uint8_t b : r) {
      tag += hex[b >> 4];
      tag += hex[b & 15];
    }
    // ".NAME.tmp-RANDOM.EXT": hidden, and keeping the extension (image
    // writers pick the format from it).
    fs::path tmp = dir / ("." + t.stem().string() + ".tmp-" + tag + t.extension().string());
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return TemporaryFile{tmp.string(), fd};
    if (errno != EEXIST)
      throw FormatError("file-write", target, std::string("cannot create a file here: ") + std::strerror(errno));
  }
  throw FormatError("file-write", target, "cannot create a temporary file beside it (every name tried exists)");
}

namespace {

// Writes `bytes` to a new temporary beside `path` and flushes it to the
// disk; returns the temporary's name. On failure removes it and throws
// file-write naming `path`. `unchanged` ends the messages: what the failure
// left as it was.
std::string write_temporary(const std::string& path, std::span<const uint8_t> bytes, const char* unchanged) {
  TemporaryFile tmp = create_temporary_beside(path);
  int fd = tmp.fd;
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = errno;
      ::close(fd);
      ::unlink(tmp.path.c_str());
      throw FormatError("file-write", path, std::string("write failed: ") + std::strerror(err) + "; " + unchanged);
    }
    done += size_t(n);
  }
  bool synced = ::fsync(fd) == 0;
  int sync_err = errno;
  bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    int err = synced ? errno : sync_err;
    ::unlink(tmp.path.c_str());
    throw FormatError("file-write", path, std::string("flush failed: ") + std::strerror(err) + "; " + unchanged);
  }
  return tmp.path;
}

}  // namespace

void write_file_atomic(const std::string& path, std::span<const uint8_t> bytes) {
  std::string tmp = write_temporary(path, bytes, "the previous file, if any, is unchanged");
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
      staged.push_back(write_temporary(f.path, f.bytes, "nothing was replaced"));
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
