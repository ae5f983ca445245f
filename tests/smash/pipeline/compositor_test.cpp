// The compositor (pipeline/compositor.h): lanes written in order at the
// pixel their position names, the depth tests, helper, killed and
// off-screen lanes dropped, colours through their storage.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "pipeline/compositor.h"
#include "pipeline_test_util.h"

using smash::Batch;
using smash::DepthTest;
using smash::Framebuffer;
using smash::detail::Compositor;

namespace {

formats::ParamDecl param(formats::Storage storage, uint8_t components, bool normalized = true) {
  return {"", formats::Semantic::Param, storage, components, normalized};
}

// Colour f32x4, depth f32x1, position f32x2.
const formats::PacketLayout kOutputs{{param(formats::Storage::F32, 4), param(formats::Storage::F32, 1),
                                      param(formats::Storage::F32, 2)}};

struct Lane {
  float r, z, x, y;
};

Batch lanes(const std::vector<Lane>& ls) {
  Batch b(uint32_t(ls.size()), 0, 3);
  b.live.assign(ls.size(), 1);
  for (uint32_t l = 0; l < ls.size(); ++l) {
    b.out(0, 0, l) = ls[l].r;
    b.out(0, 1, l) = 0.5f;
    b.out(0, 2, l) = 0.25f;
    b.out(0, 3, l) = 0.75f;
    b.out(1, 0, l) = ls[l].z;
    b.out(2, 0, l) = ls[l].x;
    b.out(2, 1, l) = ls[l].y;
  }
  return b;
}

float red(Framebuffer& fb, uint32_t x, uint32_t y) { return fb.color_at(x, y)[0]; }

}  // namespace

TEST(Compositor, WritesEachLaneAtItsPixelInLaneOrder) {
  Framebuffer fb(4, 4, false);
  fb.clear({0, 0, 0, 1}, 1);
  const Batch b = lanes({{0.1f, 0.5f, 1, 2}, {0.2f, 0.5f, 3, 0}, {0.3f, 0.9f, 1, 2}});
  EXPECT_EQ(Compositor(kOutputs).composite(b, fb, DepthTest::Off), 3u);
  EXPECT_EQ(red(fb, 1, 2), 0.3f);  // the later lane wins without a depth test
  EXPECT_EQ(red(fb, 3, 0), 0.2f);
  EXPECT_EQ(fb.color_at(3, 0)[1], 0.5f);
  EXPECT_EQ(fb.color_at(3, 0)[3], 0.75f);
  EXPECT_EQ(red(fb, 0, 0), 0.0f);
}

TEST(Compositor, DepthTestsKeepTheNearerFragment) {
  const Batch b = lanes({{0.1f, 0.5f, 0, 0}, {0.2f, 0.5f, 0, 0}, {0.3f, 0.7f, 0, 0}, {0.4f, 0.25f, 0, 0}});
  struct Case {
    DepthTest test;
    uint64_t written;
    float colour, depth;
  };
  for (const Case& c : {Case{DepthTest::Less, 2, 0.4f, 0.25f}, Case{DepthTest::LessEqual, 3, 0.4f, 0.25f},
                        Case{DepthTest::Always, 4, 0.4f, 0.25f}}) {
    SCOPED_TRACE(int(c.test));
    Framebuffer fb(1, 1, true);
    fb.clear({0, 0, 0, 1}, 1);
    EXPECT_EQ(Compositor(kOutputs).composite(b, fb, c.test), c.written);
    EXPECT_EQ(red(fb, 0, 0), c.colour);
    EXPECT_EQ(*fb.depth_at(0, 0), c.depth);
  }
  // Equal depth: Less keeps the first, LessEqual takes the second.
  const Batch tie = lanes({{0.1f, 0.5f, 0, 0}, {0.2f, 0.5f, 0, 0}});
  for (auto [test, colour] : {std::pair{DepthTest::Less, 0.1f}, std::pair{DepthTest::LessEqual, 0.2f}}) {
    Framebuffer fb(1, 1, true);
    fb.clear({0, 0, 0, 1}, 1);
    Compositor(kOutputs).composite(tie, fb, test);
    EXPECT_EQ(red(fb, 0, 0), colour) << int(test);
  }
}

