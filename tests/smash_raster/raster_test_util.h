// Shared helpers of the rasterizer tests: building vertices, collecting
// fragments with structural checks, and an independent reference for
// coverage and interpolation computed in double from the clip-space input.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "smash/raster.h"

namespace raster_test {

using smash::CullMode;
using smash::FragmentBatch;
using smash::RasterConfig;
using smash::Rasterizer;
using smash::RasterStats;

struct Frag {
  uint16_t x = 0, y = 0;
  uint8_t live = 0;
  float depth = 0;
  std::vector<float> values;  // varying v component c at v * 4 + c
  bool operator==(const Frag&) const = default;
};

using Vertex = std::vector<float>;  // (varyings + 1) x 4 floats, position last
using Tri = std::array<Vertex, 3>;

struct Output {
  std::vector<Frag> frags;             // in emission order
  std::vector<uint32_t> batch_counts;  // count of every delivered batch
  RasterStats stats;
  uint32_t width = 0, height = 0;
  uint32_t bad_lanes = 0;  // structural violations (see render)
};

// Renders the triangles and checks the structure of every batch: counts are
// multiples of 4, quads are 2x2 blocks at even coordinates in lane order
// (clamped into the framebuffer), no lane lies outside the framebuffer and a
// live lane is never a clamped one.
inline Output render(uint32_t width, uint32_t height, uint32_t varyings, const std::vector<Tri>& tris,
                     CullMode cull = CullMode::None, uint32_t batch_lanes = 64,
                     const RasterConfig& bands = {}) {
  Output out;
  out.width = width;
  out.height = height;
  RasterConfig config = bands;
  config.width = width;
  config.height = height;
  config.cull = cull;
  uint32_t capacity = 0;
  Rasterizer r(config, varyings, batch_lanes, [&](const FragmentBatch& b) {
    capacity = b.capacity;
    out.batch_counts.push_back(b.count);
    if (b.count % 4 != 0 || b.count > b.capacity || b.varyings != varyings) ++out.bad_lanes;
    for (uint32_t q = 0; q + 4 <= b.count; q += 4) {
      const uint32_t qx = b.x[q], qy = b.y[q];
      if (qx % 2 != 0 || qy % 2 != 0) ++out.bad_lanes;
      for (uint32_t l = 0; l < 4; ++l) {
        const uint32_t lane = q + l;
        const uint32_t px = qx + (l & 1), py = qy + (l >> 1);
        const uint32_t cx = std::min(px, width - 1), cy = std::min(py, height - 1);
        if (b.x[lane] != cx || b.y[lane] != cy) ++out.bad_lanes;
        if (b.x[lane] >= width || b.y[lane] >= height) ++out.bad_lanes;
        if (b.live[lane] > 1 || (b.live[lane] && (px != cx || py != cy))) ++out.bad_lanes;
        Frag f;
        f.x = b.x[lane];
        f.y = b.y[lane];
        f.live = b.live[lane];
        f.depth = b.depth[lane];
        for (uint32_t k = 0; k < varyings * 4; ++k) f.values.push_back(b.values[size_t(k) * b.capacity + lane]);
        out.frags.push_back(std::move(f));
      }
    }
  });
  for (const Tri& t : tris) r.triangle(t[0], t[1], t[2]);
  r.flush();
  out.stats = r.stats();
  // Every batch but the last is full.
  for (size_t i = 0; i + 1 < out.batch_counts.size(); ++i)
    if (out.batch_counts[i] != capacity) ++out.bad_lanes;
  if (out.stats.fragments_live != uint64_t(std::count_if(out.frags.begin(), out.frags.end(), [](const Frag& f) { return f.live; })))
    ++out.bad_lanes;
  if (out.stats.quads * 4 != out.frags.size()) ++out.bad_lanes;
  return out;
}

// Live fragments per pixel, row-major.
inline std::vector<int> live_counts(const Output& o) {
  std::vector<int> c(size_t(o.width) * o.height, 0);
  for (const Frag& f : o.frags)
    if (f.live) ++c[size_t(f.y) * o.width + f.x];
  return c;
}

// A vertex at window position (xw, yw) with NDC depth z_ndc and clip w.
inline Vertex win_vertex(uint32_t width, uint32_t height, double xw, double yw, std::vector<float> varyings = {},
                         double z_ndc = 0.0, double w = 1.0) {
  Vertex v = std::move(varyings);
  v.push_back(float((2.0 * xw / width - 1.0) * w));
  v.push_back(float((1.0 - 2.0 * yw / height) * w));
  v.push_back(float(z_ndc * w));
  v.push_back(float(w));
  return v;
}

// A vertex from a clip-space position.
inline Vertex clip_vertex(double x, double y, double z, double w, std::vector<float> varyings = {}) {
  Vertex v = std::move(varyings);
  v.push_back(float(x));
  v.push_back(float(y));
  v.push_back(float(z));
  v.push_back(float(w));
  return v;
}

// The independent reference: the point of the triangle's plane seen through
// NDC point (u, v) is lambda (u, v, 1) = P0 + s (P1 - P0) + t (P2 - P0) in
// (x, y, w), solved in double by Cramer's rule. Everything linear in clip
// space (varyings, z) follows from s and t.
struct Hit {
  double s = 0, t = 0, lambda = 0;
};

class Reference {
 public:
  Reference(const Tri& tri, uint32_t width, uint32_t height, uint32_t varyings)
      : width_(width), height_(height), comps_(varyings * 4) {
    for (int i = 0; i < 3; ++i) {
      for (uint32_t k = 0; k < comps_ + 4; ++k) v_[i].push_back(double(tri[i][k]));
    }
  }

