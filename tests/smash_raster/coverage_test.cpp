// Coverage: watertightness of fans and split quads, the top-left rule, face
// culling, slivers.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "raster_test_util.h"

namespace raster_test {
namespace {

constexpr uint32_t kW = 64, kH = 64;

// Signed distance (pixels) of point p to the directed line a -> b, positive
// on the left when y points down... computed as a plain cross product
// divided by the length; callers only compare signs consistently.
double line_distance(double ax, double ay, double bx, double by, double px, double py) {
  const double dx = bx - ax, dy = by - ay;
  return (dx * (py - ay) - dy * (px - ax)) / std::hypot(dx, dy);
}

// A fan of n triangles around (cx, cy) with its rim on a circle, in a
// framebuffer of kW x kH (or w x h); checks that every pixel clearly inside
// the rim polygon is covered exactly once, every pixel clearly outside
// never, no pixel twice, and that more than min_inside pixels are inside.
void check_fan(double cx, double cy, double radius, int n, double phase, uint32_t w = kW, uint32_t h = kH,
               int min_inside = 1500) {
  std::vector<std::array<double, 2>> rim;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2 * std::numbers::pi * k / n;
    // Through float, as the vertices will be.
    rim.push_back({double(float(cx + radius * std::cos(a))), double(float(cy + radius * std::sin(a)))});
  }
  std::vector<Tri> tris;
  for (int k = 0; k < n; ++k) {
    const auto& p = rim[k];
    const auto& q = rim[(k + 1) % n];
    tris.push_back({win_vertex(w, h, cx, cy), win_vertex(w, h, p[0], p[1]), win_vertex(w, h, q[0], q[1])});
  }
  Output o = render(w, h, 0, tris);
  EXPECT_EQ(o.bad_lanes, 0u);
  EXPECT_EQ(o.stats.triangles_in, uint64_t(n));
  EXPECT_EQ(o.stats.triangles_drawn + o.stats.triangles_culled, uint64_t(n));
  std::vector<int> counts = live_counts(o);
  int wrong = 0, inside = 0;
  for (uint32_t py = 0; py < h; ++py)
    for (uint32_t px = 0; px < w; ++px) {
      const double x = px + 0.5, y = py + 0.5;
      // The rim runs clockwise on screen (angle grows with y down), so the
      // inside is where every edge distance is positive.
      double dmin = 1e30;
      for (int k = 0; k < n; ++k) {
        const auto& p = rim[k];
        const auto& q = rim[(k + 1) % n];
        dmin = std::min(dmin, line_distance(p[0], p[1], q[0], q[1], x, y));
      }
      const int c = counts[py * w + px];
      const int expect = dmin > 0.01 ? 1 : dmin < -0.01 ? 0 : -1;
      inside += expect == 1;
      if (c > 1 || (expect >= 0 && c != expect)) {
        if (++wrong <= 5) ADD_FAILURE() << "fan pixel (" << px << ", " << py << "): " << c << ", expected " << expect;
      }
    }
  EXPECT_EQ(wrong, 0) << "fan of " << n << " around (" << cx << ", " << cy << ")";
  EXPECT_GT(inside, min_inside);
}

TEST(RasterCoverage, FanOf64AroundAPoint) { check_fan(31.3, 29.7, 25.0, 64, 0.1); }
TEST(RasterCoverage, FanOf1000AroundAPoint) { check_fan(31.3, 29.7, 25.0, 1000, 0.0); }
// Around the last pixel of an odd framebuffer, the rim far past its right
// and bottom edges: the quads of the last column and row hang over the
// edge, and their lanes outside it must never be live (render counts any
// as a bad lane), in partly covered blocks (a test per lane) as in full ones.
TEST(RasterCoverage, FanOverTheLastColumnAndRowOfAnOddFramebuffer) {
  check_fan(60.6, 44.4, 9.0, 48, 0.2, 61, 45, 60);
  check_fan(58.2, 43.9, 30.0, 7, 0.1, 61, 45, 400);
}
// The centre on a pixel centre; with phase 0 the spokes at 0 and 180 degrees
// run exactly through pixel centres.
TEST(RasterCoverage, FanAroundAPixelCentre) {
  check_fan(32.5, 32.5, 25.0, 64, 0.0);
  check_fan(32.5, 32.5, 25.0, 1000, 0.0);
}

// Coverage of the rectangle [x0, x1] x [y0, y1] (edges off pixel centres):
// every pixel inside exactly once, nothing outside.
void check_rect(const std::vector<Tri>& tris, double x0, double y0, double x1, double y1, const char* what) {
  Output o = render(kW, kH, 0, tris);
  EXPECT_EQ(o.bad_lanes, 0u) << what;
  std::vector<int> counts = live_counts(o);
  int wrong = 0;
  for (uint32_t py = 0; py < kH; ++py)
    for (uint32_t px = 0; px < kW; ++px) {
      const double x = px + 0.5, y = py + 0.5;
      const int expect = x > x0 && x < x1 && y > y0 && y < y1 ? 1 : 0;
      const int c = counts[py * kW + px];
      if (c != expect && ++wrong <= 5)
        ADD_FAILURE() << what << ": pixel (" << px << ", " << py << "): " << c << ", expected " << expect;
    }
  EXPECT_EQ(wrong, 0) << what;
}

constexpr double kX0 = 10.25, kY0 = 8.375, kX1 = 50.75, kY1 = 40.125;

TEST(RasterCoverage, QuadSplitByEitherDiagonal) {
  auto v = [](double x, double y) { return win_vertex(kW, kH, x, y); };
  check_rect({{v(kX0, kY0), v(kX1, kY0), v(kX1, kY1)}, {v(kX0, kY0), v(kX1, kY1), v(kX0, kY1)}}, kX0, kY0, kX1, kY1,
             "diagonal 1");
  check_rect({{v(kX1, kY0), v(kX1, kY1), v(kX0, kY1)}, {v(kX1, kY0), v(kX0, kY1), v(kX0, kY0)}}, kX0, kY0, kX1, kY1,
             "diagonal 2");
  // Mixed windings.
  check_rect({{v(kX0, kY0), v(kX1, kY1), v(kX1, kY0)}, {v(kX0, kY0), v(kX1, kY1), v(kX0, kY1)}}, kX0, kY0, kX1, kY1,
             "mixed windings");
}

TEST(RasterCoverage, QuadSplitIntoAGrid) {
  for (int n : {3, 7, 16}) {
    // Grid points through float (not on the sub-pixel grid); every triangle
    // uses the same floats for a shared vertex.
    std::vector<Vertex> pts;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        pts.push_back(win_vertex(kW, kH, kX0 + (kX1 - kX0) * i / n, kY0 + (kY1 - kY0) * j / n));
    auto at = [&](int i, int j) { return pts[size_t(j) * (n + 1) + i]; };
    std::vector<Tri> tris;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if ((i + j) % 2 == 0) {
          tris.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          tris.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        } else {
          tris.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
          tris.push_back({at(i + 1, j + 1), at(i, j + 1), at(i + 1, j)});  // other winding
        }
      }
    check_rect(tris, kX0, kY0, kX1, kY1, ("grid " + std::to_string(n)).c_str());
  }
}

