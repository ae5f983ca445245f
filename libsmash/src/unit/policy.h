// Precision policies of the shader unit (internal): the scalar type and the
// per-element operations that differ between modes. Everything else (the
// arithmetic itself) is the same template code in every mode.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "smash_math.h"

namespace smash::unit {

// The batch forms of EX2, LG2, POW, SIN and COS (the shader unit passes a
// lane group at once) for a policy P without vector versions of its own:
// each lane through P's per-lane function. P's per-lane functions hide these
// names, so P brings them in with SMASH_LANE_BY_LANE.
template <class P, class T> struct LaneByLane {
  static void ex2(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = P::ex2(x[i]); }
  static void lg2(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = P::lg2(x[i]); }
  static void sin(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = P::sin(x[i]); }
  static void cos(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = P::cos(x[i]); }
  static void pow(const T* x, const T* y, T* out, uint32_t n) {
    for (uint32_t i = 0; i < n; ++i) out[i] = P::pow(x[i], y[i]);
  }
};
#define SMASH_LANE_BY_LANE(P, T)   \
  using LaneByLane<P, T>::ex2;     \
  using LaneByLane<P, T>::lg2;     \
  using LaneByLane<P, T>::sin;     \
  using LaneByLane<P, T>::cos;     \
  using LaneByLane<P, T>::pow

// Reference: fp64 registers, the host's double libm.
struct ReferencePolicy : LaneByLane<ReferencePolicy, double> {
  SMASH_LANE_BY_LANE(ReferencePolicy, double);
  using T = double;
  static constexpr bool kStoreTransform = false;
  static T store(T x) { return x; }
  // Applied to inputs and constants as they are loaded into registers.
  static T load(T x) { return x; }
  // load is the identity on float registers: inputs are copied as they are.
  static constexpr bool kLoadIsCopy = false;
  static T rcp(T x) { return 1.0 / x; }
  static T rsq(T x) { return 1.0 / std::sqrt(x); }
  static T sqrt(T x) { return std::sqrt(x); }
  static T ex2(T x) { return std::exp2(x); }
  static T lg2(T x) { return std::log2(x); }
  static T pow(T x, T y) { return std::pow(x, y); }
  static T sin(T x) { return std::sin(x); }
  static T cos(T x) { return std::cos(x); }
  // NRM3: x * nrm_factor(dot) computed as x / sqrt(dot).
  static T nrm(T x, T dot) { return x / std::sqrt(dot); }
  // NOISE over n lanes: out[i] = noise(x[i], y[i], z[i]).
  static void noise(const T* x, const T* y, const T* z, T* out, uint32_t n) { math::perlin_noise(x, y, z, out, n); }
};

// Accurate: fp32, the machine's accurate transcendentals. rcp, sqrt and
// division are correctly rounded in smash_math, so the IEEE operators give
// the same bits and are used inline (they vectorize).
struct AccuratePolicy {
  using T = float;
  static constexpr bool kStoreTransform = false;
  static T store(T x) { return x; }
  static T load(T x) { return x; }
  static constexpr bool kLoadIsCopy = true;
  static T rcp(T x) { return 1.0f / x; }
  static T rsq(T x) { return math::rsqrt_accurate(x); }
  static T sqrt(T x) { return std::sqrt(x); }
  static T ex2(T x) { return math::exp2_accurate(x); }
  static T lg2(T x) { return math::log2_accurate(x); }
  static T pow(T x, T y) { return math::pow_accurate(x, y); }
  static T sin(T x) { return math::sin_accurate(x); }
  static T cos(T x) { return math::cos_accurate(x); }
  // Over n lanes at once: the accurate functions' batch forms are vector code.
  static void ex2(const T* x, T* out, uint32_t n) { math::exp2_accurate(x, out, n); }
  static void lg2(const T* x, T* out, uint32_t n) { math::log2_accurate(x, out, n); }
  static void pow(const T* x, const T* y, T* out, uint32_t n) { math::pow_accurate(x, y, out, n); }
  static void sin(const T* x, T* out, uint32_t n) { math::sin_accurate(x, out, n); }
  static void cos(const T* x, T* out, uint32_t n) { math::cos_accurate(x, out, n); }
  static T nrm(T x, T dot) { return x / std::sqrt(dot); }
  static void noise(const T* x, const T* y, const T* z, T* out, uint32_t n) { math::perlin_noise(x, y, z, out, n); }
};


// Fast: fp32, cheap approximations, every result flushed to zero when
// denormal.
struct FastPolicy : LaneByLane<FastPolicy, float> {
  SMASH_LANE_BY_LANE(FastPolicy, float);
  using T = float;
  static constexpr bool kStoreTransform = true;
  static T store(T x) { return math::flush_denormal(x); }
  // SPEC 7.1: in a flush-to-zero mode a subnormal input counts as a zero of
  // the same sign, so subnormal inputs and constants are flushed on load.
  static T load(T x) { return math::flush_denormal(x); }
  static constexpr bool kLoadIsCopy = false;
  static T rcp(T x) { return math::rcp_fast(x); }
  static T rsq(T x) { return math::rsqrt_fast(x); }
  static T sqrt(T x) { return math::sqrt_fast(x); }
  static T ex2(T x) { return math::exp2_fast(x); }
  static T lg2(T x) { return math::log2_fast(x); }
  static T pow(T x, T y) { return math::pow_fast(x, y); }
  static T sin(T x) { return math::sin_fast(x); }
  static T cos(T x) { return math::cos_fast(x); }
  static T nrm(T x, T dot) { return x * math::rsqrt_fast(dot); }
  static void noise(const T* x, const T* y, const T* z, T* out, uint32_t n) { math::perlin_noise(x, y, z, out, n); }
};

// Half: fp32 arithmetic (accurate transcendentals), binary16 storage of
// every value written to a temporary or an output.
struct HalfPolicy : AccuratePolicy {
  static constexpr bool kStoreTransform = true;
  static T store(T x) { return math::round_to_half(x); }
};

}  // namespace smash::unit
