// The rasterizer's interface: batches, configuration errors, statistics,
// batching invariance.
#include <algorithm>
#include <array>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include "raster_test_util.h"

namespace raster_test {
namespace {

TEST(RasterBatch, ResetSizesTheArrays) {
  FragmentBatch b;
  b.reset(3, 64);
  EXPECT_EQ(b.varyings, 3u);
  EXPECT_EQ(b.capacity, 64u);
  EXPECT_EQ(b.count, 0u);
  EXPECT_EQ(b.values.size(), 3u * 4 * 64);
  EXPECT_EQ(b.depth.size(), 64u);
  EXPECT_EQ(b.x.size(), 64u);
  EXPECT_EQ(b.y.size(), 64u);
  EXPECT_EQ(b.live.size(), 64u);
  b.value(2, 3, 63) = 5.f;
  EXPECT_EQ(b.values[(2 * 4 + 3) * 64 + 63], 5.f);
  b.count = 8;
  b.reset(0, 6);  // rounded up to a multiple of 4
  EXPECT_EQ(b.capacity, 8u);
  EXPECT_EQ(b.count, 0u);
  EXPECT_TRUE(b.values.empty());
}

TEST(RasterConfigErrors, BadBatchSizeOrFramebuffer) {
  RasterConfig c;
  c.width = c.height = 16;
  EXPECT_THROW(Rasterizer(c, 1, 0, nullptr), std::invalid_argument);
  EXPECT_THROW(Rasterizer(c, 1, 6, nullptr), std::invalid_argument);
  c.width = 20000;
  EXPECT_THROW(Rasterizer(c, 1, 64, nullptr), std::invalid_argument);
  c.width = 16;
  Rasterizer r(c, 1, 64, nullptr);  // no sink: fragments are dropped
  const Vertex ok = clip_vertex(0, 0, 0, 1, {0, 0, 0, 0});
  const Vertex shorter(4, 0.f);
  EXPECT_THROW(r.triangle(ok, ok, shorter), std::invalid_argument);
  r.triangle(clip_vertex(-1, -1, 0, 1, {0, 0, 0, 0}), clip_vertex(1, -1, 0, 1, {0, 0, 0, 0}),
             clip_vertex(0, 1, 0, 1, {0, 0, 0, 0}));
  r.flush();
  EXPECT_GT(r.stats().fragments_live, 0u);
}

TEST(RasterConfigErrors, EmptyFramebufferDrawsNothing) {
  Output o = render(0, 0, 0, {{clip_vertex(-1, -1, 0, 1), clip_vertex(1, -1, 0, 1), clip_vertex(0, 1, 0, 1)}});
  EXPECT_TRUE(o.frags.empty());
  EXPECT_EQ(o.stats.triangles_culled, 1u);
}

TEST(RasterStatsTest, CountsAddUp) {
  constexpr uint32_t W = 32, H = 32;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Tri> tris = {
      {win_vertex(W, H, 2, 2), win_vertex(W, H, 30, 3), win_vertex(W, H, 5, 29)},        // drawn (clockwise)
      {win_vertex(W, H, 2, 2), win_vertex(W, H, 5, 29), win_vertex(W, H, 30, 3)},        // back-culled? (ccw = front)
      {clip_vertex(nan, 0, 0, 1), clip_vertex(1, 0, 0, 1), clip_vertex(0, 1, 0, 1)},     // non-finite
      {clip_vertex(0, 0, 0, -1), clip_vertex(1, 0, 0, -1), clip_vertex(0, 1, 0, -1)},    // behind
      {clip_vertex(-0.5, 0, 0, 1), clip_vertex(0.5, 0, 0, 1), clip_vertex(0, 0.5, 0, -1)},  // clipped
  };
  Output o = render(W, H, 0, tris, CullMode::Back);
  EXPECT_EQ(o.bad_lanes, 0u);
  EXPECT_EQ(o.stats.triangles_in, 5u);
  EXPECT_EQ(o.stats.triangles_culled, 3u);  // the clockwise one, NaN, behind
  EXPECT_EQ(o.stats.triangles_drawn, 2u);
  EXPECT_EQ(o.stats.triangles_clipped, 1u);
  EXPECT_EQ(o.stats.quads * 4, o.frags.size());
}

// Random triangles (some clipped, with perspective) rendered with different
// batch sizes give the same fragments in the same order, bit for bit; each
// triangle alone gives the same fragments as in the stream.
TEST(RasterBatching, SameFragmentsWhateverTheBatchSize) {
  constexpr uint32_t W = 50, H = 38;
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), w(0.2, 3.0), val(-10, 10);
  std::vector<Tri> tris;
  for (int i = 0; i < 120; ++i) {
    Tri t;
    for (auto& v : t) {
      const double ww = i % 10 == 0 ? w(rng) - 1.0 : w(rng);
      v = clip_vertex(pos(rng) * ww, pos(rng) * ww, pos(rng) * ww * 0.5, ww,
                      {float(val(rng)), float(val(rng)), float(val(rng)), float(val(rng)), float(val(rng)),
                       float(val(rng)), float(val(rng)), float(val(rng))});
    }
    tris.push_back(t);
  }
  auto same = [](const std::vector<Frag>& a, const std::vector<Frag>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].live != b[i].live) return false;
      if (std::memcmp(&a[i].depth, &b[i].depth, sizeof(float)) != 0) return false;
      if (a[i].values.size() != b[i].values.size() ||
          std::memcmp(a[i].values.data(), b[i].values.data(), a[i].values.size() * sizeof(float)) != 0)
        return false;
    }
    return true;
  };
  Output base = render(W, H, 2, tris, CullMode::None, 4);
  EXPECT_EQ(base.bad_lanes, 0u);
  EXPECT_GT(base.stats.fragments_live, 1000u);
  EXPECT_GT(base.stats.triangles_clipped, 5u);
  for (uint32_t lanes : {64u, 1024u, 12u}) {
    Output o = render(W, H, 2, tris, CullMode::None, lanes);
    EXPECT_EQ(o.bad_lanes, 0u);
    EXPECT_TRUE(same(base.frags, o.frags)) << lanes;
    EXPECT_EQ(o.stats.quads, base.stats.quads);
  }
  // One at a time, concatenated.
  std::vector<Frag> cat;
  for (const Tri& t : tris) {
    Output o = render(W, H, 2, {t}, CullMode::None, 1024);
    cat.insert(cat.end(), o.frags.begin(), o.frags.end());
  }
  EXPECT_TRUE(same(base.frags, cat));
}

