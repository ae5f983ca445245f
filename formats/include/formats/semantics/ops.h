// The meaning of each opcode (formats/SPEC.md 7), defined once.
//
// Each definition computes one lane's result from its source values (after
// swizzle, modifiers and the mode's load), before the mode's store. They
// are templates over the lane type T: a float or double scalar here; the
// interpreter applies them over rows of lanes in loops the compiler
// vectorizes, the host program and the compiler's folder over one lane. A
// definition that differs between precision modes takes the mode M
// (formats/semantics/modes.h); all others are the same in every mode.
//
// Nothing outside formats/semantics computes an opcode: the shader unit,
// the host program (libsmash) and the folder (libsh) call these.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "formats/semantics/math.h"

namespace formats::ops {

// The unsigned integer of a lane type's width.
template <class T> using Bits = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;

// ---- source modifiers (SPEC 7.1): sign-bit operations, exact for NaN -----
// IEEE 754's abs and negate, which change the sign bit only (NaN included),
// written as the operators rather than as integer operations on the bits:
// GCC 12's vectorizer miscompiles `x == bit_cast(bit_cast(x) ^ sign)` (a
// comparison of a value with its own negation, SEQ r0, i0, -i0) into a
// constant, which the native engine's differential test found.
template <class T> inline T modified(T x, bool abs, bool negate) {
  if (abs) x = std::fabs(x);
  if (negate) x = -x;
  return x;
}

// ---- per-component operations (SPEC 7.2): d.c = f(a.c, b.c, c'.c) --------
// Function objects, so a kernel can take one as a template argument. MIN
// and MAX are written as selects so the loops over lanes vectorize.
struct Mov {
  template <class T> T operator()(T x) const { return x; }
};
struct Add {
  template <class T> T operator()(T x, T y) const { return x + y; }
};
struct Mul {
  template <class T> T operator()(T x, T y) const { return x * y; }
};
// Not fused (reference, accurate): the product is rounded to the working
// precision before the add.
struct Mad {
  template <class T> T operator()(T x, T y, T z) const {
    const T p = x * y;
    return p + z;
  }
};
// Fused (one rounding of x*y + z), in a mode that says so (M::kFusedMad:
// fast). std::fma is exactly defined, so its bits are the same in every
// engine: an FMA instruction where the code is built for one (native code's
// AVX2 variant), the C library's fmaf otherwise.
struct MadFused {
  template <class T> T operator()(T x, T y, T z) const { return std::fma(x, y, z); }
  // Over rows of float lanes (the interpreter's form, math::fma_rows).
  static void rows(const float* x, const float* y, const float* z, float* r, uint32_t n) {
    math::fma_rows(x, y, z, r, n);
  }
};
template <class M> concept FusesMad = M::kFusedMad;
// Not fused, in a mode whose store rounds a number (M::kStoreRounds: half):
// the product is stored as a MUL's result is (M::store, to binary16), then
// added, so that a MAD gives the bits of the MUL and ADD it stands for and
// the compiler's fusing of the two (libsh's fuse_multiply_add) changes no
// image (SPEC 7.2, 7.9). In reference and accurate the store changes only a
// NaN, which the sum's own store makes canonical anyway, so Mad leaves it
// out there.
template <class M> struct MadStoredProduct {
  template <class T> T operator()(T x, T y, T z) const {
    const T p = M::store(x * y);
    return p + z;
  }
};
template <class M> concept StoreRounds = M::kStoreRounds;
// MAD's definition in mode M.
template <class M>
using MadOf = std::conditional_t<FusesMad<M>, MadFused, std::conditional_t<StoreRounds<M>, MadStoredProduct<M>, Mad>>;
// Exactly one NaN gives the other operand; min(+-0, -+0) = -0.
struct Min {
  template <class T> T operator()(T x, T y) const {
    T r = y < x ? y : x;
    r = x == y ? (std::signbit(x) ? x : y) : r;
    r = y != y ? x : r;
    return x != x ? y : r;
  }
};
// Exactly one NaN gives the other operand; max(+-0, -+0) = +0.
struct Max {
  template <class T> T operator()(T x, T y) const {
    T r = x < y ? y : x;
    r = x == y ? (std::signbit(x) ? y : x) : r;
    r = y != y ? x : r;
    return x != x ? y : r;
  }
};
struct Abs {
  template <class T> T operator()(T x) const { return std::fabs(x); }
};
// floor, bit for bit IEEE (+-0, +-inf and NaN unchanged).
struct Flr {
  template <class T> T operator()(T x) const { return math::floor_exact(x); }
};
struct Frc {
  template <class T> T operator()(T x) const { return x - math::floor_exact(x); }
};
struct Slt {
  template <class T> T operator()(T x, T y) const { return x < y ? T(1) : T(0); }
};
struct Sge {
  template <class T> T operator()(T x, T y) const { return x >= y ? T(1) : T(0); }
};
struct Seq {
  template <class T> T operator()(T x, T y) const { return x == y ? T(1) : T(0); }
};
struct Sne {
  template <class T> T operator()(T x, T y) const { return x != y ? T(1) : T(0); }
};
// -0 and NaN select the third source.
struct Cmp {
  template <class T> T operator()(T x, T y, T z) const { return x < T(0) ? y : z; }
};
// a*b + (1 - a)*c', this formula (not c' + a*(b - c')).
struct Lrp {
  template <class T> T operator()(T x, T y, T z) const {
    const T p = x * y;
    const T q = (T(1) - x) * z;
    return p + q;
  }
};

// ---- dot products (SPEC 7.2): summed left to right, each product and sum
// rounded. a(c), b(c) give component c of the sources. H (DPH) adds b.w.
template <int N, bool H, class A, class B> inline auto dot(const A& a, const B& b) {
  auto r = a(0) * b(0);
  for (int c = 1; c < N; ++c) {
    const auto p = a(c) * b(c);
    r = r + p;
  }
  if constexpr (H) r = r + b(3);
  return r;
}

// ---- 3-vector operations ---------------------------------------------------
// XPD: component k of a.xyz x b.xyz (k = 3: 0).
template <class A, class B> inline auto cross(const A& a, const B& b, int k) {
  using T = std::remove_cvref_t<decltype(a(0))>;
  switch (k) {
    case 0: return T(a(1) * b(2) - a(2) * b(1));
    case 1: return T(a(2) * b(0) - a(0) * b(2));
    case 2: return T(a(0) * b(1) - a(1) * b(0));
    default: return T(0);
  }
}
// NRM3's squared length, x*x + y*y + z*z left to right.
template <class A> inline auto length_squared3(const A& a) {
  auto d = a(0) * a(0);
  const auto y = a(1) * a(1);
  d = d + y;
  const auto z = a(2) * a(2);
  return d + z;
}
// NRM3: component k of a.xyz / |a.xyz| in mode M (k = 3: 0). A zero vector
// gives NaN (0/0).
template <class M, class A> inline typename M::T normalize3(const A& a, int k) {
  using T = typename M::T;
  if (k == 3) return T(0);
  return M::nrm(a(k), length_squared3(a));
}

// Scalar functions (SPEC 7.3) differ between modes: they are the mode's
// own (modes.h: M::rcp ... M::cos per lane, and batch forms over a lane
// group that are bit for bit the per-lane ones).

// ---- NOISE (SPEC 7.7): d[k] = noise_n(2^k p) -------------------------------
// The point component k samples: 2^k times the first `dims` coordinates,
// the others 0.
template <class T> struct NoisePoint {
  T x, y, z;
};
template <class T> inline NoisePoint<T> noise_point(int dims, int k, T px, T py, T pz) {
  const T s = T(1u << k);
  return {s * px, dims >= 2 ? s * py : T(0), dims >= 3 ? s * pz : T(0)};
}

// ---- quad derivatives (SPEC 7.4): lanes 4q..4q+3 of a quad are top-left,
// top-right, bottom-left, bottom-right; every lane's source is read,
// active or not. N lanes (a multiple of 4); U may be narrower than T
// (texture coordinates are float in every mode).
template <uint32_t N, class T, class U> inline void quad_ddx(const T* a, U* out) {
  for (uint32_t q = 0; q < N; q += 4) {
    const U top = static_cast<U>(a[q + 1] - a[q]);
    const U bottom = static_cast<U>(a[q + 3] - a[q + 2]);
    out[q] = top;
    out[q + 1] = top;
    out[q + 2] = bottom;
    out[q + 3] = bottom;
  }
}
template <uint32_t N, class T, class U> inline void quad_ddy(const T* a, U* out) {
  for (uint32_t q = 0; q < N; q += 4) {
    const U left = static_cast<U>(a[q + 2] - a[q]);
    const U right = static_cast<U>(a[q + 3] - a[q + 1]);
    out[q] = left;
    out[q + 1] = right;
    out[q + 2] = left;
    out[q + 3] = right;
  }
}

// ---- conditions (SPEC 7.5, 7.6) --------------------------------------------
// IF and BRK: true when a.x != 0 (NaN true, +-0 false).
template <class T> inline bool is_true(T x) { return x != T(0); }
// KIL: any component < 0 (NaN and -0 are not).
template <class T> inline bool kills(T x, T y, T z, T w) { return x < T(0) || y < T(0) || z < T(0) || w < T(0); }
// TXP: a coordinate divided by the component after the coordinate (IEEE).
template <class T> inline T project(T coordinate, T divisor) { return coordinate / divisor; }

}  // namespace formats::ops