// A random triangulation: a fan from a random interior vertex to the
// corners, then random points inserted (each splits the triangle that
// strictly contains it into three, or a boundary triangle's edge into two).
// All points are on the sub-pixel grid, and containment is decided in exact
// integer arithmetic, so it is a valid triangulation after snapping too.
TEST(RasterCoverage, QuadRandomTriangulation) {
  std::mt19937 rng(12345);
  constexpr int64_t S = 256;
  const int64_t X0 = int64_t(kX0 * S), Y0 = int64_t(kY0 * S), X1 = int64_t(kX1 * S), Y1 = int64_t(kY1 * S);
  auto cross = [](const std::array<int64_t, 2>& a, const std::array<int64_t, 2>& b, const std::array<int64_t, 2>& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  };
  for (int trial = 0; trial < 4; ++trial) {
    std::uniform_int_distribution<int64_t> rx(X0 + 1, X1 - 1), ry(Y0 + 1, Y1 - 1);
    std::vector<std::array<int64_t, 2>> pts = {{X0, Y0}, {X1, Y0}, {X1, Y1}, {X0, Y1}, {rx(rng), ry(rng)}};
    std::vector<std::array<uint32_t, 3>> tris = {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}};
    for (int k = 0; k < 150; ++k) {
      std::array<int64_t, 2> p;
      const bool boundary = k % 5 == 0;
      if (boundary) {
        switch (rng() % 4) {
          case 0: p = {rx(rng), Y0}; break;
          case 1: p = {rx(rng), Y1}; break;
          case 2: p = {X0, ry(rng)}; break;
          default: p = {X1, ry(rng)}; break;
        }
      } else {
        p = {rx(rng), ry(rng)};
      }
      bool placed = false;
      for (size_t t = 0; t < tris.size() && !placed; ++t) {
        const auto tri = tris[t];
        int64_t c[3];
        for (int e = 0; e < 3; ++e) c[e] = cross(pts[tri[e]], pts[tri[(e + 1) % 3]], p);
        const int64_t area = cross(pts[tri[0]], pts[tri[1]], pts[tri[2]]);
        const int sign = area > 0 ? 1 : -1;
        int zero = -1, positive = 0;
        for (int e = 0; e < 3; ++e) {
          if (c[e] * sign > 0) ++positive;
          else if (c[e] == 0) zero = e;
        }
        const uint32_t pi = uint32_t(pts.size());
        if (positive == 3 && !boundary) {
          pts.push_back(p);
          tris[t] = {tri[0], tri[1], pi};
          tris.push_back({tri[1], tri[2], pi});
          tris.push_back({tri[2], tri[0], pi});
          placed = true;
        } else if (positive == 2 && zero >= 0 && boundary) {
          // p is strictly inside edge (tri[zero], tri[zero+1]), a boundary edge.
          const uint32_t a = tri[zero], b = tri[(zero + 1) % 3], c2 = tri[(zero + 2) % 3];
          if (pts[a] == p || pts[b] == p) break;
          pts.push_back(p);
          tris[t] = {a, pi, c2};
          tris.push_back({pi, b, c2});
          placed = true;
        }
      }
    }
    std::vector<Tri> out;
    auto v = [&](uint32_t i) { return win_vertex(kW, kH, double(pts[i][0]) / S, double(pts[i][1]) / S); };
    for (const auto& t : tris) out.push_back({v(t[0]), v(t[1]), v(t[2])});
    EXPECT_GT(out.size(), 100u);
    check_rect(out, kX0, kY0, kX1, kY1, "random triangulation");
  }
}