// Row bands: each band emits exactly the quads of the unbanded rasterizer
// whose row lies in its stripes, bit for bit and in the same order, so the
// bands together cover every pixel once. Stripes of 2 rows, of 16, and of
// more rows than the framebuffer (all in band 0).
TEST(RasterBands, EachBandEmitsItsStripesOfTheUnbandedFragments) {
  constexpr uint32_t W = 61, H = 47;  // odd: the last quad row is clamped
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), w(0.2, 3.0), val(-10, 10);
  std::vector<Tri> tris;
  for (int i = 0; i < 80; ++i) {
    Tri t;
    for (auto& v : t) {
      const double ww = w(rng);
      v = clip_vertex(pos(rng) * ww, pos(rng) * ww, pos(rng) * ww * 0.5, ww, {float(val(rng)), float(val(rng)), float(val(rng)), float(val(rng))});
    }
    tris.push_back(t);
  }
  const Output base = render(W, H, 1, tris);
  ASSERT_EQ(base.bad_lanes, 0u);
  ASSERT_GT(base.stats.quads, 500u);
  for (uint32_t rows : {2u, 16u, 64u}) {
    for (uint32_t count : {2u, 3u}) {
      uint64_t quads = 0;
      for (uint32_t band = 0; band < count; ++band) {
        SCOPED_TRACE("rows " + std::to_string(rows) + ", band " + std::to_string(band) + " of " + std::to_string(count));
        RasterConfig bc;
        bc.band_rows = rows;
        bc.band_count = count;
        bc.band_index = band;
        const Output o = render(W, H, 1, tris, CullMode::None, 64, bc);
        EXPECT_EQ(o.bad_lanes, 0u);
        std::vector<Frag> expected;
        for (size_t q = 0; q + 4 <= base.frags.size(); q += 4)
          if ((base.frags[q].y / rows) % count == band)  // a quad's first lane holds its row
            expected.insert(expected.end(), base.frags.begin() + q, base.frags.begin() + q + 4);
        EXPECT_TRUE(o.frags == expected) << o.frags.size() << " fragments against " << expected.size();
        EXPECT_EQ(o.stats.triangles_in, base.stats.triangles_in);
        EXPECT_EQ(o.stats.triangles_drawn, base.stats.triangles_drawn);
        quads += o.stats.quads;
      }
      EXPECT_EQ(quads, base.stats.quads);
    }
  }
}

