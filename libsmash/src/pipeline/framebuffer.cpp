#include "smash/framebuffer.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "smash/context.h"
#include "smash/image_file.h"

namespace smash {

Framebuffer::Framebuffer(uint32_t width, uint32_t height, bool with_depth)
    : width_(width), height_(height), color_(size_t(width) * height * 4, 0.0f) {
  if (with_depth) depth_.assign(size_t(width) * height, 1.0f);
}

void Framebuffer::clear(const std::array<float, 4>& color, float depth) {
  // Sixteen floats a store (four 16-byte stores with SSE2): four pixels of
  // colour, or sixteen of depth; GCC 12 at -O2 kept the loops of a pixel at
  // a time and std::fill at about 8 instructions a pixel each.
  using Floats16 = float __attribute__((vector_size(64)));
  const float r = color[0], g = color[1], b = color[2], a = color[3];
  const Floats16 four_pixels = {r, g, b, a, r, g, b, a, r, g, b, a, r, g, b, a};
  const Floats16 depths = Floats16{} + depth;
  const auto fill = [](std::vector<float>& v, const Floats16& pattern) {
    if (v.empty()) return;  // no depth buffer
    float* p = v.data();
    size_t i = 0;
    for (const size_t n = v.size(); i + 16 <= n; i += 16) std::memcpy(p + i, &pattern, sizeof pattern);
    std::memcpy(p + i, &pattern, (v.size() - i) * sizeof(float));  // the rest: whole pixels of the pattern
  };
  fill(color_, four_pixels);
  fill(depth_, depths);
}

std::array<float, 4> Framebuffer::pixel(uint32_t x, uint32_t y) const {
  const float* p = &color_[(size_t(y) * width_ + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}

std::vector<uint8_t> Framebuffer::rgba8() const {
  std::vector<uint8_t> out(color_.size());
  const float* in = color_.data();
  uint8_t* o = out.data();
  // A pixel at a time: a loop of four, which the compiler makes vector code.
  for (size_t p = 0, n = color_.size(); p < n; p += 4)
    for (size_t i = p; i < p + 4; ++i) {
      float v = in[i];
      v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
      // v * 255 + 0.5 lies in [0.5, 255.5]: its floor is its truncation.
      o[i] = uint8_t(int32_t(v * 255.0f + 0.5f));
    }
  return out;
}

void Framebuffer::write_image(const std::string& path, int channels) const {
  if (channels != 3 && channels != 4) throw ApiError("write_image: channels must be 3 or 4");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  bool is_float = ext == ".exr" || ext == ".hdr";
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw ApiError(path + ": cannot write an image with this extension (" + OIIO::geterror() + ")");
  OIIO::ImageSpec spec(int(width_), int(height_), channels, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  std::string err;
  if (is_float) {
    std::vector<float> pixels(size_t(width_) * height_ * channels);
    for (size_t p = 0, n = size_t(width_) * height_; p < n; ++p)
      for (int c = 0; c < channels; ++c) pixels[p * channels + c] = color_[p * 4 + c];
    err = write_image_file(path, *out, spec, OIIO::TypeDesc::FLOAT, pixels.data());
  } else {
    std::vector<uint8_t> rgba = rgba8(), pixels(size_t(width_) * height_ * channels);
    for (size_t p = 0, n = size_t(width_) * height_; p < n; ++p)
      for (int c = 0; c < channels; ++c) pixels[p * channels + c] = rgba[p * 4 + c];
    err = write_image_file(path, *out, spec, OIIO::TypeDesc::UINT8, pixels.data());
  }
  if (!err.empty()) throw ApiError(path + ": writing the image failed: " + err + "; the previous file, if any, is unchanged");
}

}  // namespace smash