// Set of covered pixels of one triangle, for every vertex order.
std::vector<int> coverage_all_orders(const Tri& t, bool* same) {
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  std::vector<int> first;
  *same = true;
  for (const auto& p : perms) {
    Output o = render(kW, kH, 0, {{t[p[0]], t[p[1]], t[p[2]]}});
    EXPECT_EQ(o.bad_lanes, 0u);
    std::vector<int> c = live_counts(o);
    if (first.empty())
      first = c;
    else if (c != first)
      *same = false;
  }
  return first;
}

TEST(RasterCoverage, TopLeftRuleOnEdgesThroughPixelCentres) {
  auto v = [](double x, double y) { return win_vertex(kW, kH, x, y); };
  // Right angle at the top left: its top (y = 3.5) and left (x = 2.5) edges
  // are owned, the hypotenuse x + y = 10 (through pixel centres) is not.
  bool same = false;
  std::vector<int> a = coverage_all_orders({v(2.5, 3.5), v(6.5, 3.5), v(2.5, 7.5)}, &same);
  EXPECT_TRUE(same);
  // The complement: its bottom (y = 7.5) and right (x = 6.5) edges are not
  // owned, the hypotenuse is (it is a left edge of this triangle).
  std::vector<int> b = coverage_all_orders({v(6.5, 3.5), v(6.5, 7.5), v(2.5, 7.5)}, &same);
  EXPECT_TRUE(same);
  for (uint32_t py = 0; py < kH; ++py)
    for (uint32_t px = 0; px < kW; ++px) {
      const double x = px + 0.5, y = py + 0.5;
      const int ea = x >= 2.5 && y >= 3.5 && x + y < 10 ? 1 : 0;
      const int eb = x < 6.5 && y < 7.5 && x + y >= 10 ? 1 : 0;
      EXPECT_EQ(a[py * kW + px], ea) << px << "," << py;
      EXPECT_EQ(b[py * kW + px], eb) << px << "," << py;
    }
  // Together: the rectangle [2.5, 6.5) x [3.5, 7.5): columns 2..5, rows 3..6.
  int total = 0;
  for (size_t i = 0; i < a.size(); ++i) total += a[i] + b[i];
  EXPECT_EQ(total, 16);

  // A horizontal bottom edge with the interior above, and a vertical right
  // edge with the interior to the left, through centres: not owned.
  std::vector<int> c = coverage_all_orders({v(10.5, 10.5), v(14.5, 14.5), v(10.5, 14.5)}, &same);
  EXPECT_TRUE(same);
  for (uint32_t py = 8; py < 18; ++py)
    for (uint32_t px = 8; px < 18; ++px) {
      const double x = px + 0.5, y = py + 0.5;
      // Left edge x = 10.5 owned, bottom y = 14.5 not, diagonal y = x is a
      // right edge (interior below-left): not owned.
      const int e = x >= 10.5 && y < 14.5 && y > x ? 1 : 0;
      EXPECT_EQ(c[py * kW + px], e) << px << "," << py;
    }
}

