// smash::Texture storage, texel access, the MIP chain, and the texture units
// of a render (TextureBindings). Sampling is in sample.cpp, files in
// image_io.cpp.
//
// MIP chain: level k has max(1, n >> k) texels on each axis the target
// filters (1D: x; 2D and cube faces: x, y; 3D: x, y, z), down to 1 on every
// axis. Each texel of level k+1 is the box-filtered average of the level-k
// texels it covers: for an even axis exactly two texels (2x2 in 2D, 2x2x2 in
// 3D); for an odd axis the area-weighted box over n/m source texels (so a
// 5-texel row halves to 2 texels averaging [0, 2.5) and [2.5, 5)). Cube
// faces are filtered separately. Averages are computed in double from the
// stored (already quantized) texels of the previous level and stored in the
// texture's own texel format, as hardware would.
#include <algorithm>
#include <cmath>
#include <string>

#include "texture/texture_data.h"

namespace smash {

using formats::TextureTarget;

namespace {

void check_level0(const Texture& t, uint32_t x, uint32_t y, uint32_t z) {
  if (!t.data) throw TextureError("texture: the texture is empty (default constructed); create or load one first");
  const Level& b = t.data->base;
  if (x >= b.width || y >= b.height || z >= b.depth) {
    throw TextureError("texture: texel (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                       std::to_string(z) + ") is outside the " + std::to_string(b.width) + "x" +
                       std::to_string(b.height) + "x" + std::to_string(b.depth) + " image");
  }
}

// Source taps of one output texel of a box-filtered axis: n source texels to
// m (= max(1, n / 2)) output texels.
struct Taps {
  std::vector<uint32_t> index;
  std::vector<double> weight;
};

std::vector<Taps> box_taps(uint32_t n, uint32_t m) {
  std::vector<Taps> out(m);
  if (n == m) {  // axis not reduced (already 1)
    for (uint32_t i = 0; i < m; ++i) out[i] = {{i}, {1.0}};
    return out;
  }
  if (n == 2 * m) {
    for (uint32_t i = 0; i < m; ++i) out[i] = {{2 * i, 2 * i + 1}, {0.5, 0.5}};
    return out;
  }
  // Area-weighted box: output i covers [i * n / m, (i + 1) * n / m).
  const double scale = static_cast<double>(n) / m;
  for (uint32_t i = 0; i < m; ++i) {
    const double lo = i * scale, hi = (i + 1) * scale;
    for (auto j = static_cast<uint32_t>(std::floor(lo)); j < n && j < hi; ++j) {
      const double w = std::min(hi, j + 1.0) - std::max(lo, static_cast<double>(j));
      if (w > 0) {
        out[i].index.push_back(j);
        out[i].weight.push_back(w / scale);
      }
    }
  }
  return out;
}

template <TexelFormat F>
Level downsample(const Level& src, TexelFormat fmt, uint32_t channels, bool fx, bool fy, bool fz) {
  Level dst;
  dst.width = fx ? std::max(1u, src.width / 2) : src.width;
  dst.height = fy ? std::max(1u, src.height / 2) : src.height;
  dst.depth = fz ? std::max(1u, src.depth / 2) : src.depth;
  const size_t bpc = texel::bytes_per_channel(fmt);
  dst.bytes.resize(static_cast<size_t>(dst.width) * dst.height * dst.depth * channels * bpc);
  const auto tx = box_taps(src.width, dst.width);
  const auto ty = box_taps(src.height, dst.height);
  const auto tz = box_taps(src.depth, dst.depth);
  // The taps of one output texel (offsets of channel 0, weights), made once
  // for all its channels in the order every channel sums them.
  std::vector<size_t> tap_offset;
  std::vector<double> tap_weight;
  const uint8_t* src_bytes = src.bytes.data();
  for (uint32_t z = 0; z < dst.depth; ++z) {
    for (uint32_t y = 0; y < dst.height; ++y) {
      for (uint32_t x = 0; x < dst.width; ++x) {
        tap_offset.clear();
        tap_weight.clear();
        for (size_t a = 0; a < tz[z].index.size(); ++a) {
          for (size_t b = 0; b < ty[y].index.size(); ++b) {
            const double wzy = tz[z].weight[a] * ty[y].weight[b];
            const size_t row = (static_cast<size_t>(tz[z].index[a]) * src.height + ty[y].index[b]) * src.width;
            for (size_t e = 0; e < tx[x].index.size(); ++e) {
              tap_offset.push_back((row + tx[x].index[e]) * channels);
              tap_weight.push_back(wzy * tx[x].weight[e]);
            }
          }
        }
        const size_t o = ((static_cast<size_t>(z) * dst.height + y) * dst.width + x) * channels;
        for (uint32_t c = 0; c < channels; ++c) {
          double sum = 0;
          for (size_t k = 0; k < tap_offset.size(); ++k) sum += tap_weight[k] * texel::load<F>(src_bytes, tap_offset[k] + c);
          texel::store(fmt, dst.bytes.data(), o + c, static_cast<float>(sum));
        }
      }
    }
  }
  return dst;
}

Level downsample_any(const Level& src, TexelFormat fmt, uint32_t ch, bool fx, bool fy, bool fz) {
  switch (fmt) {
    case TexelFormat::U8: return downsample<TexelFormat::U8>(src, fmt, ch, fx, fy, fz);
    case TexelFormat::U16: return downsample<TexelFormat::U16>(src, fmt, ch, fx, fy, fz);
    case TexelFormat::F16: return downsample<TexelFormat::F16>(src, fmt, ch, fx, fy, fz);
    case TexelFormat::F32: return downsample<TexelFormat::F32>(src, fmt, ch, fx, fy, fz);
  }
  return {};
}

}  // namespace