// The scissor of tile (tx, ty) of a grid of size x size pixel tiles.
RasterConfig tile_scissor(uint32_t tx, uint32_t ty, uint32_t size) {
  RasterConfig sc;
  sc.scissor_x0 = tx * size;
  sc.scissor_y0 = ty * size;
  sc.scissor_x1 = (tx + 1) * size;
  sc.scissor_y1 = (ty + 1) * size;
  return sc;
}

// The quads of `frags` (four lanes each, in order) that lie in that tile:
// a quad's first lane holds its corner.
std::vector<Frag> quads_in_tile(const std::vector<Frag>& frags, uint32_t tx, uint32_t ty, uint32_t size) {
  std::vector<Frag> in;
  for (size_t q = 0; q + 4 <= frags.size(); q += 4)
    if (frags[q].x / size == tx && frags[q].y / size == ty) in.insert(in.end(), frags.begin() + q, frags.begin() + q + 4);
  return in;
}

// Scissors (tiles): each tile emits exactly the quads of the unscissored
// rasterizer that lie in it, bit for bit and in the same order, so tiles
// cover every pixel once; an empty scissor emits nothing and still counts
// every triangle as the unscissored one does.
TEST(RasterScissor, EachTileEmitsItsQuadsOfTheUnscissoredFragments) {
  constexpr uint32_t W = 61, H = 47;  // odd: the last tiles reach past the edge
  std::mt19937 rng(78);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), w(0.2, 3.0), val(-10, 10);
  std::vector<Tri> tris;
  for (int i = 0; i < 80; ++i) {
    Tri t;
    for (auto& v : t) {
      const double ww = i % 11 == 0 ? w(rng) - 1.0 : w(rng);  // some behind the eye
      v = clip_vertex(pos(rng) * ww, pos(rng) * ww, pos(rng) * ww * 0.5, ww, {float(val(rng)), float(val(rng)), float(val(rng)), float(val(rng))});
    }
    tris.push_back(t);
  }
  const Output base = render(W, H, 1, tris);
  ASSERT_EQ(base.bad_lanes, 0u);
  ASSERT_GT(base.stats.quads, 500u);
  for (uint32_t size : {2u, 16u, 64u}) {
    uint64_t quads = 0;
    for (uint32_t ty = 0; ty * size < H; ++ty)
      for (uint32_t tx = 0; tx * size < W; ++tx) {
        SCOPED_TRACE("tiles of " + std::to_string(size) + ", tile " + std::to_string(tx) + "," + std::to_string(ty));
        const Output o = render(W, H, 1, tris, CullMode::None, 64, tile_scissor(tx, ty, size));
        EXPECT_EQ(o.bad_lanes, 0u);
        const std::vector<Frag> expected = quads_in_tile(base.frags, tx, ty, size);
        EXPECT_TRUE(o.frags == expected) << o.frags.size() << " fragments against " << expected.size();
        EXPECT_EQ(o.stats.triangles_drawn, base.stats.triangles_drawn);
        quads += o.stats.quads;
      }
    EXPECT_EQ(quads, base.stats.quads) << "tiles of " << size;
  }
  RasterConfig empty;
  empty.scissor_x1 = empty.scissor_y1 = 0;
  const Output none = render(W, H, 1, tris, CullMode::Back, 64, empty);
  const Output all = render(W, H, 1, tris, CullMode::Back);
  EXPECT_TRUE(none.frags.empty());
  EXPECT_EQ(none.stats.triangles_in, all.stats.triangles_in);
  EXPECT_EQ(none.stats.triangles_culled, all.stats.triangles_culled);
  EXPECT_EQ(none.stats.triangles_clipped, all.stats.triangles_clipped);
  EXPECT_EQ(none.stats.triangles_drawn, all.stats.triangles_drawn);
  EXPECT_GT(all.stats.triangles_culled, 0u);
}

