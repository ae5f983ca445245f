// Ken Perlin's "Improved Noise" (SIGGRAPH 2002), the reference algorithm of
// https://mrl.cs.nyu.edu/~perlin/noise/ (permutation table, fade
// 6t^5 - 15t^4 + 10t^3, 12 gradient directions chosen by hash & 15),
// evaluated either all in float or all in double.
//
// Defined behaviour for every input (no UB, no crash):
//   * The lattice cell is floor(c) mod 256, computed exactly (see cell():
//     floor of c, or of c reduced by a multiple of 256, as an int; beyond
//     2^23 (float) / 2^52 (double) every value is already an integer). So
//     noise has period exactly 256 in each coordinate and
//     noise(x + 256k, ...) == noise(x, ...) bit for bit while x + 256k is
//     exact.
//   * At large coordinates the fraction c - floor(c) keeps the precision of
//     the input: in float above 2^23 every coordinate is an integer, so the
//     noise depends only on the coordinates mod 256 and is 0 where all three
//     are integers (lattice points).
//   * NaN or +-inf in any coordinate returns NaN (as Perlin's Java reference
//     does: there x - floor(x) is NaN).
//   * |noise| <= 1 (measured maximum about 0.97 in 3D, see docs/precision.md).
#include "formats/noise_permutation.h"
#include "formats/semantics/math.h"
#include "formats/semantics/batch_isa.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace formats::math {
namespace {

// The helpers are called up to 8 times per lane: inlined, the loops over
// lanes that call them become vector code.
#if defined(__GNUC__)
#define NOISE_INLINE [[gnu::always_inline]] inline
#else
#define NOISE_INLINE inline
#endif

using formats::kNoisePermutation;

// Bytes, not ints: GCC 12 emulates a gather (which costs more than scalar
// loads) only when the index vector has as many lanes as the data vector,
// so byte entries keep the hash phase scalar.
constexpr std::array<std::uint8_t, 512> make_p() {
  std::array<std::uint8_t, 512> p{};
  for (int i = 0; i < 512; ++i) p[static_cast<std::size_t>(i)] = kNoisePermutation[i & 255];
  return p;
}
constexpr std::array<std::uint8_t, 512> kP = make_p();

// Perlin's gradient of hash h:
//   h = hash & 15; u = h < 8 ? x : y; v = h < 4 ? y : h == 12 || h == 14 ? x : z;
//   ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v)
// is the sum of two signed coordinates, (+-a) + (+-b) with a = x or y and
// b = y or z (for h = 12 and 14, (u, v) = (y, x) is taken as (a, b) = (x, y)
// with the signs swapped: the addition of two finite values is commutative
// bit for bit, and grad only sees finite offsets). grad_code(hash) is that
// choice as 4 bits of flags:
constexpr unsigned kNegA = 1, kNegB = 2, kAIsY = 4, kBIsZ = 8;
constexpr unsigned grad_code(int hash) {
  const int h = hash & 15;
  const int u = h < 8 ? 0 : 1, v = h < 4 ? 1 : (h == 12 || h == 14) ? 0 : 2;  // 0 = x, 1 = y, 2 = z
  const bool neg_u = (h & 1) != 0, neg_v = (h & 2) != 0;
  const bool swap = u > v;  // (y, x)
  const int a = swap ? v : u, b = swap ? u : v;
  const bool neg_a = swap ? neg_v : neg_u, neg_b = swap ? neg_u : neg_v;
  return (neg_a ? kNegA : 0) | (neg_b ? kNegB : 0) | (a == 1 ? kAIsY : 0) | (b == 2 ? kBIsZ : 0);
}
// The corners (x, y, z) and (x, y, z + 1) have the hashes kP[k] and
// kP[k + 1] (k <= 510): kGradPair[k] holds both codes, kP[k]'s in bits 0-3
// and kP[k + 1]'s in bits 4-7, so the hash phase makes 4 loads and stores
// per lane instead of 8; taking the flags from bits 4-7 costs the gradients
// one shift more (for kNegA; the other flags are shifted anyway).
constexpr unsigned kUpper = 4;
constexpr std::array<std::uint8_t, 511> make_grad_pair() {
  std::array<std::uint8_t, 511> g{};
  for (std::size_t k = 0; k < g.size(); ++k)
    g[k] = static_cast<std::uint8_t>(grad_code(kP[k]) | grad_code(kP[k + 1]) << kUpper);
  return g;
}
constexpr std::array<std::uint8_t, 511> kGradPair = make_grad_pair();

// Codes and masks as wide as T: the bit operations on T's bits below need
// integers of its width.
template <class T> using Bits = typename detail::FloatBits<T>::type;

template <class T> NOISE_INLINE T fade(T t) { return t * t * t * (t * (t * 6 - 15) + 10); }
template <class T> NOISE_INLINE T lerp(T t, T a, T b) { return a + t * (b - a); }

// All ones where bit k of w is set, else 0: the bit shifted to the top and
// spread by top_bit_mask (for 64 bits GCC emits a 32-bit arithmetic shift
// and a shuffle: SSE2 has no 64-bit one).
template <unsigned k, class B> NOISE_INLINE B bit_mask(B w) {
  return detail::top_bit_mask(w << (sizeof(B) * 8 - 1 - k));
}

// The gradient of the code in bits kAt to kAt + 3 of w (a kGradPair entry)
// at (x, y, z), in operations on the bits, which give the same ones: a
// select is a mask choosing between two bit patterns, and -a is a with its
// sign bit flipped (for every a), so only the final addition is floating
// point. The selects of Perlin's form on hash & 15 compiled into
// compare-and-blend sequences of about twice as many instructions, and did
// not vectorize for double (64-bit integer compares are not SSE2).
template <unsigned kAt, class T> NOISE_INLINE T grad(Bits<T> w, T x, T y, T z) {
  using B = Bits<T>;
  constexpr int kSign = sizeof(T) * 8 - 1;
  constexpr auto bit = [](unsigned flag) { return kAt + static_cast<unsigned>(std::countr_zero(flag)); };
  const B bx = std::bit_cast<B>(x), by = std::bit_cast<B>(y), bz = std::bit_cast<B>(z);
  const B a = bx ^ ((bx ^ by) & bit_mask<bit(kAIsY)>(w));
  const B b = by ^ ((by ^ bz) & bit_mask<bit(kBIsZ)>(w));
  return std::bit_cast<T>(a ^ ((w >> bit(kNegA)) << kSign)) + std::bit_cast<T>(b ^ ((w >> bit(kNegB)) << kSign));
}

// A coordinate's cell index floor(c) mod 256 and its offsets from the cell's
// two lattice planes, c - floor(c) and that minus 1, from a conversion to
// int (two exact floors, of c and of c / 256, executed more instructions).
// Every float or double of magnitude >= kBig is a multiple of 256 (its ulp
// is at least 2^8), so its cell is 0 and its offset +0, as for c = 0: such c,
// and inf and NaN (their point's result is NaN anyway, and they must not
// reach the conversion), are replaced by 0 with a mask; -0 is made +0 by
// adding +0. A double below 2^60 may still exceed int range: it is first
// reduced by the nearest multiple m of 2^30 (rounded by the addition of
// kRound, whose ulp is 2^30; default rounding mode, which
// floor_exact_branchless needs too). That changes neither the cell index
// nor the offset: r = c - m is exact (Sterbenz), and where m != 0,
// |c| >= 2^29, so c - floor(c) and r - floor(r) are both exact. (A float r
// is c.) floor(r) is the truncation t, minus 1 where t > r, and the offset
// r - floor(r) the same subtraction as Perlin's (rounded where it is
// inexact, for tiny negative c), +0 where r is an integer as r is not -0.
// t > r: for float a compare, whose mask is added to the int t; for double,
// whose compare masks are 64-bit and t 32-bit (GCC vectorized neither that
// nor a select on the compare), the sign of r - t (negative exactly where
// t > r, as r is not -0), 1 subtracted in double and floor(r) converted once
// more.
template <class T> NOISE_INLINE std::uint32_t cell(T c, T& near, T& far) {
  using B = Bits<T>;
  constexpr bool kFloat = sizeof(T) == 4;
  constexpr B kBigBits = std::bit_cast<B>(kFloat ? T(0x1p31) : T(0x1p60));
  const B b = std::bit_cast<B>(c);
  const T ci = std::bit_cast<T>(b & detail::top_bit_mask((b & (~B(0) >> 1)) - kBigBits)) + T(0);  // |c| < kBig
  if constexpr (kFloat) {
    const std::int32_t t = static_cast<std::int32_t>(ci);
    const std::int32_t fl = t - static_cast<std::int32_t>(static_cast<T>(t) > ci);
    near = ci - static_cast<T>(fl);
    far = near - T(1);
    return static_cast<std::uint32_t>(fl) & 255;
  } else {
    constexpr T kRound = 0x1.8p82;  // |ci| < 2^60: ci + kRound lies in [2^82, 2^83), where the ulp is 2^30
    const T r = ci - ((ci + kRound) - kRound);
    const T t = static_cast<T>(static_cast<std::int32_t>(r));
    const T fl = t - std::bit_cast<T>(detail::top_bit_mask(std::bit_cast<B>(r - t)) & std::bit_cast<B>(T(1)));
    near = r - fl;
    far = near - T(1);
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(fl)) & 255;
  }
}

