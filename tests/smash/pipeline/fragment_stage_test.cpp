// The fragment stage (pipeline/fragment_stage.h): level 1's inputs made
// from a rasterized batch (varyings through their storage, depth, pixel
// position), the program run, the lanes counted; and the two analyses of a
// fragment program the pipeline decides by.
#include <gtest/gtest.h>

#include "pipeline/fragment_stage.h"
#include "pipeline_test_util.h"

using namespace smash_test;
using smash::FragmentBatch;
using smash::detail::FragmentStage;
using smash::detail::ShadedFragments;

namespace {

// Colour = i0 + i1; depth and position passed through.
const std::string kPassThrough = "  ADD o0, i0, i1\n  MOV o1, i2\n  MOV o2, i3\n";

// Two quads of lanes: varying v of lane l is (l, 10 v, -l, 1); depth l / 8;
// pixels of the quads at (2, 4) and (6, 4). Lanes 1 and 6 are helpers.
FragmentBatch two_quads() {
  FragmentBatch f;
  f.reset(2, 8);
  f.count = 8;
  for (uint32_t l = 0; l < 8; ++l) {
    for (uint32_t v = 0; v < 2; ++v) {
      f.value(v, 0, l) = float(l);
      f.value(v, 1, l) = 10.0f * float(v);
      f.value(v, 2, l) = -float(l);
      f.value(v, 3, l) = 1;
    }
    f.depth[l] = float(l) / 8;
    f.x[l] = uint16_t((l < 4 ? 2 : 6) + l % 2);
    f.y[l] = uint16_t(4 + (l % 4) / 2);
    f.live[l] = l == 1 || l == 6 ? 0 : 1;
  }
  return f;
}

struct Shaded {
  ShadedFragments s;
  formats::Module m;
};

Shaded shade(const std::string& text, FragmentBatch f, uint32_t width = 16, uint32_t height = 16) {
  Shaded r{ShadedFragments{}, load(text)};
  auto engine = smash::make_level_engine(smash::EngineKind::Interpreter, r.m, 1, "test", smash::Precision::Accurate);
  auto worker = engine->make_worker();
  FragmentStage stage(r.m.levels[1]);
  r.s.frags = std::move(f);
  stage.shade(r.s, *worker, {r.m.constants, nullptr}, width, height, true);
  return r;
}

}  // namespace

TEST(FragmentStage, InputsAreTheVaryingsThenDepthAndPosition) {
  const Shaded r = shade(fragment_text("", kPassThrough), two_quads());
  const smash::Batch& b = r.s.batch;
  ASSERT_EQ(b.count, 8u);
  for (uint32_t l = 0; l < 8; ++l) {
    SCOPED_TRACE("lane " + std::to_string(l));
    EXPECT_EQ(b.live[l], l == 1 || l == 6 ? 0 : 1);
    if (!b.live[l]) continue;  // a helper's outputs are left as they were
    EXPECT_EQ(b.out(0, 0, l), 2.0f * float(l));  // i0 + i1
    EXPECT_EQ(b.out(0, 1, l), 10.0f);
    EXPECT_EQ(b.out(1, 0, l), float(l) / 8);      // depth, (z, 0, 0, 1)
    EXPECT_EQ(b.out(1, 3, l), 1.0f);
    EXPECT_EQ(b.out(2, 0, l), float((l < 4 ? 2 : 6) + l % 2));  // pixel x, y
    EXPECT_EQ(b.out(2, 1, l), float(4 + (l % 4) / 2));
  }
}

// Every component of the depth (z, 0, 0, 1) and position (x, y, 0, 1)
// inputs, on a batch of 7 live lanes (no quads): the stage writes them
// four lanes at a time and then the rest, so lanes 4 to 6 are the rest.
// Pixel indices up to the largest framebuffer's stay exact.
TEST(FragmentStage, DepthAndPositionOfEveryLaneAlsoPastTheLastFour) {
  FragmentBatch f;
  // 15 lanes: eight converted at once, then four, then three alone.
  constexpr uint32_t n = 15;
  f.reset(2, 16);
  f.count = n;
  const uint16_t xs[n] = {0, 1, 255, 256, 4097, 12345, 16383, 7, 8, 9, 32767, 511, 512, 16382, 3};
  const uint16_t ys[n] = {16383, 9999, 3, 2, 1, 0, 8191, 65535, 100, 4, 5, 6, 1023, 1024, 2};
  for (uint32_t l = 0; l < n; ++l) {
    for (uint32_t v = 0; v < 2; ++v)
      for (uint32_t c = 0; c < 4; ++c) f.value(v, c, l) = float(l + c);
    f.depth[l] = 1.0f - float(l) / 16;
    f.x[l] = xs[l];
    f.y[l] = ys[l];
    f.live[l] = 1;
  }
  const Shaded r = shade(fragment_text("", kPassThrough), f);
  const smash::Batch& b = r.s.batch;
  ASSERT_EQ(b.count, n);
  for (uint32_t l = 0; l < n; ++l) {
    SCOPED_TRACE("lane " + std::to_string(l));
    const float depth[4] = {1.0f - float(l) / 16, 0, 0, 1}, position[4] = {float(xs[l]), float(ys[l]), 0, 1};
    for (uint32_t c = 0; c < 4; ++c) {
      EXPECT_EQ(b.out(1, c, l), depth[c]) << "depth component " << c;
      EXPECT_EQ(b.out(2, c, l), position[c]) << "position component " << c;
    }
  }
}