// Without whole quads (a fragment program that takes no derivatives) only
// the covered pixels are emitted: exactly the live lanes of the whole-quad
// rasterizer, bit for bit and in the same order, with the same statistics,
// in batches of at most the capacity that leave no room for another quad.
TEST(RasterNoQuads, EmitsTheLiveLanesOfTheWholeQuadRasterizer) {
  constexpr uint32_t W = 53, H = 41;
  std::mt19937 rng(991);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), w(0.2, 3.0), val(-10, 10);
  std::vector<Tri> tris;
  for (int i = 0; i < 90; ++i) {
    Tri t;
    for (auto& v : t) {
      const double ww = i % 9 == 0 ? w(rng) - 1.0 : w(rng);
      v = clip_vertex(pos(rng) * ww, pos(rng) * ww, pos(rng) * ww * 0.5, ww, {float(val(rng)), float(val(rng)), float(val(rng)), float(val(rng))});
    }
    tris.push_back(t);
  }
  const Output base = render(W, H, 1, tris);
  ASSERT_EQ(base.bad_lanes, 0u);
  std::vector<Frag> expected;
  for (const Frag& f : base.frags)
    if (f.live) expected.push_back(f);
  ASSERT_GT(expected.size(), 1000u);
  ASSERT_LT(expected.size(), base.frags.size());  // there were helpers to leave out
  for (uint32_t lanes : {64u, 12u}) {
    SCOPED_TRACE("batch of " + std::to_string(lanes));
    RasterConfig config;
    config.width = W;
    config.height = H;
    config.whole_quads = false;
    std::vector<Frag> got;
    std::vector<uint32_t> counts;
    uint32_t capacity = 0;
    Rasterizer r(config, 1, lanes, [&](const FragmentBatch& b) {
      capacity = b.capacity;
      counts.push_back(b.count);
      for (uint32_t l = 0; l < b.count; ++l) {
        Frag f;
        f.x = b.x[l];
        f.y = b.y[l];
        f.live = b.live[l];
        f.depth = b.depth[l];
        for (uint32_t k = 0; k < 4; ++k) f.values.push_back(b.values[size_t(k) * b.capacity + l]);
        got.push_back(std::move(f));
      }
    });
    for (const Tri& t : tris) r.triangle(t[0], t[1], t[2]);
    r.flush();
    EXPECT_TRUE(got == expected) << got.size() << " fragments against " << expected.size();
    for (size_t i = 0; i < counts.size(); ++i) {
      EXPECT_LE(counts[i], capacity) << i;
      if (i + 1 < counts.size()) {
        EXPECT_GT(counts[i] + 4, capacity) << i;
      }
    }
    EXPECT_EQ(r.stats().quads, base.stats.quads);
    EXPECT_EQ(r.stats().fragments_live, base.stats.fragments_live);
    EXPECT_EQ(r.stats().triangles_drawn, base.stats.triangles_drawn);
  }
}

TEST(RasterConfigErrors, BadBands) {
  RasterConfig c;
  c.width = c.height = 16;
  for (auto [rows, count, index] : {std::array<uint32_t, 3>{0, 1, 0}, {3, 2, 0}, {16, 0, 0}, {16, 2, 2}}) {
    c.band_rows = rows;
    c.band_count = count;
    c.band_index = index;
    EXPECT_THROW(Rasterizer(c, 1, 64, nullptr), std::invalid_argument) << rows << " " << count << " " << index;
  }
}

