// The machine's own transcendental functions, Perlin noise and fp16
// rounding: part of the meaning of the ISA (formats/SPEC.md 7), shared by
// the machine (libsmash), the compiler's folder (libsh) and the host program.
//
// `accurate` and `fast` results must not depend on the host's libm or on
// compiler flags, so the same artifact renders the same bytes everywhere:
// these are implemented here with plain IEEE fp32/fp64 arithmetic (+ - * /,
// sqrt, which IEEE 754 rounds exactly), with no FMA contraction. Bounds are
// measured by tests/smash_math and documented in docs/precision.md.
// `reference` mode uses the host's double-precision libm instead.
#pragma once

#include "formats/semantics/fp_env.h"

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace formats::math {

namespace detail {

template <class T> struct FloatBits;
template <> struct FloatBits<float> { using type = std::uint32_t; };
template <> struct FloatBits<double> { using type = std::uint64_t; };

// All ones where b's top bit is set, else 0. Built from a shift and a
// subtraction because SSE2 has those for 32- and 64-bit lanes but no 64-bit
// compare, and because GCC turns a mask from `c ? ~0 : 0` back into a
// branch around the FP operation it guards.
template <class U> inline U top_bit_mask(U b) { return U(0) - (b >> (sizeof(U) * 8 - 1)); }

// floor_exact_branchless's body, for float and double alike.
template <class T> inline T floor_branchless(T x) {
  using Bits = typename FloatBits<T>::type;
  // 2^23 or 2^52: every float/double of this magnitude is an integer.
  constexpr T kIntegral = T(std::numeric_limits<T>::digits == 24 ? 8388608.0 : 4503599627370496.0);
  const T ax = std::fabs(x);
  // |x| rounded to an integer by the addition (for |x| < kIntegral the sum
  // lies in [kIntegral, 2 kIntegral], where the spacing is 1), with x's sign:
  // an integer within 1/2 of x, so floor(x) is it or it minus 1. -0 stays -0.
  const T r = std::copysign((ax + kIntegral) - kIntegral, x);
  const Bits above = top_bit_mask(std::bit_cast<Bits>(x - r));  // r > x; x - r is +0 when equal
  const T f = r - std::bit_cast<T>(above & std::bit_cast<Bits>(T(1)));  // -0 - 0 is -0
  // |x| < kIntegral compared as integers, false for inf and NaN (their bits
  // are larger): those and the large integers come back as they are.
  const Bits in_range = top_bit_mask(std::bit_cast<Bits>(ax) - std::bit_cast<Bits>(kIntegral));
  const Bits xb = std::bit_cast<Bits>(x);
  return std::bit_cast<T>(xb ^ ((xb ^ std::bit_cast<Bits>(f)) & in_range));
}

}  // namespace detail

// floor(x), bit for bit (-0 stays -0, NaN and +-inf come back unchanged),
// inline: baseline x86-64 has no rounding instruction, so std::floor is a
// libm call per element. Values of magnitude >= 2^23 (float) or 2^52
// (double) are integers already. For scalar code: its selects compile to
// branches, which are cheap where inputs are coherent (texture coordinates,
// fragment positions), but keep a loop of it from vectorizing.
inline float floor_exact(float x) {
  const float t = static_cast<float>(static_cast<int32_t>(std::fabs(x) < 8388608.0f ? x : 0.0f));
  const float f = t > x ? t - 1.0f : t;
  return std::fabs(x) < 8388608.0f && f != x ? f : x;
}
inline double floor_exact(double x) {
  const double t = static_cast<double>(static_cast<int64_t>(std::fabs(x) < 4503599627370496.0 ? x : 0.0));
  const double f = t > x ? t - 1.0 : t;
  return std::fabs(x) < 4503599627370496.0 && f != x ? f : x;
}

// floor_exact(x), the same bits, for loops over lanes: every operation runs
// for every input and the choices are bit masks, so a fixed-length loop of
// it has no control flow and GCC vectorizes it on SSE2, for float and double
// (floor_exact's selects guard FP operations, which GCC will not speculate:
// they may trap). Scalar, it executes more instructions than floor_exact
// (about 29 against 25 in a loop) but never mispredicts. Needs the default
// rounding mode (to nearest).
inline float floor_exact_branchless(float x) { return detail::floor_branchless(x); }
inline double floor_exact_branchless(double x) { return detail::floor_branchless(x); }

// The canonical quiet NaN for a NaN x (binary32 0x7FC00000, binary64
// 0x7FF8000000000000), x otherwise: what every register holds for a NaN
// (SPEC 7.1). C++ compilers treat a NaN's sign and payload as
// insignificant (GCC commutes the operands of + and *, whose NaN result
// x86 takes from the first, and folds a / -b into -a / b), so no engine
// written in C++ could promise them; canonical NaNs make the bits the same
// in every engine, at every vector width and under every optimization.
// Bit operations only, so loops of it vectorize.
template <class T> inline T canonical_nan(T x) {
  using B = typename detail::FloatBits<T>::type;
  constexpr B kQuietNaN = sizeof(T) == 8 ? B(0x7FF8000000000000ull) : B(0x7FC00000u);
  const B is_nan = B(0) - B(x != x);
  return std::bit_cast<T>((std::bit_cast<B>(x) & ~is_nan) | (kQuietNaN & is_nan));
}

// Accurate mode (measured against MPFR by tests/smash_math, enforced there):
// rcp (1/x) and sqrt are correctly rounded (<= 0.5 ULP); rsqrt, exp2, log2,
// pow, sin and cos are computed in double and rounded once, <= 0.501 ULP over
// the whole float range (sin/cos with a Payne-Hanek reduction for
// |x| >= 2^23), except exp2 (1 ULP: x < -149 gives +0 by rule). Denormals
// are kept. Vulkan's bounds (exp2 3+2|x| ULP, log2 3 ULP / 2^-21 absolute in
// [0.5, 2], sin/cos 2^-11 absolute in [-pi, pi], rsqrt 2 ULP) are far looser.
// Special values (both modes): rcp(+-0) = +-inf; rsqrt(+-0) = +-inf,
// rsqrt(<0) = NaN; sqrt(-0) = -0, sqrt(<0) = NaN; log2(+-0) = -inf,
// log2(<0) = NaN, log2(inf) = inf; exp2(-inf) = 0, exp2(>= 128) = inf,
// exp2(< -149) = 0; pow as ISO C Annex F (pow(x, 0) = 1 and pow(1, y) = 1
// even for NaN); sin/cos(inf) = NaN; NaN in, NaN out.
float rcp_accurate(float x);
float rsqrt_accurate(float x);
float sqrt_accurate(float x);
float exp2_accurate(float x);
float log2_accurate(float x);
float pow_accurate(float x, float y);
float sin_accurate(float x);
float cos_accurate(float x);
// The same over lanes: out[i] = f(x[i]) (pow: f(x[i], y[i])) for i < n,
// bit for bit the functions above, in vector code over blocks of lanes;
// out may be one of the inputs.
void exp2_accurate(const float* x, float* out, std::size_t n);
void log2_accurate(const float* x, float* out, std::size_t n);
void pow_accurate(const float* x, const float* y, float* out, std::size_t n);
void sin_accurate(const float* x, float* out, std::size_t n);
void cos_accurate(const float* x, float* out, std::size_t n);

// Fast mode (SPEC 7.3): accurate's storage (no flush), rcp, rsqrt and
// sqrt as the IEEE operations in float (1/x, 1/sqrt(x), sqrt(x): inline,
// they vectorize), the others short float polynomials, inline and without
// branches (formats/semantics/fast_math.h, included below). Bounds:
// docs/precision.md.
inline float rcp_fast(float x) { return 1.0f / x; }
inline float rsqrt_fast(float x) { return 1.0f / std::sqrt(x); }
inline float sqrt_fast(float x) { return std::sqrt(x); }
// out[i] = fma(a[i], b[i], c[i]) (fast mode's MAD, one rounding) for i < n:
// the FMA instruction where the CPU has it, else the C library's fmaf;
// out may be one of the inputs.
void fma_rows(const float* a, const float* b, const float* c, float* out, std::size_t n);

// fp16 storage: x rounded to IEEE 754 binary16 (to nearest, ties to even)
// and widened back to float: |x| >= 65520 (the tie above 65504) gives
// +-inf, binary16 subnormals (multiples of 2^-24) are kept, signed zeros
// keep their sign, and a NaN stays a quiet NaN of its sign with the top 9
// bits of its payload (what the conversion instructions, x86's
// vcvtps2ph/vcvtph2ps, give; the half mode then makes it canonical).
// Inline and without branches: every case is computed and the answer
// chosen by bit masks, so the loops of the half mode's loads and stores
// (one call per lane) vectorize, in the interpreter's batches and in native
// gangs alike (docs/precision.md). The CPU's conversion (F16C vcvtps2ph,
// vcvtph2ps) gives the same bits but is not used: GCC 12 does not
// vectorize it, and one lane at a time it measured slower than this in
// AVX2 vectors (bench/bench_half.cpp).
inline float round_to_half(float x) {
  using detail::top_bit_mask;
  const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
  const std::uint32_t sign = b & 0x80000000u;
  const std::uint32_t mag = b & 0x7fffffffu;
  // For 2^e <= |x| < 2^(e+1), binary16's spacing is 2^(max(e, -14) - 10)
  // (below 2^-14 the subnormals' 2^-24). Adding grid = 2^(max(e, -14) + 13)
  // gives a float sum whose ulp is that spacing, so the addition rounds |x|
  // to the half grid, to nearest even (grid is an even multiple of the
  // spacing); subtracting grid again is exact. A carry to 2^(e+1) is the
  // correct result. The sum is +0 or positive: the sign goes back on as
  // bits. (Needs the default rounding mode, as all of the semantics.) The
  // cases are masks from integer compares: magnitudes are below 2^31, so
  // a - c has its top bit set exactly when a < c.
  const std::uint32_t exponent = mag & 0x7f800000u;
  const std::uint32_t below_normal = top_bit_mask(exponent - 0x38800000u);  // |x| < 2^-14
  const float grid = std::bit_cast<float>(((exponent & ~below_normal) | (0x38800000u & below_normal)) + 0x06800000u);
  const float magnitude = std::bit_cast<float>(mag);
  const std::uint32_t rounded = std::bit_cast<std::uint32_t>((magnitude + grid) - grid);
  // |x| >= 65520 (where grid may overflow) is inf; a NaN, the quiet binary16
  // NaN with the top 9 bits of its payload, widened.
  const std::uint32_t nan = (mag | 0x00400000u) & ~0x1fffu;
  const std::uint32_t is_finite = top_bit_mask(mag - 0x477ff000u);  // |x| < 65520
  const std::uint32_t is_number = top_bit_mask(mag - 0x7f800001u);  // not NaN
  std::uint32_t r = (rounded & is_finite) | (0x7f800000u & ~is_finite);
  r = (r & is_number) | (nan & ~is_number);
  return std::bit_cast<float>(sign | r);
}

// Ken Perlin's improved noise (2002 reference algorithm), deterministic;
// period 256 in each coordinate (cell = floor(c) mod 256, exact for every
// finite c), 0 at integer lattice points, |noise| <= 1, NaN when a
// coordinate is NaN or inf. 1D and 2D are the 3D function with the missing
// coordinates zero. Computed in float (accurate/fast/half) or double.
float perlin_noise(float x, float y, float z);
double perlin_noise(double x, double y, double z);
// out[i] = perlin_noise(x[i], y[i], z[i]) for i < n, bit for bit, in
// vector code over blocks of lanes; out may be one of the inputs.
void perlin_noise(const float* x, const float* y, const float* z, float* out, std::size_t n);
void perlin_noise(const double* x, const double* y, const double* z, double* out, std::size_t n);

}  // namespace formats::math

#include "formats/semantics/fast_math.h"
