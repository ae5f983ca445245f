// The `fast` precision mode's transcendentals (formats/SPEC.md 7.3,
// docs/precision.md), inline: short float polynomials written without
// branches, so that a loop of them over a gang's or a chunk's lanes is
// vector code in the interpreter and in native code alike, with the same
// bits at every vector width (each is a fixed sequence of IEEE binary32
// operations and exact integer and bit operations; -ffp-contract=off, so
// no compiler fuses them). Only sin and cos of a finite |x| > 4096 leave
// the inline code: those lanes go to the out-of-line sin_fast/cos_fast
// (formats/src/math/transcendental.cpp), which reduce the argument with
// accurate's reduction.
//
// Also here: the bit helpers and C pow's special cases that the accurate
// functions (transcendental.cpp) share with these.
#pragma once

#include <bit>
#include <cstdint>

#include "formats/semantics/math.h"  // which includes this header at its end

namespace formats::math {

namespace detail {

#if defined(__GNUC__)
#define SMASH_MATH_INLINE [[gnu::always_inline]] inline
#else
#define SMASH_MATH_INLINE inline
#endif

// All ones where c holds. The functions below choose between results with
// bit masks: GCC vectorizes a blend of bits, not a select whose arm is an
// FP operation (it may trap, so it is not speculated).
SMASH_MATH_INLINE std::uint32_t mask_of(bool c) { return 0u - static_cast<std::uint32_t>(c); }
SMASH_MATH_INLINE std::uint32_t blend(std::uint32_t m, std::uint32_t a, std::uint32_t b) { return (a & m) | (b & ~m); }
SMASH_MATH_INLINE std::uint64_t blend(std::uint64_t m, std::uint64_t a, std::uint64_t b) { return (a & m) | (b & ~m); }
SMASH_MATH_INLINE std::uint32_t fbits(float x) { return std::bit_cast<std::uint32_t>(x); }
SMASH_MATH_INLINE float fvalue(std::uint32_t b) { return std::bit_cast<float>(b); }

inline constexpr std::uint32_t kOneBits = 0x3f800000u, kInfBits = 0x7f800000u, kNaNBits = 0x7fc00000u;

// Round to nearest integer (ties to even), |t| < 2^22.
SMASH_MATH_INLINE float round_f(float t) {
  constexpr float kMagic = 0x1.8p23f;
  return (t + kMagic) - kMagic;
}

// ---- pow's special cases (ISO C Annex F.10.4.4), shared by every fp32 mode.
struct PowCase {
  std::uint32_t special;  // all ones where the result is `value`, not |x|^y
  std::uint32_t value;    // the special result
  std::uint32_t sign;     // the sign bit of the result where it is +-|x|^y
};
SMASH_MATH_INLINE PowCase pow_case(float x, float y) {
  using u32 = std::uint32_t;
  using i32 = std::int32_t;
  const u32 xb = fbits(x), yb = fbits(y);
  // |x| and |y| as integers order like the floats, NaN above inf.
  const i32 axb = static_cast<i32>(xb & 0x7fffffffu), ayb = static_cast<i32>(yb & 0x7fffffffu);
  // Whether y is an integer and odd: |y| >= 2^24 is an even integer (as are
  // inf and NaN here, whose results do not use it); below, the conversion is
  // in range and exact for integers.
  // (The mask comes from the bits: GCC would make ay < 2^24 a branch
  // around the conversions, which does not vectorize.)
  const u32 small = top_bit_mask(static_cast<u32>(ayb) - fbits(0x1p24f));
  const float ay_small = fvalue(static_cast<u32>(ayb) & small);
  const i32 iy = static_cast<i32>(ay_small);
  const u32 integer = mask_of(static_cast<float>(iy) == ay_small);
  const u32 sign = xb & 0x80000000u & integer & (0u - static_cast<u32>(iy & 1));  // x < 0, y odd
  // y > 0 where it is used (y is neither 0 nor NaN there).
  const u32 y_pos = mask_of((yb >> 31) == 0);
  // From the lowest priority up, each case overriding those before.
  u32 special = mask_of((xb >> 31) != 0) & ~integer;  // x < 0, y not an integer
  u32 value = kNaNBits;
  const u32 x_inf = mask_of(axb == 0x7f800000);
  value = blend(x_inf, blend(y_pos, kInfBits, 0u) ^ sign, value);
  const u32 x_zero = mask_of(axb == 0);
  value = blend(x_zero, blend(y_pos, 0u, kInfBits) ^ sign, value);
  const u32 y_inf = mask_of(ayb == 0x7f800000);
  const u32 grows = mask_of((axb > 0x3f800000) == ((yb >> 31) == 0));  // |x| > 1 and y = +inf, or < 1 and -inf
  value = blend(y_inf, blend(mask_of(axb == 0x3f800000), kOneBits, blend(grows, kInfBits, 0u)), value);
  const u32 nan = mask_of((axb > 0x7f800000) | (ayb > 0x7f800000));
  value = blend(nan, kNaNBits, value);
  const u32 one = mask_of((xb == kOneBits) | (ayb == 0));  // even for NaN
  value = blend(one, kOneBits, value);
  special |= x_inf | x_zero | y_inf | nan | one;
  return {special, value, sign};
}
// The result given |x|^y computed for finite x != 0, finite y != 0 (any
// value elsewhere).
SMASH_MATH_INLINE float pow_result(const PowCase& c, float abs_pow) {
  return fvalue(blend(c.special, c.value, fbits(abs_pow) ^ c.sign));
}

// ---- fast kernels ------------------------------------------------------------

// 2^x for x in [-150, 129] (any other x gives some value): x = k + f with
// k = round(x), |f| <= 1/2, the degree-6 polynomial of 2^f (Cephes exp2f
// coefficients), then the exact scaling by 2^k in two factors 2^(k>>1) and
// 2^(k - (k>>1)), both normal, so a result below FLT_MIN is rounded once to
// a subnormal (as accurate keeps them) and one above FLT_MAX becomes inf.
SMASH_MATH_INLINE float exp2_fast_kernel(float x) {
  const float kf = round_f(x);
  const float f = x - kf;  // exact
  float p = 1.535336188319500e-4f;
  p = p * f + 1.339887440266574e-3f;
  p = p * f + 9.618437357674640e-3f;
  p = p * f + 5.550332471162809e-2f;
  p = p * f + 2.402264791363012e-1f;
  p = p * f + 6.931472028550421e-1f;
  p = p * f + 1.0f;
  const std::int32_t k = static_cast<std::int32_t>(kf);
  const std::int32_t k1 = k >> 1, k2 = k - k1;  // in [-75, 65]
  const float s1 = fvalue(static_cast<std::uint32_t>(k1 + 127) << 23);
  const float s2 = fvalue(static_cast<std::uint32_t>(k2 + 127) << 23);
  return (p * s1) * s2;
}

// log2(x) for a positive finite x (subnormals included; any other x gives
// some value): a subnormal is first scaled by 2^23 (exact), then x = 2^e m
// with m in (sqrt(1/2), sqrt(2)], s = (m - 1)/(m + 1) and the atanh series
// 2/ln2 (s + s^3/3 + ... + s^9/9) in float.
SMASH_MATH_INLINE float log2_fast_kernel(float x) {
  using u32 = std::uint32_t;
  using i32 = std::int32_t;
  const u32 subnormal = mask_of(fbits(x) < 0x00800000u);
  const float xn = x * fvalue(blend(subnormal, fbits(0x1p23f), kOneBits));
  const u32 b = fbits(xn);
  const i32 e0 = static_cast<i32>(b >> 23) - 127 - static_cast<i32>(subnormal & 23u);
  const float m0 = fvalue((b & 0x7fffffu) | 0x3f800000u);
  const u32 above = mask_of(m0 > 1.41421356f);
  const float m = m0 * fvalue(blend(above, fbits(0.5f), kOneBits));  // exact
  const i32 e = e0 + static_cast<i32>(above & 1u);
  const float s = (m - 1.0f) / (m + 1.0f);
  const float s2 = s * s;
  // 2/(ln2 (2k+1)), k = 0..4
  float p = 0.32059889797532527f;
  p = p * s2 + 0.41219858311113255f;
  p = p * s2 + 0.57707801635558536f;
  p = p * s2 + 0.96179669392597560f;
  p = p * s2 + 2.8853900817779268f;
  return static_cast<float>(e) + s * p;
}

// Cephes sinf/cosf polynomials on |r| <= pi/4.
SMASH_MATH_INLINE float sin_poly_fast(float r) {
  const float z = r * r;
  return r + (r * z) * ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f);
}
SMASH_MATH_INLINE float cos_poly_fast(float r) {
  const float z = r * r;
  return (1.0f - 0.5f * z) +
         (z * z) * ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f);
}