// Coverage per block: a large right triangle has blocks outside its
// hypotenuse, blocks across it and blocks wholly inside, and covers exactly
// the pixel centres inside it (px + py <= 62: the centres' px + py + 1 is
// never the hypotenuse's 63.95), each once, with no lane test in the full
// blocks.
TEST(RasterBlocks, EmptyPartialAndFullBlocksCoverTheSamePixels) {
  constexpr uint32_t S = 64;
  const Tri t = {win_vertex(S, S, 0.25, 0.25), win_vertex(S, S, 0.25, 63.7), win_vertex(S, S, 63.7, 0.25)};
  const Output o = render(S, S, 0, {t});
  ASSERT_EQ(o.bad_lanes, 0u);
  EXPECT_GT(o.stats.blocks_empty, 0u);
  EXPECT_GT(o.stats.blocks_partial, 0u);
  EXPECT_GT(o.stats.blocks_full, 0u);
  // Every quad of the triangle's box visited: rows of 32 quads, 8 blocks.
  EXPECT_EQ(o.stats.blocks_empty + o.stats.blocks_partial + o.stats.blocks_full, 32u * 8u);
  const std::vector<int> live = live_counts(o);
  for (uint32_t py = 0; py < S; ++py)
    for (uint32_t px = 0; px < S; ++px) ASSERT_EQ(live[py * S + px], px + py <= 62 ? 1 : 0) << px << "," << py;
}

TEST(RasterConfigErrors, OddScissorEdges) {
  RasterConfig c;
  c.width = c.height = 16;
  for (auto [x0, y0, x1, y1] : {std::array<uint32_t, 4>{1, 0, 8, 8}, {0, 3, 8, 8}, {0, 0, 7, 8}, {0, 0, 8, 9}}) {
    c.scissor_x0 = x0;
    c.scissor_y0 = y0;
    c.scissor_x1 = x1;
    c.scissor_y1 = y1;
    EXPECT_THROW(Rasterizer(c, 1, 64, nullptr), std::invalid_argument) << x0 << " " << y0 << " " << x1 << " " << y1;
  }
}

