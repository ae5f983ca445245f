// The machine's transcendental functions, accurate and fast (see formats/semantics/math.h).
//
// Determinism: everything here is plain IEEE arithmetic (+ - * / and sqrt,
// on float, double and integers), compiled with -ffp-contract=off and
// -fno-fast-math, with no call into libm. Conversions between integer, float
// and double are exactly specified by IEEE 754 / C++ (round to nearest even).
// So every host with IEEE binary32/binary64 arithmetic (x86-64 SSE, AArch64)
// returns the same bits.
//
// Accurate mode computes in double internally and rounds once to float:
//   * rcp, sqrt: one correctly rounded float operation (<= 0.5 ULP).
//   * rsqrt: 1/sqrt in double, rounded to float (<= 0.5 ULP + 2^-28 ULP).
//   * exp2: n + f split, degree-12 Taylor polynomial of 2^f on |f| <= 1/2
//     (truncation < 2^-52), exact scaling by 2^n.
//   * log2: x = 2^e * m, m in [sqrt(1/2), sqrt(2)), log(m) = 2 atanh(s),
//     s = (m-1)/(m+1), series to s^21 (truncation < 2^-50 relative).
//   * pow: exp2(y * log2(x)) with both in double: the exponent has a
//     relative error below 2^-48, i.e. < 2^-40 absolute for every result that
//     is not 0 or inf, so the float result is within 0.5 + 2^-15 ULP.
//   * sin, cos: argument reduction by pi/2 in double. |x| < 2^23: Cody-Waite
//     with pi/2 split in 30 + 30 + 53 bits (products k*C1, k*C2 exact).
//     |x| >= 2^23 (x is then an integer m * 2^e): Payne-Hanek with 128 bits
//     of 2/pi chosen at bit offset e, integer arithmetic. The reduced
//     argument has a relative error of about 2^-52 for every float, so sin
//     and cos are within 0.5 + 2^-20 ULP over the whole float range.
// Fast mode computes in float with short polynomials (inline, in
// formats/semantics/fast_math.h; sin and cos of |x| > 4096 here). Bounds:
// docs/precision.md.
#include "formats/semantics/math.h"
#include "formats/semantics/batch_isa.h"

