// The binary32 level of detail (formats/SPEC.md 7.6, "Level of detail"):
// the rule of accurate, fast and half, which the specialized sampler and
// the reference sampler's non-reference path share (sample.cpp). Reference
// keeps the exact rule in double (sample.cpp's lod_rho and lod_lambda).
//
//   v[k][c]  = d[k][c] * size[c]                  k = d/dx, d/dy; c < dims
//   len2[k]  = (v[k][0] * v[k][0] + v[k][1] * v[k][1]) + v[k][2] * v[k][2]
//   rho2     = len2[1] if it is NaN, else max(len2[0], len2[1])
//   lambda   = bias + 0.5 * log2_fast(rho2)       NaN reads as 0
//
// each operation one binary32 rounding, left to right as written (the sum
// of one or two terms where dims is 1 or 2). rho2 is rho squared, so no
// square root: log2(rho) = log2(rho2) / 2, and the halving is exact.
// log2_fast is the fast mode's LG2 (formats/semantics/fast_math.h: the
// exponent, and an atanh series in float for the significand; exact where
// rho2 is a power of two, no libm), so a lane's lambda is a few binary32
// operations, branch free, and a loop over lanes is vector code. The MIP
// level and blend weight come from this lambda in binary32 (pick_levels).
#pragma once

#include <cstdint>

#include "formats/semantics/math.h"

namespace smash::lod32 {

// rho2 (above) from the derivatives dd[d/dx, d/dy][axis] of the Dims
// filtered coordinates and the sizes of level 0 on those axes. Dims is a
// constant so that the loops unroll: a loop of lanes over it is vector code.
template <int Dims>
[[gnu::always_inline]] inline float rho2(const float (&dd)[2][3], const float (&size)[3]) {
  float len2[2] = {0.0f, 0.0f};
#pragma GCC unroll 2
  for (int k = 0; k < 2; ++k) {
#pragma GCC unroll 3
    for (int c = 0; c < Dims; ++c) {
      const float v = dd[k][c] * size[c];
      len2[k] += v * v;
    }
  }
  // A NaN in either vector makes lambda NaN (read as 0, SPEC 7.6): the
  // comparison alone would drop a NaN len2[1]. Both comparisons are made
  // whatever their values (a comparison made only on one arm would keep
  // GCC from turning the choice into a vector blend).
  const float l0 = len2[0], l1 = len2[1];
  const float longer = l0 < l1 ? l1 : l0;
  const bool nan1 = l1 != l1;
  return nan1 ? l1 : longer;
}

// lambda (above) from rho2 and the bias; a NaN lambda reads as 0.
[[gnu::always_inline]] inline float lambda(float bias, float rho2) {
  const float lam = bias + 0.5f * formats::math::log2_fast(rho2);
  return lam != lam ? 0.0f : lam;
}

// lambda without derivatives: the bias (NaN reads as 0).
[[gnu::always_inline]] inline float lambda(float bias) { return bias != bias ? 0.0f : bias; }

}  // namespace smash::lod32
