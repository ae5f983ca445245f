// Opening the files the toolchain reads, and the temporary files of its
// atomic writes: the one place where a path from a scene, a manifest, the
// command line or a host becomes an open file.
//
// Reading: open_input_file opens the path without blocking (a FIFO with no
// writer cannot hang the open), checks on the open descriptor that it is a
// regular file (not a FIFO, device, socket or directory) and that its size is
// within the caller's limit, and only then lets the caller read. Every reader
// goes through it: artifacts, manifests, scenes, textures, OBJ meshes, target
// descriptions (docs/limits.md, "Files").
//
// Writing: the temporary of an atomic write is created beside its target
// with an unpredictable name and O_CREAT | O_EXCL | O_NOFOLLOW, so a file or
// symbolic link planted at a guessed name cannot redirect the write.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace formats {

// The size limits of the files the toolchain reads whole (or, for images,
// through a decoder), other than the .smb (Limits::max_file_bytes):
// docs/limits.md, "Files". A larger file is refused before it is read.
inline constexpr uint64_t kMaxManifestBytes = uint64_t(16) << 20;      // a manifest (.json)
inline constexpr uint64_t kMaxSceneBytes = uint64_t(16) << 20;         // a scene file
inline constexpr uint64_t kMaxMeshFileBytes = uint64_t(256) << 20;     // an OBJ mesh
inline constexpr uint64_t kMaxTextureFileBytes = uint64_t(1) << 30;    // an image file
inline constexpr uint64_t kMaxTargetFileBytes = uint64_t(1) << 20;     // a target description
inline constexpr uint64_t kMaxTextFileBytes = uint64_t(64) << 20;      // a .sasm text program

// A regular file open for reading, of a size checked against a limit.
class InputFile {
 public:
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  const std::string& path() const { return path_; }
  uint64_t size() const { return size_; }
  int fd() const { return fd_; }

  // The whole file (size() bytes). Throws FormatError file-read if it cannot
  // be read or changes size meanwhile.
  std::vector<uint8_t> read_all();
  // Up to n bytes from the start (for magic numbers), without moving the
  // file position.
  std::vector<uint8_t> read_prefix(size_t n);

 private:
  friend InputFile open_input_file(const std::string&, uint64_t, std::string_view);
  InputFile(std::string path, int fd, uint64_t size) : path_(std::move(path)), fd_(fd), size_(size) {}
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

// Opens `path` for reading. Throws FormatError naming the path:
//   file-read         it does not exist or cannot be opened;
//   file-not-regular  it is a FIFO, a character or block device, a socket or
//                     a directory;
//   limit-exceeded    it is larger than max_bytes ("the file is N bytes; the
//                     limit is M", and `limit`, when given, names the limit
//                     to raise: "; raise LIMIT to read it").
InputFile open_input_file(const std::string& path, uint64_t max_bytes, std::string_view limit = {});

// A temporary file beside `target` (same folder, so the rename that
// completes the write stays in one file system), created with an
// unpredictable name, O_CREAT | O_EXCL | O_NOFOLLOW and mode 0666 less the
// umask. Throws FormatError file-write naming `target`.
struct TemporaryFile {
  std::string path;
  int fd = -1;
};
TemporaryFile create_temporary_beside(const std::string& target);

}  // namespace formats