TEST(RasterCoverage, SharedEdgesThroughPixelCentresCoverOnce) {
  auto v = [](double x, double y) { return win_vertex(kW, kH, x, y); };
  // A 4x4 grid of squares whose sides all run through pixel centres.
  std::vector<Tri> tris;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const double x0 = 4.5 + 8 * i, y0 = 6.5 + 8 * j, x1 = x0 + 8, y1 = y0 + 8;
      tris.push_back({v(x0, y0), v(x1, y0), v(x1, y1)});
      tris.push_back({v(x0, y1), v(x0, y0), v(x1, y1)});
    }
  Output o = render(kW, kH, 0, tris);
  std::vector<int> counts = live_counts(o);
  for (uint32_t py = 0; py < kH; ++py)
    for (uint32_t px = 0; px < kW; ++px) {
      const double x = px + 0.5, y = py + 0.5;
      const int e = x >= 4.5 && x < 36.5 && y >= 6.5 && y < 38.5 ? 1 : 0;
      ASSERT_EQ(counts[py * kW + px], e) << px << "," << py;
    }
}

TEST(RasterCoverage, CullingBothWindings) {
  auto v = [](double x, double y) { return win_vertex(kW, kH, x, y); };
  // On screen: top-left, bottom-left, top-right is counter-clockwise as the
  // viewer sees it (and in NDC): a front face.
  const Tri ccw = {v(10, 10), v(10, 30), v(30, 10)};
  const Tri cw = {v(10, 10), v(30, 10), v(10, 30)};
  struct Case {
    CullMode mode;
    bool ccw_drawn, cw_drawn;
  } cases[] = {{CullMode::None, true, true}, {CullMode::Back, true, false}, {CullMode::Front, false, true}};
  for (const Case& c : cases) {
    Output a = render(kW, kH, 0, {ccw}, c.mode);
    Output b = render(kW, kH, 0, {cw}, c.mode);
    EXPECT_EQ(a.stats.fragments_live > 0, c.ccw_drawn) << int(c.mode);
    EXPECT_EQ(b.stats.fragments_live > 0, c.cw_drawn) << int(c.mode);
    EXPECT_EQ(a.stats.triangles_culled, c.ccw_drawn ? 0u : 1u);
    EXPECT_EQ(b.stats.triangles_culled, c.cw_drawn ? 0u : 1u);
    EXPECT_EQ(a.stats.triangles_drawn, c.ccw_drawn ? 1u : 0u);
    if (c.ccw_drawn && c.cw_drawn) {
      EXPECT_EQ(live_counts(a), live_counts(b));
    }
  }
  // The same with NDC given directly: (-1,-1), (1,-1), (0,1) is
  // counter-clockwise with y up, OpenGL's front face.
  const Tri gl = {clip_vertex(-1, -1, 0, 1), clip_vertex(1, -1, 0, 1), clip_vertex(0, 1, 0, 1)};
  EXPECT_GT(render(kW, kH, 0, {gl}, CullMode::Back).stats.fragments_live, 0u);
  EXPECT_EQ(render(kW, kH, 0, {gl}, CullMode::Front).stats.fragments_live, 0u);
  // Clip-space w < 0 on all vertices is behind the eye: never drawn, whatever
  // the winding.
  const Tri neg = {clip_vertex(1, 1, 0, -1), clip_vertex(-1, 1, 0, -1), clip_vertex(0, -1, 0, -1)};
  EXPECT_EQ(render(kW, kH, 0, {neg}).stats.fragments_live, 0u);
}

