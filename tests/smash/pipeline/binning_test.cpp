// Binning (pipeline/binning.h): a triangle goes to the tiles that hold a
// pixel of its box (Rasterizer::bounds; tests/smash_raster, RasterBounds,
// shows the boxes give each tile exactly its quads); each tile keeps the
// order of addition.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "pipeline/binning.h"
#include "pipeline/thread_pool.h"

using smash::PixelBox;
using smash::detail::Bins;
using smash::detail::TileGrid;

namespace {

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
  Bins b(TileGrid{250, 128, 64});  // 4 x 2 tiles, the last column 58 pixels wide
  b.add(0, PixelBox{10, 10, 40, 50});    // inside tile 0
  b.add(1, PixelBox{70, 30, 140, 100});  // tiles 1, 2, 5, 6
  b.add(2, PixelBox{63, 70, 64, 90});    // a pixel either side of the edge of tiles 4 and 5
  b.add(3, PixelBox{249, 127, 249, 127});  // the last pixel
  b.add(4, PixelBox{0, 63, 0, 63});      // one pixel, tile 0's last row
  EXPECT_EQ(bin(b, 0), (std::vector<uint32_t>{0, 4}));
  EXPECT_EQ(bin(b, 1), (std::vector<uint32_t>{1}));
  EXPECT_EQ(bin(b, 2), (std::vector<uint32_t>{1}));
  EXPECT_EQ(bin(b, 3), (std::vector<uint32_t>{}));
  EXPECT_EQ(bin(b, 4), (std::vector<uint32_t>{2}));
  EXPECT_EQ(bin(b, 5), (std::vector<uint32_t>{1, 2}));
  EXPECT_EQ(bin(b, 6), (std::vector<uint32_t>{1}));
  EXPECT_EQ(bin(b, 7), (std::vector<uint32_t>{3}));
  b.reset(TileGrid{250, 128, 64});  // empties every tile
  for (uint32_t t = 0; t < 8; ++t) EXPECT_TRUE(bin(b, t).empty()) << "tile " << t;
}

// Ranges of triangles binned in parallel, each into its own Bins, and
// gathered per tile in range order give every tile the triangles one Bins
// adding them all in order holds: in draw order (increasing numbers).
TEST(Binning, RangesBinnedInParallelGatherInDrawOrder) {
  const TileGrid grid{256, 128, 64};  // 4 x 2 tiles
  const uint32_t count = 300;
  std::vector<PixelBox> boxes(count);
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t x = (i * 37) % 256, y = (i * 53) % 128, r = 4 + (i * 11) % 40;  // many cross a tile edge
    boxes[i] = {x, y, std::min(x + r, 255u), std::min(y + r, 127u)};
  }
  Bins whole(grid);
  for (uint32_t i = 0; i < count; ++i) whole.add(i, boxes[i]);
  smash::detail::ThreadPool pool(3);
  for (uint32_t range : {1u, 7u, 64u, count}) {
    SCOPED_TRACE("ranges of " + std::to_string(range));
    const uint32_t ranges = (count + range - 1) / range;
    std::vector<Bins> parts(ranges, Bins(grid));
    pool.parallel_for(ranges, [&](uint32_t r, uint32_t) {
      for (uint32_t i = r * range; i < std::min(count, (r + 1) * range); ++i) parts[r].add(i, boxes[i]);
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
