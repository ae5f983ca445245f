// math::floor_exact and math::floor_exact_branchless against std::floor,
// bit for bit: the shader unit's FLR/FRC, the texture sampler's coordinate
// reduction and the noise's lattice cells rely on them.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "formats/semantics/math.h"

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
void expect_floor_bits(T x, T got, const char* which) {
  const T want = std::floor(x);
  if (std::isnan(want)) {
    EXPECT_TRUE(std::isnan(got)) << which << " " << x;
    return;
  }
  EXPECT_EQ(std::bit_cast<Bits>(got), std::bit_cast<Bits>(want))
      << which << ": x = " << x << ": " << got << " vs " << want;
}

template <class T, class Bits>
void expect_same_bits(T x) {
  expect_floor_bits<T, Bits>(x, formats::math::floor_exact(x), "floor_exact");
  expect_floor_bits<T, Bits>(x, formats::math::floor_exact_branchless(x), "floor_exact_branchless");
}

// floor_exact_branchless as the noise uses it: in a fixed-length loop over
// local arrays, which GCC vectorizes, so the vector code is what is checked.
template <class T, class Bits>
void expect_lanes_same_bits(const std::vector<T>& xs) {
  constexpr std::size_t kLanes = 16;
  for (std::size_t b = 0; b + kLanes <= xs.size(); b += kLanes) {
    T in[kLanes], out[kLanes];
    for (std::size_t i = 0; i < kLanes; ++i) in[i] = xs[b + i];
    for (std::size_t i = 0; i < kLanes; ++i) out[i] = formats::math::floor_exact_branchless(in[i]);
    for (std::size_t i = 0; i < kLanes; ++i) expect_floor_bits<T, Bits>(in[i], out[i], "lanes");
  }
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

TEST(FloorExact, BranchlessLanesFloat) {
  std::vector<float> xs = edge_values<float>();
  std::mt19937 rng(5);
  for (int i = 0; i < 400000; ++i) xs.push_back(std::bit_cast<float>(static_cast<uint32_t>(rng())));
  std::uniform_real_distribution<float> near(-300.0f, 300.0f);
  for (int i = 0; i < 100000; ++i) xs.push_back(near(rng));
  // Every float of [-4, 4) at the spacing of 2^-20 and around 2^23.
  for (int i = -(4 << 20); i < (4 << 20); i += 37) xs.push_back(std::ldexp(static_cast<float>(i), -20));
  for (int i = -100; i < 100; ++i) {
    xs.push_back(8388608.0f + static_cast<float>(i) * 0.5f);
    xs.push_back(-8388608.0f + static_cast<float>(i) * 0.5f);
  }
  expect_lanes_same_bits<float, uint32_t>(xs);
}

TEST(FloorExact, BranchlessLanesDouble) {
  std::vector<double> xs = edge_values<double>();
  std::mt19937_64 rng(13);
  for (int i = 0; i < 400000; ++i) xs.push_back(std::bit_cast<double>(static_cast<uint64_t>(rng())));
  std::uniform_real_distribution<double> near(-300.0, 300.0);
  for (int i = 0; i < 100000; ++i) xs.push_back(near(rng));
  for (int i = -100; i < 100; ++i) {
    xs.push_back(4503599627370496.0 + static_cast<double>(i) * 0.5);
    xs.push_back(-4503599627370496.0 + static_cast<double>(i) * 0.5);
  }
  expect_lanes_same_bits<double, uint64_t>(xs);
}

}  // namespace
