// Normative special values: identical in accurate and fast mode.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>

#include "formats/semantics/math.h"

namespace sm = formats::math;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kDenorm = std::numeric_limits<float>::denorm_min();

using F1 = float (*)(float);
using F2 = float (*)(float, float);
struct Modes1 {
  const char* name;
  F1 acc, fast;
};
struct Modes2 {
  const char* name;
  F2 acc, fast;
};
const Modes1 kRcp{"rcp", sm::rcp_accurate, sm::rcp_fast};
const Modes1 kRsqrt{"rsqrt", sm::rsqrt_accurate, sm::rsqrt_fast};
const Modes1 kSqrt{"sqrt", sm::sqrt_accurate, sm::sqrt_fast};
const Modes1 kExp2{"exp2", sm::exp2_accurate, sm::exp2_fast};
const Modes1 kLog2{"log2", sm::log2_accurate, sm::log2_fast};
const Modes1 kSin{"sin", sm::sin_accurate, sm::sin_fast};
const Modes1 kCos{"cos", sm::cos_accurate, sm::cos_fast};
const Modes2 kPow{"pow", sm::pow_accurate, sm::pow_fast};

// Same value and same sign (NaN matches any NaN).
::testing::AssertionResult same(float got, float want) {
  if (std::isnan(want) ? std::isnan(got)
                       : (got == want && std::signbit(got) == std::signbit(want)))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << " (0x" << std::hex << std::bit_cast<std::uint32_t>(got)
                                       << "), want " << want;
}

void check(const Modes1& f, float x, float want) {
  EXPECT_TRUE(same(f.acc(x), want)) << f.name << "_accurate(" << x << ")";
  EXPECT_TRUE(same(f.fast(x), want)) << f.name << "_fast(" << x << ")";
}
void check(const Modes2& f, float x, float y, float want) {
  EXPECT_TRUE(same(f.acc(x, y), want)) << f.name << "_accurate(" << x << ", " << y << ")";
  EXPECT_TRUE(same(f.fast(x, y), want)) << f.name << "_fast(" << x << ", " << y << ")";
}

}  // namespace

TEST(Special, Rcp) {
  check(kRcp, 0.0f, kInf);
  check(kRcp, -0.0f, -kInf);
  check(kRcp, kInf, 0.0f);
  check(kRcp, -kInf, -0.0f);
  check(kRcp, kNaN, kNaN);
  check(kRcp, 1.0f, 1.0f);
  check(kRcp, -4.0f, -0.25f);
}

TEST(Special, Rsqrt) {
  check(kRsqrt, 0.0f, kInf);
  check(kRsqrt, -0.0f, -kInf);
  check(kRsqrt, -1.0f, kNaN);
  check(kRsqrt, -kInf, kNaN);
  check(kRsqrt, kInf, 0.0f);
  check(kRsqrt, kNaN, kNaN);
  check(kRsqrt, 4.0f, 0.5f);
}

TEST(Special, Sqrt) {
  check(kSqrt, 0.0f, 0.0f);
  check(kSqrt, -0.0f, -0.0f);
  check(kSqrt, -1.0f, kNaN);
  check(kSqrt, -kInf, kNaN);
  check(kSqrt, kInf, kInf);
  check(kSqrt, kNaN, kNaN);
  check(kSqrt, 9.0f, 3.0f);
}

TEST(Special, Exp2) {
  check(kExp2, -kInf, 0.0f);
  check(kExp2, kInf, kInf);
  check(kExp2, kNaN, kNaN);
  check(kExp2, 0.0f, 1.0f);
  check(kExp2, -0.0f, 1.0f);
  check(kExp2, 128.0f, kInf);
  check(kExp2, 128.0001f, kInf);
  check(kExp2, 1000.0f, kInf);
  check(kExp2, -149.5f, 0.0f);
  check(kExp2, -150.0f, 0.0f);
  check(kExp2, -1000.0f, 0.0f);
  check(kExp2, 10.0f, 1024.0f);
  check(kExp2, -3.0f, 0.125f);
  check(kExp2, 127.0f, 0x1p127f);
  check(kExp2, -126.0f, FLT_MIN);
  EXPECT_TRUE(std::isfinite(sm::exp2_accurate(127.99f)));
  EXPECT_TRUE(std::isfinite(sm::exp2_fast(127.99f)));
  EXPECT_TRUE(std::isfinite(sm::exp2_accurate(std::nextafter(128.0f, 0.0f))));
  // Below FLT_MIN both keep denormals (fast too since it stopped flushing,
  // SPEC 7.1): 2^-140 and 2^-149 are exact subnormals.
  for (const F1 f : {kExp2.acc, kExp2.fast}) {
    EXPECT_TRUE(same(f(-149.0f), kDenorm));
    EXPECT_TRUE(same(f(-140.0f), 0x1p-140f));
    EXPECT_TRUE(same(f(-130.0f), 0x1p-130f));
  }
}

TEST(Special, Log2) {
  check(kLog2, 0.0f, -kInf);
  check(kLog2, -0.0f, -kInf);
  check(kLog2, -1.0f, kNaN);
  check(kLog2, -kInf, kNaN);
  check(kLog2, kInf, kInf);
  check(kLog2, kNaN, kNaN);
  check(kLog2, 1.0f, 0.0f);
  check(kLog2, 2.0f, 1.0f);
  check(kLog2, 0x1p-126f, -126.0f);
  check(kLog2, 0x1p127f, 127.0f);
  EXPECT_TRUE(same(sm::log2_accurate(kDenorm), -149.0f));
  EXPECT_TRUE(same(sm::log2_fast(kDenorm), -149.0f));  // a subnormal is a number, not 0
  EXPECT_TRUE(same(sm::log2_fast(0x1p-140f), -140.0f));
  EXPECT_TRUE(std::isnan(sm::log2_fast(-kDenorm)));
}