TEST(FragmentStage, CountsLanesAndTheStreams) {
  const Shaded r = shade(fragment_text("", "  KIL i0.z\n" + kPassThrough), two_quads());
  const smash::detail::FragmentCounters& c = r.s.counters;
  // i0.z = -lane: every live lane but lane 0 is killed.
  EXPECT_EQ(c.helpers, 2u);
  EXPECT_EQ(c.shaded, 6u);
  EXPECT_EQ(c.killed, 5u);
  EXPECT_EQ(c.written, 0u);  // the compositor's to count
  EXPECT_EQ(c.level.invocations, 8u);
  EXPECT_GT(c.level.instructions, 0u);
  // Fragment packets: the header and f32x4, f32x4, f32x1, f32x2 in; f32x4,
  // f32x1, f32x2 out; only live lanes travel, only survivors leave.
  EXPECT_EQ(c.to_fragment.packets, 6u);
  EXPECT_EQ(c.to_fragment.words, 6u * (1 + 11));
  EXPECT_EQ(c.to_compositor.packets, 1u);
  EXPECT_EQ(c.to_compositor.words, 1u * (1 + 7));
}

TEST(FragmentStage, VaryingsAndPositionGoThroughTheirStorage) {
  // i1 stored as normalized u8, the position as normalized u16 (pixel
  // centres over the framebuffer size).
  std::string text = fragment_text("", kPassThrough);
  const std::string b_in = ".input \"b\" param f32x4\n.input \"pdz\"";
  text.replace(text.find(b_in), b_in.size(), ".input \"b\" param u8x4\n.input \"pdz\"");
  const std::string xy_in = ".input \"pdxy\" param f32x2";
  text.replace(text.find(xy_in), xy_in.size(), ".input \"pdxy\" param u16x2");
  const std::string xy_out = ".output \"fpdxy\" param f32x2";
  text.replace(text.find(xy_out), xy_out.size(), ".output \"fpdxy\" param u16x2");
  FragmentBatch f = two_quads();
  f.value(1, 0, 0) = 0.3f;
  Shaded r = shade(text, f, 16, 8);
  smash::Batch& b = r.s.batch;
  EXPECT_EQ(b.in(1, 0, 0), formats::storage_round_trip(0.3f, formats::Storage::U8, true));
  EXPECT_EQ(b.in(1, 1, 0), 1.0f);  // 10 clamped to 1
  EXPECT_EQ(b.in(3, 0, 0), formats::storage_round_trip(2.5f / 16, formats::Storage::U16, true));
  EXPECT_EQ(b.in(3, 1, 0), formats::storage_round_trip(4.5f / 8, formats::Storage::U16, true));
}

TEST(FragmentStage, PositionPassesThroughOnlyAnUnconditionalMove) {
  auto passes = [](const std::string& code) {
    return smash::detail::position_passes_through(load(fragment_text(".const c0 1 1 1 1\n", code)).levels[1]);
  };
  EXPECT_TRUE(passes(kPassThrough));
  EXPECT_TRUE(passes("  MOV o0, i0\n  MOV o1, i2\n  MOV o2.xy, i3.xyzw\n"));
  EXPECT_FALSE(passes("  MOV o0, i0\n  MOV o1, i2\n  MOV o2, i0\n"));         // another input
  EXPECT_FALSE(passes("  MOV o0, i0\n  MOV o1, i2\n  ADD o2, i3, c0\n"));     // moved
  EXPECT_FALSE(passes("  MOV o0, i0\n  MOV o1, i2\n  MOV o2.x, i3\n"));       // y never written
  EXPECT_FALSE(passes("  MOV o0, i0\n  MOV o1, i2\n  MOV o2, -i3\n"));        // negated
  EXPECT_FALSE(passes("  MOV o0, i0\n  MOV o1, i2\n  IF c0.x\n  MOV o2, i3\n  ENDIF\n"));  // maybe not at all
}

TEST(FragmentStage, QuadsAreNeededByDerivativesAndLevelsOfDetail) {
  const std::string textures = ".texture \"image\" 2D 4 t0\n";
  auto needs = [&](const std::string& code, const smash::Sampler* sampler) {
    formats::Module m = load(fragment_text("", code + "  MOV o1, i2\n  MOV o2, i3\n", 4, textures));
    smash::TextureBindings bound;
    if (sampler)
      bound.bind(0, smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::U8, 4, 2, 2), *sampler);
    return smash::detail::needs_quads(m.levels[1], bound);
  };
  EXPECT_FALSE(needs("  MOV o0, i0\n", nullptr));
  EXPECT_TRUE(needs("  DDX o0, i0\n", nullptr));
  smash::Sampler one_level;
  one_level.mag = one_level.min = smash::Filter::Nearest;
  one_level.mip = smash::MipFilter::None;
  EXPECT_FALSE(needs("  TEX.2D o0, i0, t0\n", &one_level));  // no level of detail to choose
  smash::Sampler mipmapped = one_level;
  mipmapped.mip = smash::MipFilter::Nearest;
  EXPECT_TRUE(needs("  TEX.2D o0, i0, t0\n", &mipmapped));
  EXPECT_TRUE(needs("  TEX.2D o0, i0, t0\n", nullptr));  // nothing bound: assume the worst
}
