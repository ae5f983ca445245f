// round_to_half: float -> binary16 (round to nearest even) -> float.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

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

// The rounding stated another way, in double: a finite x with
// 2^e <= |x| < 2^(e+1) lies on binary16's grid of spacing
// 2^(max(e, -14) - 10) (below 2^-14 the subnormals' 2^-24); |x| divided
// by that spacing is exact in double, and nearbyint rounds it to an
// integer, ties to even. A result past 65504 is infinite. A NaN becomes
// the binary16 NaN of its sign whose fraction is the top 10 bits of the
// float's with the quiet bit set, widened back.
float reference_round_to_half(float x) {
  const std::uint32_t b = bits(x);
  if (std::isnan(x)) {
    const std::uint32_t h = ((b >> 16) & 0x8000u) | 0x7c00u | 0x0200u | ((b >> 13) & 0x03ffu);
    return std::bit_cast<float>(((h & 0x8000u) << 16) | 0x7f800000u | ((h & 0x03ffu) << 13));
  }
  const double a = std::fabs(static_cast<double>(x));
  if (a == 0.0 || std::isinf(a)) return x;
  int e = 0;
  std::frexp(a, &e);  // a = m 2^e, m in [1/2, 1)
  const int spacing = std::max(e - 1, -14) - 10;
  const double r = std::ldexp(std::nearbyint(std::ldexp(a, -spacing)), spacing);
  const double v = r > 65504.0 ? std::numeric_limits<double>::infinity() : r;
  return static_cast<float>(std::signbit(x) ? -v : v);
}

// The CPU's own conversion (F16C's vcvtps2ph to nearest even, then
// vcvtph2ps) where it has one: a third statement of the rule.
#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("f16c")]] float hardware_round_to_half(float x) {
  return _cvtsh_ss(_cvtss_sh(x, _MM_FROUND_TO_NEAREST_INT));
}
bool have_hardware_half() { return __builtin_cpu_supports("f16c"); }
#else
float hardware_round_to_half(float x) { return x; }
bool have_hardware_half() { return false; }
#endif

// round_to_half(x) against the reference (and the CPU), bit for bit.
void expect_as_reference(float x) {
  ASSERT_EQ(bits(sm::round_to_half(x)), bits(reference_round_to_half(x))) << "x bits 0x" << std::hex << bits(x);
  if (have_hardware_half()) {
    ASSERT_EQ(bits(sm::round_to_half(x)), bits(hardware_round_to_half(x))) << "x bits 0x" << std::hex << bits(x);
  }
}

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

// Every float exponent (subnormal floats, normals, inf/NaN), both signs,
// with fractions around binary16's rounding position (bit 13) and at the
// ends of the range.
TEST(Half, EveryFloatExponentAsTheReference) {
  const std::uint32_t fractions[] = {0x000000u, 0x000001u, 0x000fffu, 0x001000u, 0x001001u, 0x001fffu,
                                     0x002000u, 0x003000u, 0x005000u, 0x3ff000u, 0x400000u, 0x7fe000u,
                                     0x7fefffu, 0x7ff000u, 0x7ff001u, 0x7fffffu, 0x2aaaaau, 0x555555u};
  for (std::uint32_t sign : {0u, 0x80000000u})
    for (std::uint32_t e = 0; e < 256; ++e)
      for (std::uint32_t f : fractions) expect_as_reference(std::bit_cast<float>(sign | (e << 23) | f));
}

// The midpoints between adjacent halfs and their float neighbours, both
// signs, from the reference (the test above checks them against halfs).
TEST(Half, MidpointsAndNeighboursAsTheReference) {
  for (std::uint32_t h = 0; h < 0x7c00; ++h) {  // every finite positive half and the one above it
    const double lo = half_to_float(static_cast<std::uint16_t>(h));
    const double hi = h == 0x7bff ? 65536.0 : half_to_float(static_cast<std::uint16_t>(h + 1));
    const float mid = static_cast<float>((lo + hi) / 2);  // exact: 12 significant bits
    for (float s : {1.0f, -1.0f})
      for (float x : {mid, std::nextafter(mid, 0.0f), std::nextafter(mid, 1e30f)}) expect_as_reference(s * x);
  }
}

// A strided sweep over all 2^32 float bit patterns (the stride is odd and
// not a power of two, so every bit position and the low fraction bits
// vary): about a million values, in blocks run through a loop as the half
// mode's loads and stores run the function (one the compiler vectorizes),
// each checked against the reference.
TEST(Half, StridedSweepOfFloatBitsAsTheReference) {
  constexpr std::uint64_t kStride = 4093, kEnd = std::uint64_t(1) << 32;
  constexpr std::size_t kBlock = 1024;
  float in[kBlock], out[kBlock];
  for (std::uint64_t b = 0; b < kEnd; b += kStride * kBlock) {
    std::size_t n = 0;
    for (; n < kBlock && b + n * kStride < kEnd; ++n) in[n] = std::bit_cast<float>(static_cast<std::uint32_t>(b + n * kStride));
    for (std::size_t i = 0; i < n; ++i) out[i] = sm::round_to_half(in[i]);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(bits(out[i]), bits(reference_round_to_half(in[i]))) << "x bits 0x" << std::hex << bits(in[i]);
      if (have_hardware_half()) {
        ASSERT_EQ(bits(out[i]), bits(hardware_round_to_half(in[i]))) << "x bits 0x" << std::hex << bits(in[i]);
      }
    }
  }
}

// The named edges, bit for bit.
TEST(Half, EdgesBitForBit) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(bits(sm::round_to_half(65519.99f)), bits(65504.0f));
  EXPECT_EQ(bits(sm::round_to_half(-65519.99f)), bits(-65504.0f));
  EXPECT_EQ(bits(sm::round_to_half(65520.0f)), bits(inf));
  EXPECT_EQ(bits(sm::round_to_half(65504.0f)), bits(65504.0f));
  EXPECT_EQ(bits(sm::round_to_half(-inf)), bits(-inf));
  EXPECT_EQ(bits(sm::round_to_half(0x1p-24f)), bits(0x1p-24f));
  EXPECT_EQ(bits(sm::round_to_half(-0x1p-24f)), bits(-0x1p-24f));
  // NaNs: quiet, their sign kept, the payload's top 9 bits kept.
  EXPECT_EQ(bits(sm::round_to_half(std::bit_cast<float>(0x7f800001u))), 0x7fc00000u);
  EXPECT_EQ(bits(sm::round_to_half(std::bit_cast<float>(0xff800001u))), 0xffc00000u);
  EXPECT_EQ(bits(sm::round_to_half(std::bit_cast<float>(0x7fc00000u))), 0x7fc00000u);
  EXPECT_EQ(bits(sm::round_to_half(std::bit_cast<float>(0x7fffffffu))), 0x7fffe000u);
  EXPECT_EQ(bits(sm::round_to_half(std::bit_cast<float>(0x7f802000u))), 0x7fc02000u);
}
