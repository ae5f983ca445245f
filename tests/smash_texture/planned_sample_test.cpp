// The specialized sampler (plan_sampler, sample.cpp) against the reference
// sampler (sample_reference: the general per-lane and staged paths it
// replaced in Texture::sample): the same bits for random textures of every
// target, format and channel count (inf and NaN texels included in the
// float formats), samplers of every filter, MIP filter and per-axis wrap,
// and coordinates, derivatives, biases, active masks and batch lengths that
// reach its exact fallbacks (coordinates below 2^-15, levels of detail at a
// step of the level pick or of the blend weight's rounding), in every
// precision mode (the mode chooses the LOD rule, SPEC 7.6). The tests of
// the exact LOD's slack and fallback and of LodMemo concern the exact rule
// (reference mode): the binary32 rule (lod.h) has neither.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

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

// The modes: reference's exact LOD rule and the binary32 rule of the
// others (SPEC 7.6); the specialized sampler gives the reference sampler's
// bits in each.
constexpr Precision kModes[] = {Precision::Reference, Precision::Accurate, Precision::Fast, Precision::Half};

float random_texel(std::mt19937& rng, TexelFormat f) {
  if (f == TexelFormat::F16 || f == TexelFormat::F32) {
    const int k = std::uniform_int_distribution<int>(0, 49)(rng);
    if (k == 0) return kInf;
    if (k == 1) return kNaN;
    if (k == 2) return -0.0f;
    if (k < 6) return std::uniform_real_distribution<float>(-100.0f, 100.0f)(rng);
  }
  return std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
}

Texture random_texture(std::mt19937& rng, TextureTarget target, TexelFormat format) {
  const uint32_t channels = std::uniform_int_distribution<uint32_t>(1, 4)(rng);
  const auto size = [&](uint32_t hi) { return std::uniform_int_distribution<uint32_t>(1, hi)(rng); };
  uint32_t w = 1, h = 1, d = 1;
  switch (target) {
    case TextureTarget::Tex1D: w = std::uniform_int_distribution<int>(0, 9)(rng) == 0 ? 16384 - size(2) + 1 : size(40); break;
    case TextureTarget::Tex2D: w = size(37), h = size(37); break;
    case TextureTarget::Tex3D: w = size(9), h = size(9), d = size(9); break;
    case TextureTarget::Cube: w = h = size(9), d = 6; break;
  }
  Texture t = Texture::create(target, format, channels, w, h, d);
  for (uint32_t z = 0; z < d; ++z)
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x)
        t.set_texel(x, y, z, {random_texel(rng, format), random_texel(rng, format), random_texel(rng, format),
                              random_texel(rng, format)});
  return t;
}

