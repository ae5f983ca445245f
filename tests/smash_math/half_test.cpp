// round_to_half: float -> binary16 (round to nearest even) -> float.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>

#include "formats/semantics/math.h"

namespace sm = formats::math;

namespace {

// An independent decoder of binary16.
float half_to_float(std::uint16_t h) {
  const int sign = h >> 15, e = (h >> 10) & 31, m = h & 1023;
  double v = 0.0;
  if (e == 0) v = std::ldexp(static_cast<double>(m), -24);
  else if (e == 31) v = m ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
  else v = std::ldexp(static_cast<double>(1024 + m), e - 25);
  return static_cast<float>(sign ? -v : v);
}

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

}  // namespace

TEST(Half, EveryHalfRoundTrips) {
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const float f = half_to_float(static_cast<std::uint16_t>(h));
    const float r = sm::round_to_half(f);
    if (std::isnan(f)) {
      EXPECT_TRUE(std::isnan(r)) << "half 0x" << std::hex << h;
    } else {
      EXPECT_EQ(bits(r), bits(f)) << "half 0x" << std::hex << h;
    }
  }
}

TEST(Half, MidpointsTieToEvenAndNeighboursRoundToNearest) {
  for (std::uint32_t h = 0; h < 0x7bff; ++h) {  // every pair of adjacent finite positive halfs
    for (float s : {1.0f, -1.0f}) {
      const float lo = s * half_to_float(static_cast<std::uint16_t>(h));
      const float hi = s * half_to_float(static_cast<std::uint16_t>(h + 1));
      const float mid = static_cast<float>((static_cast<double>(lo) + hi) / 2);  // exact: 12 bits
      const float even = (h & 1) ? hi : lo;
      ASSERT_EQ(bits(sm::round_to_half(mid)), bits(even)) << "midpoint " << mid;
      ASSERT_EQ(bits(sm::round_to_half(std::nextafter(mid, lo))), bits(lo)) << "below midpoint " << mid;
      ASSERT_EQ(bits(sm::round_to_half(std::nextafter(mid, hi))), bits(hi)) << "above midpoint " << mid;
    }
  }
}

TEST(Half, OverflowEdge) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(sm::round_to_half(65504.0f), 65504.0f);
  EXPECT_EQ(sm::round_to_half(65519.0f), 65504.0f);
  EXPECT_EQ(sm::round_to_half(std::nextafter(65520.0f, 0.0f)), 65504.0f);
  EXPECT_EQ(sm::round_to_half(65520.0f), inf);  // the tie rounds to even: inf
  EXPECT_EQ(sm::round_to_half(-65520.0f), -inf);
  EXPECT_EQ(sm::round_to_half(1e10f), inf);
  EXPECT_EQ(sm::round_to_half(FLT_MAX), inf);
  EXPECT_EQ(sm::round_to_half(inf), inf);
  EXPECT_EQ(sm::round_to_half(-inf), -inf);
  EXPECT_TRUE(std::isnan(sm::round_to_half(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(sm::round_to_half(std::bit_cast<float>(0x7f800001u))));  // signalling NaN stays NaN
  EXPECT_TRUE(std::isnan(sm::round_to_half(std::bit_cast<float>(0xff800001u))));
}

TEST(Half, Subnormals) {
  const float min_sub = 0x1p-24f;
  EXPECT_EQ(sm::round_to_half(min_sub), min_sub);
  EXPECT_EQ(bits(sm::round_to_half(0x1p-25f)), bits(0.0f));  // tie to even (0)
  EXPECT_EQ(sm::round_to_half(std::nextafter(0x1p-25f, 1.0f)), min_sub);
  EXPECT_EQ(sm::round_to_half(0x1.8p-24f), 0x1p-23f);  // tie 1.5 -> 2
  EXPECT_EQ(sm::round_to_half(0x1.4p-23f), 0x1p-23f);  // tie 2.5 -> 2
  EXPECT_EQ(bits(sm::round_to_half(-0x1p-26f)), bits(-0.0f));
  EXPECT_EQ(bits(sm::round_to_half(std::numeric_limits<float>::denorm_min())), bits(0.0f));
  EXPECT_EQ(bits(sm::round_to_half(-std::numeric_limits<float>::denorm_min())), bits(-0.0f));
  EXPECT_EQ(sm::round_to_half(std::nextafter(0x1p-14f, 0.0f)), 0x1p-14f);  // largest subnormal rounds up to min normal
  EXPECT_EQ(sm::round_to_half(0x1p-14f - 0x1p-24f), 0x1p-14f - 0x1p-24f);  // largest half subnormal
  EXPECT_EQ(bits(sm::round_to_half(0.0f)), bits(0.0f));
  EXPECT_EQ(bits(sm::round_to_half(-0.0f)), bits(-0.0f));
}

TEST(Half, Normals) {
  EXPECT_EQ(sm::round_to_half(1.0f), 1.0f);
  EXPECT_EQ(sm::round_to_half(1.0f + 0x1p-11f), 1.0f);                      // tie to even
  EXPECT_EQ(sm::round_to_half(1.0f + 0x3p-11f), 1.0f + 0x1p-9f);            // tie to even, up
  EXPECT_EQ(sm::round_to_half(std::nextafter(2.0f, 0.0f)), 2.0f);           // carry into the exponent
  EXPECT_EQ(sm::round_to_half(0.1f), 0.0999755859375f);
  EXPECT_EQ(sm::round_to_half(-3.14159265f), -3.140625f);
}