// sin (kCos false) or cos of x, given |x| = (4N + q) pi/2 + r: the
// polynomial of the quadrant, its sign, sin's odd symmetry.
template <bool kCos> SMASH_MATH_INLINE float sin_cos_fast_from_reduced(float x, std::uint32_t q, float r) {
  const std::uint32_t quadrant = q + (kCos ? 1u : 0u);  // cos(x) = sin(x + pi/2)
  const std::uint32_t odd = 0u - (quadrant & 1u);
  const std::uint32_t v = blend(odd, fbits(cos_poly_fast(r)), fbits(sin_poly_fast(r)));
  const std::uint32_t sign = ((quadrant & 2u) << 30) ^ (kCos ? 0u : fbits(x) & 0x80000000u);
  return fvalue(v ^ sign);
}

// The largest |x| the inline reduction takes: for |x| <= 4096, k < 2^12,
// so k times each part of pi/2 below is exact.
inline constexpr float kFastReductionLimit = 4096.0f;

// sin or cos of x for |x| <= 4096 (float Cody-Waite reduction by pi/2 in
// three parts of 11, 11 and 24 bits), and NaN for +-inf and NaN; any other
// x gives some value (sin_fast/cos_fast take those).
template <bool kCos> SMASH_MATH_INLINE float sin_cos_fast_kernel(float x) {
  constexpr float kMagic = 0x1.8p23f;
  constexpr float kF1 = 1.5703125f, kF2 = 0x1.fb4p-12f, kF3 = 7.54978995489188216e-8f;
  const std::uint32_t ab = fbits(x) & 0x7fffffffu;
  const float ax = fvalue(ab & mask_of(fvalue(ab) <= kFastReductionLimit));  // 0 beyond, and for inf, NaN
  const float shifted = ax * 0.636619772f + kMagic;  // round(ax 2/pi): its low bits are the quadrant
  const float kf = shifted - kMagic;
  const float r = ((ax - kf * kF1) - kf * kF2) - kf * kF3;
  const float v = sin_cos_fast_from_reduced<kCos>(x, fbits(shifted) & 3u, r);
  return fvalue(blend(mask_of(ab >= kInfBits), kNaNBits, fbits(v)));
}

}  // namespace detail