  std::optional<Hit> solve(double xw, double yw) const {
    const double u = 2.0 * xw / width_ - 1.0, v = 1.0 - 2.0 * yw / height_;
    const double* p0 = &v_[0][comps_];
    const double* p1 = &v_[1][comps_];
    const double* p2 = &v_[2][comps_];
    // Columns: e1 = P1 - P0, e2 = P2 - P0, -(u, v, 1); right side -P0 (x, y, w).
    const double a[3][3] = {{p1[0] - p0[0], p2[0] - p0[0], -u},
                            {p1[1] - p0[1], p2[1] - p0[1], -v},
                            {p1[3] - p0[3], p2[3] - p0[3], -1.0}};
    const double rhs[3] = {-p0[0], -p0[1], -p0[3]};
    auto det3 = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d = det3(a);
    if (d == 0 || !std::isfinite(d)) return std::nullopt;
    double sol[3];
    for (int c = 0; c < 3; ++c) {
      double m[3][3];
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) m[r][k] = k == c ? rhs[r] : a[r][k];
      sol[c] = det3(m) / d;
    }
    return Hit{sol[0], sol[1], sol[2]};
  }

  // Whether the visible (clipped) triangle covers window point (xw, yw).
  bool covers(double xw, double yw) const {
    auto h = solve(xw, yw);
    if (!h || !(h->lambda > 0)) return false;
    if (h->s < 0 || h->t < 0 || h->s + h->t > 1) return false;
    const double z = lerp(h->s, h->t, comps_ + 2);
    return z >= -h->lambda && z <= h->lambda;
  }

  // 1 or 0 where the pixel centre is clearly inside or outside, -1 within
  // `margin` pixels of an edge (either answer is right there).
  int classify(uint32_t px, uint32_t py, double margin = 0.02) const {
    const double cx = px + 0.5, cy = py + 0.5;
    const bool c = covers(cx, cy);
    const double off[4][2] = {{margin, 0}, {-margin, 0}, {0, margin}, {0, -margin}};
    for (const auto& o : off)
      if (covers(cx + o[0], cy + o[1]) != c) return -1;
    return c ? 1 : 0;
  }