TEST(TexturePlanned, MatchesTheReferenceSamplerBitForBit) {
  std::mt19937 rng(20261224);
  const TextureTarget targets[] = {TextureTarget::Tex1D, TextureTarget::Tex2D, TextureTarget::Tex2D,
                                   TextureTarget::Tex3D, TextureTarget::Cube};
  const TexelFormat formats_[] = {TexelFormat::U8, TexelFormat::U8, TexelFormat::U16, TexelFormat::F16,
                                  TexelFormat::F32};
  const Wrap wraps[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};
  const Filter filters[] = {Filter::Nearest, Filter::Linear};
  const MipFilter mips[] = {MipFilter::None, MipFilter::Nearest, MipFilter::Linear};
  const uint32_t lane_counts[] = {64, 64, 1, 37, 130};
  uint64_t compared = 0;
  for (int round = 0; round < 600; ++round) {
    const TextureTarget target = targets[round % std::size(targets)];
    const TexelFormat format = formats_[(round / 5) % std::size(formats_)];
    Texture t = random_texture(rng, target, format);
    Sampler s;
    s.mag = filters[std::uniform_int_distribution<int>(0, 1)(rng)];
    s.min = filters[std::uniform_int_distribution<int>(0, 1)(rng)];
    s.mip = mips[round % 3];
    for (auto& wr : s.wrap) wr = wraps[std::uniform_int_distribution<int>(0, 2)(rng)];

    const uint32_t lanes = lane_counts[round % std::size(lane_counts)];
    Batch planned(lanes), reference(lanes);
    for (uint32_t l = 0; l < lanes; ++l) {
      for (int c = 0; c < 4; ++c) {
        planned.coord[c][l] = random_coord(rng);
        planned.ddx[c][l] = random_derivative(rng);
        planned.ddy[c][l] = random_derivative(rng);
      }
      planned.bias[l] = std::uniform_int_distribution<int>(0, 3)(rng) == 0
                            ? static_cast<float>(std::uniform_int_distribution<int>(-2, 3)(rng))
                            : std::uniform_real_distribution<float>(-2.0f, 3.0f)(rng);
      planned.active[l] = std::uniform_int_distribution<int>(0, 3)(rng) != 0 ? 1u : 0u;
    }
    reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
    reference.bias = planned.bias, reference.active = planned.active;
    const bool derivs = round % 7 != 6, with_bias = round % 4 == 1, with_active = round % 2 == 0;

    const smash::SamplePlan plan = smash::plan_sampler(*t.data, s);
    for (Precision mode : kModes) {
      smash::sample_planned(*t.data, plan, planned.args(derivs, with_bias, with_active, mode));
      smash::sample_reference(*t.data, s, reference.args(derivs, with_bias, with_active, mode));
      for (uint32_t l = 0; l < lanes; ++l) {
        for (int c = 0; c < 4; ++c) {
          ASSERT_EQ(std::bit_cast<uint32_t>(planned.out[c][l]), std::bit_cast<uint32_t>(reference.out[c][l]))
              << "round " << round << " lane " << l << " channel " << c << ": coordinate (" << planned.coord[0][l]
              << ", " << planned.coord[1][l] << ", " << planned.coord[2][l] << "), target "
              << formats::texture_target_name(target) << ", " << t.width() << "x" << t.height() << "x"
              << t.depth() << "x" << t.channels() << ", format " << static_cast<int>(format) << ", mip "
              << static_cast<int>(s.mip) << ", mode " << smash::precision_name(mode);
        }
      }
      compared += lanes;
    }
  }
  EXPECT_GT(compared, 4 * 30000u);
}

// Levels of detail at a step of the level pick, where the specialized
// log2's slack covers the step and the lane takes the exact fallback:
// derivatives (a, a) give rho = sqrt(2) a (lambda = log2(a) + 1/2 within an
// ulp: mip Nearest's step between two levels, decided by lambda's last
// bit), and (2^j, 2^(j - q)) give lambda a hair above an integer (mip
// Linear's step, where the blend weight has steps far finer than the slack).
TEST(TexturePlanned, LevelsOfDetailAtAStepMatchTheReference) {
  Texture square = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 32, 32);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) square.set_texel(x, y, 0, {float(x * 32 + y) / 1024.0f, 0, 0, 0});
  for (MipFilter mip : {MipFilter::Linear, MipFilter::Nearest}) {
    const Sampler s = sampler(Filter::Linear, Wrap::Repeat, mip);
    Batch planned(64), reference(64);
    for (uint32_t l = 0; l < 64; ++l) {
      const int j = -9 + static_cast<int>(l % 4), q = 8 + static_cast<int>(l / 8) % 8;
      planned.coord[0][l] = 0.3f + 0.01f * static_cast<float>(l), planned.coord[1][l] = 0.7f;
      planned.ddx[0][l] = std::ldexp(1.0f, j);
      planned.ddx[1][l] = l % 8 < 4 ? std::ldexp(1.0f, j) : std::ldexp(l % 2 ? 1.0f : -1.0f, j - q);
      planned.ddy[0][l] = 0.0f, planned.ddy[1][l] = 0.0f;
    }
    reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
    smash::sample_planned(*square.data, smash::plan_sampler(*square.data, s), planned.args(true, false));
    smash::sample_reference(*square.data, s, reference.args(true, false));
    for (uint32_t l = 0; l < 64; ++l)
      EXPECT_EQ(std::bit_cast<uint32_t>(planned.out[0][l]), std::bit_cast<uint32_t>(reference.out[0][l]))
          << "lane " << l << ", mip " << static_cast<int>(mip);
  }
}