// ---- the fast functions (SPEC 7.3's special values, no flush) ---------------

// 2^x: x < -149 gives +0 (SPEC 7.3), x >= 128 +inf, NaN NaN.
SMASH_MATH_INLINE float exp2_fast(float x) {
  using namespace detail;
  const std::uint32_t in_range = mask_of((x >= -150.0f) & (x <= 129.0f));
  std::uint32_t v = fbits(exp2_fast_kernel(fvalue(fbits(x) & in_range)));
  v = blend(mask_of(x < -149.0f), 0u, v);
  v = blend(mask_of(x >= 128.0f), kInfBits, v);
  return fvalue(blend(mask_of(x != x), kNaNBits, v));
}

// log2(x): log2(+-0) = -inf, log2(x < 0) = NaN, log2(+inf) = +inf.
SMASH_MATH_INLINE float log2_fast(float x) {
  using namespace detail;
  std::uint32_t v = fbits(log2_fast_kernel(x));
  v = blend(mask_of(fbits(x) == kInfBits), kInfBits, v);
  v = blend(mask_of(x == 0.0f), 0xff800000u, v);
  v = blend(mask_of(x < 0.0f), kNaNBits, v);
  return fvalue(blend(mask_of(x != x), kNaNBits, v));
}

// x^y = exp2_fast(y log2|x|) with C pow's special cases and sign.
SMASH_MATH_INLINE float pow_fast(float x, float y) {
  using namespace detail;
  const float t = y * log2_fast_kernel(fvalue(fbits(x) & 0x7fffffffu));
  return pow_result(pow_case(x, y), exp2_fast(t));
}

// sin and cos of every x (out of line: |x| > 4096 needs accurate's
// reduction). Equal to detail::sin_cos_fast_kernel where |x| <= 4096.
float sin_fast(float x);
float cos_fast(float x);

// The same over n lanes (out[i] = f(x[i]), pow f(x[i], y[i])), bit for
// bit; inline loops that vectorize. out may be one of the inputs.
inline void exp2_fast(const float* x, float* out, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) out[i] = exp2_fast(x[i]);
}
inline void log2_fast(const float* x, float* out, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) out[i] = log2_fast(x[i]);
}
inline void pow_fast(const float* x, const float* y, float* out, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) out[i] = pow_fast(x[i], y[i]);
}
// Every lane through the inline kernel (one loop, vector code) unless some
// lane lies beyond the inline reduction (rare): then lane by lane, those
// through sin_fast/cos_fast.
template <bool kCos> inline void sin_cos_fast(const float* x, float* out, std::uint32_t n) {
  auto beyond = [](float v) {
    const std::uint32_t ab = detail::fbits(v) & 0x7fffffffu;
    return static_cast<std::uint32_t>((ab > detail::fbits(detail::kFastReductionLimit)) & (ab < detail::kInfBits));
  };
  std::uint32_t any = 0;
  for (std::uint32_t i = 0; i < n; ++i) any |= beyond(x[i]);
  if (any == 0) {
    for (std::uint32_t i = 0; i < n; ++i) out[i] = detail::sin_cos_fast_kernel<kCos>(x[i]);
    return;
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const float v = x[i];
    out[i] = beyond(v) ? (kCos ? cos_fast(v) : sin_fast(v)) : detail::sin_cos_fast_kernel<kCos>(v);
  }
}
inline void sin_fast(const float* x, float* out, std::uint32_t n) { sin_cos_fast<false>(x, out, n); }
inline void cos_fast(const float* x, float* out, std::uint32_t n) { sin_cos_fast<true>(x, out, n); }

}  // namespace formats::math

#undef SMASH_MATH_INLINE