// out[i] = noise(xs[i], ys[i], zs[i]) for L lanes, in phases over local
// arrays. Only the corners' hashes take one loop iteration per lane: table
// lookups have no vector form in SSE2 (GCC's emulated gathers cost more than
// scalar loads). The cells and offsets, the gradients, the interpolation and
// the NaN of non-finite lanes are bit operations and arithmetic whose every
// operand is a load, which GCC vectorizes (an FP operation inside a select
// would not be: it may trap, so it is not speculated).
template <class T, std::size_t L>
NOISE_INLINE void improved_noise(const T* xs, const T* ys, const T* zs, T* out) {
  using W = Bits<T>;
  constexpr W kAbs = ~W(0) >> 1, kInf = std::bit_cast<W>(std::numeric_limits<T>::infinity());
  // The inputs copied first: with their loads in the cell loop, GCC wanted
  // an alias check for double and left that loop scalar.
  T cx[L], cy[L], cz[L];
  for (std::size_t i = 0; i < L; ++i) {
    cx[i] = xs[i];
    cy[i] = ys[i];
    cz[i] = zs[i];
  }
  // ok: all ones where the point is finite (each |c| below inf, compared as
  // integers).
  W ok[L];
  T x[L], y[L], z[L], x1[L], y1[L], z1[L];
  std::uint32_t X[L], Y[L], Z[L];
  for (std::size_t i = 0; i < L; ++i) {
    ok[i] = detail::top_bit_mask(((std::bit_cast<W>(cx[i]) & kAbs) - kInf) &
                                 ((std::bit_cast<W>(cy[i]) & kAbs) - kInf) & ((std::bit_cast<W>(cz[i]) & kAbs) - kInf));
    X[i] = cell(cx[i], x[i], x1[i]);
    Y[i] = cell(cy[i], y[i], y1[i]);
    Z[i] = cell(cz[i], z[i], z1[i]);
  }
  // The gradient codes of the cell's 8 corners: g[0] has those of
  // (x, y, z) = (0,0,0) and (0,0,1), g[1] (1,0,0) and (1,0,1), g[2] (0,1,0)
  // and (0,1,1), g[3] (1,1,0) and (1,1,1). Indices as size_t from unsigned
  // values: no sign extension before each load, and k + 1 folds into the
  // load's address.
  Bits<T> g[4][L];
  for (std::size_t i = 0; i < L; ++i) {
    const auto p = [](std::size_t k) { return std::size_t{kP[k]}; };
    const std::size_t Xi = X[i], Yi = Y[i], Zi = Z[i];
    const std::size_t A = p(Xi) + Yi, AA = p(A) + Zi, AB = p(A + 1) + Zi;
    const std::size_t B = p(Xi + 1) + Yi, BA = p(B) + Zi, BB = p(B + 1) + Zi;
    g[0][i] = kGradPair[AA];
    g[1][i] = kGradPair[BA];
    g[2][i] = kGradPair[AB];
    g[3][i] = kGradPair[BB];
  }
  T n[L];
  for (std::size_t i = 0; i < L; ++i) {
    const T u = fade(x[i]), v = fade(y[i]), w = fade(z[i]);
    n[i] = lerp(w,
                lerp(v, lerp(u, grad<0>(g[0][i], x[i], y[i], z[i]), grad<0>(g[1][i], x1[i], y[i], z[i])),
                     lerp(u, grad<0>(g[2][i], x[i], y1[i], z[i]), grad<0>(g[3][i], x1[i], y1[i], z[i]))),
                lerp(v, lerp(u, grad<kUpper>(g[0][i], x[i], y[i], z1[i]), grad<kUpper>(g[1][i], x1[i], y[i], z1[i])),
                     lerp(u, grad<kUpper>(g[2][i], x[i], y1[i], z1[i]), grad<kUpper>(g[3][i], x1[i], y1[i], z1[i]))));
  }
  constexpr W kNaN = std::bit_cast<W>(std::numeric_limits<T>::quiet_NaN());
  for (std::size_t i = 0; i < L; ++i) out[i] = std::bit_cast<T>((std::bit_cast<W>(n[i]) & ok[i]) | (kNaN & ~ok[i]));
}

