// The precision modes of the ISA (formats/SPEC.md 7, docs/precision.md):
// each is the lane type of its registers and the per-element operations
// that differ between modes (how a value is loaded into and stored in a
// register, and the scalar functions). Everything else is the same
// definition in every mode (formats/semantics/ops.h).
//
// The machine's shader units, its host program and the compiler's folder
// all compute through these; nothing else defines opcode arithmetic.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "formats/semantics/math.h"

namespace formats::modes {

// The batch forms of EX2, LG2, POW, SIN and COS (a shader unit passes a
// lane group at once) for a mode M without vector versions of its own:
// each lane through M's per-lane function. M's per-lane functions hide these
// names, so M brings them in with SMASH_LANE_BY_LANE.
template <class M, class T> struct LaneByLane {
  static void ex2(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = M::ex2(x[i]); }
  static void lg2(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = M::lg2(x[i]); }
  static void sin(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = M::sin(x[i]); }
  static void cos(const T* x, T* out, uint32_t n) { for (uint32_t i = 0; i < n; ++i) out[i] = M::cos(x[i]); }
  static void pow(const T* x, const T* y, T* out, uint32_t n) {
    for (uint32_t i = 0; i < n; ++i) out[i] = M::pow(x[i], y[i]);
  }
};
#define SMASH_LANE_BY_LANE(M, T)   \
  using LaneByLane<M, T>::ex2;     \
  using LaneByLane<M, T>::lg2;     \
  using LaneByLane<M, T>::sin;     \
  using LaneByLane<M, T>::cos;     \
  using LaneByLane<M, T>::pow

// Reference: fp64 registers, the host's double libm (the oracle the other
// modes are measured against; not bit-reproducible across libms).
struct Reference : LaneByLane<Reference, double> {
  SMASH_LANE_BY_LANE(Reference, double);
  using T = double;
  static constexpr const char* kName = "reference";
  // Applied to every value written to a register (temporary or output):
  // in every mode at least a NaN becomes the canonical NaN (SPEC 7.1).
  static T store(T x) { return math::canonical_nan(x); }
  // Applied to inputs and constants as they are loaded into registers (the
  // same NaN rule, so where a value lives never changes its bits).
  static T load(T x) { return math::canonical_nan(x); }
  static T rcp(T x) { return 1.0 / x; }
  static T rsq(T x) { return 1.0 / std::sqrt(x); }
  static T sqrt(T x) { return std::sqrt(x); }
  static T ex2(T x) { return std::exp2(x); }
  static T lg2(T x) { return std::log2(x); }
  static T pow(T x, T y) { return std::pow(x, y); }
  static T sin(T x) { return std::sin(x); }
  static T cos(T x) { return std::cos(x); }
  // NRM3: component x of a vector whose squared length is dot.
  static T nrm(T x, T dot) { return x / std::sqrt(dot); }
  // NOISE over n lanes: out[i] = noise(x[i], y[i], z[i]).
  static void noise(const T* x, const T* y, const T* z, T* out, uint32_t n) { math::perlin_noise(x, y, z, out, n); }
};

// Accurate: fp32, the machine's accurate transcendentals. rcp, sqrt and
// division are correctly rounded, so the IEEE operators are used inline
// (they vectorize).
struct Accurate {
  using T = float;
  static constexpr const char* kName = "accurate";
  static T store(T x) { return math::canonical_nan(x); }
  static T load(T x) { return math::canonical_nan(x); }
  static T rcp(T x) { return 1.0f / x; }
  static T rsq(T x) { return math::rsqrt_accurate(x); }
  static T sqrt(T x) { return std::sqrt(x); }
  static T ex2(T x) { return math::exp2_accurate(x); }
  static T lg2(T x) { return math::log2_accurate(x); }
  static T pow(T x, T y) { return math::pow_accurate(x, y); }
  static T sin(T x) { return math::sin_accurate(x); }
  static T cos(T x) { return math::cos_accurate(x); }
  // Over n lanes at once: the accurate functions' batch forms are vector
  // code, bit for bit the per-lane functions.
  static void ex2(const T* x, T* out, uint32_t n) { math::exp2_accurate(x, out, n); }
  static void lg2(const T* x, T* out, uint32_t n) { math::log2_accurate(x, out, n); }
  static void pow(const T* x, const T* y, T* out, uint32_t n) { math::pow_accurate(x, y, out, n); }
  static void sin(const T* x, T* out, uint32_t n) { math::sin_accurate(x, out, n); }
  static void cos(const T* x, T* out, uint32_t n) { math::cos_accurate(x, out, n); }
  static T nrm(T x, T dot) { return x / std::sqrt(dot); }
  static void noise(const T* x, const T* y, const T* z, T* out, uint32_t n) { math::perlin_noise(x, y, z, out, n); }
};

// Fast: binary32 registers with subnormals kept, as accurate, but a NaN
// in a register is any NaN: loads and stores are plain copies, and a NaN
// becomes the canonical one only as it leaves the machine (an output, a
// host-program result: leave() below). No opcode's result depends on a
// NaN's sign or payload (only on whether it is one), so the engines still
// agree bit for bit on everything that leaves. Cheaper arithmetic where it
// is deterministic: MAD fused (one rounding, std::fma: exactly defined, so
// the same bits everywhere), rsqrt and NRM3 as 1/sqrt in float, and short
// float polynomials for the transcendentals, inline and branch-free so that
// loops of them vectorize (fast_math.h).
struct Fast {
  using T = float;
  static constexpr const char* kName = "fast";
  static constexpr bool kFusedMad = true;
  static constexpr bool kAnyNaNInRegisters = true;
  static T store(T x) { return x; }
  static T load(T x) { return x; }
  static T rcp(T x) { return math::rcp_fast(x); }
  static T rsq(T x) { return math::rsqrt_fast(x); }
  static T sqrt(T x) { return math::sqrt_fast(x); }
  static T ex2(T x) { return math::exp2_fast(x); }
  static T lg2(T x) { return math::log2_fast(x); }
  static T pow(T x, T y) { return math::pow_fast(x, y); }
  static T sin(T x) { return math::sin_fast(x); }
  static T cos(T x) { return math::cos_fast(x); }
  static void ex2(const T* x, T* out, uint32_t n) { math::exp2_fast(x, out, n); }
  static void lg2(const T* x, T* out, uint32_t n) { math::log2_fast(x, out, n); }
  static void pow(const T* x, const T* y, T* out, uint32_t n) { math::pow_fast(x, y, out, n); }
  static void sin(const T* x, T* out, uint32_t n) { math::sin_fast(x, out, n); }
  static void cos(const T* x, T* out, uint32_t n) { math::cos_fast(x, out, n); }
  static T nrm(T x, T dot) { return x * math::rsqrt_fast(dot); }
  static void noise(const T* x, const T* y, const T* z, T* out, uint32_t n) { math::perlin_noise(x, y, z, out, n); }
};

// Half: every register holds a binary16 value. Inputs and constants are
// rounded to binary16 as they are loaded, every result as it is stored;
// the arithmetic between is fp32 with the accurate transcendentals. Because
// loads round too, where a value lives (an input read directly, or a copy
// in a temporary) never changes it, so the compiler's register choices
// cannot change an image. MAD's product is rounded to binary16 as a MUL's
// result is stored (kStoreRounds, ops::MadOf), so neither can the
// compiler's fusing of a MUL into an ADD.
struct Half : Accurate {
  static constexpr const char* kName = "half";
  static constexpr bool kStoreRounds = true;
  static T store(T x) { return math::canonical_nan(math::round_to_half(x)); }
  static T load(T x) { return math::canonical_nan(math::round_to_half(x)); }
};

// Whether mode M's registers may hold any NaN (fast), so that its values
// must be made canonical as they leave the machine; in the other modes
// store() already did. leave(x): a register's value as it leaves (an
// output, a host-program result), in every mode.
template <class M> concept AnyNaNInRegisters = M::kAnyNaNInRegisters;
template <class T> inline T leave(T x) { return math::canonical_nan(x); }

// The modes by name at run time, in the order of smash::Precision and the
// C ABI's SMASH_PRECISION_*.
enum class Mode : uint8_t { Reference = 0, Accurate = 1, Fast = 2, Half = 3 };
inline constexpr Mode kAllModes[] = {Mode::Reference, Mode::Accurate, Mode::Fast, Mode::Half};

// f(M{}) for the mode's type M.
template <class F> decltype(auto) with_mode(Mode m, F&& f) {
  switch (m) {
    case Mode::Reference: return f(Reference{});
    case Mode::Fast: return f(Fast{});
    case Mode::Half: return f(Half{});
    case Mode::Accurate: break;
  }
  return f(Accurate{});
}

}  // namespace formats::modes