// Rasterizer::bounds, the tiled draw's binning: it classifies a triangle as
// triangle() does (the same triangle counts) and every quad triangle()
// emits for it lies at a pixel of its box (none without a box); tiles given
// only the triangles whose box holds one of their pixels emit exactly their
// quads of the unscissored rasterizer, bit for bit and in order. Small
// triangles (a few pixels, as a tessellated sphere's), ones spanning tiles,
// clipped ones, degenerate ones (two vertices equal, collinear), back
// faces, one not finite.
TEST(RasterBounds, TilesGivenTheTrianglesOfTheirBoxesEmitTheirQuads) {
  constexpr uint32_t W = 61, H = 47;  // odd: the last tiles reach past the edge
  std::mt19937 rng(79);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), w(0.2, 3.0), val(-10, 10), win(-4.0, 65.0), size(0.3, 6.0);
  std::vector<Tri> tris;
  for (int i = 0; i < 120; ++i) {
    Tri t;
    if (i % 2 == 0) {  // small, in window coordinates
      const double cx = win(rng), cy = win(rng);
      for (auto& v : t) v = win_vertex(W, H, cx + size(rng), cy + size(rng), {float(val(rng)), 0, 0, 1});
    } else {
      for (auto& v : t) {
        const double ww = i % 7 == 0 ? w(rng) - 1.0 : w(rng);  // some behind the eye
        v = clip_vertex(pos(rng) * ww, pos(rng) * ww, pos(rng) * ww * 0.5, ww, {float(val(rng)), 0, 0, 1});
      }
    }
    tris.push_back(t);
  }
  const std::vector<float> one = {1, 0, 0, 1};  // the varying
  tris.push_back({win_vertex(W, H, 3, 3, one), win_vertex(W, H, 3, 3, one), win_vertex(W, H, 20, 9, one)});  // two equal
  tris.push_back({win_vertex(W, H, 3, 3, one), win_vertex(W, H, 10, 6, one), win_vertex(W, H, 17, 9, one)});  // collinear
  tris.push_back({clip_vertex(std::nan(""), 0, 0, 1, one), clip_vertex(1, 0, 0, 1, one), clip_vertex(0, 1, 0, 1, one)});
  const Output base = render(W, H, 1, tris, CullMode::Back);
  ASSERT_EQ(base.bad_lanes, 0u);
  ASSERT_GT(base.stats.quads, 300u);
  ASSERT_GT(base.stats.triangles_clipped, 3u);

  RasterConfig config;
  config.width = W;
  config.height = H;
  config.cull = CullMode::Back;
  Rasterizer classify(config, 1, 4, nullptr);
  std::vector<std::optional<smash::PixelBox>> boxes;
  for (const Tri& t : tris) boxes.push_back(classify.bounds(t[0], t[1], t[2]));
  EXPECT_EQ(classify.stats().triangles_in, base.stats.triangles_in);
  EXPECT_EQ(classify.stats().triangles_culled, base.stats.triangles_culled);
  EXPECT_EQ(classify.stats().triangles_clipped, base.stats.triangles_clipped);
  EXPECT_EQ(classify.stats().triangles_drawn, base.stats.triangles_drawn);
  EXPECT_EQ(classify.stats().quads, 0u);
  EXPECT_FALSE(boxes[tris.size() - 3] || boxes[tris.size() - 2] || boxes[tris.size() - 1]);  // the last three
  size_t spanning = 0;  // triangles whose box spans tiles of 16
  for (size_t i = 0; i < tris.size(); ++i) {
    SCOPED_TRACE("triangle " + std::to_string(i));
    const Output alone = render(W, H, 1, {tris[i]}, CullMode::Back);
    if (!boxes[i]) {
      EXPECT_EQ(alone.stats.quads, 0u);
      continue;
    }
    const smash::PixelBox& b = *boxes[i];
    ASSERT_TRUE(b.x0 <= b.x1 && b.x1 < W && b.y0 <= b.y1 && b.y1 < H);
    spanning += b.x0 / 16 != b.x1 / 16 || b.y0 / 16 != b.y1 / 16;
    for (size_t q = 0; q + 4 <= alone.frags.size(); q += 4) {
      const uint32_t qx = alone.frags[q].x, qy = alone.frags[q].y;  // the quad's top-left pixel
      EXPECT_TRUE(qx + 1 >= b.x0 && qx <= b.x1 && qy + 1 >= b.y0 && qy <= b.y1) << qx << "," << qy;
      for (size_t l = q; l < q + 4; ++l) {
        const Frag& f = alone.frags[l];
        EXPECT_TRUE(!f.live || (f.x >= b.x0 && f.x <= b.x1 && f.y >= b.y0 && f.y <= b.y1)) << f.x << "," << f.y;
      }
    }
  }
  EXPECT_GT(spanning, 10u);

  for (uint32_t tile : {2u, 16u, 64u}) {
    uint64_t quads = 0;
    for (uint32_t ty = 0; ty * tile < H; ++ty)
      for (uint32_t tx = 0; tx * tile < W; ++tx) {
        SCOPED_TRACE("tiles of " + std::to_string(tile) + ", tile " + std::to_string(tx) + "," + std::to_string(ty));
        std::vector<Tri> binned;
        for (size_t i = 0; i < tris.size(); ++i)
          if (boxes[i] && boxes[i]->x0 / tile <= tx && tx <= boxes[i]->x1 / tile && boxes[i]->y0 / tile <= ty &&
              ty <= boxes[i]->y1 / tile)
            binned.push_back(tris[i]);
        const Output o = render(W, H, 1, binned, CullMode::Back, 64, tile_scissor(tx, ty, tile));
        EXPECT_EQ(o.bad_lanes, 0u);
        const std::vector<Frag> expected = quads_in_tile(base.frags, tx, ty, tile);
        EXPECT_TRUE(o.frags == expected) << o.frags.size() << " fragments against " << expected.size();
        quads += o.stats.quads;
      }
    EXPECT_EQ(quads, base.stats.quads) << "tiles of " << tile;
  }
}

}  // namespace
}  // namespace raster_test
