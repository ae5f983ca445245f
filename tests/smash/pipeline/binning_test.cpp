// Binning (pipeline/binning.h): a triangle goes to the tiles its window
// box touches, widened a pixel; one behind the eye or not finite to every
// tile; one off the screen to none; each tile keeps the order of addition.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pipeline/binning.h"
#include "pipeline/thread_pool.h"

using smash::detail::Bins;
using smash::detail::TileGrid;

namespace {

// The clip-space position (x, y, 0, w) of window point (px, py) on a
// framebuffer of w_px x h_px, at clip w.
std::array<float, 4> at(double px, double py, double w_px, double h_px, double w = 1) {
  return {float((px / w_px * 2 - 1) * w), float((1 - py / h_px * 2) * w), 0, float(w)};
}

std::vector<uint32_t> bin(const Bins& b, uint32_t t) {
  std::span<const uint32_t> s = b.tile(t);
  return {s.begin(), s.end()};
}

}  // namespace

TEST(Binning, TheGridCoversTheFramebuffer) {
  const TileGrid g{130, 64, 64};
  EXPECT_EQ(g.columns(), 3u);
  EXPECT_EQ(g.rows(), 1u);
  EXPECT_EQ(g.count(), 3u);
  const TileGrid::Rect r = g.rect(2);
  EXPECT_EQ(r.x0, 128u);
  EXPECT_EQ(r.x1, 192u);  // past the edge: the rasterizer clamps
  EXPECT_EQ(r.y0, 0u);
  EXPECT_EQ(r.y1, 64u);
  EXPECT_THROW(Bins(TileGrid{64, 64, 7}), std::invalid_argument);
}

TEST(Binning, ATriangleGoesToTheTilesItsBoxTouches) {
  Bins b(TileGrid{256, 128, 64});  // 4 x 2 tiles
  // Inside tile 0.
  auto a = at(10, 10, 256, 128, 2), c = at(40, 12, 256, 128, 2), d = at(20, 50, 256, 128, 2);
  b.add(0, a.data(), c.data(), d.data());
  // From tile 1 into tile 6 (x 70..140, y 30..100): tiles 1, 2, 5, 6.
  auto e = at(70, 30, 256, 128), f = at(140, 40, 256, 128), g = at(100, 100, 256, 128);
  b.add(1, e.data(), f.data(), g.data());
  // One pixel from the edge of tile 0 and 1: the margin takes tile 1 too.
  auto h = at(2, 70, 256, 128), i = at(63.5, 70, 256, 128), j = at(30, 90, 256, 128);
  b.add(2, h.data(), i.data(), j.data());
  EXPECT_EQ(bin(b, 0), (std::vector<uint32_t>{0}));
  EXPECT_EQ(bin(b, 1), (std::vector<uint32_t>{1}));
  EXPECT_EQ(bin(b, 2), (std::vector<uint32_t>{1}));
  EXPECT_EQ(bin(b, 3), (std::vector<uint32_t>{}));
  EXPECT_EQ(bin(b, 4), (std::vector<uint32_t>{2}));
  EXPECT_EQ(bin(b, 5), (std::vector<uint32_t>{1, 2}));
  EXPECT_EQ(bin(b, 6), (std::vector<uint32_t>{1}));
  EXPECT_EQ(bin(b, 7), (std::vector<uint32_t>{}));
}

TEST(Binning, UnboundedTrianglesGoEverywhereAndOffscreenOnesNowhere) {
  Bins b(TileGrid{128, 128, 64});
  auto a = at(10, 10, 128, 128), c = at(40, 12, 128, 128);
  auto behind = at(20, 50, 128, 128, -1);  // w < 0: the clipped part may be anywhere
  b.add(0, a.data(), c.data(), behind.data());
  auto nan = a;
  nan[0] = std::numeric_limits<float>::quiet_NaN();
  b.add(1, nan.data(), c.data(), a.data());
  auto o1 = at(-50, 10, 128, 128), o2 = at(-10, 10, 128, 128), o3 = at(-30, 60, 128, 128);  // left of the screen
  b.add(2, o1.data(), o2.data(), o3.data());
  for (uint32_t t = 0; t < 4; ++t) EXPECT_EQ(bin(b, t), (std::vector<uint32_t>{0, 1})) << "tile " << t;
}

// Ranges of triangles binned in parallel, each into its own Bins, and
// gathered per tile in range order give every tile the triangles one Bins
// adding them all in order holds: in draw order (increasing numbers).
TEST(Binning, RangesBinnedInParallelGatherInDrawOrder) {
  const TileGrid grid{256, 128, 64};  // 4 x 2 tiles
  const uint32_t count = 300;
  std::vector<std::array<std::array<float, 4>, 3>> tris(count);
  for (uint32_t i = 0; i < count; ++i) {
    const double cx = (i * 37) % 256, cy = (i * 53) % 128, r = 4 + (i * 11) % 40;  // many cross a tile edge
    tris[i] = {at(cx - r, cy, 256, 128), at(cx + r, cy - r, 256, 128), at(cx, cy + r, 256, 128, 1 + i % 3)};
  }
  Bins whole(grid);
  for (uint32_t i = 0; i < count; ++i) whole.add(i, tris[i][0].data(), tris[i][1].data(), tris[i][2].data());
  smash::detail::ThreadPool pool(3);
  for (uint32_t range : {1u, 7u, 64u, count}) {
    SCOPED_TRACE("ranges of " + std::to_string(range));
    const uint32_t ranges = (count + range - 1) / range;
    std::vector<Bins> parts(ranges, Bins(grid));
    pool.parallel_for(ranges, [&](uint32_t r, uint32_t) {
      for (uint32_t i = r * range; i < std::min(count, (r + 1) * range); ++i)
        parts[r].add(i, tris[i][0].data(), tris[i][1].data(), tris[i][2].data());
    });
    size_t binned = 0;
    std::vector<uint32_t> scratch;
    for (uint32_t t = 0; t < grid.count(); ++t) {
      std::span<const uint32_t> got = smash::detail::gather_tile(parts, t, scratch);
      EXPECT_EQ(std::vector<uint32_t>(got.begin(), got.end()), bin(whole, t)) << "tile " << t;
      EXPECT_TRUE(std::is_sorted(got.begin(), got.end()) && std::adjacent_find(got.begin(), got.end()) == got.end())
          << "tile " << t;
      binned += got.size();
    }
    EXPECT_GT(binned, size_t(count));  // some triangles lie in several tiles
  }
}
