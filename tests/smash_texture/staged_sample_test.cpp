// The staged lookup path (linear 1D/2D lookups of u8 textures, sample.cpp)
// against the per-lane path every other lookup takes: the same bits for
// random textures, samplers, coordinates (special values included),
// derivatives, biases, active masks and batch lengths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "texture/texture_data.h"
#include "texture_test_util.h"

namespace {

using namespace smash_texture_test;
using formats::TextureTarget;
using smash::Filter;
using smash::MipFilter;
using smash::TexelFormat;
using smash::Wrap;

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

TEST(TextureStaged, MatchesThePerLanePathBitForBit) {
  std::mt19937 rng(20261214);
  const Wrap wraps[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};
  const MipFilter mips[] = {MipFilter::None, MipFilter::Nearest, MipFilter::Linear};
  const uint32_t lane_counts[] = {64, 64, 1, 37, 130};
  uint64_t compared = 0;
  for (int round = 0; round < 300; ++round) {
    const bool two_d = round % 4 != 0;
    const uint32_t channels = std::uniform_int_distribution<uint32_t>(1, 4)(rng);
    const uint32_t w = std::uniform_int_distribution<uint32_t>(1, 37)(rng);
    const uint32_t h = two_d ? std::uniform_int_distribution<uint32_t>(1, 37)(rng) : 1;
    Texture t = Texture::create(two_d ? TextureTarget::Tex2D : TextureTarget::Tex1D, TexelFormat::U8, channels, w, h);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) t.set_texel(x, y, 0, {unit(rng), unit(rng), unit(rng), unit(rng)});

    Sampler s;
    s.mag = s.min = Filter::Linear;
    s.mip = mips[round % 3];
    for (auto& wr : s.wrap) wr = wraps[std::uniform_int_distribution<int>(0, 2)(rng)];

    const uint32_t lanes = lane_counts[round % std::size(lane_counts)];
    Batch staged(lanes), per_lane(lanes);
    for (uint32_t l = 0; l < lanes; ++l) {
      for (int c = 0; c < 4; ++c) {
        staged.coord[c][l] = random_coord(rng);
        staged.ddx[c][l] = random_derivative(rng);
        staged.ddy[c][l] = random_derivative(rng);
      }
      staged.bias[l] = std::uniform_real_distribution<float>(-2.0f, 3.0f)(rng);
      staged.active[l] = std::uniform_int_distribution<int>(0, 3)(rng) != 0 ? 1u : 0u;
    }
    per_lane.coord = staged.coord, per_lane.ddx = staged.ddx, per_lane.ddy = staged.ddy;
    per_lane.bias = staged.bias, per_lane.active = staged.active;
    const bool derivs = round % 5 != 4, with_bias = round % 3 == 1, with_active = round % 2 == 0;

    // The mode chooses the LOD rule (SPEC 7.6): the exact one, or binary32.
    const auto mode = round % 2 == 0 ? smash::Precision::Reference : smash::Precision::Accurate;
    ASSERT_TRUE(smash::sample_staged(*t.data, s, staged.args(derivs, with_bias, with_active, mode)));
    smash::sample_per_lane(*t.data, s, per_lane.args(derivs, with_bias, with_active, mode));
    for (uint32_t l = 0; l < lanes; ++l) {
      for (int c = 0; c < 4; ++c) {
        ASSERT_EQ(bits(staged.out[c][l]), bits(per_lane.out[c][l]))
            << "round " << round << " lane " << l << " channel " << c << ": coordinate (" << staged.coord[0][l]
            << ", " << staged.coord[1][l] << "), " << w << "x" << h << "x" << channels;
      }
    }
    compared += lanes;
  }
  EXPECT_GT(compared, 10000u);
}

TEST(TextureStaged, TakesOnlyLinearOneAndTwoDimensionalU8Lookups) {
  Batch b(4);
  Sampler linear;
  linear.mag = linear.min = Filter::Linear;
  Sampler nearest_min = linear;
  nearest_min.min = Filter::Nearest;
  Texture u8 = Texture::create(TextureTarget::Tex2D, TexelFormat::U8, 3, 4, 4);
  Texture f32 = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 3, 4, 4);
  Texture cube = Texture::create(TextureTarget::Cube, TexelFormat::U8, 3, 4, 4);
  Texture vol = Texture::create(TextureTarget::Tex3D, TexelFormat::U8, 3, 4, 4, 4);
  EXPECT_TRUE(smash::sample_staged(*u8.data, linear, b.args(true, false)));
  EXPECT_FALSE(smash::sample_staged(*u8.data, nearest_min, b.args(true, false)));
  EXPECT_FALSE(smash::sample_staged(*f32.data, linear, b.args(true, false)));
  EXPECT_FALSE(smash::sample_staged(*cube.data, linear, b.args(true, false)));
  EXPECT_FALSE(smash::sample_staged(*vol.data, linear, b.args(true, false)));
}

}  // namespace
