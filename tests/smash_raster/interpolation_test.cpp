// Interpolation: perspective-correct varyings against ray casting, depth
// linear in screen space, helper lanes.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>

#include "raster_test_util.h"

namespace raster_test {
namespace {

// OpenGL's perspective projection (column vectors, eye looks down -z).
struct Camera {
  double fovy = 60.0 * std::numbers::pi / 180.0, aspect = 1.0, n = 0.5, f = 50.0;
  double focal() const { return 1.0 / std::tan(fovy / 2); }
  std::array<double, 4> project(const std::array<double, 3>& e) const {
    const double fo = focal();
    return {fo / aspect * e[0], fo * e[1], (f + n) / (n - f) * e[2] + 2 * f * n / (n - f), -e[2]};
  }
  // Eye-space direction of the ray through window point (xw, yw).
  std::array<double, 3> ray(double xw, double yw, uint32_t width, uint32_t height) const {
    const double u = 2.0 * xw / width - 1.0, v = 1.0 - 2.0 * yw / height;
    return {u * aspect / focal(), v / focal(), -1.0};
  }
  double depth(double ze) const {  // window depth of an eye-space z
    const double zc = (f + n) / (n - f) * ze + 2 * f * n / (n - f);
    return zc / -ze * 0.5 + 0.5;
  }
};

Vertex eye_vertex(const Camera& cam, const std::array<double, 3>& e, std::vector<float> varyings) {
  const auto c = cam.project(e);
  return clip_vertex(c[0], c[1], c[2], c[3], std::move(varyings));
}

// A textured parallelogram O + s U + t V (s, t in [0, 1]) receding in depth,
// drawn as two triangles with texture coordinates (s, t) and the eye-space
// position as varyings. Every live fragment is checked against the ray-plane
// intersection at its pixel centre, computed in double in eye space.
TEST(RasterInterpolation, PerspectiveCorrectTexturedQuadInDepth) {
  constexpr uint32_t W = 96, H = 80;
  Camera cam;
  cam.aspect = double(W) / H;
  const std::array<double, 3> O = {-1.5, -1.0, -2.0}, U = {3.0, 0.2, -1.0}, V = {0.4, 1.6, -12.0};
  auto point = [&](double s, double t) {
    return std::array<double, 3>{O[0] + s * U[0] + t * V[0], O[1] + s * U[1] + t * V[1], O[2] + s * U[2] + t * V[2]};
  };
  auto vert = [&](double s, double t) {
    const auto e = point(s, t);
    return eye_vertex(cam, e, {float(s), float(t), 0.f, 1.f, float(e[0]), float(e[1]), float(e[2]), 1.f});
  };
  const std::vector<Tri> tris = {{vert(0, 0), vert(1, 0), vert(1, 1)}, {vert(0, 0), vert(1, 1), vert(0, 1)}};
  Output o = render(W, H, 2, tris);
  EXPECT_EQ(o.bad_lanes, 0u);
  EXPECT_EQ(o.stats.triangles_clipped, 0u);

  // Window positions of the corners, for the affine comparison.
  auto window = [&](double s, double t) {
    const auto c = cam.project(point(s, t));
    return std::array<double, 2>{(c[0] / c[3] + 1) / 2 * W, (1 - c[1] / c[3]) / 2 * H};
  };
  const auto w00 = window(0, 0), w10 = window(1, 0), w11 = window(1, 1);

  int live = 0, bad = 0;
  double worst = 0, affine_worst = 0;
  std::map<std::pair<int, int>, int> seen;
  for (const Frag& f : o.frags) {
    if (!f.live) continue;
    ++live;
    ++seen[{f.x, f.y}];
    const double cx = f.x + 0.5, cy = f.y + 0.5;
    const auto d = cam.ray(cx, cy, W, H);
    // lambda d = O + s U + t V: Cramer's rule on [U V -d] (s t lambda) = -O.
    const double m[3][3] = {{U[0], V[0], -d[0]}, {U[1], V[1], -d[1]}, {U[2], V[2], -d[2]}};
    auto det = [](const double a[3][3]) {
      return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
             a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double D = det(m);
    double sol[3];
    for (int c = 0; c < 3; ++c) {
      double a[3][3];
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) a[r][k] = k == c ? -O[r] : m[r][k];
      sol[c] = det(a) / D;
    }
    const double s = sol[0], t = sol[1], lambda = sol[2];
    const double ex = lambda * d[0], ey = lambda * d[1], ez = lambda * d[2];
    // Texture coordinates change by at most ~0.05 per pixel here; the snap
    // of the vertices moves them by at most 1/512 pixel.
    const double err = std::max({std::abs(f.values[0] - s), std::abs(f.values[1] - t)});
    worst = std::max(worst, err);
    if (err > 5e-4 || std::abs(f.values[2]) > 0 || f.values[3] != 1.0f) ++bad;
    if (std::abs(f.values[4] - ex) > 2e-3 || std::abs(f.values[5] - ey) > 2e-3 || std::abs(f.values[6] - ez) > 1e-2)
      ++bad;
    if (std::abs(f.depth - cam.depth(ez)) > 1e-5) ++bad;
    // What affine (screen-linear) interpolation would give in the first
    // triangle, to show the test tells them apart.
    const double det2 = (w10[0] - w00[0]) * (w11[1] - w00[1]) - (w11[0] - w00[0]) * (w10[1] - w00[1]);
    const double b1 = ((cx - w00[0]) * (w11[1] - w00[1]) - (w11[0] - w00[0]) * (cy - w00[1])) / det2;
    const double b2 = ((w10[0] - w00[0]) * (cy - w00[1]) - (cx - w00[0]) * (w10[1] - w00[1])) / det2;
    if (b1 >= 0 && b2 >= 0 && b1 + b2 <= 1) affine_worst = std::max(affine_worst, std::abs(b1 + b2 - s));
  }
  EXPECT_EQ(bad, 0) << "worst texture coordinate error " << worst;
  EXPECT_GT(live, 800);
  EXPECT_GT(affine_worst, 0.05);
  for (const auto& [p, n] : seen) EXPECT_EQ(n, 1) << p.first << "," << p.second;
}

// Depth is z_ndc / 2 + 1/2 interpolated linearly in screen space, not
// perspective-corrected (for a plane in eye space the two agree with the
// true depth; here the vertices' depths are chosen freely, so only screen-
// linear interpolation matches the plane through (x_w, y_w, depth)).
TEST(RasterInterpolation, DepthLinearInScreenSpace) {
  constexpr uint32_t W = 64, H = 64;
  // Window positions, NDC depth and very different w per vertex.
  const double P[3][4] = {{4.3, 5.1, -0.8, 1.0}, {60.2, 12.7, 0.9, 8.0}, {20.9, 58.4, 0.1, 0.25}};
  Tri tri;
  for (int i = 0; i < 3; ++i) tri[i] = win_vertex(W, H, P[i][0], P[i][1], {float(P[i][2]), 0.f, 0.f, 0.f}, P[i][2], P[i][3]);
  Output o = render(W, H, 1, {tri});
  EXPECT_EQ(o.bad_lanes, 0u);
  // Reference from the float inputs, in double.
  double X[3], Y[3], Dp[3];
  for (int i = 0; i < 3; ++i) {
    const double w = tri[i][7];
    X[i] = (tri[i][4] / w + 1) / 2 * W;
    Y[i] = (1 - tri[i][5] / w) / 2 * H;
    Dp[i] = tri[i][6] / w * 0.5 + 0.5;
  }
  const double area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  int live = 0;
  double persp_diff = 0;
  for (const Frag& f : o.frags) {
    if (!f.live) continue;
    ++live;
    const double cx = f.x + 0.5, cy = f.y + 0.5;
    const double b1 = ((cx - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (cy - Y[0])) / area;
    const double b2 = ((X[1] - X[0]) * (cy - Y[0]) - (cx - X[0]) * (Y[1] - Y[0])) / area;
    const double b0 = 1 - b1 - b2;
    const double want = b0 * Dp[0] + b1 * Dp[1] + b2 * Dp[2];
    EXPECT_NEAR(f.depth, want, 1e-4) << f.x << "," << f.y;
    // The perspective-corrected NDC z (varying 0 holds z_ndc per vertex).
    const double persp = f.values[0] * 0.5 + 0.5;
    persp_diff = std::max(persp_diff, std::abs(persp - want));
  }
  EXPECT_GT(live, 1000);
  EXPECT_GT(persp_diff, 0.1);  // the two interpolations do differ here
}

// Affine varyings (w = 1): the window position itself as a varying. Every
// lane, live or helper, holds its own pixel centre (helpers extrapolate).
TEST(RasterInterpolation, HelperLanesExtrapolate) {
  constexpr uint32_t W = 7, H = 6;  // odd width: quads hang over the right edge
  auto v = [&](double x, double y) { return win_vertex(W, H, x, y, {float(x), float(y), 2.5f, -1.f}); };
  // Covers only pixel (5, 5)'s centre: the quad at (4, 4) has helpers in
  // lanes 0..2. (Vertices on the sub-pixel grid, so snapping moves nothing.)
  {
    Output o = render(W, H, 1, {{v(4.90625, 4.90625), v(6.203125, 5.0), v(5.0, 6.203125)}});
    ASSERT_EQ(o.frags.size(), 4u);
    for (int l = 0; l < 4; ++l) {
      const Frag& f = o.frags[l];
      EXPECT_EQ(f.x, 4 + (l & 1));
      EXPECT_EQ(f.y, 4 + (l >> 1));
      EXPECT_EQ(f.live, l == 3 ? 1 : 0);
      EXPECT_NEAR(f.values[0], f.x + 0.5, 1e-4);
      EXPECT_NEAR(f.values[1], f.y + 0.5, 1e-4);
      EXPECT_EQ(f.values[2], 2.5f);
      EXPECT_EQ(f.values[3], -1.f);
    }
  }
  // Pixel (6, 1) at the right edge: its quad (6, 0) has lanes at x = 7,
  // outside the framebuffer: clamped to x = 6, never live, values
  // extrapolated at their true position x = 7.5.
  {
    Output o = render(W, H, 1, {{v(6.09375, 0.59375), v(6.90625, 1.5), v(6.09375, 2.40625)}});
    EXPECT_EQ(o.bad_lanes, 0u);
    ASSERT_EQ(o.frags.size(), 4u);
    const double want_x[4] = {6.5, 7.5, 6.5, 7.5}, want_y[4] = {0.5, 0.5, 1.5, 1.5};
    for (int l = 0; l < 4; ++l) {
      const Frag& f = o.frags[l];
      EXPECT_EQ(f.x, 6);
      EXPECT_EQ(f.y, l >> 1);
      EXPECT_EQ(f.live, l == 2 ? 1 : 0);
      EXPECT_NEAR(f.values[0], want_x[l], 1e-4);
      EXPECT_NEAR(f.values[1], want_y[l], 1e-4);
    }
  }
}

// Helpers of a perspective triangle hold the perspective-correct
// extrapolation: the plane's values seen through their pixel centre.
TEST(RasterInterpolation, HelperLanesExtrapolatePerspectiveCorrectly) {
  constexpr uint32_t W = 32, H = 32;
  Tri tri = {win_vertex(W, H, 3.3, 2.2, {1, 0, 0, 7}, 0.1, 1.0), win_vertex(W, H, 29.1, 5.4, {0, 1, 0, 7}, 0.4, 4.0),
             win_vertex(W, H, 9.7, 30.2, {0, 0, 1, 7}, 0.7, 0.5)};
  Output o = render(W, H, 1, {tri});
  Reference ref(tri, W, H, 1);
  int helpers = 0;
  for (const Frag& f : o.frags) {
    if (f.live) continue;
    // Clamped lanes sit elsewhere; none here (W, H even).
    ++helpers;
    const double cx = f.x + 0.5, cy = f.y + 0.5;
    for (uint32_t k = 0; k < 4; ++k) {
      const double want = ref.value(cx, cy, k);
      EXPECT_NEAR(f.values[k], want, 0.02 * ref.gradient(cx, cy, k) + 1e-5) << f.x << "," << f.y << " c" << k;
    }
    // The barycentrics still sum to one.
    EXPECT_NEAR(f.values[0] + f.values[1] + f.values[2], 1.0, 1e-5);
  }
  EXPECT_GT(helpers, 20);
}

// The reference check on a few general triangles (no clipping).
TEST(RasterInterpolation, GeneralTrianglesMatchReference) {
  constexpr uint32_t W = 48, H = 40;
  check_against_reference({win_vertex(W, H, 1.2, 3.4, {1, 2, 3, 4}, -0.5, 2.0),
                           win_vertex(W, H, 45.3, 9.9, {-1, 0, 5, 4}, 0.5, 0.7),
                           win_vertex(W, H, 20.1, 38.8, {0, 7, -2, 4}, 0.9, 9.0)},
                          W, H, 1);
  check_against_reference({win_vertex(W, H, 47.0, 0.5, {1, 0, 0, 0}, 0.0, 1.0),
                           win_vertex(W, H, 0.5, 20.0, {0, 1, 0, 0}, 0.2, 1.0),
                           win_vertex(W, H, 30.0, 39.5, {0, 0, 1, 0}, -0.2, 1.0)},
                          W, H, 1);
}


// Interpolation::Planes (every precision mode but reference) against the
// exact rule, over random clip-space triangles (many crossing clip planes,
// w from 0.1 to 4, varyings of magnitudes 1e-3 to 1e3): the same lanes, and
// on every covered lane each varying and the depth within the bound of
// formats/SPEC.md (section 12.1): |v' - v| <= ulp(max(|v|, |v'|)) +
// 2^-48 M, with M = |v0| + |v1 - v0| + |v2 - v0| of the drawn triangle,
// here bounded from the input vertices by max |v_i| + 2 (max v_i - min v_i)
// (clipping makes convex combinations of them). A varying equal at the
// three vertices stays bit-exact (-0 becomes +0, as the formula gives).
TEST(RasterInterpolation, PlanesStayWithinTheStatedBoundOfExact) {
  constexpr uint32_t W = 64, H = 64, kVaryings = 2, kTriangles = 600;
  std::mt19937 rng(9182);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), wdist(0.1, 4.0), expo(-3.0, 3.0);
  uint64_t live_lanes = 0, changed = 0;
  double worst = 0;  // largest error as a fraction of the bound
  for (uint32_t t = 0; t < kTriangles; ++t) {
    Tri tri;
    const double scale = std::pow(10.0, expo(rng));
    const float constant = float(unit(rng) * scale);
    for (Vertex& v : tri) {
      for (uint32_t k = 0; k < kVaryings * 4; ++k)
        v.push_back(k == 3 ? constant : k == 7 ? -0.0f : float(unit(rng) * scale));
      const double w = wdist(rng);
      v.push_back(float(1.5 * unit(rng) * w));
      v.push_back(float(1.5 * unit(rng) * w));
      v.push_back(float(1.2 * unit(rng) * w));
      v.push_back(float(w));
    }
    RasterConfig planes;
    planes.interpolation = smash::Interpolation::Planes;
    const Output exact = render(W, H, kVaryings, {tri});
    const Output fast = render(W, H, kVaryings, {tri}, CullMode::None, 64, planes);
    ASSERT_EQ(exact.bad_lanes, 0u);
    ASSERT_EQ(fast.bad_lanes, 0u);
    ASSERT_EQ(exact.frags.size(), fast.frags.size()) << "triangle " << t;
    double m[kVaryings * 4];
    for (uint32_t k = 0; k < kVaryings * 4; ++k) {
      const auto [lo, hi] = std::minmax({tri[0][k], tri[1][k], tri[2][k]});
      m[k] = std::max(std::abs(lo), std::abs(hi)) + 2.0 * (double(hi) - double(lo));
    }
    auto bound = [](float a, float b, double mag) {
      const float big = std::max(std::abs(a), std::abs(b));
      return double(std::nextafter(big, INFINITY) - big) + 0x1p-48 * mag;
    };
    for (size_t i = 0; i < exact.frags.size(); ++i) {
      const Frag &e = exact.frags[i], &f = fast.frags[i];
      ASSERT_TRUE(e.x == f.x && e.y == f.y && e.live == f.live) << "triangle " << t << " lane " << i;
      for (uint32_t k = 0; k < kVaryings * 4; ++k) ASSERT_TRUE(std::isfinite(f.values[k]));
      if (!e.live) continue;  // helpers: extrapolated, the bound is for covered lanes
      ++live_lanes;
      if (!(e == f)) ++changed;
      const double db = bound(e.depth, f.depth, 3.0);
      EXPECT_LE(std::abs(double(e.depth) - double(f.depth)), db) << "triangle " << t << " lane " << i;
      worst = std::max(worst, std::abs(double(e.depth) - double(f.depth)) / db);
      for (uint32_t k = 0; k < kVaryings * 4; ++k) {
        const float a = e.values[k], b = f.values[k];
        if (k == 3 || k == 7) {
          // v0 + r1 (v1 - v0) + r2 (v2 - v0) of a constant: the constant,
          // but -0 + (+0) = +0.
          const float expect = k == 3 ? constant : 0.0f;
          EXPECT_EQ(std::bit_cast<uint32_t>(a), std::bit_cast<uint32_t>(expect));
          EXPECT_EQ(std::bit_cast<uint32_t>(b), std::bit_cast<uint32_t>(expect));
        }
        const double vb = bound(a, b, m[k]);
        EXPECT_LE(std::abs(double(a) - double(b)), vb) << "triangle " << t << " lane " << i << " component " << k;
        worst = std::max(worst, std::abs(double(a) - double(b)) / vb);
      }
    }
  }
  EXPECT_GT(live_lanes, 100000u);  // the triangles cover enough to mean something
  std::printf("covered lanes %llu, of which %llu changed bits; largest error %.3f of the bound\n",
              (unsigned long long)live_lanes, (unsigned long long)changed, worst);
}

}  // namespace
}  // namespace raster_test
