// Helpers of the texture tests: one-lane and many-lane lookups.
#pragma once

#include <array>
#include <cstdint>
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

  LookupArgs args(bool derivs, bool with_bias, bool with_active = false) {
    LookupArgs a;
    a.lanes = lanes;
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

}  // namespace smash_texture_test
