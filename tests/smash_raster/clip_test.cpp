// Clipping: the near plane, vertices behind the eye and at w = 0, non-finite
// positions, the guard band (a triangle a million pixels wide). Every case
// is checked pixel by pixel against the ray-plane reference in double
// (raster_test_util.h), which sees the unclipped triangle.
#include <cmath>
#include <limits>
#include <random>

#include "raster_test_util.h"

namespace raster_test {
namespace {

constexpr uint32_t kW = 64, kH = 48;

// Perspective projection (OpenGL, aspect 4:3, near 0.5, far 20) of eye-space
// points, with the eye-space position and a per-vertex tag as varyings.
Vertex eye(double x, double y, double z, std::vector<float> tag) {
  const double f = 1.0 / std::tan(0.5), aspect = double(kW) / kH, n = 0.5, fa = 20.0;
  std::vector<float> v = {float(x), float(y), float(z), 1.f};
  v.insert(v.end(), tag.begin(), tag.end());
  return clip_vertex(f / aspect * x, f * y, (fa + n) / (n - fa) * z + 2 * fa * n / (n - fa), -z, std::move(v));
}

TEST(RasterClip, CrossesTheNearPlane) {
  // One vertex between the eye and the near plane (w = 0.2 < near).
  const Tri t = {eye(-2, -1.5, -4, {1, 0, 0, 0}), eye(2.5, -1, -5, {0, 1, 0, 0}), eye(0.1, 0.05, -0.2, {0, 0, 1, 0})};
  Output o = render(kW, kH, 2, {t});
  EXPECT_EQ(o.stats.triangles_clipped, 1u);
  EXPECT_EQ(o.stats.triangles_drawn, 1u);
  EXPECT_GT(check_against_reference(t, kW, kH, 2), 100);
}

TEST(RasterClip, VertexBehindTheEye) {
  // w < 0: the projected vertex would land on the wrong side of the screen.
  const Tri t = {eye(-2, -1.5, -4, {1, 0, 0, 0}), eye(2.5, -1, -5, {0, 1, 0, 0}), eye(0.5, 1.0, 3.0, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(t, kW, kH, 2), 100);
  // Two vertices behind.
  const Tri u = {eye(-2, -1.5, -4, {1, 0, 0, 0}), eye(2.5, -1, 5, {0, 1, 0, 0}), eye(0.5, 1.0, 3.0, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(u, kW, kH, 2), 20);
}

TEST(RasterClip, VertexAtWZero) {
  // Eye-space z = 0: clip w = 0 exactly.
  const Tri t = {eye(-2, -1.5, -4, {1, 0, 0, 0}), eye(2.5, -1, -5, {0, 1, 0, 0}), eye(0.5, 1.0, 0.0, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(t, kW, kH, 2), 100);
  // In clip space with z = 0, so only w >= kMinW and the guard band clip: the
  // visible part reaches w -> 0+, i.e. runs off to infinity on screen.
  const Tri c = {clip_vertex(-0.5, -0.5, 0, 1, {1, 0, 0, 0}), clip_vertex(0.5, -0.5, 0, 1, {0, 1, 0, 0}),
                 clip_vertex(0.0, 0.8, 0, -1, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(c, kW, kH, 1), 100);
  // A vertex exactly at w = 0 (and x = y = z = 0, the eye point).
  const Tri e = {clip_vertex(-0.5, -0.5, 0, 1, {1, 0, 0, 0}), clip_vertex(0.5, -0.5, 0, 1, {0, 1, 0, 0}),
                 clip_vertex(0, 0, 0, 0, {0, 0, 1, 0})};
  Output o = render(kW, kH, 1, {e});
  EXPECT_EQ(o.bad_lanes, 0u);
  EXPECT_EQ(o.stats.triangles_in, 1u);
}

TEST(RasterClip, EntirelyBehindOrOutside) {
  const std::vector<Tri> tris = {
      {eye(-2, -1.5, 4, {}), eye(2.5, -1, 5, {}), eye(0.5, 1.0, 3.0, {})},  // behind the eye
      {eye(-2, -1.5, -40, {}), eye(2.5, -1, -50, {}), eye(0.5, 1.0, -30, {})},  // beyond far
      {eye(-2, -1.5, -0.1, {}), eye(2.5, -1, -0.2, {}), eye(0.5, 1.0, -0.3, {})},  // before near
      {clip_vertex(1e6, 0, 0, 1), clip_vertex(2e6, 1, 0, 1), clip_vertex(1e6, 1e6, 0, 1)},  // beyond the guard band
  };
  // Positions only (no varyings).
  std::vector<Tri> positions;
  for (const Tri& t : tris) positions.push_back({Vertex(t[0].end() - 4, t[0].end()), Vertex(t[1].end() - 4, t[1].end()),
                                                 Vertex(t[2].end() - 4, t[2].end())});
  Output o = render(kW, kH, 0, positions);
  EXPECT_EQ(o.frags.size(), 0u);
  EXPECT_EQ(o.stats.triangles_in, 4u);
  EXPECT_EQ(o.stats.triangles_culled, 4u);
  EXPECT_EQ(o.stats.triangles_drawn, 0u);
}

TEST(RasterClip, NonFinitePositionsAreCulled) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const Tri good = {clip_vertex(-0.5, -0.5, 0, 1), clip_vertex(0.5, -0.5, 0, 1), clip_vertex(0, 0.5, 0, 1)};
  std::vector<Tri> tris;
  for (float bad : {inf, -inf, nan})
    for (int vtx = 0; vtx < 3; ++vtx)
      for (int c = 0; c < 4; ++c) {
        Tri t = good;
        t[vtx][c] = bad;
        tris.push_back(t);
      }
  Output o = render(kW, kH, 0, tris);
  EXPECT_EQ(o.frags.size(), 0u);
  EXPECT_EQ(o.stats.triangles_in, 36u);
  EXPECT_EQ(o.stats.triangles_culled, 36u);
  // Huge finite values are fine (clipped), and NaN varyings do not matter to
  // coverage.
  const float big = std::numeric_limits<float>::max();
  std::vector<Tri> more = {
      {clip_vertex(-big, -big, 0, 1), clip_vertex(big, -big, 0, 1), clip_vertex(0, big, 0, 1)},
      {clip_vertex(-0.5, -0.5, 0, big), clip_vertex(0.5, -0.5, 0, 1), clip_vertex(0, 0.5, 0, 1)},
      {clip_vertex(-0.5, -0.5, -big, big), clip_vertex(big, -0.5, big, big), clip_vertex(0, 0.5, 0, 1)},
  };
  Output m = render(kW, kH, 0, more);
  EXPECT_EQ(m.bad_lanes, 0u);
  EXPECT_EQ(m.stats.triangles_in, 3u);
  // The first covers the whole viewport exactly once.
  Output full = render(kW, kH, 0, {more[0]});
  for (int c : live_counts(full)) EXPECT_EQ(c, 1);
  const Tri nan_varying = {clip_vertex(-0.5, -0.5, 0, 1, {nan, inf, 0, 0}), clip_vertex(0.5, -0.5, 0, 1, {0, 0, 0, 0}),
                           clip_vertex(0, 0.5, 0, 1, {0, 0, 0, 0})};
  Output n = render(kW, kH, 1, {nan_varying});
  EXPECT_GT(n.stats.fragments_live, 100u);
}

// A triangle a million pixels wide: the guard band clips it; coverage and
// varyings inside the viewport must match the reference.
TEST(RasterClip, MillionPixelsWide) {
  auto v = [](double x, double y, double w, std::vector<float> tag) {
    return win_vertex(kW, kH, x, y, std::move(tag), 0.25, w);
  };
  // w = 1: an edge crosses the viewport diagonally.
  const Tri a = {v(-1e6, -1e6 + 20.3, 1, {1, 0, 0, 0}), v(1e6, 1e6 + 30.3, 1, {0, 1, 0, 0}), v(-1e6, 2e6, 1, {0, 0, 1, 0})};
  const int na = check_against_reference(a, kW, kH, 1);
  EXPECT_GT(na, 200);
  EXPECT_LT(na, int(kW * kH));
  // With perspective (different w): still correct.
  const Tri b = {v(-1e6, -1e6 + 20.3, 2.0, {1, 0, 0, 0}), v(1e6, 1e6 + 30.3, 0.5, {0, 1, 0, 0}), v(-1e6, 2e6, 7.0, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(b, kW, kH, 1), 200);
  // All three vertices far outside, two edges through the viewport.
  const Tri c = {v(-1e6, 20.7, 1, {1, 0, 0, 0}), v(1e6, 45.1, 1, {0, 1, 0, 0}), v(1e6, -3.9, 1, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(c, kW, kH, 1), 100);
  // A long sliver crossing the viewport.
  const Tri s = {v(-5e5, 20.3, 1, {1, 0, 0, 0}), v(5e5, 22.6, 1, {0, 1, 0, 0}), v(5e5, 25.7, 1, {0, 0, 1, 0})};
  EXPECT_GT(check_against_reference(s, kW, kH, 1), 40);
}

// Random triangles with random clip-space positions (many crossing planes),
// each against the reference.
TEST(RasterClip, RandomTrianglesMatchReference) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> pos(-3, 3), w(-1.0, 3.0);
  for (int i = 0; i < 40; ++i) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      std::vector<float> tag = {0, 0, 0, float(i)};
      tag[k] = 1;
      t[k] = clip_vertex(pos(rng), pos(rng), pos(rng) * 0.5, w(rng), tag);
    }
    check_against_reference(t, kW, kH, 1);
  }
}

}  // namespace
}  // namespace raster_test
