// Perlin's improved noise against an independent transcription of his Java
// reference (https://mrl.cs.nyu.edu/~perlin/noise/), in double.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "formats/semantics/math.h"

namespace sm = formats::math;

namespace {

// ---- a line-by-line transcription of ImprovedNoise.java (valid while
// floor(x) fits an int).
const int kPermutation[] = {
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142, 8, 99, 37,
    240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32, 57, 177,
    33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71, 134, 139, 48, 27, 166, 77, 146,
    158, 231, 83, 111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25,
    63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100,
    109, 198, 173, 186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153,
    101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246,
    97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192,
    214, 31, 181, 199, 106, 157, 184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114,
    67, 29, 24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180};
static_assert(sizeof(kPermutation) / sizeof(kPermutation[0]) == 256);

struct Java {
  int p[512];
  Java() {
    for (int i = 0; i < 256; i++) p[256 + i] = p[i] = kPermutation[i];
  }
  static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  static double lerp(double t, double a, double b) { return a + t * (b - a); }
  static double grad(int hash, double x, double y, double z) {
    int h = hash & 15;
    double u = h < 8 ? x : y, v = h < 4 ? y : h == 12 || h == 14 ? x : z;
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
  }
  double noise(double x, double y, double z) const {
    int X = static_cast<int>(std::floor(x)) & 255, Y = static_cast<int>(std::floor(y)) & 255,
        Z = static_cast<int>(std::floor(z)) & 255;
    x -= std::floor(x);
    y -= std::floor(y);
    z -= std::floor(z);
    double u = fade(x), v = fade(y), w = fade(z);
    int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z, B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
    return lerp(w,
                lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
                     lerp(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
                lerp(v, lerp(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
                     lerp(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
  }
};
const Java kJava;

float nf(float x, float y, float z) { return sm::perlin_noise(x, y, z); }
double nd(double x, double y, double z) { return sm::perlin_noise(x, y, z); }

}  // namespace

TEST(Noise, PermutationIsAPermutation) {
  bool seen[256] = {};
  for (int v : kPermutation) {
    ASSERT_FALSE(seen[v]);
    seen[v] = true;
  }
}

TEST(Noise, KnownValue) {
  // The value Perlin's Java reference prints for noise(3.14, 42, 7).
  EXPECT_NEAR(kJava.noise(3.14, 42, 7), 0.13691995878400012, 1e-15);
  EXPECT_NEAR(nd(3.14, 42, 7), 0.13691995878400012, 1e-15);
  EXPECT_NEAR(nf(3.14f, 42.0f, 7.0f), 0.13691995878400012, 2e-6);
}

TEST(Noise, MatchesReferenceTranscription) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> c(-600.0, 600.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = c(rng), y = c(rng), z = c(rng);
    const double ref = kJava.noise(x, y, z);
    ASSERT_NEAR(nd(x, y, z), ref, 1e-13) << x << " " << y << " " << z;
    const float fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
    ASSERT_NEAR(nf(fx, fy, fz), kJava.noise(fx, fy, fz), 2e-5) << fx << " " << fy << " " << fz;
  }
}

TEST(Noise, Range) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> c(-300.0, 300.0);
  double maxd = 0.0;
  float maxf = 0.0f;
  for (int i = 0; i < 200000; ++i) {
    const double x = c(rng), y = c(rng), z = c(rng);
    maxd = std::max(maxd, std::fabs(nd(x, y, z)));
    maxf = std::max(maxf, std::fabs(nf(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z))));
  }
  std::printf("max |noise| over 200000 random points: double %.6f float %.6f\n", maxd, static_cast<double>(maxf));
  EXPECT_LE(maxd, 1.0);
  EXPECT_LE(maxf, 1.0f);
  EXPECT_GT(maxd, 0.8);  // the noise does use its range
}

TEST(Noise, ZeroAtLatticePoints) {
  for (int x = -5; x <= 5; ++x)
    for (int y = -5; y <= 5; ++y)
      for (int z = -5; z <= 5; ++z) {
        ASSERT_EQ(nd(x, y, z), 0.0);
        ASSERT_EQ(nf(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), 0.0f);
      }
  EXPECT_EQ(nf(1e8f, -1e8f, 16777216.0f), 0.0f);
  EXPECT_EQ(nf(FLT_MAX, -FLT_MAX, 0x1p100f), 0.0f);
  EXPECT_EQ(nd(1e300, -1e300, 0x1p60), 0.0);
}

TEST(Noise, DeterministicAndPeriodic) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> c(0.0f, 256.0f);
  for (int i = 0; i < 2000; ++i) {
    const float x = c(rng), y = c(rng), z = c(rng);
    const float a = nf(x, y, z);
    ASSERT_EQ(std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(nf(x, y, z)));
    // period 256 exactly, while x + 256 is exact
    const float x2 = x + 256.0f;
    if (x2 - 256.0f == x) {
      ASSERT_EQ(nf(x2, y, z), a);
    }
    ASSERT_EQ(nd(static_cast<double>(x) + 512.0, y, z), nd(x, y, z));
  }
}

TEST(Noise, LargeCoordinates) {
  for (float big : {1e4f, 1e6f, 1e7f, 1e8f, -1e4f, -1e6f, -1e7f, -1e8f}) {
    for (float off : {0.0f, 0.25f, 0.5f, 0.7f}) {
      const float x = big + off;  // above 2^23 the offset is lost: x is an integer
      const float got = nf(x, 0.5f, 0.3f);
      EXPECT_NEAR(got, kJava.noise(x, 0.5, static_cast<double>(0.3f)), 2e-5) << x;
      EXPECT_LE(std::fabs(got), 1.0f);
      EXPECT_NEAR(nd(x, 0.5, 0.3), kJava.noise(x, 0.5, 0.3), 1e-13) << x;
    }
  }
  // Beyond int range the reference transcription cannot go; the noise is the
  // one at the coordinate mod 256 (a huge float is a multiple of 256).
  EXPECT_EQ(nf(0x1p40f, 0.5f, 0.3f), nf(0.0f, 0.5f, 0.3f));
  EXPECT_EQ(nf(FLT_MAX, 0.5f, 0.3f), nf(0.0f, 0.5f, 0.3f));
  EXPECT_EQ(nd(0x1p80, 0.5, 0.3), nd(0.0, 0.5, 0.3));
  EXPECT_EQ(nd(0x1p52 + 3.0, 0.5, 0.3), nd(3.0, 0.5, 0.3));
}

TEST(Noise, NonFiniteIsNaN) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(nf(inf, 0.5f, 0.5f)));
  EXPECT_TRUE(std::isnan(nf(0.5f, -inf, 0.5f)));
  EXPECT_TRUE(std::isnan(nf(0.5f, 0.5f, nan)));
  EXPECT_TRUE(std::isnan(nd(static_cast<double>(nan), 0.0, 0.0)));
  EXPECT_TRUE(std::isnan(nd(0.0, 0.0, -static_cast<double>(inf))));
}

