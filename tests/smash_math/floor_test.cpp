// math::floor_exact against std::floor, bit for bit: the shader unit's
// FLR/FRC and the texture sampler's coordinate reduction rely on it.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "smash_math.h"

namespace {

template <class T>
std::vector<T> edge_values() {
  using L = std::numeric_limits<T>;
  const T big = std::is_same_v<T, float> ? T(8388608.0) : T(4503599627370496.0);  // 2^23, 2^52
  std::vector<T> v = {T(0), -T(0), T(0.5), -T(0.5), T(1), -T(1), T(1.5), -T(1.5), T(2.5), -T(2.5),
                      big, -big, big - 1, -(big - 1), big - T(0.5), -(big - T(0.5)), big * 2, -big * 2,
                      L::min(), -L::min(), L::denorm_min(), -L::denorm_min(), L::max(), L::lowest(),
                      L::infinity(), -L::infinity(), L::quiet_NaN(), -L::quiet_NaN(), L::epsilon(),
                      T(1) - L::epsilon(), -(T(1) - L::epsilon()), T(2147483647.0), T(-2147483648.0),
                      T(1e30), T(-1e30)};
  for (T x : std::vector<T>(v)) {
    v.push_back(std::nextafter(x, T(0)));
    v.push_back(std::nextafter(x, L::infinity()));
    v.push_back(std::nextafter(x, -L::infinity()));
  }
  return v;
}

template <class T, class Bits>
void expect_same_bits(T x) {
  const T want = std::floor(x), got = smash::math::floor_exact(x);
  if (std::isnan(want)) {
    EXPECT_TRUE(std::isnan(got)) << x;
    return;
  }
  EXPECT_EQ(std::bit_cast<Bits>(got), std::bit_cast<Bits>(want)) << "x = " << x << ": " << got << " vs " << want;
}

TEST(FloorExact, FloatEdgesAndRandom) {
  for (float x : edge_values<float>()) expect_same_bits<float, uint32_t>(x);
  std::mt19937 rng(7);
  for (int i = 0; i < 2000000; ++i) {
    const float x = std::bit_cast<float>(static_cast<uint32_t>(rng()));
    expect_same_bits<float, uint32_t>(x);
  }
  std::uniform_real_distribution<float> near(-1000.0f, 1000.0f);
  for (int i = 0; i < 200000; ++i) expect_same_bits<float, uint32_t>(near(rng));
}

TEST(FloorExact, DoubleEdgesAndRandom) {
  for (double x : edge_values<double>()) expect_same_bits<double, uint64_t>(x);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000000; ++i) {
    const double x = std::bit_cast<double>(static_cast<uint64_t>(rng()));
    expect_same_bits<double, uint64_t>(x);
  }
  std::uniform_real_distribution<double> near(-1000.0, 1000.0);
  for (int i = 0; i < 200000; ++i) expect_same_bits<double, uint64_t>(near(rng));
}

}  // namespace
