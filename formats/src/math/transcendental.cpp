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
// Fast mode computes in float with short polynomials and flushes denormal
// inputs and results to zero (keeping the sign). Bounds: docs/precision.md.
#include "formats/semantics/math.h"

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
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

inline u32 bits_of(float x) { return std::bit_cast<u32>(x); }
inline float float_of(u32 b) { return std::bit_cast<float>(b); }
inline u64 bits_of(double x) { return std::bit_cast<u64>(x); }
inline double double_of(u64 b) { return std::bit_cast<double>(b); }

inline bool is_nan(float x) { return (bits_of(x) & 0x7fffffffu) > 0x7f800000u; }
inline bool is_inf(float x) { return (bits_of(x) & 0x7fffffffu) == 0x7f800000u; }
inline bool sign_bit(float x) { return (bits_of(x) >> 31) != 0; }
inline float abs_f(float x) { return float_of(bits_of(x) & 0x7fffffffu); }
inline float neg_if(bool neg, float v) { return neg ? -v : v; }

// Round to nearest integer (ties to even).
inline float round_f(float t) {  // |t| < 2^22
  constexpr float kMagic = 0x1.8p23f;
  return (t + kMagic) - kMagic;
}

// ---------------------------------------------------------------- masks
// The batch forms compute every lane and choose results with bit masks
// (all ones where a condition holds): GCC vectorizes a blend of bits, not a
// select whose arm is an FP operation (it may trap, so it is not
// speculated).
TM_INLINE u32 mask_of(bool c) { return 0u - static_cast<u32>(c); }
TM_INLINE u32 blend(u32 m, u32 a, u32 b) { return (a & m) | (b & ~m); }
TM_INLINE u64 blend(u64 m, u64 a, u64 b) { return (a & m) | (b & ~m); }

constexpr u32 kOneBits = 0x3f800000u, kInfBits = 0x7f800000u;
constexpr u32 kNaNBits = std::bit_cast<u32>(kNaN);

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
// The special cases of C pow (ISO C Annex F.10.4.4), shared by both modes.
struct PowCase {
  u32 special;  // all ones where the result is `value`, not |x|^y
  u32 value;    // the special result
  u32 sign;     // the sign bit of the result where it is +-|x|^y
};
TM_INLINE PowCase pow_case(float x, float y) {
  const u32 xb = bits_of(x), yb = bits_of(y);
  // |x| and |y| as integers order like the floats, NaN above inf.
  const i32 axb = static_cast<i32>(xb & 0x7fffffffu), ayb = static_cast<i32>(yb & 0x7fffffffu);
  // Whether y is an integer and odd: |y| >= 2^24 is an even integer (as are
  // inf and NaN here, whose results do not use it); below, the conversion is
  // in range and exact for integers.
  // (The mask comes from the bits: GCC would make ay < 2^24 a branch
  // around the conversions, which does not vectorize.)
  const u32 small = detail::top_bit_mask(static_cast<u32>(ayb) - bits_of(0x1p24f));
  const float ay_small = float_of(static_cast<u32>(ayb) & small);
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
TM_INLINE float pow_result(const PowCase& c, float abs_pow) {
  return float_of(blend(c.special, c.value, bits_of(abs_pow) ^ c.sign));
}

// ---------------------------------------------------------------- fast helpers
inline float ftz(float x) { return flush_denormal(x); }

// 2^x for x in [-126, 128), float, no specials. Degree-6 polynomial on
// |f| <= 1/2 (Cephes exp2f coefficients).
inline float exp2_fast_core(float x) {
  const float kf = round_f(x);
  const float f = x - kf;  // exact
  float p = 1.535336188319500e-4f;
  p = p * f + 1.339887440266574e-3f;
  p = p * f + 9.618437357674640e-3f;
  p = p * f + 5.550332471162809e-2f;
  p = p * f + 2.402264791363012e-1f;
  p = p * f + 6.931472028550421e-1f;
  p = p * f + 1.0f;
  const i32 k = static_cast<i32>(kf);
  const i32 rb = static_cast<i32>(bits_of(p)) + k * (1 << 23);
  if (rb >= 0x7f800000) return kInf;
  return float_of(static_cast<u32>(rb));
}

// log2(x) for positive normal finite x, float. atanh series to s^9.
inline float log2_fast_core(float x) {
  const u32 b = bits_of(x);
  i32 e = static_cast<i32>(b >> 23) - 127;
  float m = float_of((b & 0x7fffffu) | 0x3f800000u);
  if (m > 1.41421356f) {
    m *= 0.5f;
    e += 1;
  }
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

inline float sin_poly_f(float r) {  // |r| <= pi/4, Cephes sinf
  const float z = r * r;
  return r + (r * z) * ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f);
}
inline float cos_poly_f(float r) {  // |r| <= pi/4, Cephes cosf
  const float z = r * r;
  return (1.0f - 0.5f * z) +
         (z * z) * ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f);
}