uint32_t full_level_count(const Texture::Data& d) {
  uint32_t n = d.base.width;
  if (d.target != TextureTarget::Tex1D) n = std::max(n, d.base.height);
  if (d.target == TextureTarget::Tex3D) n = std::max(n, d.base.depth);
  uint32_t levels = 1;
  while (n > 1) {
    n /= 2;
    ++levels;
  }
  return levels;
}

void Texture::Data::ensure_mips() {
  if (mips_built.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(mip_mutex);
  if (mips_built.load(std::memory_order_relaxed)) return;
  const bool fy = target != TextureTarget::Tex1D;
  const bool fz = target == TextureTarget::Tex3D;
  std::vector<Level> chain;
  const uint32_t n = full_level_count(*this);
  for (uint32_t l = 1; l < n; ++l) {
    chain.push_back(downsample_any(l == 1 ? base : chain.back(), format, channels, true, fy, fz));
    make_unorm_copy(*this, chain.back());
  }
  mips = std::move(chain);
  mips_built.store(true, std::memory_order_release);
}

void make_unorm_copy(const Texture::Data& d, Level& lv) {
  lv.unorm.clear();
  const size_t texels = static_cast<size_t>(lv.width) * lv.height * lv.depth;
  const bool wanted = d.format == TexelFormat::U8 &&
                      (d.target == TextureTarget::Tex1D || d.target == TextureTarget::Tex2D) &&
                      texels <= kMaxUnormCopyTexels;
  if (!wanted) return;
  lv.unorm.assign(texels * 4, 0.0f);
  for (size_t t = 0; t < texels; ++t)
    for (uint32_t c = 0; c < d.channels; ++c) lv.unorm[t * 4 + c] = texel::kUnorm8[lv.bytes[t * d.channels + c]];
}

void Texture::Data::make_base_unorm() {
  std::lock_guard<std::mutex> lock(mip_mutex);
  if (base_unorm_made.load(std::memory_order_relaxed)) return;
  make_unorm_copy(*this, base);
  base_unorm_made.store(true, std::memory_order_release);
}

uint64_t texture_bytes_with_mips(TextureTarget target, TexelFormat format, uint32_t channels, uint32_t width,
                                 uint32_t height, uint32_t depth) {
  const uint64_t texel = uint64_t(channels) * texel::bytes_per_channel(format);
  uint64_t w = width, h = height, d = depth, total = 0;
  for (;;) {
    total += w * h * d * texel;
    const bool last = w == 1 && (target == TextureTarget::Tex1D || h == 1) && (target != TextureTarget::Tex3D || d == 1);
    if (last) return total;
    w = std::max<uint64_t>(1, w / 2);
    if (target != TextureTarget::Tex1D) h = std::max<uint64_t>(1, h / 2);
    if (target == TextureTarget::Tex3D) d = std::max<uint64_t>(1, d / 2);
  }
}

Texture Texture::create(TextureTarget target, TexelFormat format, uint32_t channels, uint32_t width, uint32_t height,
                        uint32_t depth) {
  const std::string what = "texture: cannot create a " + std::string(formats::texture_target_name(target)) +
                           " texture of " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                           std::to_string(depth) + " texels with " + std::to_string(channels) + " channels: ";
  if (channels < 1 || channels > 4) throw TextureError(what + "a texel has 1 to 4 channels");
  if (width == 0 || height == 0 || depth == 0) throw TextureError(what + "every size must be at least 1");
  constexpr uint32_t kMax = 16384;
  if (width > kMax || height > kMax || depth > kMax) {
    throw TextureError(what + "every size must be at most " + std::to_string(kMax));
  }
  switch (target) {
    case TextureTarget::Tex1D:
      if (height != 1 || depth != 1) throw TextureError(what + "a 1D texture has height 1 and depth 1");
      break;
    case TextureTarget::Tex2D:
      if (depth != 1) throw TextureError(what + "a 2D texture has depth 1");
      break;
    case TextureTarget::Tex3D: break;
    case TextureTarget::Cube:
      if (width != height) throw TextureError(what + "cube map faces must be square (width == height)");
      if (depth == 1) depth = 6;
      if (depth != 6) throw TextureError(what + "a cube map has 6 faces (depth 6, or 1 meaning 6)");
      break;
  }
  const size_t bytes = static_cast<size_t>(width) * height * depth * channels * texel::bytes_per_channel(format);
  // A bound on the whole image with the MIP chain a sampler may build
  // (docs/limits.md), so a 16384^3 request, or a file header that claims
  // 16384^2 RGBA texels, is refused rather than allocated.
  const uint64_t with_mips = texture_bytes_with_mips(target, format, channels, width, height, depth);
  if (with_mips > kMaxTextureBytes) {
    throw TextureError(what + "the image and its MIP chain would need " + std::to_string(with_mips) +
                       " bytes, more than the limit of " + std::to_string(kMaxTextureBytes) +
                       " (1 GiB, docs/limits.md); use a smaller image");
  }
  Texture t;
  t.data = std::make_shared<Data>();
  t.data->target = target;
  t.data->format = format;
  t.data->channels = channels;
  t.data->base.width = width;
  t.data->base.height = height;
  t.data->base.depth = depth;
  t.data->base.bytes.assign(bytes, 0);  // zero bytes read 0 in every format
  return t;
}

TextureTarget Texture::target() const { return data ? data->target : TextureTarget::Tex2D; }
TexelFormat Texture::format() const { return data ? data->format : TexelFormat::U8; }
uint32_t Texture::channels() const { return data ? data->channels : 0; }
uint32_t Texture::width() const { return data ? data->base.width : 0; }
uint32_t Texture::height() const { return data ? data->base.height : 0; }
uint32_t Texture::depth() const { return data ? data->base.depth : 0; }

void Texture::set_texel(uint32_t x, uint32_t y, uint32_t z, const std::array<float, 4>& rgba) {
  check_level0(*this, x, y, z);
  Data& d = *data;
  if (d.mips_built.load(std::memory_order_acquire) || d.base_unorm_made.load(std::memory_order_acquire)) {
    // The chain and the float copy of level 0 are stale now: drop them; the
    // next lookups that need them make them again. (Changing texels while
    // another thread samples is a race the caller must avoid, as with any
    // image.)
    std::lock_guard<std::mutex> lock(d.mip_mutex);
    d.mips.clear();
    d.mips_built.store(false, std::memory_order_release);
    d.base.unorm.clear();
    d.base_unorm_made.store(false, std::memory_order_release);
  }
  const size_t o = ((static_cast<size_t>(z) * d.base.height + y) * d.base.width + x) * d.channels;
  for (uint32_t c = 0; c < d.channels; ++c) texel::store(d.format, d.base.bytes.data(), o + c, rgba[c]);
}

std::array<float, 4> Texture::texel(uint32_t x, uint32_t y, uint32_t z, uint32_t level) const {
  check_level0(*this, 0, 0, 0);
  const Data& d = *data;
  if (level > 0) {
    data->ensure_mips();
    if (level >= d.built_levels()) {
      throw TextureError("texture: level " + std::to_string(level) + " does not exist; the MIP chain has " +
                         std::to_string(d.built_levels()) + " levels");
    }
  }
  const Level& lv = d.level(level);
  if (x >= lv.width || y >= lv.height || z >= lv.depth) {
    throw TextureError("texture: texel (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                       std::to_string(z) + ") is outside level " + std::to_string(level) + " (" +
                       std::to_string(lv.width) + "x" + std::to_string(lv.height) + "x" + std::to_string(lv.depth) +
                       ")");
  }
  std::array<float, 4> out = {0.0f, 0.0f, 0.0f, 1.0f};
  const size_t o = ((static_cast<size_t>(z) * lv.height + y) * lv.width + x) * d.channels;
  for (uint32_t c = 0; c < d.channels; ++c) {
    switch (d.format) {
      case TexelFormat::U8: out[c] = texel::load<TexelFormat::U8>(lv.bytes.data(), o + c); break;
      case TexelFormat::U16: out[c] = texel::load<TexelFormat::U16>(lv.bytes.data(), o + c); break;
      case TexelFormat::F16: out[c] = texel::load<TexelFormat::F16>(lv.bytes.data(), o + c); break;
      case TexelFormat::F32: out[c] = texel::load<TexelFormat::F32>(lv.bytes.data(), o + c); break;
    }
  }
  return out;
}

void Texture::build_mips() {
  check_level0(*this, 0, 0, 0);
  data->ensure_mips();
}

uint32_t Texture::levels() const { return data ? data->built_levels() : 0; }

// ---------------------------------------------------------------------------
// TextureBindings

void TextureBindings::bind(uint32_t unit, Texture texture, Sampler sampler) {
  if (!texture.data) {
    throw TextureError("texture unit " + std::to_string(unit) +
                       ": cannot bind an empty texture; create or load one first");
  }
  if (unit >= units_.size()) units_.resize(static_cast<size_t>(unit) + 1);
  // The lookup function is chosen here, once, for the texture's format,
  // target and channels and the sampler's state (sample.cpp).
  auto plan = std::make_shared<const SamplePlan>(plan_sampler(*texture.data, sampler));
  units_[unit] = std::make_unique<Entry>(Entry{std::move(texture), sampler, std::move(plan)});
}

bool TextureBindings::bound(uint32_t unit) const { return unit < units_.size() && units_[unit] != nullptr; }

const Sampler* TextureBindings::sampler(uint32_t unit) const {
  return bound(unit) ? &units_[unit]->sampler : nullptr;
}

void TextureBindings::sample(uint32_t unit, TextureTarget target, const LookupArgs& args) {
  if (!bound(unit)) {
    throw TextureError("texture unit " + std::to_string(unit) + " has no texture bound; bind one before drawing");
  }
  const Entry& e = *units_[unit];
  if (e.texture.target() != target) {
    throw TextureError("texture unit " + std::to_string(unit) + " holds a " +
                       std::string(formats::texture_target_name(e.texture.target())) +
                       " texture but the program looks it up as " +
                       std::string(formats::texture_target_name(target)) +
                       "; bind a texture of the program's target to this unit");
  }
  sample_planned(*e.texture.data, *e.plan, args);
}

}  // namespace smash