// Whole blocks of kBlock lanes, then the rest one lane at a time. For
// baseline x86-64, 4 lanes (one SSE vector of floats) executed fewer
// instructions per noise than blocks of 2 or 8 (8: 10% more for float, 0.4%
// fewer for double); for AVX2, 8 (one AVX vector of floats).
template <class T, std::size_t kBlock>
NOISE_INLINE void noise_lanes(const T* x, const T* y, const T* z, T* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) improved_noise<T, kBlock>(x + i, y + i, z + i, out + i);
  for (; i < n; ++i) improved_noise<T, 1>(x + i, y + i, z + i, out + i);
}

// The batch forms compiled for each instruction set (batch_isa.h): the same
// operations on the same values, so the same bits (no contraction, no
// instruction of AVX2 rounds otherwise than SSE2's).
void noise_rows_baseline(const float* x, const float* y, const float* z, float* out, std::size_t n) {
  noise_lanes<float, 4>(x, y, z, out, n);
}
void noise_rows_baseline(const double* x, const double* y, const double* z, double* out, std::size_t n) {
  noise_lanes<double, 4>(x, y, z, out, n);
}
#if SMASH_MATH_HAS_AVX2_BATCHES
SMASH_MATH_AVX2 void noise_rows_avx2(const float* x, const float* y, const float* z, float* out, std::size_t n) {
  noise_lanes<float, 8>(x, y, z, out, n);
}
SMASH_MATH_AVX2 void noise_rows_avx2(const double* x, const double* y, const double* z, double* out, std::size_t n) {
  noise_lanes<double, 4>(x, y, z, out, n);
}
#endif

}  // namespace