TEST(Compositor, DropsHelpersKilledAndOffscreenLanes) {
  Framebuffer fb(2, 2, false);
  fb.clear({0, 0, 0, 1}, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Batch b = lanes({{0.1f, 0, 0, 0}, {0.2f, 0, 1, 0}, {0.3f, 0, 2, 0}, {0.4f, 0, -1, 1}, {0.5f, 0, nan, 1},
                   {0.6f, 0, 1, 1}});
  b.live[0] = 0;    // a helper
  b.killed[1] = 1;  // killed
  EXPECT_EQ(Compositor(kOutputs).composite(b, fb, DepthTest::Off), 1u);  // only lane 5
  EXPECT_EQ(red(fb, 0, 0), 0.0f);
  EXPECT_EQ(red(fb, 1, 0), 0.0f);
  EXPECT_EQ(red(fb, 0, 1), 0.0f);
  EXPECT_EQ(red(fb, 1, 1), 0.6f);
  // Batch's own meaning: no live flags at all means every lane is live.
  b.live.clear();
  b.killed.assign(b.count, 0);
  EXPECT_EQ(Compositor(kOutputs).composite(b, fb, DepthTest::Off), 3u);
}

TEST(Compositor, ColourAndPositionGoThroughTheirStorage) {
  // Colour u8x3 (normalized; alpha reads 1), position as normalized u16:
  // the pixel is floor(position * size).
  const formats::PacketLayout outputs{{param(formats::Storage::U8, 3), param(formats::Storage::F32, 1),
                                       param(formats::Storage::U16, 2)}};
  Framebuffer fb(8, 4, false);
  fb.clear({0, 0, 0, 0}, 1);
  const Batch b = lanes({{0.3f, 0, 5.5f / 8, 2.5f / 4}});
  EXPECT_EQ(Compositor(outputs).composite(b, fb, DepthTest::Off), 1u);
  const float* px = fb.color_at(5, 2);
  EXPECT_EQ(px[0], formats::storage_round_trip(0.3f, formats::Storage::U8, true));
  EXPECT_EQ(px[1], formats::storage_round_trip(0.5f, formats::Storage::U8, true));
  EXPECT_EQ(px[3], 1.0f);
}

// The pixel of a position that is an integer inside the framebuffer is
// taken as it is; every other position goes through its storage and the
// floor. These cases sit at the edges of that shortcut: each would land on
// another pixel if the shortcut took it.
TEST(Compositor, PositionsBeyondTheExactIntegersGoThroughStorage) {
  struct Case {
    formats::Storage storage;
    uint8_t components;
    float x, y;
    uint32_t px, py;  // where the storage and floor(v + 0.5) put it
  };
  const float minus_zero = -0.0f;
  for (const Case& c : {
           Case{formats::Storage::U8, 2, 300, 1, 255, 1},    // u8 clamps 300 to 255
           Case{formats::Storage::U16, 2, 2.5f, 1, 3, 1},    // u16 rounds 2.5 to 3
           Case{formats::Storage::F32, 2, 2.5f, 1.25f, 3, 1},  // floor(2.5 + 0.5), floor(1.25 + 0.5)
           Case{formats::Storage::F32, 2, minus_zero, 2, 0, 2},
           Case{formats::Storage::U16, 1, 4, 3, 4, 0},       // one component: y reads 0
       }) {
    SCOPED_TRACE(testing::Message() << int(c.storage) << " x" << int(c.components) << " at " << c.x << ", " << c.y);
    const formats::PacketLayout outputs{{param(formats::Storage::F32, 4), param(formats::Storage::F32, 1),
                                         param(c.storage, c.components, false)}};
    Framebuffer fb(512, 4, false);
    fb.clear({0, 0, 0, 1}, 1);
    EXPECT_EQ(Compositor(outputs).composite(lanes({{0.5f, 0, c.x, c.y}}), fb, DepthTest::Off), 1u);
    EXPECT_EQ(red(fb, c.px, c.py), 0.5f);
  }
}

// Random batches against a model of the compositor's rules written out
// lane by lane (every position through its storage and the floor, no
// shortcut): live, helper and killed lanes, integer and fractional
// positions in and out of the framebuffer, NaN and -0, several lanes on one
// pixel, each depth test, colour, depth and position storages. Both
// composite()s (the untraced form's instances per depth test and colour
// storage, the traced form with its observer) must give the model's pixels
// bit for bit, its count and, traced, each lane's fate.
namespace {

struct ModelLane {
  smash::FragmentFate fate;
  uint32_t lane;
};

uint64_t model_composite(const formats::PacketLayout& outputs, const Batch& b, Framebuffer& fb, DepthTest test,
                         std::vector<ModelLane>& fates) {
  const formats::ParamDecl &color = outputs.params[0], &depth = outputs.params[1], &position = outputs.params[2];
  const auto through = [](const formats::ParamDecl& p, float v) {
    return formats::storage_round_trip(v, p.storage, p.normalized);
  };
  uint64_t written = 0;
  for (uint32_t lane = 0; lane < b.count; ++lane) {
    if (!b.live.empty() && !b.live[lane]) continue;
    if (b.killed[lane]) {
      fates.push_back({smash::FragmentFate::Killed, lane});
      continue;
    }
    const float x = through(position, b.out(2, 0, lane));
    const float y = position.components >= 2 ? through(position, b.out(2, 1, lane)) : 0.0f;
    const bool normalized = position.storage != formats::Storage::F32 && position.normalized;
    const float fx = std::floor(normalized ? x * float(fb.width()) : x + 0.5f);
    const float fy = std::floor(normalized ? y * float(fb.height()) : y + 0.5f);
    if (!(fx >= 0 && fy >= 0 && fx < float(fb.width()) && fy < float(fb.height()))) {
      fates.push_back({smash::FragmentFate::OutsideFramebuffer, lane});
      continue;
    }
    const uint32_t px = uint32_t(fx), py = uint32_t(fy);
    const float z = through(depth, b.out(1, 0, lane));
    if (test != DepthTest::Off) {
      const float d = *fb.depth_at(px, py);
      if (!(test == DepthTest::Always || (test == DepthTest::Less ? z < d : z <= d))) {
        fates.push_back({smash::FragmentFate::DepthFailed, lane});
        continue;
      }
      *fb.depth_at(px, py) = z;
    }
    float rgba[4] = {0, 0, 0, 1};
    for (uint32_t c = 0; c < color.components; ++c) rgba[c] = through(color, b.out(0, c, lane));
    std::memcpy(fb.color_at(px, py), rgba, sizeof rgba);
    fates.push_back({smash::FragmentFate::Written, lane});
    ++written;
  }
  return written;
}

}  // namespace

TEST(Compositor, EveryDepthTestAndStorageAsTheLaneByLaneRules) {
  using formats::Storage;
  struct Layout {
    formats::ParamDecl color, depth, position;
  };
  const std::vector<Layout> layouts = {
      {param(Storage::F32, 4), param(Storage::F32, 1), param(Storage::F32, 2)},
      {param(Storage::F32, 3), param(Storage::F32, 1), param(Storage::U16, 2, false)},  // Phong's
      {param(Storage::F32, 1), param(Storage::U16, 1), param(Storage::U8, 2, false)},
      {param(Storage::U8, 3), param(Storage::F32, 1), param(Storage::U16, 2, false)},
      {param(Storage::U16, 4), param(Storage::U8, 1), param(Storage::F32, 3)},
      {param(Storage::U8, 2), param(Storage::F32, 1), param(Storage::U16, 2, true)},  // normalized position
      {param(Storage::F32, 4), param(Storage::F32, 1), param(Storage::U16, 1, false)},  // y reads 0
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::mt19937 rng(18);
  const auto pick = [&](uint32_t n) { return uint32_t(rng() % n); };
  const auto unit = [&] { return float(rng() % 1024) / 1023.0f; };
  const uint32_t w = 5, h = 3;
  uint64_t lanes_seen = 0, fast_lanes = 0;
  for (size_t li = 0; li < layouts.size(); ++li) {
    const Layout& l = layouts[li];
    const formats::PacketLayout outputs{{l.color, l.depth, l.position}};
    const bool normalized = l.position.storage != Storage::F32 && l.position.normalized;
    for (DepthTest test : {DepthTest::Off, DepthTest::Less, DepthTest::LessEqual, DepthTest::Always}) {
      for (int round = 0; round < 12; ++round) {
        SCOPED_TRACE(testing::Message() << "layout " << li << " test " << int(test) << " round " << round);
        const uint32_t count = 1 + pick(37);  // also the lanes past the last four
        Batch b(count, 0, 3);
        if (pick(4) != 0) {  // else no live flags: every lane live
          b.live.resize(count);
          for (auto& v : b.live) v = pick(5) != 0;
        }
        for (auto& v : b.killed) v = pick(8) == 0;
        for (uint32_t lane = 0; lane < count; ++lane) {
          for (uint32_t c = 0; c < 4; ++c) b.out(0, c, lane) = pick(10) == 0 ? -0.25f + 1.5f * unit() : unit();
          b.out(1, 0, lane) = float(pick(5)) * 0.25f;  // ties between lanes on one pixel
          for (uint32_t c = 0; c < 2; ++c) {
            const uint32_t size = c == 0 ? w : h;
            const uint32_t kind = pick(10);
            float v = normalized ? (float(pick(size)) + 0.5f) / float(size) : float(pick(size));
            if (kind == 0) v = nan;
            else if (kind == 1) v = -0.0f;
            else if (kind == 2) v = -1.0f;
            else if (kind == 3) v = float(size + pick(300));  // past the edge, past u8's codes
            else if (kind == 4) v += 0.5f;                     // ties of the rounding
            else if (kind == 5) v = unit() * float(size);
            b.out(2, c, lane) = v;
          }
          b.out(2, 2, lane) = 7.0f;
          const float x = b.out(2, 0, lane), y = b.out(2, 1, lane);
          fast_lanes += !normalized && x >= 0 && y >= 0 && x < w && y < h && x == std::floor(x) && y == std::floor(y);
        }
        lanes_seen += count;
        Framebuffer start(w, h, true);
        for (uint32_t y = 0; y < h; ++y)
          for (uint32_t x = 0; x < w; ++x) {
            for (uint32_t c = 0; c < 4; ++c) start.color_at(x, y)[c] = unit();
            *start.depth_at(x, y) = float(pick(5)) * 0.25f;
          }
        Framebuffer expected = start, untraced = start, traced = start;
        std::vector<ModelLane> fates;
        const uint64_t n = model_composite(outputs, b, expected, test, fates);
        const Compositor compositor(outputs);
        EXPECT_EQ(compositor.composite(b, untraced, test), n);
        std::vector<ModelLane> observed;
        EXPECT_EQ(compositor.composite(b, traced, test,
                                       [&](uint32_t lane, const Compositor::LaneOutcome& o) {
                                         observed.push_back({o.fate, lane});
                                       }),
                  n);
        EXPECT_TRUE(smash_test::same_bits(untraced.color(), expected.color()));
        EXPECT_TRUE(smash_test::same_bits(untraced.depth(), expected.depth()));
        EXPECT_TRUE(smash_test::same_bits(traced.color(), expected.color()));
        EXPECT_TRUE(smash_test::same_bits(traced.depth(), expected.depth()));
        ASSERT_EQ(observed.size(), fates.size());
        for (size_t i = 0; i < fates.size(); ++i) {
          EXPECT_EQ(observed[i].lane, fates[i].lane);
          EXPECT_EQ(int(observed[i].fate), int(fates[i].fate)) << "lane " << fates[i].lane;
        }
      }
    }
  }
  // The batches reach the shortcut and its every alternative.
  EXPECT_GT(fast_lanes, lanes_seen / 6);
  EXPECT_LT(fast_lanes, lanes_seen * 3 / 4);
}