#include <bit>
#include <cmath>  // std::sqrt only: IEEE 754 correctly rounded
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace formats::math {
namespace {

// The kernels and the classifications are inlined into the loops over lanes
// of the batch forms, so those loops have no calls and vectorize.
#if defined(__GNUC__)
#define TM_INLINE [[gnu::always_inline]] inline
#else
#define TM_INLINE inline
#endif

using u32 = std::uint32_t;
using i32 = std::int32_t;
using u64 = std::uint64_t;
__extension__ typedef unsigned __int128 u128;
__extension__ typedef __int128 i128;

constexpr float kInf = std::numeric_limits<float>::infinity();

inline u32 bits_of(float x) { return std::bit_cast<u32>(x); }
inline float float_of(u32 b) { return std::bit_cast<float>(b); }
inline u64 bits_of(double x) { return std::bit_cast<u64>(x); }
inline double double_of(u64 b) { return std::bit_cast<double>(b); }

inline bool is_nan(float x) { return (bits_of(x) & 0x7fffffffu) > 0x7f800000u; }
inline bool is_inf(float x) { return (bits_of(x) & 0x7fffffffu) == 0x7f800000u; }
inline float abs_f(float x) { return float_of(bits_of(x) & 0x7fffffffu); }

// ---------------------------------------------------------------- masks
// The batch forms compute every lane and choose results with bit masks
// (formats/semantics/fast_math.h's helpers, shared with the fast functions).
using detail::blend;
using detail::kInfBits;
using detail::kNaNBits;
using detail::mask_of;

// ---------------------------------------------------------------- exp2
// Taylor coefficients ln2^k / k!, computed at compile time in double.
struct Exp2Coeffs {
  double c[13];
  constexpr Exp2Coeffs() : c{} {
    constexpr double kLn2 = 0x1.62e42fefa39efp-1;
    c[0] = 1.0;
    for (int k = 1; k < 13; ++k) c[k] = c[k - 1] * kLn2 / k;
  }
};
constexpr Exp2Coeffs kExp2{};

// 2^t for finite t in [-1000, 1000]; relative error < 2^-51. Branch-free
// and with no conversion to an integer (SSE2 has none from double to a
// 64-bit integer), so a loop of it over lanes vectorizes. Any other t gives
// some value without undefined behaviour (the batch forms compute every lane
// and discard those).
TM_INLINE double exp2_kernel(double t) {
  constexpr double kMagic = 0x1.8p52;
  const double shifted = t + kMagic;  // round to nearest integer, ties to even
  const double kd = shifted - kMagic;
  const double f = t - kd;  // exact, |f| <= 1/2
  double p = kExp2.c[12];
#pragma GCC unroll 12
  for (int k = 11; k >= 0; --k) p = p * f + kExp2.c[k];
  // shifted's bits are those of 1.5 * 2^52 plus kd (|kd| <= 1000) in the low
  // bits, so adding the bias and shifting out the rest gives 2^kd. p * 2^kd
  // (p in [0.70, 1.42]) is a normal double: the product is exact.
  return p * double_of((bits_of(shifted) + 1023) << 52);
}

// ---------------------------------------------------------------- log2
struct Log2Coeffs {
  double c[11];  // 1/(2k+1)
  constexpr Log2Coeffs() : c{} {
    for (int k = 0; k < 11; ++k) c[k] = 1.0 / (2 * k + 1);
  }
};
constexpr Log2Coeffs kLog2{};

// log2(x) for a positive normal finite double; relative error < 2^-50.
// Branch-free like exp2_kernel: any other x gives some value.
TM_INLINE double log2_kernel(double x) {
  const u64 b = bits_of(x);
  const double m1 = double_of((b & 0x000fffffffffffffull) | 0x3ff0000000000000ull);
  // The exponent as a double without an integer conversion: 2^52 + biased
  // exponent, exactly, minus 2^52 + bias. (b >> 52 has no sign bit for x > 0.)
  const double e1 = double_of((b >> 52) | 0x4330000000000000ull) - (0x1p52 + 1023.0);
  // Above sqrt(2), m / 2 and e + 1, as operations by constants chosen with
  // a bit mask (GCC makes a select of constants a branch around the
  // operation again, and does not vectorize that); both are exact. m1 and
  // sqrt(2) are positive: their bits order like them.
  const u64 above = detail::top_bit_mask(bits_of(0x1.6a09e667f3bcdp0) - bits_of(m1));
  const double m = m1 * double_of(blend(above, bits_of(0.5), bits_of(1.0)));
  const double e = e1 + double_of(above & bits_of(1.0));
  const double s = (m - 1.0) / (m + 1.0);  // m - 1 exact (Sterbenz)
  const double s2 = s * s;
  double p = kLog2.c[10];
#pragma GCC unroll 10
  for (int k = 9; k >= 0; --k) p = p * s2 + kLog2.c[k];
  constexpr double kTwoLog2e = 0x1.71547652b82fep1;  // 2/ln2
  return e + (kTwoLog2e * s) * p;
}

// ---------------------------------------------------------------- sin, cos
// 2/pi in 32-bit words, preceded by one zero word: stream bit 31 + k is the
// bit of weight 2^-k (k >= -31).
constexpr u32 kTwoOverPi[] = {
    0x00000000u, 0xA2F9836Eu, 0x4E441529u, 0xFC2757D1u, 0xF534DDC0u,
    0xDB629599u, 0x3C439041u, 0xFE5163ABu, 0xDEBBC561u, 0xB7246E3Au,
    0x424DD2E0u, 0x06492EEAu, 0x09D1921Cu, 0xFE1DEB1Cu, 0xB129A73Eu,
};
constexpr double kPiOver2 = 0x1.921fb54442d18p0;
constexpr double kTwoOverPiD = 0x1.45f306dc9c883p-1;
// pi/2 = kC1 + kC2 + kC3 (30 + 30 + 53 bits).
constexpr double kC1 = 0x1.921fb54p+0;
constexpr double kC2 = 0x4.42d1846p-32;
constexpr double kC3 = 0x9.898cc51701b8p-64;

// Reduces ax (finite, >= 0): ax = (4N + q) pi/2 + r with |r| <= pi/4 (plus
// rounding); q in [0, 3] and r with a relative error of ~2^-52.
// For ax < 2^23, Cody-Waite; branch-free, so a loop of it vectorizes. Any
// other ax gives some q and r without undefined behaviour.
TM_INLINE u64 reduce_half_pi_small(float ax, double& r) {
  constexpr double kMagic = 0x1.8p52;
  const double x = ax;
  const double shifted = x * kTwoOverPiD + kMagic;  // round to nearest integer
  const double kd = shifted - kMagic;
  r = ((x - kd * kC1) - kd * kC2) - kd * kC3;
  return bits_of(shifted) & 3;  // kd's low bits (kd < 2^51)
}

// For ax >= 2^23 (ax is then an integer mant * 2^e), Payne-Hanek: integer
// arithmetic on 128 bits of 2/pi chosen at bit offset e.
u64 reduce_half_pi_large(float ax, double& r) {
  // e in [0, 104].
  const u32 b = bits_of(ax);
  const int e = static_cast<int>(b >> 23) - 150;
  const u64 mant = (b & 0x7fffffu) | 0x800000u;
  // Bits of 2/pi of weights 2^-(e-1) .. 2^-(e+126): the bits above give
  // multiples of 4 (whole turns), the ones below an error < 2^-102.
  const int p = e - 1 + 31;
  const int w = p / 32, o = p % 32;
  u128 a = (static_cast<u128>(kTwoOverPi[w]) << 96) | (static_cast<u128>(kTwoOverPi[w + 1]) << 64) |
           (static_cast<u128>(kTwoOverPi[w + 2]) << 32) | static_cast<u128>(kTwoOverPi[w + 3]);
  if (o != 0) a = (a << o) | static_cast<u128>(kTwoOverPi[w + 4] >> (32 - o));
  const u128 prod = static_cast<u128>(mant) * a;  // mod 2^128: 2 integer bits, 126 fraction bits
  u64 q = static_cast<u64>(prod >> 126);
  const i128 frac = static_cast<i128>(prod << 2);  // in [-1/2, 1/2) of a quadrant, 2^-128 units
  if (frac < 0) q += 1;
  r = (static_cast<double>(frac) * 0x1p-128) * kPiOver2;
  return q & 3;
}

inline u64 reduce_half_pi(float ax, double& r) {
  return ax < 0x1p23f ? reduce_half_pi_small(ax, r) : reduce_half_pi_large(ax, r);
}

// Taylor series on |r| <= pi/4 + eps: truncation < 2^-55.
TM_INLINE double sin_kernel(double r) {
  const double r2 = r * r;
  // coefficients (-1)^k / (2k+1)!, k = 1..7
  constexpr double s1 = -1.0 / 6, s2 = s1 / -20, s3 = s2 / -42, s4 = s3 / -72, s5 = s4 / -110,
                   s6 = s5 / -156, s7 = s6 / -210;
  const double p = s1 + r2 * (s2 + r2 * (s3 + r2 * (s4 + r2 * (s5 + r2 * (s6 + r2 * s7)))));
  return r + (r * r2) * p;
}
TM_INLINE double cos_kernel(double r) {
  const double r2 = r * r;
  // coefficients (-1)^k / (2k)!, k = 2..8
  constexpr double c2 = 1.0 / 24, c3 = c2 / -30, c4 = c3 / -56, c5 = c4 / -90, c6 = c5 / -132,
                   c7 = c6 / -182, c8 = c7 / -240;
  const double p = c2 + r2 * (c3 + r2 * (c4 + r2 * (c5 + r2 * (c6 + r2 * (c7 + r2 * c8)))));
  return (1.0 - 0.5 * r2) + (r2 * r2) * p;
}

// ---------------------------------------------------------------- pow
// The special cases of C pow, shared with fast mode (fast_math.h).
using detail::pow_case;
using detail::pow_result;

// ---------------------------------------------------------------- batches
// Each accurate function is a template over a compile-time lane count L: the
// scalar function is its one-lane case, the batch form runs it over blocks.
// The inputs are copied first (out may be one of them, and the vectorizer
// needs no alias check), then each phase is a loop over local arrays:
// the kernel in double for every lane, whatever its input, then the special
// values blended in.
template <std::size_t L> TM_INLINE void exp2_accurate_lanes(const float* xs, float* out) {
  float x[L], r[L];
  for (std::size_t i = 0; i < L; ++i) x[i] = xs[i];
  for (std::size_t i = 0; i < L; ++i) r[i] = static_cast<float>(exp2_kernel(static_cast<double>(x[i])));
  for (std::size_t i = 0; i < L; ++i) {
    u32 v = bits_of(r[i]);
    v = blend(mask_of(x[i] < -149.0f), 0u, v);  // normative: below the smallest denormal -> +0
    v = blend(mask_of(x[i] >= 128.0f), kInfBits, v);
    v = blend(mask_of(is_nan(x[i])), bits_of(x[i]), v);
    out[i] = float_of(v);
  }
}

template <std::size_t L> TM_INLINE void log2_accurate_lanes(const float* xs, float* out) {
  float x[L], r[L];
  for (std::size_t i = 0; i < L; ++i) x[i] = xs[i];
  for (std::size_t i = 0; i < L; ++i) r[i] = static_cast<float>(log2_kernel(static_cast<double>(x[i])));
  for (std::size_t i = 0; i < L; ++i) {
    u32 v = bits_of(r[i]);
    v = blend(mask_of(is_inf(x[i])), kInfBits, v);  // -inf: NaN below
    v = blend(mask_of(x[i] == 0.0f), bits_of(-kInf), v);
    v = blend(mask_of(x[i] < 0.0f), kNaNBits, v);
    v = blend(mask_of(is_nan(x[i])), bits_of(x[i]), v);
    out[i] = float_of(v);
  }
}

template <std::size_t L> TM_INLINE void pow_accurate_lanes(const float* xs, const float* ys, float* out) {
  float x[L], y[L], r[L];
  for (std::size_t i = 0; i < L; ++i) {
    x[i] = xs[i];
    y[i] = ys[i];
  }
  for (std::size_t i = 0; i < L; ++i) {
    const double t = static_cast<double>(y[i]) * log2_kernel(static_cast<double>(abs_f(x[i])));
    // Clamped to +-1000, beyond which the float result is inf or 0 anyway,
    // with a mask made from the bits (GCC turns compares here into branches
    // with exp2_kernel evaluated at +-1000 in one arm).
    const u64 tb = bits_of(t);
    const u64 big = detail::top_bit_mask(bits_of(1000.0) - (tb & 0x7fffffffffffffffull));
    const double clamped = double_of(blend(big, bits_of(1000.0) | (tb & 0x8000000000000000ull), tb));
    r[i] = static_cast<float>(exp2_kernel(clamped));
  }
  for (std::size_t i = 0; i < L; ++i) out[i] = pow_result(pow_case(x[i], y[i]), r[i]);
}

// sin (kCos false) or cos: cos(x) = sin(x + pi/2), one quadrant on.
template <bool kCos, std::size_t L> TM_INLINE void sin_cos_accurate_lanes(const float* xs, float* out) {
  float x[L];
  for (std::size_t i = 0; i < L; ++i) x[i] = xs[i];
  double r[L];
  u64 q[L];
  for (std::size_t i = 0; i < L; ++i) q[i] = reduce_half_pi_small(abs_f(x[i]), r[i]);
  // Large finite arguments (rare) lane by lane.
  for (std::size_t i = 0; i < L; ++i)
    if (abs_f(x[i]) >= 0x1p23f && abs_f(x[i]) < kInf) q[i] = reduce_half_pi_large(abs_f(x[i]), r[i]);
  float v[L];
  u32 neg[L];
  for (std::size_t i = 0; i < L; ++i) {
    const u64 quadrant = q[i] + (kCos ? 1 : 0);
    const u64 odd = 0 - (quadrant & 1);
    v[i] = static_cast<float>(double_of(blend(odd, bits_of(cos_kernel(r[i])), bits_of(sin_kernel(r[i])))));
    neg[i] = static_cast<u32>(quadrant & 2) << 30;
  }
  for (std::size_t i = 0; i < L; ++i) {
    const u32 sign = neg[i] ^ (kCos ? 0u : bits_of(x[i]) & 0x80000000u);  // sin(-x) = -sin(x)
    u32 b = bits_of(v[i]) ^ sign;
    b = blend(mask_of(is_inf(x[i])), kNaNBits, b);
    b = blend(mask_of(is_nan(x[i])), bits_of(x[i]), b);
    out[i] = float_of(b);
  }
}

// Blocks of kBlock lanes, then the rest one lane at a time.
constexpr std::size_t kBlock = 8;
template <class F> TM_INLINE void for_blocks(std::size_t n, F f) {
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) f(i, std::integral_constant<std::size_t, kBlock>{});
  for (; i < n; ++i) f(i, std::integral_constant<std::size_t, 1>{});
}

// The batch forms, each compiled for baseline x86-64 and for AVX2
// (batch_isa.h): the same source, so the same bits.
#define SMASH_ACCURATE_BATCHES(SUFFIX, ATTRIBUTE)                                                          \
  ATTRIBUTE void exp2_rows_##SUFFIX(const float* x, float* out, std::size_t n) {                          \
    for_blocks(n, [&](std::size_t i, auto len) { exp2_accurate_lanes<decltype(len)::value>(x + i, out + i); }); \
  }                                                                                                        \
  ATTRIBUTE void log2_rows_##SUFFIX(const float* x, float* out, std::size_t n) {                          \
    for_blocks(n, [&](std::size_t i, auto len) { log2_accurate_lanes<decltype(len)::value>(x + i, out + i); }); \
  }                                                                                                        \
  ATTRIBUTE void pow_rows_##SUFFIX(const float* x, const float* y, float* out, std::size_t n) {           \
    for_blocks(n, [&](std::size_t i, auto len) {                                                           \
      pow_accurate_lanes<decltype(len)::value>(x + i, y + i, out + i);                                     \
    });                                                                                                    \
  }                                                                                                        \
  ATTRIBUTE void sin_rows_##SUFFIX(const float* x, float* out, std::size_t n) {                           \
    for_blocks(n, [&](std::size_t i, auto len) {                                                           \
      sin_cos_accurate_lanes<false, decltype(len)::value>(x + i, out + i);                                 \
    });                                                                                                    \
  }                                                                                                        \
  ATTRIBUTE void cos_rows_##SUFFIX(const float* x, float* out, std::size_t n) {                           \
    for_blocks(n, [&](std::size_t i, auto len) {                                                           \
      sin_cos_accurate_lanes<true, decltype(len)::value>(x + i, out + i);                                  \
    });                                                                                                    \
  }
