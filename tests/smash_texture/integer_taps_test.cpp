// The specialized sampler's taps in integers (taps.h, planned_axis_taps)
// against the rule they implement, written here independently in double as
// sample.cpp's header states it: s reduced by the wrap mode (NaN -> 0;
// Repeat s - floor(s), Mirror s - 2 floor(s / 2), non-finite -> 0, Clamp
// clamped to [0, 1]), u = s n, Nearest texel floor(u), Linear texels
// floor(u - 1/2) and the next with weight (u - 1/2) - floor(u - 1/2) rounded
// to float, indices wrapped (Repeat mod n, Clamp to [0, n - 1], Mirror mod
// 2n reflected). Every index and the weight's bits must be equal, for
// coordinates next to texel edges and centres, huge and tiny magnitudes
// (the tiny ones, 0 < |x| < 2^-15, are where the doubles round and the
// integer method reproduces the roundings), subnormals, negatives, NaN and
// infinities, every wrap and filter, and sizes 1 to 16384 (powers of two and
// not).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "texture/taps.h"
#include "texture/texture_data.h"
#include "texture_test_util.h"

namespace {

using smash::Filter;
using smash::Wrap;

struct SpecTaps {
  uint32_t i0, i1;
  float a;  // Linear: the weight of i1
};

double spec_reduce(float x, Wrap w) {
  double s = x;
  if (std::isnan(s)) return 0.0;
  switch (w) {
    case Wrap::Repeat:
      if (std::isinf(s)) return 0.0;
      s -= std::floor(s);
      return s < 1.0 ? s : 0.0;  // s in [0, 1): -tiny + 1 rounds to 1, which is 0
    case Wrap::Clamp: return std::min(std::max(s, 0.0), 1.0);
    case Wrap::Mirror:
      if (std::isinf(s)) return 0.0;
      s -= 2.0 * std::floor(s / 2.0);
      return s < 2.0 ? s : 0.0;  // period 2
  }
  return 0.0;
}

uint32_t spec_wrap(int64_t i, int64_t n, Wrap w) {
  switch (w) {
    case Wrap::Repeat: return static_cast<uint32_t>(((i % n) + n) % n);
    case Wrap::Clamp: return static_cast<uint32_t>(std::min(std::max(i, int64_t{0}), n - 1));
    case Wrap::Mirror: {
      const int64_t m = ((i % (2 * n)) + 2 * n) % (2 * n);
      return static_cast<uint32_t>(m < n ? m : 2 * n - 1 - m);
    }
  }
  return 0;
}

SpecTaps spec_taps(float x, uint32_t size, Wrap w, Filter f) {
  const auto n = static_cast<int64_t>(size);
  const double u = spec_reduce(x, w) * static_cast<double>(size);
  if (f == Filter::Nearest) {
    const uint32_t i = spec_wrap(static_cast<int64_t>(std::floor(u)), n, w);
    return {i, i, 0.0f};
  }
  const double v = u - 0.5;
  const double fl = std::floor(v);
  const auto i = static_cast<int64_t>(fl);
  return {spec_wrap(i, n, w), spec_wrap(i + 1, n, w), static_cast<float>(v - fl)};
}

template <Wrap W, Filter F>
smash::taps::Axis planned(float x, uint32_t size) {
  return smash::taps::planned_axis_taps<W, F>(x, size);
}

smash::taps::Axis planned(float x, uint32_t size, Wrap w, Filter f) {
  const bool nearest = f == Filter::Nearest;
  switch (w) {
    case Wrap::Repeat: return nearest ? planned<Wrap::Repeat, Filter::Nearest>(x, size) : planned<Wrap::Repeat, Filter::Linear>(x, size);
    case Wrap::Clamp: return nearest ? planned<Wrap::Clamp, Filter::Nearest>(x, size) : planned<Wrap::Clamp, Filter::Linear>(x, size);
    case Wrap::Mirror: return nearest ? planned<Wrap::Mirror, Filter::Nearest>(x, size) : planned<Wrap::Mirror, Filter::Linear>(x, size);
  }
  return {};
}

constexpr uint32_t kSizes[] = {1, 2, 3, 5, 7, 64, 255, 256, 257, 1000, 4097, 13325, 16383, 16384};
constexpr Wrap kWraps[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};
constexpr Filter kFilters[] = {Filter::Nearest, Filter::Linear};

const char* wrap_name(Wrap w) { return w == Wrap::Repeat ? "repeat" : (w == Wrap::Clamp ? "clamp" : "mirror"); }

// The specialized sampler's taps against the rule's, bit for bit (the
// weight where the filter is linear).
testing::AssertionResult taps_match_the_rule(float x, uint32_t n, Wrap w, Filter f) {
  const SpecTaps want = spec_taps(x, n, w, f);
  const smash::taps::Axis got = planned(x, n, w, f);
  const bool linear = f == Filter::Linear;
  if (got.i0 == want.i0 && got.i1 == want.i1 &&
      (!linear || std::bit_cast<uint32_t>(got.a) == std::bit_cast<uint32_t>(want.a)))
    return testing::AssertionSuccess();
  return testing::AssertionFailure() << "x = " << std::hexfloat << x << std::defaultfloat << ", size " << n << ", "
                                     << wrap_name(w) << (linear ? ", linear" : ", nearest") << ": taps (" << got.i0
                                     << ", " << got.i1 << ", " << std::hexfloat << got.a << "), the rule's ("
                                     << want.i0 << ", " << want.i1 << ", " << want.a << ")";
}

// x and its `k` neighbours (in ulps) on either side.
void add_with_neighbours(std::vector<float>& xs, float x, int k) {
  xs.push_back(x);
  float lo = x, hi = x;
  for (int j = 0; j < k; ++j) {
    lo = std::nextafter(lo, -std::numeric_limits<float>::infinity());
    hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
    xs.push_back(lo), xs.push_back(hi);
  }
}

// Coordinates that probe one size: texel edges k/n and centres (k + 1/2)/n
// (and their negatives, in the periods around 0, 1 and 2) a few ulps either
// side, magnitudes near 2^24, 2^-15 and the float range's ends, and random
// bit patterns.
std::vector<float> coordinates(uint32_t n, std::mt19937& rng) {
  std::vector<float> xs;
  const double dn = n;
  const int64_t ks[] = {0, 1, 2, n / 2, int64_t{n} - 1, n, int64_t{n} + 1, 2 * int64_t{n} - 1, 2 * int64_t{n},
                        3 * int64_t{n} + 1, 1000 * int64_t{n} + 3};
  for (int64_t k : ks) {
    for (double sign : {1.0, -1.0}) {
      add_with_neighbours(xs, static_cast<float>(sign * static_cast<double>(k) / dn), 3);
      add_with_neighbours(xs, static_cast<float>(sign * (static_cast<double>(k) + 0.5) / dn), 3);
    }
  }
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float specials[] = {0.0f, kInf, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::max(),
                            0x1p24f, 0x1p23f, 0x1p23f + 0.5f, 0x1p-15f, 0x1p-16f, 0x1.8p-16f, 0x1p-38f,
                            0x1p-52f, 0x1p-53f, 0x1p-54f, 0x1p-55f, 0x1.8p-53f, 0x1.8p-54f, 0x1.8p-55f, 0x1p-126f,
                            std::numeric_limits<float>::denorm_min(), 0x1.fffffep-127f, 80581 * 0x1p-55f};
  for (float x : specials) {
    add_with_neighbours(xs, x, 2);
    add_with_neighbours(xs, -x, 2);
  }
  // Tiny coordinates of every exponent, their bits at random.
  for (int e = -149; e < -15; ++e) {
    for (int j = 0; j < 3; ++j) {
      const float x = std::ldexp(std::uniform_real_distribution<float>(1.0f, 2.0f)(rng), e);
      xs.push_back(x), xs.push_back(-x);
    }
  }
  for (int j = 0; j < 300; ++j) xs.push_back(std::bit_cast<float>(static_cast<uint32_t>(rng())));
  return xs;
}

TEST(TextureIntegerTaps, MatchTheDoubleRuleBitForBit) {
  std::mt19937 rng(20261225);
  uint64_t compared = 0, tiny = 0;
  for (uint32_t n : kSizes) {
    const std::vector<float> xs = coordinates(n, rng);
    for (Wrap w : kWraps) {
      for (Filter f : kFilters) {
        for (float x : xs) {
          ASSERT_TRUE(taps_match_the_rule(x, n, w, f));
          const SpecTaps want = spec_taps(x, n, w, f);
          const bool linear = f == Filter::Linear;
          // The reference sampler's arithmetic is the rule too.
          const smash::taps::Axis ref = smash::taps::axis_taps(smash::taps::reduce_coord(x, w), n, w, f);
          ASSERT_TRUE(ref.i0 == want.i0 && ref.i1 == want.i1 &&
                      (!linear || std::bit_cast<uint32_t>(ref.a) == std::bit_cast<uint32_t>(want.a)))
              << "reference taps, x = " << std::hexfloat << x;
          ++compared;
          tiny += std::fabs(x) > 0.0f && std::fabs(x) < 0x1p-15f ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(compared, 100000u);
  EXPECT_GT(tiny, 20000u);
}

// Where the rule's doubles round, the weight differs from the exactly
// rounded weight float(frac(u - 1/2)), so a method that computed the exact
// value (and rounded once) would be wrong there. x = 80581 2^-55 on 13325
// texels: u = (2^30 + 1) 2^-55 = 2^-25 + 2^-55, exact 1/2 + u is above the
// midpoint 1/2 + 2^-25 of two floats (rounds up), but u - 1/2 rounds to a
// double (a tie, to even) that puts v + 1 on the midpoint, which rounds to
// even: 1/2. Negative tiny coordinates: s = 1 + x rounds first (ties at
// |x| = (2j + 1) 2^-54 to even), then u = s n.
TEST(TextureIntegerTaps, TinyCoordinatesRoundAsTheDoublesDo) {
  const float x = 80581 * 0x1p-55f;
  const SpecTaps want = spec_taps(x, 13325, Wrap::Repeat, Filter::Linear);
  EXPECT_EQ(want.a, 0.5f);  // the doubles' result
  const long double exact = 0.5L + static_cast<long double>(x) * 13325.0L;  // 55 bits: exact
  EXPECT_EQ(static_cast<float>(exact), 0.5f + 0x1p-24f);  // one rounding: the other float
  for (Wrap w : kWraps) {
    EXPECT_EQ(std::bit_cast<uint32_t>(planned(x, 13325, w, Filter::Linear).a), std::bit_cast<uint32_t>(0.5f))
        << wrap_name(w);
  }

  // More such cases, built: u = T 2^-K with T = (2j + 1) 2^(K - 25) + d
  // (an odd d: bits under a double's last place of u - 1/2, within 2^-52 of
  // a float's midpoint of 1/2 + u), factored as T = m n with n <= 16384 texels
  // and x = m 2^-K a float (m < 2^24). long double (64 bits) holds 1/2 + u
  // exactly (K <= 60), so the single rounding is known.
  int built = 0, differ = 0;
  for (int k = 55; k <= 60; ++k) {
    for (int64_t j = 0; j < 60; ++j) {
      for (int64_t d = -31; d <= 31; d += 2) {
        const int64_t big = (2 * j + 1) * (int64_t{1} << (k - 25)) + d;
        for (int64_t n = big / (int64_t{1} << 24) + 1; n <= 16384; ++n) {
          if (big % n != 0) continue;
          const float tx = std::ldexp(static_cast<float>(big / n), -k);  // big / n < 2^24: exact
          const auto un = static_cast<uint32_t>(n);
          const SpecTaps rule = spec_taps(tx, un, Wrap::Repeat, Filter::Linear);
          const long double exact_v = 0.5L + std::ldexp(static_cast<long double>(big), -k);
          differ += static_cast<float>(exact_v) != rule.a ? 1 : 0;
          ++built;
          for (Wrap w : kWraps) {
            ASSERT_EQ(std::bit_cast<uint32_t>(planned(tx, un, w, Filter::Linear).a), std::bit_cast<uint32_t>(rule.a))
                << "x = " << std::hexfloat << tx << ", size " << n << ", " << wrap_name(w);
          }
          break;  // one size per T
        }
      }
    }
  }
  EXPECT_GT(built, 100);
  EXPECT_GT(differ, 10);

  // Negative, near a float's midpoint: s = p + x rounds to p - m q (q =
  // 2^-53 p, p = 1 Repeat, 2 Mirror), u = s n to p n - R 2^b q, and the
  // weight is 1/2 - R 2^b q, a midpoint where R 2^b q = c 2^-26 (c odd):
  // x = -m q and -(m + 1/2) q (a tie of the first rounding) for m next to
  // c 2^-26 / (n q), on every size.
  int near_midpoint = 0;
  for (uint32_t n : kSizes) {
    for (Wrap w : {Wrap::Repeat, Wrap::Mirror}) {
      const int place = w == Wrap::Repeat ? 53 : 52;  // q = 2^-place
      for (int64_t c = 1; c < 40; c += 2) {
        const int64_t m0 = (c << (place - 26)) / n;
        for (int64_t m = std::max<int64_t>(m0 - 3, 1); m <= m0 + 3; ++m) {
          for (int64_t twice : {2 * m, 2 * m + 1}) {
            const float tx = -std::ldexp(static_cast<float>(twice), -place - 1);
            if (static_cast<int64_t>(-std::ldexp(tx, place + 1)) != twice) continue;  // not a float
            for (Filter f : kFilters) {
              ASSERT_TRUE(taps_match_the_rule(tx, n, w, f));
            }
            ++near_midpoint;
          }
        }
      }
    }
  }
  EXPECT_GT(near_midpoint, 2000);

  // Negative: the ties of s = 1 + x (Repeat) and s = 2 + x (Mirror), and
  // those of u = s n, on sizes of every bit width.
  for (uint32_t n : kSizes) {
    for (int k = 50; k <= 56; ++k) {
      for (int odd = 1; odd <= 7; odd += 2) {
        const float tx = -std::ldexp(static_cast<float>(odd), -k);
        for (Wrap w : {Wrap::Repeat, Wrap::Mirror}) {
          for (Filter f : kFilters) {
            ASSERT_TRUE(taps_match_the_rule(tx, n, w, f));
          }
        }
      }
    }
  }
}

// The lookups take these taps: a 1D f32 texture whose texels are their
// index, sampled at tiny and edge coordinates through the specialized
// sampler and the reference, bit for bit, every wrap and filter.
TEST(TextureIntegerTaps, LookupsAtTinyCoordinatesMatchTheReference) {
  using namespace smash_texture_test;
  std::mt19937 rng(11);
  for (uint32_t n : {1u, 3u, 256u, 13325u}) {
    Texture t = Texture::create(formats::TextureTarget::Tex1D, smash::TexelFormat::F32, 1, n, 1, 1);
    for (uint32_t i = 0; i < n; ++i) t.set_texel(i, 0, 0, {static_cast<float>(i), 0.0f, 0.0f, 1.0f});
    Batch planned_batch(64), reference(64);
    for (uint32_t l = 0; l < 64; ++l) {
      const float mag = std::ldexp(std::uniform_real_distribution<float>(1.0f, 2.0f)(rng),
                                   std::uniform_int_distribution<int>(-149, -10)(rng));
      planned_batch.coord[0][l] = l % 2 == 0 ? mag : -mag;
    }
    planned_batch.coord[0][0] = 80581 * 0x1p-55f, planned_batch.coord[0][1] = -0x1p-54f;
    reference.coord = planned_batch.coord;
    for (Wrap w : kWraps) {
      for (Filter f : kFilters) {
        Sampler s;
        s.mag = s.min = f;
        s.mip = smash::MipFilter::None;
        s.wrap = {w, w, w};
        smash::sample_planned(*t.data, smash::plan_sampler(*t.data, s), planned_batch.args(false, false));
        smash::sample_reference(*t.data, s, reference.args(false, false));
        for (uint32_t l = 0; l < 64; ++l) {
          ASSERT_EQ(std::bit_cast<uint32_t>(planned_batch.out[0][l]), std::bit_cast<uint32_t>(reference.out[0][l]))
              << "x = " << std::hexfloat << planned_batch.coord[0][l] << ", size " << n << ", " << wrap_name(w);
        }
      }
    }
  }
}

}  // namespace