// Lanes that need the exact fallback of the specialized LOD (the
// reference's lod_lambda, with libm's log2): derivatives (1, 2^-q) texels
// (q = 22 .. 25) give rho = sqrt(1 + 2^-2q), a hair above 1, and lambda
// about 2^-2q / (2 ln 2): inside the table log2's slack of the step at 0,
// where the two ends of the slack pick differently (magnification, and
// level 0 blended with level 1), and finer than that log2's own error, so
// the blend weight from the table's lambda is not the reference's either.
// Level 0 is a checkerboard of 0 and 1 texels, sampled at the centres of 0
// texels, and level 1 is 1/2 everywhere: a lane reads 1/2 times its blend
// weight, so every wrong pick shows.
TEST(TexturePlanned, LevelsOfDetailInsideTheSlackTakeTheReferenceLambda) {
  Texture checker = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 32, 32);
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x) checker.set_texel(x, y, 0, {static_cast<float>((x + y) % 2), 0, 0, 0});
  const Sampler s = sampler(Filter::Linear, Wrap::Repeat, MipFilter::Linear);
  Batch planned(64), reference(64);
  for (uint32_t l = 0; l < 64; ++l) {
    const int q = 22 + static_cast<int>(l % 4);
    const uint32_t x = 2 * (l % 16), y = l / 16;  // (x + y) % 2 == 0 where y is even
    planned.coord[0][l] = (static_cast<float>(x + y % 2) + 0.5f) / 32.0f;
    planned.coord[1][l] = (static_cast<float>(y) + 0.5f) / 32.0f;
    const float sign = l % 8 < 4 ? 1.0f : -1.0f;
    planned.ddx[0][l] = sign / 32.0f, planned.ddx[1][l] = std::ldexp(1.0f / 32.0f, -q);
    planned.ddy[0][l] = 0.0f, planned.ddy[1][l] = l % 16 < 8 ? 0.0f : std::ldexp(-1.0f / 32.0f, -q - 1);
  }
  reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
  smash::sample_planned(*checker.data, smash::plan_sampler(*checker.data, s), planned.args(true, false));
  smash::sample_reference(*checker.data, s, reference.args(true, false));
  for (uint32_t l = 0; l < 64; ++l) {
    EXPECT_GT(reference.out[0][l], 0.0f) << "lane " << l << ": the reference blends in level 1";
    EXPECT_LT(reference.out[0][l], 1e-12f) << "lane " << l;
    EXPECT_EQ(std::bit_cast<uint32_t>(planned.out[0][l]), std::bit_cast<uint32_t>(reference.out[0][l]))
        << "lane " << l << ": " << planned.out[0][l] << " against " << reference.out[0][l];
  }
}

// Lanes of a 2x2 quad with the fine derivatives a fragment lookup has (d/dx
// shared along each row, d/dy along each column), so that neighbouring lanes
// often have the same rho, and biases that differ between some of them: the
// specialized sampler's shared LOD (LodMemo) must match a lane only where
// its bias and rho both match.
TEST(TexturePlanned, LanesOfEqualRhoShareTheirLevelsOnlyWithTheirBias) {
  std::mt19937 rng(83);
  Texture t = random_texture(rng, TextureTarget::Tex2D, TexelFormat::U8);
  const float biases[] = {0.0f, 0.0f, 1.5f, -0.75f};
  for (MipFilter mip : {MipFilter::Linear, MipFilter::Nearest}) {
    const Sampler s = sampler(Filter::Linear, Wrap::Repeat, mip);
    Batch planned(64), reference(64);
    for (uint32_t q = 0; q < 64; q += 4) {
      float row[2][2], column[2][2];  // d/dx of the top and bottom rows, d/dy of the left and right columns
      for (auto* d : {row, column})
        for (int k = 0; k < 2; ++k)
          for (int c = 0; c < 2; ++c) d[k][c] = std::ldexp(random_derivative(rng), -3);
      if (q % 8 == 0) row[1][0] = row[0][0], row[1][1] = row[0][1];
      for (uint32_t i = 0; i < 4; ++i) {
        const uint32_t l = q + i;
        for (int c = 0; c < 2; ++c) {
          planned.coord[c][l] = random_coord(rng);
          planned.ddx[c][l] = row[i / 2][c];
          planned.ddy[c][l] = column[i % 2][c];
        }
        planned.bias[l] = biases[std::uniform_int_distribution<int>(0, 3)(rng)];
      }
    }
    reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
    reference.bias = planned.bias;
    for (bool with_bias : {false, true}) {
      smash::sample_planned(*t.data, smash::plan_sampler(*t.data, s), planned.args(true, with_bias));
      smash::sample_reference(*t.data, s, reference.args(true, with_bias));
      for (uint32_t l = 0; l < 64; ++l)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(std::bit_cast<uint32_t>(planned.out[c][l]), std::bit_cast<uint32_t>(reference.out[c][l]))
              << "lane " << l << " channel " << c << ", mip " << static_cast<int>(mip) << ", bias " << with_bias;
    }
  }
}

