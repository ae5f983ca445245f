// The compositor (pipeline/compositor.h): lanes written in order at the
// pixel their position names, the depth tests, helper, killed and
// off-screen lanes dropped, colours through their storage.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