TEST(Special, Pow) {
  // pow(x, +-0) = 1 for every x, NaN included; pow(1, y) = 1 for every y.
  for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 2.5f, -2.5f, kInf, -kInf, kNaN}) {
    check(kPow, x, 0.0f, 1.0f);
    check(kPow, x, -0.0f, 1.0f);
  }
  for (float y : {0.0f, 1.0f, -1.0f, 0.5f, 1e30f, kInf, -kInf, kNaN}) check(kPow, 1.0f, y, 1.0f);
  // NaN otherwise.
  check(kPow, kNaN, 1.0f, kNaN);
  check(kPow, 2.0f, kNaN, kNaN);
  // Zero base.
  check(kPow, 0.0f, 2.0f, 0.0f);
  check(kPow, 0.0f, 3.0f, 0.0f);
  check(kPow, 0.0f, 0.5f, 0.0f);
  check(kPow, 0.0f, -2.0f, kInf);
  check(kPow, 0.0f, -0.5f, kInf);
  check(kPow, 0.0f, -3.0f, kInf);
  check(kPow, -0.0f, 3.0f, -0.0f);  // C sign rule: odd integer keeps the sign
  check(kPow, -0.0f, 2.0f, 0.0f);
  check(kPow, -0.0f, -3.0f, -kInf);
  check(kPow, -0.0f, -2.0f, kInf);
  check(kPow, -0.0f, -0.5f, kInf);
  check(kPow, 0.0f, kInf, 0.0f);
  check(kPow, 0.0f, -kInf, kInf);
  // Negative base.
  check(kPow, -2.0f, 0.5f, kNaN);
  check(kPow, -8.0f, 1.0f / 3.0f, kNaN);
  check(kPow, -2.0f, 3.0f, -8.0f);
  check(kPow, -2.0f, 2.0f, 4.0f);
  check(kPow, -2.0f, -1.0f, -0.5f);
  check(kPow, -2.0f, -2.0f, 0.25f);
  check(kPow, -1.0f, kInf, 1.0f);
  check(kPow, -1.0f, -kInf, 1.0f);
  check(kPow, -1.0f, 0x1p24f, 1.0f);    // large floats are even integers
  check(kPow, -1.0f, 16777215.0f, -1.0f);
  check(kPow, -3.0f, 1e30f, kInf);
  // Infinite exponent.
  check(kPow, 0.5f, kInf, 0.0f);
  check(kPow, 0.5f, -kInf, kInf);
  check(kPow, 2.0f, kInf, kInf);
  check(kPow, 2.0f, -kInf, 0.0f);
  check(kPow, -0.5f, kInf, 0.0f);
  check(kPow, -2.0f, kInf, kInf);
  // Infinite base.
  check(kPow, kInf, 2.0f, kInf);
  check(kPow, kInf, -2.0f, 0.0f);
  check(kPow, -kInf, 3.0f, -kInf);
  check(kPow, -kInf, 2.0f, kInf);
  check(kPow, -kInf, 0.5f, kInf);
  check(kPow, -kInf, -3.0f, -0.0f);
  check(kPow, -kInf, -2.0f, 0.0f);
  // Overflow and exact powers.
  check(kPow, 2.0f, 128.0f, kInf);
  check(kPow, 2.0f, 10.0f, 1024.0f);
  check(kPow, 4.0f, 0.5f, 2.0f);
  check(kPow, 2.0f, -3.0f, 0.125f);
  check(kPow, 10.0f, 39.0f, kInf);
  check(kPow, -10.0f, 39.0f, -kInf);
  EXPECT_TRUE(std::isfinite(sm::pow_accurate(2.0f, 127.99f)));
  EXPECT_TRUE(same(sm::pow_accurate(2.0f, -149.0f), kDenorm));
  EXPECT_TRUE(same(sm::pow_fast(2.0f, -149.0f), kDenorm));
}

TEST(Special, SinCos) {
  for (const Modes1* f : {&kSin, &kCos}) {
    check(*f, kInf, kNaN);
    check(*f, -kInf, kNaN);
    check(*f, kNaN, kNaN);
  }
  check(kSin, 0.0f, 0.0f);
  check(kSin, -0.0f, -0.0f);
  check(kCos, 0.0f, 1.0f);
  check(kCos, -0.0f, 1.0f);
  EXPECT_TRUE(same(sm::sin_accurate(kDenorm), kDenorm));
  EXPECT_TRUE(same(sm::sin_fast(kDenorm), kDenorm));
  EXPECT_TRUE(same(sm::sin_fast(-kDenorm), -kDenorm));
  for (float x : {1e10f, -1e20f, FLT_MAX, -FLT_MAX}) {
    for (const Modes1* f : {&kSin, &kCos}) {
      EXPECT_LE(std::fabs(f->acc(x)), 1.0f);
      EXPECT_LE(std::fabs(f->fast(x)), 1.0f);
    }
  }
}

// Fast keeps subnormals as accurate does (SPEC 7.1, since it stopped
// flushing them): the IEEE results, checked against the exact values.
TEST(Special, FastKeepsSubnormals) {
  EXPECT_TRUE(same(sm::rcp_fast(kDenorm), kInf));
  EXPECT_TRUE(same(sm::rcp_fast(0x1p127f), 0x1p-127f));
  EXPECT_TRUE(same(sm::rcp_accurate(0x1p127f), 0x1p-127f));
  EXPECT_TRUE(same(sm::sqrt_fast(0x1p-140f), 0x1p-70f));
  EXPECT_TRUE(same(sm::rsqrt_fast(0x1p-140f), 0x1p70f));
}
