// Ken Perlin's "Improved Noise" (SIGGRAPH 2002), the reference algorithm of
// https://mrl.cs.nyu.edu/~perlin/noise/ (permutation table, fade
// 6t^5 - 15t^4 + 10t^3, 12 gradient directions chosen by hash & 15),
// evaluated either all in float or all in double.
//
// Defined behaviour for every input (no UB, no crash):
//   * The lattice cell is floor(c) mod 256, computed exactly in floating
//     point (floor of a float/double via integer conversion only where it is
//     in range; beyond 2^23 (float) / 2^52 (double) every value is already
//     an integer). So noise has period exactly 256 in each coordinate and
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
#include "smash_math.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace smash::math {
namespace {

// The helpers are called 8 times per evaluation: inlined, the compiler
// turns grad's branches into selects.
#if defined(__GNUC__)
#define NOISE_INLINE [[gnu::always_inline]] inline
#else
#define NOISE_INLINE inline
#endif

using formats::kNoisePermutation;

constexpr std::array<int, 512> make_p() {
  std::array<int, 512> p{};
  for (int i = 0; i < 512; ++i) p[static_cast<std::size_t>(i)] = kNoisePermutation[i & 255];
  return p;
}
constexpr std::array<int, 512> kP = make_p();

template <class T> bool finite(T x) { return x - x == x - x; }  // false for NaN and inf

template <class T> NOISE_INLINE int mod256(T fl) {  // fl integer-valued: fl mod 256 in [0, 255], exact
  const T q = floor_exact(fl * static_cast<T>(1.0 / 256));
  return static_cast<int>(fl - q * static_cast<T>(256));
}

template <class T> NOISE_INLINE T fade(T t) { return t * t * t * (t * (t * 6 - 15) + 10); }
template <class T> NOISE_INLINE T lerp(T t, T a, T b) { return a + t * (b - a); }
template <class T> NOISE_INLINE T grad(int hash, T x, T y, T z) {
  const int h = hash & 15;
  const T u = h < 8 ? x : y;
  const T v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

template <class T> T improved_noise(T x, T y, T z) {
  if (!finite(x) || !finite(y) || !finite(z)) return std::numeric_limits<T>::quiet_NaN();
  const T fx = floor_exact(x), fy = floor_exact(y), fz = floor_exact(z);
  const int X = mod256(fx), Y = mod256(fy), Z = mod256(fz);
  x -= fx;
  y -= fy;
  z -= fz;
  const T u = fade(x), v = fade(y), w = fade(z);
  const auto p = [](int i) { return kP[static_cast<std::size_t>(i)]; };
  const int A = p(X) + Y, AA = p(A) + Z, AB = p(A + 1) + Z;
  const int B = p(X + 1) + Y, BA = p(B) + Z, BB = p(B + 1) + Z;
  const T one = 1;
  return lerp(w,
              lerp(v, lerp(u, grad(p(AA), x, y, z), grad(p(BA), x - one, y, z)),
                   lerp(u, grad(p(AB), x, y - one, z), grad(p(BB), x - one, y - one, z))),
              lerp(v, lerp(u, grad(p(AA + 1), x, y, z - one), grad(p(BA + 1), x - one, y, z - one)),
                   lerp(u, grad(p(AB + 1), x, y - one, z - one), grad(p(BB + 1), x - one, y - one, z - one))));
}

}  // namespace

float perlin_noise(float x, float y, float z) { return improved_noise<float>(x, y, z); }
double perlin_noise(double x, double y, double z) { return improved_noise<double>(x, y, z); }

}  // namespace smash::math
