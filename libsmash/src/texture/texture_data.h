// Private storage of smash::Texture: the texel bytes of every level and the
// lazily built MIP chain. Shared by texture.cpp, sample.cpp and image_io.cpp.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <vector>

#include "smash/texture.h"

namespace smash {

namespace texel {

// IEEE binary16 <-> binary32, bit exact (round to nearest even on the way
// down, subnormals kept, +-inf kept, NaN kept a quiet NaN).
inline float half_to_float(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exp = (h >> 10) & 0x1Fu;
  uint32_t mant = h & 0x3FFu;
  uint32_t bits;
  if (exp == 0) {
    if (mant == 0) {
      bits = sign;
    } else {  // subnormal: normalize
      int e = -1;
      do {
        ++e;
        mant <<= 1;
      } while ((mant & 0x400u) == 0);
      mant &= 0x3FFu;
      bits = sign | (static_cast<uint32_t>(127 - 15 - e) << 23) | (mant << 13);
    }
  } else if (exp == 0x1F) {
    bits = sign | 0x7F800000u | (mant << 13) | (mant != 0 ? 0x00400000u : 0u);
  } else {
    bits = sign | ((exp + (127 - 15)) << 23) | (mant << 13);
  }
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

inline uint16_t float_to_half(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  const auto sign = static_cast<uint16_t>((bits >> 16) & 0x8000u);
  const uint32_t exp = (bits >> 23) & 0xFFu;
  const uint32_t mant = bits & 0x7FFFFFu;
  if (exp == 0xFF) {  // inf or NaN
    return static_cast<uint16_t>(sign | 0x7C00u | (mant != 0 ? 0x200u | (mant >> 13) : 0u));
  }
  const int e = static_cast<int>(exp) - 127 + 15;
  if (e >= 0x1F) return static_cast<uint16_t>(sign | 0x7C00u);  // overflow -> inf
  if (e <= 0) {
    // Subnormal half (or zero): shift the full significand into place.
    if (e < -10) return sign;  // below half the smallest subnormal: +-0
    const uint32_t m = mant | 0x800000u;
    const int shift = 14 - e;  // 24-bit significand -> 10-bit field at exponent -14
    uint32_t h = m >> shift;
    const uint32_t rem = m & ((1u << shift) - 1u);
    const uint32_t halfway = 1u << (shift - 1);
    if (rem > halfway || (rem == halfway && (h & 1u))) ++h;
    return static_cast<uint16_t>(sign | h);
  }
  uint32_t h = (static_cast<uint32_t>(e) << 10) | (mant >> 13);
  const uint32_t rem = mant & 0x1FFFu;
  if (rem > 0x1000u || (rem == 0x1000u && (h & 1u))) ++h;  // may carry into the exponent: correct
  return static_cast<uint16_t>(sign | h);
}

inline size_t bytes_per_channel(TexelFormat f) {
  switch (f) {
    case TexelFormat::U8: return 1;
    case TexelFormat::U16: return 2;
    case TexelFormat::F16: return 2;
    case TexelFormat::F32: return 4;
  }
  return 4;
}

// k / 255 for every byte k, correctly rounded (a table: a division per
// texel channel was a measurable share of a lookup).
inline constexpr std::array<float, 256> kUnorm8 = [] {
  std::array<float, 256> t{};
  for (int k = 0; k < 256; ++k) t[static_cast<size_t>(k)] = static_cast<float>(k) / 255.0f;
  return t;
}();

// Reads channel value `i` (an index into the channel array) as a float.
template <TexelFormat F>
inline float load(const uint8_t* base, size_t i) {
  if constexpr (F == TexelFormat::U8) {
    return kUnorm8[base[i]];
  } else if constexpr (F == TexelFormat::U16) {
    uint16_t v;
    std::memcpy(&v, base + 2 * i, 2);
    return static_cast<float>(v) / 65535.0f;
  } else if constexpr (F == TexelFormat::F16) {
    uint16_t v;
    std::memcpy(&v, base + 2 * i, 2);
    return half_to_float(v);
  } else {
    float v;
    std::memcpy(&v, base + 4 * i, 4);
    return v;
  }
}

// Writes a float into channel slot `i`: u8/u16 clamp to 0..1 and round to
// nearest (NaN stores 0); f16 rounds to nearest even.
inline void store(TexelFormat f, uint8_t* base, size_t i, float v) {
  switch (f) {
    case TexelFormat::U8: {
      const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
      base[i] = static_cast<uint8_t>(c * 255.0f + 0.5f);
      return;
    }
    case TexelFormat::U16: {
      const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
      const auto u = static_cast<uint16_t>(c * 65535.0f + 0.5f);
      std::memcpy(base + 2 * i, &u, 2);
      return;
    }
    case TexelFormat::F16: {
      const uint16_t h = float_to_half(v);
      std::memcpy(base + 2 * i, &h, 2);
      return;
    }
    case TexelFormat::F32: std::memcpy(base + 4 * i, &v, 4); return;
  }
}

}  // namespace texel

// One level of an image: width x height x depth texels (depth = 6 faces for
// cube maps at every level), channels interleaved, rows top to bottom.
struct Level {
  uint32_t width = 1, height = 1, depth = 1;
  std::vector<uint8_t> bytes;
  // The level's texels widened once for the linear u8 lookups
  // (sample.cpp, linear_u8_level): 4 floats a texel, channel c =
  // kUnorm8[its byte] (the quotient a lookup computed per tap), channels
  // past the texture's count 0. Only u8 1D and 2D levels of at most
  // kMaxUnormCopyTexels texels have one (make_unorm_copy); empty otherwise.
  std::vector<float> unorm;
};

// The most texels of a level with a float copy (Level::unorm): 256 x 256,
// 1 MiB of floats; a texture's copies together are at most twice that (the
// levels of a chain halve). Larger levels are read from their bytes.
inline constexpr size_t kMaxUnormCopyTexels = size_t{256} * 256;

struct Texture::Data {
  formats::TextureTarget target = formats::TextureTarget::Tex2D;
  TexelFormat format = TexelFormat::U8;
  uint32_t channels = 4;
  Level base;  // level 0

