// Ken Perlin's "Improved Noise" (SIGGRAPH 2002), the reference algorithm of
// https://mrl.cs.nyu.edu/~perlin/noise/ (permutation table, fade
// 6t^5 - 15t^4 + 10t^3, 12 gradient directions chosen by hash & 15),
// evaluated either all in float or all in double.
//
// Defined behaviour for every input (no UB, no crash):
//   * The lattice cell is floor(c) mod 256, computed exactly in floating
//     point (floor_exact_branchless, floor bit for bit; beyond 2^23 (float) /
//     2^52 (double) every value is already an integer). So noise has
//     period exactly 256 in each coordinate and noise(x + 256k, ...) ==
//     noise(x, ...) bit for bit while x + 256k is exact.
//   * At large coordinates the fraction c - floor(c) keeps the precision of
//     the input: in float above 2^23 every coordinate is an integer, so the
//     noise depends only on the coordinates mod 256 and is 0 where all three
//     are integers (lattice points).
//   * NaN or +-inf in any coordinate returns NaN (as Perlin's Java reference
//     does: there x - floor(x) is NaN).
//   * |noise| <= 1 (measured maximum about 0.97 in 3D, see docs/precision.md).
#include "formats/noise_permutation.h"
#include "smash_math.h"

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace smash::math {
namespace {

// The helpers are called 8 times per lane: inlined, the compiler turns
// grad's branches into selects, and the loops over lanes into vector code.
#if defined(__GNUC__)
#define NOISE_INLINE [[gnu::always_inline]] inline
#else
#define NOISE_INLINE inline
#endif

using formats::kNoisePermutation;

// Bytes, not ints: GCC 12 emulates a gather (which costs more than scalar
// loads) only when the index vector has as many lanes as the data vector,
// so byte entries with int indices keep the hash phase scalar.
constexpr std::array<std::uint8_t, 512> make_p() {
  std::array<std::uint8_t, 512> p{};
  for (int i = 0; i < 512; ++i) p[static_cast<std::size_t>(i)] = kNoisePermutation[i & 255];
  return p;
}
constexpr std::array<std::uint8_t, 512> kP = make_p();

template <class T> NOISE_INLINE bool finite(T x) { return x - x == x - x; }  // false for NaN and inf

// fl integer-valued: fl mod 256 in [0, 255], exact. As a 32-bit int for
// double too: SSE2 converts packed doubles to 32-bit ints, not 64-bit.
template <class T> NOISE_INLINE std::int32_t mod256(T fl) {
  const T q = floor_exact_branchless(fl * static_cast<T>(1.0 / 256));
  return static_cast<std::int32_t>(fl - q * static_cast<T>(256));
}

template <class T> NOISE_INLINE T fade(T t) { return t * t * t * (t * (t * 6 - 15) + 10); }
template <class T> NOISE_INLINE T lerp(T t, T a, T b) { return a + t * (b - a); }
template <class T, class Int> NOISE_INLINE T grad(Int hash, T x, T y, T z) {
  const Int h = hash & 15;
  const T u = h < 8 ? x : y;
  const T v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

// A coordinate's cell index floor(c) mod 256 and its offsets from the cell's
// two lattice planes, c - floor(c) and that minus 1. A coordinate of a point
// that is not finite is taken as 0: the point's result is NaN anyway, and
// inf or NaN must not reach the conversion to int. ok is 0 or 1; the zero
// is made with a mask rather than a select, which GCC would turn into a
// branch with the arithmetic below copied into both arms.
template <class T, class Int> NOISE_INLINE std::int32_t cell(T c, Int ok, T& near, T& far) {
  using Bits = typename detail::FloatBits<T>::type;
  const T ci = std::bit_cast<T>(std::bit_cast<Bits>(c) & (Bits(0) - static_cast<Bits>(ok)));
  const T fl = floor_exact_branchless(ci);
  near = ci - fl;
  far = near - T(1);
  return mod256(fl);
}

// out[i] = noise(xs[i], ys[i], zs[i]) for L lanes, in phases over local
// arrays. Only the corners' hashes take one loop iteration per lane: table
// lookups have no vector form in SSE2 (GCC's emulated gathers cost more than
// scalar loads). The cells and offsets (floor_exact_branchless), the
// gradients, the interpolation and the NaN of non-finite lanes are selects
// and arithmetic whose every operand is a load, which GCC vectorizes for
// float (an FP operation inside a select would not be: it may trap, so it is
// not speculated). For double only the cell phase does: the gradients'
// selects on 64-bit hashes need 64-bit integer compares, which SSE2 lacks.
template <class T, std::size_t L>
NOISE_INLINE void improved_noise(const T* xs, const T* ys, const T* zs, T* out) {
  // Hashes and flags as wide as T: the selects over T need masks of its width.
  using Int = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;
  T cx[L], cy[L], cz[L];
  Int ok[L];
  for (std::size_t i = 0; i < L; ++i) {
    cx[i] = xs[i];
    cy[i] = ys[i];
    cz[i] = zs[i];
    ok[i] = finite(cx[i]) & finite(cy[i]) & finite(cz[i]);
  }
  T x[L], y[L], z[L], x1[L], y1[L], z1[L];
  std::int32_t X[L], Y[L], Z[L];
  for (std::size_t i = 0; i < L; ++i) {
    X[i] = cell(cx[i], ok[i], x[i], x1[i]);
    Y[i] = cell(cy[i], ok[i], y[i], y1[i]);
    Z[i] = cell(cz[i], ok[i], z[i], z1[i]);
  }
  // The hashes of the cell's 8 corners: (x, y, z) = (0,0,0), (1,0,0), (0,1,0),
  // (1,1,0), then the same with z + 1.
  Int h[8][L];
  for (std::size_t i = 0; i < L; ++i) {
    const auto p = [](Int k) { return Int{kP[static_cast<std::size_t>(k)]}; };
    const Int A = p(X[i]) + Y[i], AA = p(A) + Z[i], AB = p(A + 1) + Z[i];
    const Int B = p(X[i] + 1) + Y[i], BA = p(B) + Z[i], BB = p(B + 1) + Z[i];
    h[0][i] = p(AA);
    h[1][i] = p(BA);
    h[2][i] = p(AB);
    h[3][i] = p(BB);
    h[4][i] = p(AA + 1);
    h[5][i] = p(BA + 1);
    h[6][i] = p(AB + 1);
    h[7][i] = p(BB + 1);
  }
  T n[L];
  for (std::size_t i = 0; i < L; ++i) {
    const T u = fade(x[i]), v = fade(y[i]), w = fade(z[i]);
    n[i] = lerp(w,
                lerp(v, lerp(u, grad(h[0][i], x[i], y[i], z[i]), grad(h[1][i], x1[i], y[i], z[i])),
                     lerp(u, grad(h[2][i], x[i], y1[i], z[i]), grad(h[3][i], x1[i], y1[i], z[i]))),
                lerp(v, lerp(u, grad(h[4][i], x[i], y[i], z1[i]), grad(h[5][i], x1[i], y[i], z1[i])),
                     lerp(u, grad(h[6][i], x[i], y1[i], z1[i]), grad(h[7][i], x1[i], y1[i], z1[i]))));
  }
  for (std::size_t i = 0; i < L; ++i) out[i] = ok[i] ? n[i] : std::numeric_limits<T>::quiet_NaN();
}

// Whole blocks of kBlock lanes, then the rest one lane at a time. 4 lanes
// (one SSE vector of floats) executed fewer instructions per noise than
// blocks of 8 or 16; for double, whose cell phase alone vectorizes, 4 lanes
// executed fewer than 1 or 2 and about as many as 8 or 16.
constexpr std::size_t kBlock = 4;

template <class T> void noise_lanes(const T* x, const T* y, const T* z, T* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) improved_noise<T, kBlock>(x + i, y + i, z + i, out + i);
  for (; i < n; ++i) improved_noise<T, 1>(x + i, y + i, z + i, out + i);
}

}  // namespace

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
  noise_lanes(x, y, z, out, n);
}
void perlin_noise(const double* x, const double* y, const double* z, double* out, std::size_t n) {
  noise_lanes(x, y, z, out, n);
}

}  // namespace smash::math