namespace detail {
const NoiseBatches& noise_batches(BatchIsa isa) {
  using F = void (*)(const float*, const float*, const float*, float*, std::size_t);
  using D = void (*)(const double*, const double*, const double*, double*, std::size_t);
  static const NoiseBatches kBaseline{static_cast<F>(&noise_rows_baseline), static_cast<D>(&noise_rows_baseline)};
#if SMASH_MATH_HAS_AVX2_BATCHES
  static const NoiseBatches kAvx2{static_cast<F>(&noise_rows_avx2), static_cast<D>(&noise_rows_avx2)};
  if (isa == BatchIsa::Avx2) return kAvx2;
#endif
  (void)isa;
  return kBaseline;
}
}  // namespace detail

float perlin_noise(float x, float y, float z) {
  float r;
  improved_noise<float, 1>(&x, &y, &z, &r);
  return r;
}
double perlin_noise(double x, double y, double z) {
  double r;
  improved_noise<double, 1>(&x, &y, &z, &r);
  return r;
}
void perlin_noise(const float* x, const float* y, const float* z, float* out, std::size_t n) {
  static const detail::NoiseBatches& rows = detail::noise_batches(detail::best_batch_isa());
  rows.noise_f(x, y, z, out, n);
}
void perlin_noise(const double* x, const double* y, const double* z, double* out, std::size_t n) {
  static const detail::NoiseBatches& rows = detail::noise_batches(detail::best_batch_isa());
  rows.noise_d(x, y, z, out, n);
}

}  // namespace formats::math