  // Levels 1.. of the MIP chain. Written only under `mip_mutex` while
  // `mips_built` is false; read only after `mips_built` was seen true
  // (acquire), so concurrent samplers never see a chain half built.
  std::vector<Level> mips;
  std::atomic<bool> mips_built{false};
  std::mutex mip_mutex;
  // Whether base.unorm was made (or found not wanted) for the current
  // texels: written under `mip_mutex`, read with acquire before base.unorm
  // (ensure_base_unorm); set_texel clears both. The levels of the chain get
  // theirs as they are made (ensure_mips), published with mips_built.
  std::atomic<bool> base_unorm_made{false};

  size_t texel_count() const { return static_cast<size_t>(base.width) * base.height * base.depth; }
  // Builds the chain once (thread safe); returns with mips_built == true.
  void ensure_mips();
  // Makes base.unorm once for the current texels (thread safe), where the
  // texture wants one (make_unorm_copy).
  void ensure_base_unorm() {
    if (!base_unorm_made.load(std::memory_order_acquire)) make_base_unorm();
  }
  void make_base_unorm();
  // The level (0 = base); `level` must be < level_count() with the chain built.
  const Level& level(uint32_t l) const { return l == 0 ? base : mips[l - 1]; }
  uint32_t built_levels() const {
    return mips_built.load(std::memory_order_acquire) ? static_cast<uint32_t>(mips.size()) + 1 : 1;
  }
};

// Fills lv.unorm (Level::unorm) where the texture wants a float copy of
// this level: u8, 1D or 2D, at most kMaxUnormCopyTexels texels; else
// leaves it empty.
void make_unorm_copy(const Texture::Data& d, Level& lv);

// The number of levels a full chain of the texture has (down to 1x1x1 on
// the target's axes).
uint32_t full_level_count(const Texture::Data& d);

// The most bytes one texture may hold, its whole MIP chain included
// (docs/limits.md): checked by Texture::create, and so before a file's
// texels are read, from the sizes of its header.
inline constexpr uint64_t kMaxTextureBytes = uint64_t(1) << 30;

// The bytes of a texture of these sizes with its full MIP chain (every level
// halves width, and height unless 1D, and depth if 3D; cube maps keep their
// six faces).
uint64_t texture_bytes_with_mips(formats::TextureTarget target, TexelFormat format, uint32_t channels, uint32_t width,
                                 uint32_t height, uint32_t depth);

// The reference sampler (sample.cpp): the general implementation of the
// sampling rules, kept to check the specialized one against. Two paths:
// sample_per_lane takes any lookup; sample_staged takes linear (mag and
// min) 1D and 2D lookups of u8 textures and returns false, sampling
// nothing, for the rest. sample_reference takes any lookup through them.
void sample_per_lane(Texture::Data& data, const Sampler& s, const LookupArgs& args);
bool sample_staged(Texture::Data& data, const Sampler& s, const LookupArgs& args);
void sample_reference(Texture::Data& data, const Sampler& s, const LookupArgs& args);

// The specialized sampler (sample.cpp): plan_sampler chooses, once per
// (texture, sampler), the function of every stage of a lookup for the
// state that does not change between lookups: the texel format, target,
// channel count, filters, MIP filter and wrap of each axis, so a lookup
// runs no switch on that state per lane. It gives the bits of
// sample_reference for every lookup (tests/smash_texture/
// planned_sample_test.cpp). The stage functions work on a block of lanes
// (SampleBlock, sample.cpp).
struct SampleBlock;
// The index of SamplePlan::levels for a lookup's mode.
inline int lod_rule(Precision p) { return p == Precision::Reference ? 0 : 1; }
struct SamplePlan {
  Sampler sampler;
  // Runs one lookup of `args.lanes` lanes.
  void (*run)(Texture::Data& data, const SamplePlan& plan, const LookupArgs& args) = nullptr;
  // Each lane's level of detail and the level(s) it reads, by the rule of
  // the lookup's mode (SPEC 7.6; lod_rule): [0] reference's exact rule,
  // [1] the binary32 rule of accurate, fast and half (lod.h).
  void (*levels[2])(Texture::Data& data, const SamplePlan& plan, SampleBlock& b) = {nullptr, nullptr};
  // The taps of axis `axis` (0..2) for the block's lanes at their first
  // level (second == false) or at the second level of the lanes that blend
  // two (second == true).
  void (*taps[3])(SampleBlock& b, int axis, bool second) = {nullptr, nullptr, nullptr};
  // The weighted sum of the taps' texels of one level.
  void (*fetch)(SampleBlock& b, bool second) = nullptr;
};
SamplePlan plan_sampler(const Texture::Data& data, const Sampler& s);
inline void sample_planned(Texture::Data& data, const SamplePlan& plan, const LookupArgs& args) {
  plan.run(data, plan, args);
}

}  // namespace smash