TEST(RasterCoverage, ZeroAreaProducesNothing) {
  auto v = [](double x, double y) { return win_vertex(kW, kH, x, y); };
  std::vector<Tri> tris = {
      {v(10, 10), v(10, 10), v(10, 10)},         // a point
      {v(5.5, 5.5), v(20.5, 5.5), v(40.5, 5.5)},  // a line through centres
      {v(1, 2), v(11, 12), v(21, 22)},           // collinear, diagonal
      // Collinear after snapping: the third point is off the line by less
      // than a sub-pixel step.
      {v(1, 1), v(33, 1.0009765625), v(60, 1.001)},
  };
  Output o = render(kW, kH, 0, tris);
  EXPECT_EQ(o.frags.size(), 0u);
  EXPECT_EQ(o.stats.triangles_culled, 4u);
  EXPECT_EQ(o.stats.triangles_drawn, 0u);
}

TEST(RasterCoverage, SliverNextToItsComplement) {
  auto v = [](double x, double y) { return win_vertex(kW, kH, x, y); };
  // A quad split into a big triangle and a sliver along one side: the pair
  // still covers the quad exactly once.
  const double x0 = 3.3, y0 = 20.1, x1 = 60.7, y1 = 24.9, mid = 20.15;
  check_rect({{v(x0, y0), v(x1, y0), v(x1, mid)},
              {v(x0, y0), v(x1, mid), v(x0, y1)},
              {v(x1, mid), v(x1, y1), v(x0, y1)}},
             x0, y0, x1, y1, "sliver and complement");
  // A sliver alone (about 0.02 pixels thick) against the reference.
  const Tri s = {v(2.1, 9.9), v(61.7, 11.3), v(61.7, 11.33)};
  const int n = check_against_reference(s, kW, kH, 0);
  EXPECT_LE(n, 10);
}

}  // namespace

// Snapping rounds half a sub-pixel step away from zero (SPEC section 12):
// a right edge at 128.5 / 256 of a pixel snaps to 129 / 256, just right of
// the centres of column 0, which are then inside; rounded down to 128 / 256
// the edge would pass through them, and a right edge keeps no centre.
TEST(RasterCoverage, SnappingRoundsHalfASubpixelAwayFromZero) {
  // 2x2 pixels: x_w = x_ndc + 1, y_w = 1 - y_ndc (exact in float).
  const float right = float(-1.0 + 128.5 / 256);
  const Vertex top_left = {-1, 1, 0.5f, 1}, top_right = {right, 1, 0.5f, 1}, bottom_right = {right, -1, 0.5f, 1};
  const Output o = render(2, 2, 0, {{top_left, top_right, bottom_right}});
  EXPECT_EQ(o.bad_lanes, 0u);
  EXPECT_EQ(live_counts(o), (std::vector<int>{1, 0, 1, 0}));
  // The same edge a hair left of 128.5 / 256 snaps to 128 / 256 and keeps neither.
  const float left_of_half = std::nextafter(right, -1.0f);
  const Output o2 = render(2, 2, 0, {{top_left, {left_of_half, 1, 0.5f, 1}, {left_of_half, -1, 0.5f, 1}}});
  EXPECT_EQ(live_counts(o2), (std::vector<int>{0, 0, 0, 0}));
}

}  // namespace raster_test
