// Little-endian byte readers and writers for the .smb codec (internal).
//
// ByteCursor reads within [begin, end) of a file and turns every overrun or
// bad value into a FormatError that names the source, the byte offset and
// the section being read; the validators report through it too, so every
// rejection carries its location.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "formats/error.h"
#include "formats/limits.h"

namespace formats::detail {

std::string hex_offset(size_t offset);

class ByteCursor {
 public:
  ByteCursor(std::span<const uint8_t> file, size_t begin, size_t end, std::string source,
             std::string section)
      : file_(file), pos_(begin), end_(end), source_(std::move(source)), section_(std::move(section)) {}

  size_t pos() const { return pos_; }
  size_t end() const { return end_; }
  size_t remaining() const { return end_ - pos_; }
  const std::string& section() const { return section_; }
  void set_section(std::string s) { section_ = std::move(s); }

  [[noreturn]] void fail(const std::string& rule, const std::string& what) const { fail_at(pos_, rule, what); }
  [[noreturn]] void fail_at(size_t offset, const std::string& rule, const std::string& what) const;

  void need(size_t n, const char* what) const {
    if (n > remaining())
      fail("truncated", std::string("unexpected end of ") +
                            (section_.empty() ? "file" : section_ == "header" ? "header" : "section") +
                            " while reading " + what + " (needs " + std::to_string(n) + " bytes, " +
                            std::to_string(remaining()) + " left)");
  }
  uint8_t u8(const char* what) {
    need(1, what);
    return file_[pos_++];
  }
  uint16_t u16(const char* what) {
    need(2, what);
    uint16_t v = uint16_t(file_[pos_] | (file_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  uint32_t u32(const char* what) {
    need(4, what);
    uint32_t v = uint32_t(file_[pos_]) | (uint32_t(file_[pos_ + 1]) << 8) |
                 (uint32_t(file_[pos_ + 2]) << 16) | (uint32_t(file_[pos_ + 3]) << 24);
    pos_ += 4;
    return v;
  }
  float f32(const char* what) {
    uint32_t bits = u32(what);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  // A u32 byte length, the bytes, zero padding to a multiple of 4.
  std::string string(const char* what, const Limits& limits);
  // A u32 count that the remaining bytes can hold at `min_bytes_each`.
  uint32_t count(const char* what, uint32_t min_bytes_each, uint32_t limit);

 private:
  std::span<const uint8_t> file_;
  size_t pos_, end_;
  std::string source_;
  std::string section_;
};

class ByteWriter {
 public:
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u16(uint16_t v) {
    u8(uint8_t(v));
    u8(uint8_t(v >> 8));
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(uint8_t(v >> (8 * i)));
  }
  void f32(float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    u32(bits);
  }
  void string(const std::string& s) {
    u32(uint32_t(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    pad();
  }
  void pad() {
    while (bytes_.size() % 4) bytes_.push_back(0);
  }
  void patch_u32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_[at + i] = uint8_t(v >> (8 * i));
  }
  size_t size() const { return bytes_.size(); }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

}  // namespace formats::detail
