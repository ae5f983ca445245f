// Helpers of the texture tests: one-lane and many-lane lookups.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <vector>

#include "smash/texture.h"

namespace smash_texture_test {

using smash::LookupArgs;
using smash::Sampler;
using smash::Texture;

struct Derivs {
  std::array<float, 3> dx{}, dy{};
};

// A batch of lookups in SoA form.
struct Batch {
  explicit Batch(uint32_t n) : lanes(n) {
    for (auto& c : coord) c.assign(n, 0.0f);
    for (auto& c : ddx) c.assign(n, 0.0f);
    for (auto& c : ddy) c.assign(n, 0.0f);
    bias.assign(n, 0.0f);
    active.assign(n, 1u);
    for (auto& c : out) c.assign(n, -7.0f);
  }
  uint32_t lanes;
  std::array<std::vector<float>, 4> coord, ddx, ddy, out;
  std::vector<float> bias;
  std::vector<uint32_t> active;

  // precision: the draw's mode, which chooses the LOD rule (SPEC 7.6).
  LookupArgs args(bool derivs, bool with_bias, bool with_active = false,
                  smash::Precision precision = smash::Precision::Reference) {
    LookupArgs a;
    a.lanes = lanes;
    a.precision = precision;
    for (int c = 0; c < 4; ++c) {
      a.coord[c] = coord[c].data();
      a.out[c] = out[c].data();
      if (derivs) a.ddx[c] = ddx[c].data(), a.ddy[c] = ddy[c].data();
    }
    a.bias = with_bias ? bias.data() : nullptr;
    a.active = with_active ? active.data() : nullptr;
    return a;
  }
  std::array<float, 4> result(uint32_t l) const { return {out[0][l], out[1][l], out[2][l], out[3][l]}; }
};

inline std::array<float, 4> lookup(const Texture& t, const Sampler& s, float x, float y = 0.0f, float z = 0.0f,
                                   const Derivs* d = nullptr, const float* bias = nullptr) {
  Batch b(1);
  b.coord[0][0] = x, b.coord[1][0] = y, b.coord[2][0] = z;
  if (d) {
    for (int c = 0; c < 3; ++c) b.ddx[c][0] = d->dx[c], b.ddy[c][0] = d->dy[c];
  }
  if (bias) b.bias[0] = *bias;
  t.sample(s, b.args(d != nullptr, bias != nullptr));
  return b.result(0);
}

inline Sampler sampler(smash::Filter f, smash::Wrap w, smash::MipFilter mip = smash::MipFilter::None) {
  Sampler s;
  s.mag = s.min = f;
  s.mip = mip;
  s.wrap = {w, w, w};
  return s;
}

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A coordinate for the bit-for-bit comparisons of two samplers: special
// values (signed zeros, infinities, NaN, huge and tiny magnitudes, the
// edges of exact float integers), texel centres and edges of small sizes,
// magnitudes on both sides of 2^-15 (the fixed-point reduction's edge), and
// plain values.
inline float random_coord(std::mt19937& rng) {
  const float special[] = {0.0f,      -0.0f,     1.0f,         -1.0f,       0.5f,        2.0f,        -1e-30f,
                           1e-30f,    1e30f,     -1e30f,       kInf,        -kInf,       kNaN,        0.999999f,
                           1.000001f, -0.5f,     8388607.5f,   8388609.0f,  -8388607.5f, 16777216.0f, 16777218.0f,
                           0x1p-15f,  -0x1p-15f, 0x1.fffffep-16f, -0x1.fffffep-16f, 1e-40f, -1e-40f, 0x1p24f};
  std::uniform_int_distribution<int> kind(0, 11);
  switch (kind(rng)) {
    case 0: return special[std::uniform_int_distribution<size_t>(0, std::size(special) - 1)(rng)];
    case 1: return std::uniform_real_distribution<float>(-1e6f, 1e6f)(rng);
    case 2: {  // texel centres and edges of small sizes, where weights are 0
      const int n = std::uniform_int_distribution<int>(1, 16)(rng);
      const int k = std::uniform_int_distribution<int>(-2 * n, 2 * n)(rng);
      return (static_cast<float>(k) + (kind(rng) < 6 ? 0.5f : 0.0f)) / static_cast<float>(n);
    }
    case 3: {  // small magnitudes on both sides of 2^-15, the fixed point's edge
      const float m = std::ldexp(1.0f, std::uniform_int_distribution<int>(-40, -10)(rng)) *
                      std::uniform_real_distribution<float>(1.0f, 2.0f)(rng);
      return kind(rng) < 6 ? m : -m;
    }
    case 4: return std::uniform_real_distribution<float>(-2e7f, 2e7f)(rng);
    default: return std::uniform_real_distribution<float>(-3.0f, 3.0f)(rng);
  }
}

// A derivative for those comparisons: zero, NaN, inf, a subnormal, powers
// of two and values a few ulps from one (levels of detail at or next to an
// integer), and plain magnitudes 2^-14 .. 2^4 of either sign.
inline float random_derivative(std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 19);
  const int k = kind(rng);
  if (k == 0) return 0.0f;
  if (k == 1) return kNaN;
  if (k == 2) return kInf;
  if (k == 3) return 1e-42f;  // subnormal
  float mag;
  if (k < 8) {  // a power of two, or a few ulps from one: lambda at or next to an integer
    mag = std::ldexp(1.0f, std::uniform_int_distribution<int>(-14, 4)(rng));
    const int ulps = std::uniform_int_distribution<int>(-2, 2)(rng);
    for (int u = 0; u < ulps; ++u) mag = std::nextafter(mag, kInf);
    for (int u = 0; u > ulps; --u) mag = std::nextafter(mag, 0.0f);
  } else {
    mag = std::pow(2.0f, std::uniform_real_distribution<float>(-14.0f, 4.0f)(rng));
  }
  return kind(rng) < 10 ? mag : -mag;
}

}  // namespace smash_texture_test
