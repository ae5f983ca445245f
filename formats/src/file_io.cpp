// Whole-file reads with a size limit, and writes that never leave a partial
// file: the bytes go to a temporary file in the same directory, are flushed,
// and the temporary is renamed over the target.
#include <fcntl.h>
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

void write_file_atomic(const std::string& path, std::span<const uint8_t> bytes) {
  std::string tmp = path + ".tmp." + std::to_string(::getpid());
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
      throw FormatError("file-write", path, std::string("write failed: ") + std::strerror(err) +
                                                "; the previous file, if any, is unchanged");
    }
    done += size_t(n);
  }
  bool synced = ::fsync(fd) == 0;
  int sync_err = errno;
  bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    int err = synced ? errno : sync_err;
    ::unlink(tmp.c_str());
    throw FormatError("file-write", path, std::string("flush failed: ") + std::strerror(err) +
                                              "; the previous file, if any, is unchanged");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    ::unlink(tmp.c_str());
    throw FormatError("file-write", path, std::string("rename failed: ") + std::strerror(err));
  }
}

}  // namespace formats