// ---- The batch entry points (NOISE over a shader unit's lanes) against the
// scalar ones, and both against an independent exact transcription in T.
namespace {

// The reference algorithm in float or double with the library's rules
// (cell = floor(c) mod 256 for every finite c, NaN for a non-finite point),
// written with std::floor and std::fmod instead of the library's helpers.
template <class T> T exact_noise(T x, T y, T z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return std::numeric_limits<T>::quiet_NaN();
  const auto cell = [](T fl) {
    const T r = std::fmod(fl, T(256));  // exact
    return static_cast<int>(r < 0 ? r + T(256) : r);
  };
  const T fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int X = cell(fx), Y = cell(fy), Z = cell(fz);
  x -= fx;
  y -= fy;
  z -= fz;
  const auto fade = [](T t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const auto lerp = [](T t, T a, T b) { return a + t * (b - a); };
  const auto grad = [](int hash, T gx, T gy, T gz) {
    const int h = hash & 15;
    const T u = h < 8 ? gx : gy, v = h < 4 ? gy : h == 12 || h == 14 ? gx : gz;
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
  };
  const T u = fade(x), v = fade(y), w = fade(z);
  const int* p = kJava.p;
  const int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z, B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
  const T one = 1;
  return lerp(w,
              lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - one, y, z)),
                   lerp(u, grad(p[AB], x, y - one, z), grad(p[BB], x - one, y - one, z))),
              lerp(v, lerp(u, grad(p[AA + 1], x, y, z - one), grad(p[BA + 1], x - one, y, z - one)),
                   lerp(u, grad(p[AB + 1], x, y - one, z - one), grad(p[BB + 1], x - one, y - one, z - one))));
}

template <class T> auto bits(T v) {
  if constexpr (sizeof(T) == 4)
    return std::bit_cast<std::uint32_t>(v);
  else
    return std::bit_cast<std::uint64_t>(v);
}