SMASH_ACCURATE_BATCHES(baseline, )
#if SMASH_MATH_HAS_AVX2_BATCHES
SMASH_ACCURATE_BATCHES(avx2, SMASH_MATH_AVX2)
#endif
#undef SMASH_ACCURATE_BATCHES

const detail::AccurateBatches& best_accurate_batches() {
  static const detail::AccurateBatches& rows = detail::accurate_batches(detail::best_batch_isa());
  return rows;
}

}  // namespace

namespace detail {
const AccurateBatches& accurate_batches(BatchIsa isa) {
  static const AccurateBatches kBaseline{&exp2_rows_baseline, &log2_rows_baseline, &pow_rows_baseline,
                                         &sin_rows_baseline, &cos_rows_baseline};
#if SMASH_MATH_HAS_AVX2_BATCHES
  static const AccurateBatches kAvx2{&exp2_rows_avx2, &log2_rows_avx2, &pow_rows_avx2, &sin_rows_avx2,
                                     &cos_rows_avx2};
  if (isa == BatchIsa::Avx2) return kAvx2;
#endif
  (void)isa;
  return kBaseline;
}
}  // namespace detail

// =============================================================== accurate
float rcp_accurate(float x) { return 1.0f / x; }

float rsqrt_accurate(float x) {
  return static_cast<float>(1.0 / std::sqrt(static_cast<double>(x)));
}

