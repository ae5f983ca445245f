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
//
// Cube maps (below): the face selection both rules share (cube_project),
// and the binary32 rule's face coordinates and their derivatives
// (lod32::cube_lane), whose lambda is the rule above of the face's 2 axes.
#pragma once

#include <bit>
#include <cmath>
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

// ---------------------------------------------------------------------------
// Cube maps (formats/SPEC.md 7.6, "Cube maps"; the table in sample.cpp's
// header comment). Face selection and the projection on the face are
// comparisons, selections and sign changes of floats, all exact; the exact
// rule (reference: sample.cpp's select_face, which goes on in double) and
// the binary32 rule (accurate, fast, half: cube_project and cube_lane
// below) make the same comparisons, so they pick the same face and the
// same sc, tc, ma for every direction (ties, signed zeros, NaN and inf
// included; tests/smash_texture/cube_binary32_test.cpp checks it against
// both samplers). The rules differ only in the arithmetic that follows.
namespace smash {

// A direction r and its derivatives d[d/dx, d/dy][component] on the face
// they select: the face, sc and tc (the face axes' components with the
// table's signs), ma = |r[major]|, and their derivatives (dma: of |ma|).
struct CubeProjection {
  uint32_t face = 0;
  float sc = 0.0f, tc = 0.0f, ma = 0.0f;
  float dsc[2] = {0.0f, 0.0f}, dtc[2] = {0.0f, 0.0f}, dma[2] = {0.0f, 0.0f};
};

// a where `take_a`, else b. kLanes (code in a loop of lanes, to be vector
// code): by bit masks, as GCC if-converts chains of ?: on one condition
// only sometimes, and a branch keeps the loop scalar; else (one lane at a
// time) by ?:, which scalar code does in fewer instructions.
template <bool kLanes>
[[gnu::always_inline]] inline float lane_select(bool take_a, float a, float b) {
  if constexpr (!kLanes) return take_a ? a : b;
  const uint32_t m = 0u - static_cast<uint32_t>(take_a);
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & m) | (std::bit_cast<uint32_t>(b) & ~m));
}

// The major axis: x where |x| >= |y| and |x| >= |z|, else y where |y| >=
// |z|, else z (so ties go to x, then y; a comparison with a NaN is false).
// Selections (lane_select) on those two conditions, no branches where
// kLanes; the signs are multiplications by +-1 (exact).
template <bool kDerivs, bool kLanes = false>
[[gnu::always_inline]] inline CubeProjection cube_project(const float (&r)[3], const float (&d)[2][3]) {
  const float rx = r[0], ry = r[1], rz = r[2];
  const float ax = std::fabs(rx), ay = std::fabs(ry), az = std::fabs(rz);
  const bool x_major = (ax >= ay) & (ax >= az);
  const bool y_over_z = ay >= az;  // y is the major axis where x is not
  // The major component, and the components of sc's axis (z on the x faces,
  // else x) and of tc's (z on the y faces, else y), of r or of a derivative.
  const auto major = [&](float vx, float vy, float vz) [[gnu::always_inline]] {
    return lane_select<kLanes>(x_major, vx, lane_select<kLanes>(y_over_z, vy, vz));
  };
  const auto s_axis = [&](float vx, float vz) [[gnu::always_inline]] { return lane_select<kLanes>(x_major, vz, vx); };
  const auto t_axis = [&](float vy, float vz) [[gnu::always_inline]] {
    return lane_select<kLanes>(x_major, vy, lane_select<kLanes>(y_over_z, vz, vy));
  };
  const float rm = major(rx, ry, rz);
  const bool neg = rm < 0.0f;  // -0 and NaN read as positive
  const float sm = lane_select<kLanes>(neg, -1.0f, 1.0f);  // d|ma| = sm * d ma
  // The table's signs: sc = +x -rz, -x +rz, +-y +rx, +z +rx, -z -rx;
  // tc = +-x -ry, +y +rz, -y -rz, +-z -ry.
  const float ss = lane_select<kLanes>(x_major, -sm, lane_select<kLanes>(y_over_z, 1.0f, sm));
  const float st = lane_select<kLanes>(x_major, -1.0f, lane_select<kLanes>(y_over_z, sm, -1.0f));
  CubeProjection p;
  p.face = (x_major ? 0u : (y_over_z ? 2u : 4u)) + (neg ? 1u : 0u);
  p.sc = ss * s_axis(rx, rz), p.tc = st * t_axis(ry, rz), p.ma = std::fabs(rm);
  if constexpr (kDerivs) {
#pragma GCC unroll 2
    for (int k = 0; k < 2; ++k) {
      p.dsc[k] = ss * s_axis(d[k][0], d[k][2]), p.dtc[k] = st * t_axis(d[k][1], d[k][2]);
      p.dma[k] = sm * major(d[k][0], d[k][1], d[k][2]);
    }
  }
  return p;
}

}  // namespace smash