// Coordinates that take every path: zeros of both signs, denormals, lattice
// points, cell and period boundaries, the limits of exact floor (2^23 / 2^52)
// and of int conversion, the largest values, inf and NaN of both signs.
template <class T> std::vector<T> edge_values() {
  using lim = std::numeric_limits<T>;
  const T mant = std::ldexp(T(1), lim::digits - 1);  // 2^23 or 2^52: every value above is an integer
  std::vector<T> base = {T(0),         lim::denorm_min(), lim::min(),  T(0.5),  T(1),     T(2),       T(3),
                         T(255),       T(255.5),          T(256),      T(257),  T(1e-30), T(0.999999), T(1e6),
                         mant - 1,     mant,              mant + 2,    mant * 2, mant * 2 + 256,
                         T(2147483648.0), T(4294967296.0), std::ldexp(T(1), 63), std::ldexp(T(1), 100), lim::max(),
                         std::nextafter(T(1), T(0)), std::nextafter(T(256), T(0)), std::nextafter(mant, T(0)),
                         lim::infinity(), lim::quiet_NaN()};
  std::vector<T> v;
  for (T b : base) {
    v.push_back(b);
    v.push_back(-b);
  }
  return v;
}

// Random coordinates in several ranges, every 7th from the edge values, every
// 97th raw random bits (any float or double, NaN payloads included).
template <class T> std::vector<T> test_coordinates(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<T> edges = edge_values<T>();
  const T ranges[] = {T(1), T(8), T(300), T(1e5), T(3e7), T(1e17)};
  std::vector<T> v(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (i % 7 == 3) {
      v[i] = edges[rng() % edges.size()];
    } else if (i % 97 == 5) {
      const std::uint64_t r = rng();
      if constexpr (sizeof(T) == 4)
        v[i] = std::bit_cast<T>(static_cast<std::uint32_t>(r));
      else
        v[i] = std::bit_cast<T>(r);
    } else {
      const T range = ranges[rng() % std::size(ranges)];
      v[i] = std::uniform_real_distribution<T>(-range, range)(rng);
    }
  }
  return v;
}

template <class T> void expect_batch_matches_scalar(std::size_t lanes) {
  constexpr std::size_t kPoints = 60000;
  const std::vector<T> x = test_coordinates<T>(kPoints, 11 + lanes), y = test_coordinates<T>(kPoints, 23 + lanes),
                       z = test_coordinates<T>(kPoints, 37 + lanes);
  std::vector<T> out(lanes);
  for (std::size_t b = 0; b + lanes <= kPoints; b += lanes) {
    sm::perlin_noise(x.data() + b, y.data() + b, z.data() + b, out.data(), lanes);
    for (std::size_t i = 0; i < lanes; ++i) {
      const std::size_t k = b + i;
      const T scalar = sm::perlin_noise(x[k], y[k], z[k]);
      ASSERT_EQ(bits(out[i]), bits(scalar)) << "lane " << i << " of " << lanes << ": " << x[k] << " " << y[k] << " "
                                            << z[k];
      ASSERT_EQ(bits(scalar), bits(exact_noise(x[k], y[k], z[k]))) << x[k] << " " << y[k] << " " << z[k];
    }
  }
}

// Every combination of three edge values, in one batch per x value (NaN lanes
// next to finite ones in the same block of lanes).
template <class T> void expect_edge_combinations_match(std::size_t lanes) {
  const std::vector<T> e = edge_values<T>();
  std::vector<T> x, y, z;
  for (T a : e)
    for (T b : e)
      for (T c : e) {
        x.push_back(a);
        y.push_back(b);
        z.push_back(c);
      }
  std::vector<T> out(lanes);
  for (std::size_t b = 0; b + lanes <= x.size(); b += lanes) {
    sm::perlin_noise(x.data() + b, y.data() + b, z.data() + b, out.data(), lanes);
    for (std::size_t i = 0; i < lanes; ++i) {
      const std::size_t k = b + i;
      const T scalar = sm::perlin_noise(x[k], y[k], z[k]);
      ASSERT_EQ(bits(out[i]), bits(scalar)) << x[k] << " " << y[k] << " " << z[k];
      ASSERT_EQ(bits(scalar), bits(exact_noise(x[k], y[k], z[k]))) << x[k] << " " << y[k] << " " << z[k];
    }
  }
}

// Coordinates at and next to the cell computation's limits: every power of
// two from 2^-3 to 2^70 (through the float and double integer limits, the
// int conversion limit 2^31 and the multiples-of-256 limit) and its
// neighbours, plus a fraction, with both signs; and the tiny negative
// values whose offset c - floor(c) = c + 1 rounds (to 1 or below it).
template <class T> std::vector<T> cell_limit_values() {
  using lim = std::numeric_limits<T>;
  std::vector<T> base = {T(0), lim::denorm_min(), lim::min(), lim::epsilon() / 4, lim::epsilon() / 2, lim::epsilon(),
                         T(1e-30), T(1e-7)};
  for (int k = -3; k <= 70; ++k) {
    const T p = std::ldexp(T(1), k);
    for (T c : {p, std::nextafter(p, T(0)), std::nextafter(p, 2 * p), p + T(0.25), p * T(1.5) + T(0.5), p - T(0.75)})
      base.push_back(c);
  }
  std::vector<T> v;
  for (T b : base) {
    v.push_back(b);
    v.push_back(-b);
  }
  return v;
}