// Fast reduction: float Cody-Waite for ax <= 4096 (k < 2^12: the products
// k*F1, k*F2 are exact), the accurate reduction beyond.
inline int reduce_fast(float ax, float& r) {
  if (ax <= 4096.0f) {
    constexpr float kF1 = 1.5703125f, kF2 = 0x1.fb4p-12f, kF3 = 7.54978995489188216e-8f;
    const float kf = round_f(ax * 0.636619772f);
    r = ((ax - kf * kF1) - kf * kF2) - kf * kF3;
    return static_cast<int>(kf) & 3;
  }
  double rd = 0.0;
  const int q = static_cast<int>(reduce_half_pi(ax, rd));
  r = static_cast<float>(rd);
  return q;
}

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

}  // namespace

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
void exp2_accurate(const float* x, float* out, std::size_t n) {
  for_blocks(n, [&](std::size_t i, auto len) { exp2_accurate_lanes<decltype(len)::value>(x + i, out + i); });
}

float log2_accurate(float x) {
  float r;
  log2_accurate_lanes<1>(&x, &r);
  return r;
}
void log2_accurate(const float* x, float* out, std::size_t n) {
  for_blocks(n, [&](std::size_t i, auto len) { log2_accurate_lanes<decltype(len)::value>(x + i, out + i); });
}

float pow_accurate(float x, float y) {
  float r;
  pow_accurate_lanes<1>(&x, &y, &r);
  return r;
}
void pow_accurate(const float* x, const float* y, float* out, std::size_t n) {
  for_blocks(n, [&](std::size_t i, auto len) {
    pow_accurate_lanes<decltype(len)::value>(x + i, y + i, out + i);
  });
}

float sin_accurate(float x) {
  float r;
  sin_cos_accurate_lanes<false, 1>(&x, &r);
  return r;
}
void sin_accurate(const float* x, float* out, std::size_t n) {
  for_blocks(n, [&](std::size_t i, auto len) {
    sin_cos_accurate_lanes<false, decltype(len)::value>(x + i, out + i);
  });
}

float cos_accurate(float x) {
  float r;
  sin_cos_accurate_lanes<true, 1>(&x, &r);
  return r;
}
void cos_accurate(const float* x, float* out, std::size_t n) {
  for_blocks(n, [&](std::size_t i, auto len) {
    sin_cos_accurate_lanes<true, decltype(len)::value>(x + i, out + i);
  });
}

// =============================================================== fast
// (flush_denormal, rcp_fast, rsqrt_fast and sqrt_fast are inline in
// formats/semantics/math.h.)

float exp2_fast(float x) {
  x = ftz(x);
  if (is_nan(x)) return x;
  if (x >= 128.0f) return kInf;
  if (x < -126.0f) return 0.0f;  // result below FLT_MIN: flushed
  return exp2_fast_core(x);
}

float log2_fast(float x) {
  x = ftz(x);
  if (is_nan(x)) return x;
  if (x < 0.0f) return kNaN;
  if (x == 0.0f) return -kInf;
  if (is_inf(x)) return kInf;
  return log2_fast_core(x);
}

float pow_fast(float x, float y) {
  x = ftz(x);
  y = ftz(y);
  const PowCase c = pow_case(x, y);
  if (c.special) return ftz(float_of(c.value));
  const float t = y * log2_fast_core(abs_f(x));
  float abs_pow = kNaN;  // for a NaN t, which finite inputs cannot give; kept for safety
  if (t >= 128.0f)
    abs_pow = kInf;
  else if (t < -126.0f)
    abs_pow = 0.0f;
  else if (!is_nan(t))
    abs_pow = exp2_fast_core(t);
  return ftz(pow_result(c, abs_pow));
}

float sin_fast(float x) {
  x = ftz(x);
  if (is_nan(x)) return x;
  if (is_inf(x)) return kNaN;
  float r = 0.0f;
  const int q = reduce_fast(abs_f(x), r);
  float v = (q & 1) ? cos_poly_f(r) : sin_poly_f(r);
  if (q & 2) v = -v;
  return ftz(neg_if(sign_bit(x), v));
}

float cos_fast(float x) {
  x = ftz(x);
  if (is_nan(x)) return x;
  if (is_inf(x)) return kNaN;
  float r = 0.0f;
  const int q = reduce_fast(abs_f(x), r);
  float v = (q & 1) ? sin_poly_f(r) : cos_poly_f(r);
  if (q == 1 || q == 2) v = -v;
  return ftz(v);
}

}  // namespace formats::math
