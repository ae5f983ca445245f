// The binary32 level of detail of accurate, fast and half (SPEC 7.6,
// texture/lod.h) against the rule stated again here in double: the bound
// of SPEC 7.6 on random derivatives of every exponent a render meets, exact
// values at powers of two, and the special derivatives and biases; then
// through the samplers: the mode chooses the rule.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>

#include "texture/lod.h"
#include "texture/texture_data.h"
#include "texture_test_util.h"

namespace {

using namespace smash_texture_test;
using formats::TextureTarget;
using smash::Filter;
using smash::MipFilter;
using smash::Precision;
using smash::TexelFormat;
using smash::Wrap;

// The binary32 rule's lambda for derivatives dx, dy of `dims` axes of
// level 0 sizes `size`.
float lambda32(float bias, const float (&dx)[3], const float (&dy)[3], const float (&size)[3], int dims) {
  const float dd[2][3] = {{dx[0], dx[1], dx[2]}, {dy[0], dy[1], dy[2]}};
  const float rho2 = dims == 1   ? smash::lod32::rho2<1>(dd, size)
                     : dims == 2 ? smash::lod32::rho2<2>(dd, size)
                                 : smash::lod32::rho2<3>(dd, size);
  return smash::lod32::lambda(bias, rho2);
}

// SPEC 7.6's exact rule, lambda = bias + log2(rho), rho the longer of the
// two derivative vectors in texels, in double (each product d * size is
// exact; the squares and sums within 2^-52).
double lambda_exact(float bias, const float (&dx)[3], const float (&dy)[3], const float (&size)[3], int dims) {
  double len2[2] = {0.0, 0.0};
  for (int c = 0; c < dims; ++c) {
    const double vx = double(dx[c]) * size[c], vy = double(dy[c]) * size[c];
    len2[0] += vx * vx, len2[1] += vy * vy;
  }
  return double(bias) + std::log2(std::sqrt(std::max(len2[0], len2[1])));
}

// SPEC 7.6's bound of the binary32 lambda lam against the exact rule's
// lambda `exact` of bias `bias`: 2^-20 (1 + |log2 rho|) + 2^-24 |lam|.
double stated_bound(double exact, float bias, float lam) {
  return 0x1p-20 * (1.0 + std::fabs(exact - double(bias))) + 0x1p-24 * std::fabs(double(lam));
}

TEST(TextureLodBinary32, WithinTheStatedBoundOfTheExactRule) {
  std::mt19937 rng(1812);
  const float sizes[] = {1, 2, 3, 5, 64, 255, 256, 1000, 4096, 13325, 16384};
  std::uniform_int_distribution<size_t> size_of(0, std::size(sizes) - 1);
  std::uniform_real_distribution<float> significand(1.0f, 2.0f);
  std::uniform_int_distribution<int> exponent(-40, 20), kind(0, 7), dims_of(1, 3);
  double worst = 0.0;  // the largest error / bound
  long compared = 0;
  for (int i = 0; i < 300000; ++i) {
    const int dims = dims_of(rng);
    float size[3] = {sizes[size_of(rng)], sizes[size_of(rng)], sizes[size_of(rng)]};
    float dx[3] = {}, dy[3] = {};
    // Derivatives of every exponent, both signs, some zero, often of close
    // lengths (rho from either vector).
    for (int c = 0; c < 3; ++c) {
      const float sx = kind(rng) < 4 ? 1.0f : -1.0f, sy = kind(rng) < 4 ? 1.0f : -1.0f;
      dx[c] = kind(rng) == 0 ? 0.0f : sx * std::ldexp(significand(rng), exponent(rng));
      dy[c] = kind(rng) == 0 ? 0.0f : (kind(rng) < 2 ? -dx[c] : sy * std::ldexp(significand(rng), exponent(rng)));
    }
    const int b = kind(rng);
    const float bias = b < 3 ? 0.0f : (b < 5 ? float(b - 6) : std::uniform_real_distribution<float>(-4, 4)(rng));
    const double exact = lambda_exact(bias, dx, dy, size, dims);
    const double rho = std::exp2(exact - bias);
    if (!(rho >= 0x1p-63 && rho < 0x1p63)) continue;  // the bound's range (SPEC 7.6)
    const float lam = lambda32(bias, dx, dy, size, dims);
    const double err = std::fabs(double(lam) - exact);
    const double bound = stated_bound(exact, bias, lam);
    ASSERT_LE(err, bound) << "dims " << dims << ", d/dx (" << dx[0] << ", " << dx[1] << ", " << dx[2] << "), d/dy ("
                          << dy[0] << ", " << dy[1] << ", " << dy[2] << "), sizes (" << size[0] << ", " << size[1]
                          << ", " << size[2] << "), bias " << bias << ": " << lam << " against " << exact;
    worst = std::max(worst, err / bound);
    ++compared;
  }
  EXPECT_GT(compared, 250000);
  std::printf("binary32 lambda: largest error %.3f of the stated bound over %ld lanes\n", worst, compared);
}

TEST(TextureLodBinary32, ExactAtPowersOfTwo) {
  const float size[3] = {256, 16, 1};
  for (int j = -30; j <= 30; ++j) {
    for (float bias : {0.0f, 1.0f, -3.0f, 0.5f}) {
      // rho = 2^j * 256 on one axis of d/dx, d/dy shorter or as long.
      const float d = std::ldexp(1.0f, j);
      const float dx[3] = {-d, 0, 0}, dy[3] = {0, std::ldexp(1.0f, j + 3), 0};  // 2^(j+3) * 16 = 2^(j+7)
      EXPECT_EQ(lambda32(bias, dx, dy, size, 2), bias + float(j + 8)) << "j " << j;
      // rho2 = 2 * 4^(j+8): (a, a) texels, lambda = j + 8 + 1/2.
      const float ex[3] = {d, d * 16.0f, 0}, ey[3] = {0, 0, 0};
      EXPECT_EQ(lambda32(bias, ex, ey, size, 2), bias + float(j + 8) + 0.5f) << "j " << j;
      EXPECT_EQ(lambda32(bias, ey, ex, size, 2), bias + float(j + 8) + 0.5f) << "j " << j;
    }
  }
}

TEST(TextureLodBinary32, SpecialDerivativesAndBiases) {
  const float inf = kInf, nan = kNaN, size[3] = {64, 64, 64};
  const float one[3] = {1.0f / 64, 0, 0}, zero[3] = {0, 0, 0};
  // NaN in either vector, any component: lambda NaN, read as 0.
  for (int c = 0; c < 3; ++c) {
    float d[3] = {1, 1, 1};
    d[c] = nan;
    EXPECT_EQ(lambda32(5.0f, d, one, size, 3), 0.0f) << c;
    EXPECT_EQ(lambda32(5.0f, one, d, size, 3), 0.0f) << c;
  }
  // +-inf: rho = +inf, lambda +inf (beyond the last level), NaN with bias -inf.
  const float big[3] = {-inf, 0, 0};
  EXPECT_EQ(lambda32(0.0f, big, one, size, 1), inf);
  EXPECT_EQ(lambda32(0.0f, one, big, size, 1), inf);
  EXPECT_EQ(lambda32(-inf, big, one, size, 1), 0.0f);
  // Zero derivatives: rho = 0, lambda -inf (magnification), NaN with bias +inf.
  EXPECT_EQ(lambda32(3.0f, zero, zero, size, 3), -inf);
  EXPECT_EQ(lambda32(inf, zero, zero, size, 3), 0.0f);
  // A NaN bias: 0; with no derivatives lambda is the bias.
  EXPECT_EQ(lambda32(nan, one, one, size, 1), 0.0f);
  EXPECT_EQ(smash::lod32::lambda(nan), 0.0f);
  EXPECT_EQ(smash::lod32::lambda(-2.5f), -2.5f);
  // Beyond the bound's range (SPEC 7.6): a square past the float range
  // makes rho +inf, squares below the smallest subnormal make it 0; a
  // subnormal rho2 keeps its log2.
  const float huge[3] = {0x1p60f, 0, 0}, tiny[3] = {0x1p-82f, 0, 0}, small[3] = {0x1p-70f, 0, 0};
  EXPECT_EQ(lambda32(-100.0f, huge, zero, size, 1), inf);  // the exact rule: -100 + 66
  EXPECT_EQ(lambda32(100.0f, tiny, zero, size, 1), -inf);  // the exact rule: 100 - 76
  EXPECT_EQ(lambda32(0.0f, small, zero, size, 1), -64.0f);  // rho2 = 2^-128, subnormal
}

// Through the samplers: a lambda a hair above 0 (derivatives of (1, 2^-q)
// texels, q = 12 .. 15, lambda about 2^-2q / (2 ln 2), below binary32's
// resolution at 1 of rho2 for q >= 12) blends level 1 into the exact
// rule's lookups and not into the binary32 rule's, whose rho2 = 1 reads
// level 0 alone. Level 0 is a checkerboard of 0 and 1 texels sampled at
// 0 texels, level 1 is 1/2: a lane reads 1/2 times its blend weight. The
// specialized and the reference sampler agree in every mode.
TEST(TextureLodBinary32, TheModeChoosesTheRule) {
  Texture checker = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 32, 32);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) checker.set_texel(x, y, 0, {static_cast<float>((x + y) % 2), 0, 0, 0});
  const Sampler s = sampler(Filter::Linear, Wrap::Repeat, MipFilter::Linear);
  for (Precision mode : {Precision::Reference, Precision::Accurate, Precision::Fast, Precision::Half}) {
    Batch planned(64), reference(64);
    for (uint32_t l = 0; l < 64; ++l) {
      const int q = 12 + static_cast<int>(l % 4);
      const uint32_t x = 2 * (l % 16), y = l / 16;
      planned.coord[0][l] = (static_cast<float>(x + y % 2) + 0.5f) / 32.0f;
      planned.coord[1][l] = (static_cast<float>(y) + 0.5f) / 32.0f;
      planned.ddx[0][l] = 1.0f / 32.0f, planned.ddx[1][l] = std::ldexp(1.0f / 32.0f, -q);
    }
    reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
    smash::sample_planned(*checker.data, smash::plan_sampler(*checker.data, s), planned.args(true, false, false, mode));
    smash::sample_reference(*checker.data, s, reference.args(true, false, false, mode));
    for (uint32_t l = 0; l < 64; ++l) {
      if (mode == Precision::Reference) {
        EXPECT_GT(reference.out[0][l], 0.0f) << "lane " << l << ": the exact rule blends in level 1";
      } else {
        EXPECT_EQ(reference.out[0][l], 0.0f) << "lane " << l << ": the binary32 rule reads level 0 alone";
      }
      EXPECT_EQ(std::bit_cast<uint32_t>(planned.out[0][l]), std::bit_cast<uint32_t>(reference.out[0][l]))
          << "lane " << l << ", mode " << smash::precision_name(mode);
    }
  }
}

}  // namespace