// Each of those as x, y and z in turn, the other two coordinates random (so
// every gradient code meets them), half the time integers (lattice planes,
// where the sign of a zero offset or result shows), in batches of several
// lane counts.
template <class T> void expect_cell_limits_match(std::size_t lanes) {
  const std::vector<T> c = cell_limit_values<T>();
  std::mt19937_64 rng(lanes);
  std::uniform_real_distribution<T> other(T(-300), T(300));
  std::vector<T> x, y, z;
  for (int axis = 0; axis < 3; ++axis)
    for (int rep = 0; rep < 8; ++rep)
      for (T v : c) {
        T p[3] = {other(rng), other(rng), other(rng)};
        if (rep % 2 == 1)
          for (T& q : p) q = std::round(q);
        p[axis] = v;
        x.push_back(p[0]);
        y.push_back(p[1]);
        z.push_back(p[2]);
      }
  std::vector<T> out(lanes);
  for (std::size_t b = 0; b + lanes <= x.size(); b += lanes) {
    sm::perlin_noise(x.data() + b, y.data() + b, z.data() + b, out.data(), lanes);
    for (std::size_t i = 0; i < lanes; ++i) {
      const std::size_t k = b + i;
      const T scalar = sm::perlin_noise(x[k], y[k], z[k]);
      ASSERT_EQ(bits(out[i]), bits(scalar)) << x[k] << " " << y[k] << " " << z[k];
      ASSERT_EQ(bits(scalar), bits(exact_noise(x[k], y[k], z[k]))) << x[k] << " " << y[k] << " " << z[k];
    }
  }
}

}  // namespace

// The lane counts of the shader unit's NOISE kernel (a whole 64-lane chunk,
// an 8-lane group), one lane, and counts that leave a remainder.
TEST(NoiseBatch, FloatMatchesScalarBitForBit) {
  for (std::size_t lanes : {64u, 8u, 1u, 13u, 100u}) expect_batch_matches_scalar<float>(lanes);
}

TEST(NoiseBatch, DoubleMatchesScalarBitForBit) {
  for (std::size_t lanes : {64u, 8u, 1u, 13u, 100u}) expect_batch_matches_scalar<double>(lanes);
}

TEST(NoiseBatch, EdgeValuesMatchScalarBitForBit) {
  for (std::size_t lanes : {64u, 8u, 1u, 7u}) {
    expect_edge_combinations_match<float>(lanes);
    expect_edge_combinations_match<double>(lanes);
  }
}

TEST(NoiseBatch, NonFiniteLanesAreTheQuietNaN) {
  float x[8] = {0.5f, std::numeric_limits<float>::infinity(), 0.5f, -std::numeric_limits<float>::quiet_NaN(),
                0.25f, 1.5f, 2.5f, 3.5f};
  float y[8] = {0.5f, 0.5f, -std::numeric_limits<float>::infinity(), 0.5f, 0.25f, 1.5f, 2.5f, 3.5f};
  float z[8] = {0.3f, 0.3f, 0.3f, 0.3f, std::numeric_limits<float>::quiet_NaN(), 0.3f, 0.3f, 0.3f};
  float out[8];
  sm::perlin_noise(x, y, z, out, 8);
  for (int i : {1, 2, 3, 4}) EXPECT_EQ(bits(out[i]), bits(std::numeric_limits<float>::quiet_NaN())) << i;
  for (int i : {0, 5, 6, 7}) {
    EXPECT_TRUE(std::isfinite(out[i])) << i;
    EXPECT_EQ(bits(out[i]), bits(sm::perlin_noise(x[i], y[i], z[i]))) << i;
  }
}

TEST(NoiseBatch, InPlace) {
  const std::vector<double> x0 = test_coordinates<double>(64, 5), y = test_coordinates<double>(64, 6),
                            z = test_coordinates<double>(64, 7);
  std::vector<double> x = x0;
  sm::perlin_noise(x.data(), y.data(), z.data(), x.data(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(bits(x[i]), bits(sm::perlin_noise(x0[i], y[i], z[i]))) << i;
}

TEST(NoiseBatch, CellLimitsMatchExactTranscription) {
  for (std::size_t lanes : {4u, 64u, 1u, 7u}) {
    expect_cell_limits_match<float>(lanes);
    expect_cell_limits_match<double>(lanes);
  }
}