float sqrt_accurate(float x) { return std::sqrt(x); }

float exp2_accurate(float x) {
  float r;
  exp2_accurate_lanes<1>(&x, &r);
  return r;
}
void exp2_accurate(const float* x, float* out, std::size_t n) { best_accurate_batches().exp2(x, out, n); }

float log2_accurate(float x) {
  float r;
  log2_accurate_lanes<1>(&x, &r);
  return r;
}
void log2_accurate(const float* x, float* out, std::size_t n) { best_accurate_batches().log2(x, out, n); }

float pow_accurate(float x, float y) {
  float r;
  pow_accurate_lanes<1>(&x, &y, &r);
  return r;
}
void pow_accurate(const float* x, const float* y, float* out, std::size_t n) {
  best_accurate_batches().pow(x, y, out, n);
}

float sin_accurate(float x) {
  float r;
  sin_cos_accurate_lanes<false, 1>(&x, &r);
  return r;
}
void sin_accurate(const float* x, float* out, std::size_t n) { best_accurate_batches().sin(x, out, n); }

float cos_accurate(float x) {
  float r;
  sin_cos_accurate_lanes<true, 1>(&x, &r);
  return r;
}
void cos_accurate(const float* x, float* out, std::size_t n) { best_accurate_batches().cos(x, out, n); }

// =============================================================== fast
// (rcp_fast, rsqrt_fast, sqrt_fast, exp2_fast, log2_fast and pow_fast are
// inline in formats/semantics/math.h and fast_math.h.) sin and cos: the
// inline kernel up to |x| = 4096, beyond it accurate's reduction, rounded to
// float, and the same polynomials.
namespace {
template <bool kCos> float sin_cos_fast_lane(float x) {
  const float ax = abs_f(x);
  if (!(ax > detail::kFastReductionLimit) || is_inf(ax)) return detail::sin_cos_fast_kernel<kCos>(x);
  double rd = 0.0;
  const u64 q = reduce_half_pi(ax, rd);
  return detail::sin_cos_fast_from_reduced<kCos>(x, static_cast<u32>(q), static_cast<float>(rd));
}
}  // namespace

float sin_fast(float x) { return sin_cos_fast_lane<false>(x); }
float cos_fast(float x) { return sin_cos_fast_lane<true>(x); }

}  // namespace formats::math