// Cube maps on the specialized sampler: directions on the ties of the major
// axis (face edges and corners, and an ulp off them), the zero direction and
// NaN components, with derivatives, for every filter pair and MIP filter,
// in every mode (the binary32 cube rule's block stage, with and without a
// bias and an active mask, and a last partial block of 6 lanes), bit for
// bit with the reference; and the face the tie rule picks (x, then y) read
// from a texture whose faces are constant.
TEST(TexturePlanned, CubeMapsMatchTheReferenceAtFaceEdges) {
  std::mt19937 rng(61);
  Texture faces = Texture::create(TextureTarget::Cube, TexelFormat::U8, 1, 4, 4, 6);
  for (uint32_t z = 0; z < 6; ++z)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 4; ++x) faces.set_texel(x, y, z, {static_cast<float>(z) / 5.0f, 0, 0, 0});
  const float ties[][3] = {{1, 1, 1}, {-1, 1, 1}, {0, 1, 1}, {0, -1, -1}, {1, 0, -1}, {0, 0, -1}};
  const float tie_face[] = {0, 1, 2, 3, 0, 5};
  for (size_t i = 0; i < std::size(ties); ++i) {
    const auto texel = lookup(faces, sampler(Filter::Nearest, Wrap::Repeat), ties[i][0], ties[i][1], ties[i][2]);
    EXPECT_EQ(texel[0], tie_face[i] / 5.0f) << "direction " << i;
  }

  const Filter filters[] = {Filter::Nearest, Filter::Linear};
  const MipFilter mips[] = {MipFilter::None, MipFilter::Nearest, MipFilter::Linear};
  for (TexelFormat format : {TexelFormat::U8, TexelFormat::F32}) {
    Texture t = random_texture(rng, TextureTarget::Cube, format);
    for (int round = 0; round < 12; ++round) {
      Sampler s;
      s.mag = filters[round % 2], s.min = filters[(round / 2) % 2], s.mip = mips[round % 3];
      Batch planned(70), reference(70);
      for (uint32_t l = 0; l < planned.lanes; ++l) {
        float r[3];
        for (float& c : r) c = static_cast<float>(std::uniform_int_distribution<int>(-1, 1)(rng));
        const int k = std::uniform_int_distribution<int>(0, 5)(rng);
        if (k == 0) r[l % 3] = std::nextafter(r[l % 3], kInf);      // an ulp off a tie
        if (k == 1) r[l % 3] = random_coord(rng);                  // any value, specials included
        if (k == 2) r[l % 3] += std::uniform_real_distribution<float>(-0.5f, 0.5f)(rng);
        for (int c = 0; c < 3; ++c) {
          planned.coord[c][l] = r[c];
          planned.ddx[c][l] = random_derivative(rng);
          planned.ddy[c][l] = random_derivative(rng);
        }
        planned.bias[l] = std::uniform_real_distribution<float>(-2.0f, 3.0f)(rng);
        planned.active[l] = std::uniform_int_distribution<int>(0, 3)(rng) != 0 ? 1u : 0u;
      }
      reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
      reference.bias = planned.bias, reference.active = planned.active;
      const bool derivs = round % 4 != 3, with_bias = round % 3 == 1, with_active = round % 2 == 1;
      for (Precision mode : kModes) {
        smash::sample_planned(*t.data, smash::plan_sampler(*t.data, s),
                              planned.args(derivs, with_bias, with_active, mode));
        smash::sample_reference(*t.data, s, reference.args(derivs, with_bias, with_active, mode));
        for (uint32_t l = 0; l < planned.lanes; ++l)
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(std::bit_cast<uint32_t>(planned.out[c][l]), std::bit_cast<uint32_t>(reference.out[c][l]))
                << "round " << round << " lane " << l << " channel " << c << ": direction (" << planned.coord[0][l]
                << ", " << planned.coord[1][l] << ", " << planned.coord[2][l] << "), mode "
                << smash::precision_name(mode);
      }
    }
  }
}