namespace smash::lod32 {

// The binary32 cube rule: a lane's face, face coordinates s, t and lambda.
//
//   qs = sc / ma, qt = tc / ma, s = 0.5 * (qs + 1), t = 0.5 * (qt + 1)
//   ds[k] = 0.5 * ((dsc[k] - qs * dma[k]) / ma)     (dt[k] alike)
//
// each operation one binary32 rounding, as written (the quotient rule,
// d(sc / ma) = (dsc - (sc / ma) dma) / ma, in a form with no ma * ma to
// overflow); ma == 0 (a zero direction) reads s = t = 1/2 with zero
// derivatives, as the exact rule. lambda is rho2<2> and lambda above of
// (ds, dt) and the face's size.
struct CubeLane {
  uint32_t face = 0;
  float s = 0.5f, t = 0.5f;
  float lambda = 0.0f;
};

// The face derivatives dd[d/dx, d/dy][s, t] by the rule above (dd[k][2] = 0).
template <bool kLanes = false>
[[gnu::always_inline]] inline void cube_derivatives(const CubeProjection& p, float (&dd)[2][3]) {
  const float qs = p.sc / p.ma, qt = p.tc / p.ma;
  const bool zero = p.ma == 0.0f;
#pragma GCC unroll 2
  for (int k = 0; k < 2; ++k) {
    const float ds = 0.5f * ((p.dsc[k] - qs * p.dma[k]) / p.ma);
    const float dt = 0.5f * ((p.dtc[k] - qt * p.dma[k]) / p.ma);
    dd[k][0] = lane_select<kLanes>(zero, 0.0f, ds), dd[k][1] = lane_select<kLanes>(zero, 0.0f, dt), dd[k][2] = 0.0f;
  }
}

// Lane r, d (derivatives read only where kLod: the level of detail
// matters), bias, size: level 0's width and height (size[2] unused).
// kLanes: in a loop of lanes (lane_select); the same values either way.
template <bool kLod, bool kLanes = false>
[[gnu::always_inline]] inline CubeLane cube_lane(const float (&r)[3], const float (&d)[2][3], float bias,
                                                 const float (&size)[3]) {
  const CubeProjection p = cube_project<kLod, kLanes>(r, d);
  const float qs = p.sc / p.ma, qt = p.tc / p.ma;
  const bool zero = p.ma == 0.0f;
  CubeLane lane;
  lane.face = p.face;
  lane.s = lane_select<kLanes>(zero, 0.5f, 0.5f * (qs + 1.0f));
  lane.t = lane_select<kLanes>(zero, 0.5f, 0.5f * (qt + 1.0f));
  if constexpr (kLod) {
    float dd[2][3];
    cube_derivatives<kLanes>(p, dd);
    lane.lambda = lambda(bias, rho2<2>(dd, size));
  } else {
    lane.lambda = lambda(bias);
  }
  return lane;
}

}  // namespace smash::lod32