  // Value of clip-linear component k (varyings first, then x, y, z, w) at
  // the plane point seen through window point (xw, yw).
  double value(double xw, double yw, uint32_t k) const {
    auto h = solve(xw, yw);
    return h ? lerp(h->s, h->t, k) : NAN;
  }
  double depth(double xw, double yw) const {
    auto h = solve(xw, yw);
    return h ? lerp(h->s, h->t, comps_ + 2) / h->lambda * 0.5 + 0.5 : NAN;
  }
  // How much component k changes over one pixel around (xw, yw).
  double gradient(double xw, double yw, uint32_t k) const {
    return std::max(std::abs(value(xw + 0.5, yw, k) - value(xw - 0.5, yw, k)),
                    std::abs(value(xw, yw + 0.5, k) - value(xw, yw - 0.5, k)));
  }
  double depth_gradient(double xw, double yw) const {
    return std::max(std::abs(depth(xw + 0.5, yw) - depth(xw - 0.5, yw)),
                    std::abs(depth(xw, yw + 0.5) - depth(xw, yw - 0.5)));
  }

 private:
  double lerp(double s, double t, uint32_t k) const {
    return v_[0][k] + s * (v_[1][k] - v_[0][k]) + t * (v_[2][k] - v_[0][k]);
  }
  uint32_t width_, height_, comps_;
  std::vector<double> v_[3];
};

// Checks one triangle rendered alone against the reference: coverage of
// every pixel whose centre is clearly inside or outside, at most one live
// fragment per pixel, and the depth and varyings of every live fragment
// (within 2% of a pixel's worth of change plus rounding). Returns the number
// of pixels covered.
inline int check_against_reference(const Tri& tri, uint32_t width, uint32_t height, uint32_t varyings,
                                   CullMode cull = CullMode::None) {
  Output o = render(width, height, varyings, {tri}, cull);
  EXPECT_EQ(o.bad_lanes, 0u);
  Reference ref(tri, width, height, varyings);
  std::vector<int> counts = live_counts(o);
  int wrong = 0, covered = 0;
  for (uint32_t py = 0; py < height; ++py)
    for (uint32_t px = 0; px < width; ++px) {
      const int c = counts[size_t(py) * width + px];
      covered += c;
      const int expect = ref.classify(px, py);
      if (c > 1 || (expect >= 0 && c != expect)) {
        if (++wrong <= 5) ADD_FAILURE() << "pixel (" << px << ", " << py << "): " << c << " fragments, expected " << expect;
      }
    }
  EXPECT_EQ(wrong, 0);
  int bad_values = 0;
  for (const Frag& f : o.frags) {
    if (!f.live) continue;
    const double cx = f.x + 0.5, cy = f.y + 0.5;
    for (uint32_t k = 0; k < varyings * 4; ++k) {
      const double want = ref.value(cx, cy, k);
      const double tol = 0.02 * ref.gradient(cx, cy, k) + 2e-6 * (1 + std::abs(want));
      if (!(std::abs(double(f.values[k]) - want) <= tol)) {
        if (++bad_values <= 5)
          ADD_FAILURE() << "pixel (" << f.x << ", " << f.y << ") component " << k << ": " << f.values[k]
                        << ", expected " << want << " +- " << tol;
      }
    }
    const double want = std::clamp(ref.depth(cx, cy), 0.0, 1.0);
    const double tol = 0.02 * ref.depth_gradient(cx, cy) + 1e-6;
    if (!(std::abs(double(f.depth) - want) <= tol)) {
      if (++bad_values <= 5)
        ADD_FAILURE() << "pixel (" << f.x << ", " << f.y << ") depth " << f.depth << ", expected " << want;
    }
  }
  EXPECT_EQ(bad_values, 0);
  return covered;
}

}  // namespace raster_test