// Texture::sample and bound texture units take the specialized sampler.
TEST(TexturePlanned, TextureSampleAndBindingsUseIt) {
  std::mt19937 rng(7);
  Texture t = random_texture(rng, TextureTarget::Tex2D, TexelFormat::F32);
  Sampler s = sampler(Filter::Linear, Wrap::Mirror, MipFilter::Linear);
  s.wrap[1] = Wrap::Clamp;
  Batch direct(64), bound(64), reference(64);
  for (uint32_t l = 0; l < 64; ++l) {
    for (int c = 0; c < 4; ++c) {
      direct.coord[c][l] = random_coord(rng);
      direct.ddx[c][l] = random_derivative(rng);
      direct.ddy[c][l] = random_derivative(rng);
    }
  }
  bound.coord = reference.coord = direct.coord;
  bound.ddx = reference.ddx = direct.ddx;
  bound.ddy = reference.ddy = direct.ddy;
  smash::TextureBindings units;
  units.bind(3, t, s);
  for (Precision mode : kModes) {
    t.sample(s, direct.args(true, false, false, mode));
    units.sample(3, TextureTarget::Tex2D, bound.args(true, false, false, mode));
    smash::sample_reference(*t.data, s, reference.args(true, false, false, mode));
    for (uint32_t l = 0; l < 64; ++l)
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(std::bit_cast<uint32_t>(direct.out[c][l]), std::bit_cast<uint32_t>(reference.out[c][l])) << l;
        EXPECT_EQ(std::bit_cast<uint32_t>(bound.out[c][l]), std::bit_cast<uint32_t>(reference.out[c][l])) << l;
      }
  }
}

// The float copy of u8 levels (Level::unorm, read by the linear u8
// lookups): 4 floats a texel, each channel k / 255 correctly rounded
// (computed here in double and rounded once: the same quotient as
// float(k) / 255.0f, not kUnorm8 itself), the channels past the texture's
// count 0, for level 0 and every level of the chain, every channel count.
TEST(TextureUnormCopy, EveryLevelHoldsItsBytesOverTwoHundredFiftyFive) {
  std::mt19937 rng(20261225);
  for (uint32_t channels = 1; channels <= 4; ++channels) {
    for (TextureTarget target : {TextureTarget::Tex1D, TextureTarget::Tex2D}) {
      const uint32_t w = 37, h = target == TextureTarget::Tex2D ? 21 : 1;
      Texture t = Texture::create(target, TexelFormat::U8, channels, w, h);
      for (uint8_t& byte : t.data->base.bytes) byte = static_cast<uint8_t>(rng());
      t.data->ensure_base_unorm();
      t.build_mips();
      for (uint32_t level = 0; level < t.levels(); ++level) {
        const smash::Level& lv = t.data->level(level);
        const size_t texels = size_t{lv.width} * lv.height * lv.depth;
        ASSERT_EQ(lv.unorm.size(), 4 * texels) << "level " << level;
        for (size_t i = 0; i < texels; ++i) {
          for (uint32_t c = 0; c < 4; ++c) {
            const float expected =
                c < channels ? static_cast<float>(static_cast<double>(lv.bytes[i * channels + c]) / 255.0) : 0.0f;
            ASSERT_EQ(std::bit_cast<uint32_t>(lv.unorm[4 * i + c]), std::bit_cast<uint32_t>(expected))
                << "level " << level << " texel " << i << " channel " << c << " of " << channels;
          }
        }
      }
    }
  }
}

