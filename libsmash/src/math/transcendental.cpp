// The machine's transcendental functions, accurate and fast (see smash_math.h).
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
#include "smash_math.h"

#include <bit>
#include <cmath>  // std::sqrt only: IEEE 754 correctly rounded
#include <cstdint>
#include <limits>

namespace smash::math {
namespace {

using u32 = std::uint32_t;
using i32 = std::int32_t;
using u64 = std::uint64_t;
using i64 = std::int64_t;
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

// 2^n as a double, n in [-1022, 1023].
inline double pow2_d(int n) { return double_of(static_cast<u64>(n + 1023) << 52); }

// Round to nearest integer (ties to even), |t| < 2^51.
inline double round_d(double t) {
  constexpr double kMagic = 0x1.8p52;
  return (t + kMagic) - kMagic;
}
inline float round_f(float t) {  // |t| < 2^22
  constexpr float kMagic = 0x1.8p23f;
  return (t + kMagic) - kMagic;
}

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

// 2^t for finite t in [-1000, 1000]; relative error < 2^-51.
inline double exp2_kernel(double t) {
  const double kd = round_d(t);
  const double f = t - kd;  // exact, |f| <= 1/2
  double p = kExp2.c[12];
  for (int k = 11; k >= 0; --k) p = p * f + kExp2.c[k];
  const int n = static_cast<int>(kd);
  // p in [0.70, 1.42]; split the scale so each factor is a normal double.
  const int n1 = n / 2;
  return (p * pow2_d(n1)) * pow2_d(n - n1);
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
inline double log2_kernel(double x) {
  const u64 b = bits_of(x);
  int e = static_cast<int>(b >> 52) - 1023;
  double m = double_of((b & 0x000fffffffffffffull) | 0x3ff0000000000000ull);
  if (m > 0x1.6a09e667f3bcdp0) {  // sqrt(2)
    m *= 0.5;
    e += 1;
  }
  const double s = (m - 1.0) / (m + 1.0);  // m - 1 exact (Sterbenz)
  const double s2 = s * s;
  double p = kLog2.c[10];
  for (int k = 9; k >= 0; --k) p = p * s2 + kLog2.c[k];
  constexpr double kTwoLog2e = 0x1.71547652b82fep1;  // 2/ln2
  return static_cast<double>(e) + (kTwoLog2e * s) * p;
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
// rounding). Returns q in [0, 3] and r with a relative error of ~2^-52.
int reduce_half_pi(float ax, double& r) {
  if (ax < 0x1p23f) {
    const double x = ax;
    const double kd = round_d(x * kTwoOverPiD);
    r = ((x - kd * kC1) - kd * kC2) - kd * kC3;
    return static_cast<int>(static_cast<i64>(kd) & 3);
  }
  // ax = mant * 2^e, mant a 24-bit integer, e in [0, 104].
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
  int q = static_cast<int>(prod >> 126);
  const i128 frac = static_cast<i128>(prod << 2);  // in [-1/2, 1/2) of a quadrant, 2^-128 units
  if (frac < 0) q += 1;
  r = (static_cast<double>(frac) * 0x1p-128) * kPiOver2;
  return q & 3;
}

// Taylor series on |r| <= pi/4 + eps: truncation < 2^-55.
inline double sin_kernel(double r) {
  const double r2 = r * r;
  // coefficients (-1)^k / (2k+1)!, k = 1..7
  constexpr double s1 = -1.0 / 6, s2 = s1 / -20, s3 = s2 / -42, s4 = s3 / -72, s5 = s4 / -110,
                   s6 = s5 / -156, s7 = s6 / -210;
  const double p = s1 + r2 * (s2 + r2 * (s3 + r2 * (s4 + r2 * (s5 + r2 * (s6 + r2 * s7)))));
  return r + (r * r2) * p;
}
inline double cos_kernel(double r) {
  const double r2 = r * r;
  // coefficients (-1)^k / (2k)!, k = 2..8
  constexpr double c2 = 1.0 / 24, c3 = c2 / -30, c4 = c3 / -56, c5 = c4 / -90, c6 = c5 / -132,
                   c7 = c6 / -182, c8 = c7 / -240;
  const double p = c2 + r2 * (c3 + r2 * (c4 + r2 * (c5 + r2 * (c6 + r2 * (c7 + r2 * c8)))));
  return (1.0 - 0.5 * r2) + (r2 * r2) * p;
}

// ---------------------------------------------------------------- pow
// 0: not an integer, 1: odd integer, 2: even integer (y finite).
int integer_kind(float y) {
  const float ay = abs_f(y);
  if (ay >= 0x1p24f) return 2;
  const i32 i = static_cast<i32>(ay);
  if (static_cast<float>(i) != ay) return 0;
  return (i & 1) ? 1 : 2;
}

// The special cases of C pow (ISO C Annex F.10.4.4), shared by both modes;
// `core` computes |x|^y for finite x > 0, finite y != 0.
template <class Core>
float pow_special(float x, float y, Core core) {
  if (y == 0.0f) return 1.0f;  // even for NaN x
  if (x == 1.0f) return 1.0f;  // even for NaN y
  if (is_nan(x) || is_nan(y)) return kNaN;
  const float ax = abs_f(x);
  if (is_inf(y)) {
    if (ax == 1.0f) return 1.0f;  // (-1)^+-inf
    return ((ax > 1.0f) == (y > 0.0f)) ? kInf : 0.0f;
  }
  const int kind = integer_kind(y);
  const bool odd_neg = sign_bit(x) && kind == 1;
  if (ax == 0.0f) return neg_if(odd_neg, y > 0.0f ? 0.0f : kInf);
  if (is_inf(x)) return neg_if(odd_neg, y > 0.0f ? kInf : 0.0f);
  if (x < 0.0f && kind == 0) return kNaN;
  return neg_if(odd_neg, core(ax, y));
}

// ---------------------------------------------------------------- fast helpers
inline float ftz(float x) {
  const u32 b = bits_of(x);
  return (b & 0x7f800000u) == 0 ? float_of(b & 0x80000000u) : x;
}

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
  const int q = reduce_half_pi(ax, rd);
  r = static_cast<float>(rd);
  return q;
}

}  // namespace

// =============================================================== accurate
float rcp_accurate(float x) { return 1.0f / x; }

float rsqrt_accurate(float x) {
  return static_cast<float>(1.0 / std::sqrt(static_cast<double>(x)));
}

float sqrt_accurate(float x) { return std::sqrt(x); }

float exp2_accurate(float x) {
  if (is_nan(x)) return x;
  if (x >= 128.0f) return kInf;
  if (x < -149.0f) return 0.0f;  // normative: below the smallest denormal -> +0
  return static_cast<float>(exp2_kernel(static_cast<double>(x)));
}

float log2_accurate(float x) {
  if (is_nan(x)) return x;
  if (x < 0.0f) return kNaN;
  if (x == 0.0f) return -kInf;
  if (is_inf(x)) return kInf;
  return static_cast<float>(log2_kernel(static_cast<double>(x)));
}

float pow_accurate(float x, float y) {
  return pow_special(x, y, [](float ax, float yy) {
    double t = static_cast<double>(yy) * log2_kernel(static_cast<double>(ax));
    if (t > 1000.0) t = 1000.0;  // overflows to inf below
    if (t < -1000.0) t = -1000.0;  // underflows to 0 below
    return static_cast<float>(exp2_kernel(t));
  });
}

float sin_accurate(float x) {
  if (is_nan(x)) return x;
  if (is_inf(x)) return kNaN;
  double r = 0.0;
  const int q = reduce_half_pi(abs_f(x), r);
  double v = (q & 1) ? cos_kernel(r) : sin_kernel(r);
  if (q & 2) v = -v;
  return neg_if(sign_bit(x), static_cast<float>(v));
}

float cos_accurate(float x) {
  if (is_nan(x)) return x;
  if (is_inf(x)) return kNaN;
  double r = 0.0;
  const int q = reduce_half_pi(abs_f(x), r);
  double v = (q & 1) ? sin_kernel(r) : cos_kernel(r);
  if (q == 1 || q == 2) v = -v;
  return static_cast<float>(v);
}

// =============================================================== fast
float flush_denormal(float x) { return ftz(x); }

float rcp_fast(float x) { return ftz(1.0f / ftz(x)); }

float rsqrt_fast(float x) { return ftz(1.0f / std::sqrt(ftz(x))); }

float sqrt_fast(float x) { return ftz(std::sqrt(ftz(x))); }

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
  return ftz(pow_special(ftz(x), ftz(y), [](float ax, float yy) {
    const float t = yy * log2_fast_core(ax);
    if (is_nan(t)) return kNaN;  // cannot happen for finite inputs; kept for safety
    if (t >= 128.0f) return kInf;
    if (t < -126.0f) return 0.0f;
    return exp2_fast_core(t);
  }));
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

}  // namespace smash::math
