// The framebuffer (smash/framebuffer.h): clear writes every channel of
// every pixel, and rgba8 rounds each clamped channel to the nearest of 256
// codes (floor(v * 255 + 0.5), computed here in double as the reference).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "smash/framebuffer.h"

using smash::Framebuffer;

TEST(Framebuffer, ClearWritesEveryChannelOfEveryPixel) {
  // Sizes below, at and past clear's blocks (4 pixels of colour, 16 of
  // depth) and their remainders; and a framebuffer without depth.
  for (auto [w, h, depth] : {std::tuple{3u, 5u, true}, std::tuple{1u, 1u, true}, std::tuple{7u, 9u, true},
                             std::tuple{4u, 4u, true}, std::tuple{5u, 3u, false}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    Framebuffer fb(w, h, depth);
    fb.clear({0.25f, -1.5f, 2.0f, 0.125f}, 0.75f);
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        EXPECT_EQ(fb.pixel(x, y), (std::array<float, 4>{0.25f, -1.5f, 2.0f, 0.125f}));
        if (depth) {
          EXPECT_EQ(*fb.depth_at(x, y), 0.75f);
        }
      }
    EXPECT_EQ(fb.has_depth(), depth);
  }
}

TEST(Framebuffer, Rgba8RoundsClampedChannelsToTheNearestCode) {
  // Every code's midpoints and their neighbours, and the clamped extremes.
  std::vector<float> values = {-1.0f, -0.0f, 0.0f, 1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (int code = 0; code < 256; ++code) {
    const float mid = float((code + 0.5) / 255.0);
    values.insert(values.end(), {mid, std::nextafter(mid, 0.0f), std::nextafter(mid, 1.0f), float(code / 255.0)});
  }
  while (values.size() % 4) values.push_back(0.5f);
  Framebuffer fb(uint32_t(values.size() / 4), 1, false);
  for (size_t i = 0; i < values.size(); ++i) fb.color_at(uint32_t(i / 4), 0)[i % 4] = values[i];
  const std::vector<uint8_t> rgba = fb.rgba8();
  ASSERT_EQ(rgba.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const float v = values[i];
    const double clamped = std::isnan(v) ? 0.0 : std::fmin(std::fmax(double(v), 0.0), 1.0);
    // The float product and sum the contract names, floored.
    const float scaled = float(clamped) * 255.0f + 0.5f;
    EXPECT_EQ(int(rgba[i]), int(std::floor(double(scaled)))) << "value " << v;
  }
}