// Only u8 1D and 2D levels of at most kMaxUnormCopyTexels texels have a
// copy: other formats and targets, and larger levels, are read from bytes.
TEST(TextureUnormCopy, OnlySmallU8LevelsOfOneAndTwoDimensionsHaveOne) {
  const auto copied = [](TextureTarget target, TexelFormat format, uint32_t w, uint32_t h, uint32_t d) {
    Texture t = Texture::create(target, format, 3, w, h, d);
    t.data->ensure_base_unorm();
    return !t.data->base.unorm.empty();
  };
  EXPECT_TRUE(copied(TextureTarget::Tex2D, TexelFormat::U8, 256, 256, 1));
  EXPECT_TRUE(copied(TextureTarget::Tex1D, TexelFormat::U8, 16384, 1, 1));
  EXPECT_FALSE(copied(TextureTarget::Tex2D, TexelFormat::U8, 257, 256, 1));
  EXPECT_FALSE(copied(TextureTarget::Tex2D, TexelFormat::U16, 4, 4, 1));
  EXPECT_FALSE(copied(TextureTarget::Tex2D, TexelFormat::F32, 4, 4, 1));
  EXPECT_FALSE(copied(TextureTarget::Tex3D, TexelFormat::U8, 4, 4, 4));
  EXPECT_FALSE(copied(TextureTarget::Cube, TexelFormat::U8, 4, 4, 6));
}

// A texture whose level 0 is too large for a copy (257 x 257) and whose
// chain has copies from level 1: trilinear lookups between levels 0 and 1
// (one level read from bytes, the other from its copy) and within the
// chain give the reference sampler's bits in every mode and wrap.
TEST(TextureUnormCopy, LevelsWithAndWithoutACopyMatchTheReference) {
  std::mt19937 rng(5);
  for (uint32_t channels : {3u, 4u}) {
    Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::U8, channels, 257, 257);
    for (uint8_t& byte : t.data->base.bytes) byte = static_cast<uint8_t>(rng());
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
      const Sampler s = sampler(Filter::Linear, wrap, MipFilter::Linear);
      const smash::SamplePlan plan = smash::plan_sampler(*t.data, s);
      Batch planned(64), reference(64);
      for (uint32_t l = 0; l < 64; ++l) {
        for (int c = 0; c < 2; ++c) {
          planned.coord[c][l] = l % 4 == 0 ? random_coord(rng) : std::uniform_real_distribution<float>(-2, 3)(rng);
          // lambda from 0 to 3: level 0 blended with 1, and deeper
          planned.ddx[c][l] = std::exp2(std::uniform_real_distribution<float>(-8.5f, -5.0f)(rng));
          planned.ddy[c][l] = 0.0f;
        }
      }
      reference.coord = planned.coord, reference.ddx = planned.ddx, reference.ddy = planned.ddy;
      for (Precision mode : kModes) {
        smash::sample_planned(*t.data, plan, planned.args(true, false, false, mode));
        smash::sample_reference(*t.data, s, reference.args(true, false, false, mode));
        for (uint32_t l = 0; l < 64; ++l)
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(std::bit_cast<uint32_t>(planned.out[c][l]), std::bit_cast<uint32_t>(reference.out[c][l]))
                << "lane " << l << " channel " << c << " mode " << smash::precision_name(mode);
      }
    }
    ASSERT_TRUE(t.data->base.unorm.empty());
    ASSERT_GE(t.levels(), 2u);
    EXPECT_FALSE(t.data->level(1).unorm.empty());
  }
}

// set_texel after a lookup drops the copy with the chain: the next lookup
// reads the new texel, from a copy made again (at the texel's centre, where
// the one tap of weight 1 reads it alone).
TEST(TextureUnormCopy, SetTexelAfterALookupIsSeen) {
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::U8, 3, 1, 1);
  t.set_texel(0, 0, 0, {0.2f, 0.4f, 0.6f, 1.0f});
  const Sampler s = sampler(Filter::Linear, Wrap::Repeat);
  EXPECT_EQ(lookup(t, s, 0.5f, 0.5f)[1], static_cast<float>(102.0 / 255.0));
  ASSERT_FALSE(t.data->base.unorm.empty());
  t.set_texel(0, 0, 0, {0.2f, 1.0f, 0.6f, 1.0f});
  EXPECT_TRUE(t.data->base.unorm.empty());
  EXPECT_EQ(lookup(t, s, 0.5f, 0.5f)[1], 1.0f);
}

}  // namespace
