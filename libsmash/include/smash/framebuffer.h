// The framebuffer the compositor writes: RGBA float color, and a depth
// buffer only when a depth test needs one.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace smash {

class Framebuffer {
 public:
  Framebuffer() = default;
  Framebuffer(uint32_t width, uint32_t height, bool with_depth);

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  bool has_depth() const { return !depth_.empty(); }
  // Adds a depth buffer cleared to `depth` if there is none (a render that
  // never tests depth never allocates one).
  void ensure_depth(float depth = 1.0f) {
    if (depth_.empty()) depth_.assign(size_t(width_) * height_, depth);
  }

  void clear(const std::array<float, 4>& color, float depth = 1.0f);
  std::array<float, 4> pixel(uint32_t x, uint32_t y) const;
  float* color_at(uint32_t x, uint32_t y) { return &color_[(size_t(y) * width_ + x) * 4]; }
  float* depth_at(uint32_t x, uint32_t y) { return &depth_[size_t(y) * width_ + x]; }
  const std::vector<float>& color() const { return color_; }
  const std::vector<float>& depth() const { return depth_; }

  // 8-bit RGBA, rows top to bottom, each channel round(clamp(v, 0, 1) * 255)
  // (NaN -> 0): the bytes a PNG of this framebuffer holds.
  std::vector<uint8_t> rgba8() const;
  // Writes the image through OpenImageIO: 8-bit for PNG/TIFF/JPEG..., float
  // for EXR/HDR; `channels` 3 (RGB) or 4 (RGBA). The file is written to a
  // temporary name and renamed, so a failure never leaves a partial image.
  void write_image(const std::string& path, int channels = 3) const;

 private:
  uint32_t width_ = 0, height_ = 0;
  std::vector<float> color_;
  std::vector<float> depth_;
};

}  // namespace smash
