// The rasterizer: clipping, setup, traversal in 2x2 quads, interpolation.
//
// Setup: after clipping (raster/clip.h) every vertex has w >= kMinW and lies
// within the guard band. It is divided to NDC, mapped to window coordinates
// x_w = (x_ndc + 1) / 2 * width, y_w = (1 - y_ndc) / 2 * height (y down) in
// double and snapped to fixed point with kSubpixelBits fractional bits. Edge
// functions are evaluated in int64 at pixel centres (px + 1/2, py + 1/2):
// with the guard band every coordinate is below 2^23 in magnitude and every
// edge function below 2^50, so they are exact, and exact in double too.
//
// Interpolation is a pure function of the (clipped, snapped) triangle and the
// pixel: b_i = E_i / area in double from the exact integers; depth = d0 +
// b1 (d1 - d0) + b2 (d2 - d0); varyings use the perspective-corrected
// p_i = (b_i / w_i) / sum_j (b_j / w_j) the same way (so a varying equal at
// all three vertices is reproduced exactly). Helper lanes evaluate the same
// formulas at their own pixel centre (extrapolation), with sum_j b_j / w_j
// kept above min_j (1/w_j) / 256 so they stay finite beyond the vanishing
// line of the triangle's plane.
//
// Interpolation::Planes (every precision mode but reference) sets up, per
// triangle, k_i = (1/w_i) / area and the depth slopes (d_i - d0) / area;
// per lane q = E0 k0 + E1 k1 + E2 k2 (the plane of 1/w in the basis of the
// edge functions, from their exact integers), one division 1/q, and
// p_i = E_i k_i / q: one division per lane instead of five, the same floor
// on q, the same varying formula (so constant varyings stay exact).
#include "smash/raster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "formats/semantics/batch_isa.h"
#include "raster/clip.h"
#include "raster/lanes.h"

namespace smash {

namespace {

constexpr int64_t kOne = int64_t(1) << kSubpixelBits;  // one pixel in fixed point
constexpr int64_t kHalf = kOne / 2;                    // a pixel centre's offset
// Quads per coverage block: a block is kBlockQuads quads of one quad row
// (8 x 2 pixels), classified at its corners before its quads are visited.
constexpr int64_t kBlockQuads = 4;
// A covered-lane mask (bit l: lane l of a quad is live): its live lanes,
// and its live flags as the four bytes of FragmentBatch::live.
constexpr std::array<uint8_t, 16> kLiveLanes = [] {
  std::array<uint8_t, 16> n{};
  for (uint32_t m = 0; m < 16; ++m) n[m] = uint8_t((m & 1) + (m >> 1 & 1) + (m >> 2 & 1) + (m >> 3 & 1));
  return n;
}();
constexpr std::array<std::array<uint8_t, 4>, 16> kLiveBytes = [] {
  std::array<std::array<uint8_t, 4>, 16> bytes{};
  for (uint32_t m = 0; m < 16; ++m)
    for (uint32_t l = 0; l < 4; ++l) bytes[m][l] = uint8_t(m >> l & 1);
  return bytes;
}();
// Per varying component of a triangle: its value at vertex 0 and its
// differences to vertices 1 and 2, each four times (a quad's lanes).
constexpr size_t kVaryingLaneDoubles = 12;

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
  int64_t q = a / b;
  if (a % b != 0 && a < 0) --q;
  return q;
}
int64_t ceil_div(int64_t a, int64_t b) { return -floor_div(-a, b); }

// E(px, py) = a px + b py + c for the directed edge p -> q; inside is E > 0
// for triangles of positive area (clockwise on screen, y down). A pixel
// centre with E == 0 is covered only on a top or left edge: with that
// orientation an edge going up (dy < 0) is a left edge and a horizontal edge
// going right (dy == 0, dx > 0) is a top edge.
struct Edge {
  int64_t a, b, c, min;
  Edge(int64_t px, int64_t py, int64_t qx, int64_t qy) {
    const int64_t dx = qx - px, dy = qy - py;
    a = -dy;
    b = dx;
    c = dy * px - dx * py;
    const bool top_left = dy < 0 || (dy == 0 && dx > 0);
    min = top_left ? 0 : 1;
  }
  int64_t at(int64_t x, int64_t y) const { return a * x + b * y + c; }
};

// std::llround for |x| < 2^52, without the libm call: x - trunc(x) is exact
// there, and a fraction of at least one half rounds away from zero.
int64_t round_half_away(double x) {
  const int64_t t = int64_t(x);
  const double fraction = x - double(t);
  return t + (fraction >= 0.5 ? 1 : 0) - (fraction <= -0.5 ? 1 : 0);
}

// A quad's four lanes as vectors (raster/lanes.h).
using lanes::Lanes4d;
using lanes::Lanes4f;
using lanes::Lanes4i;

int64_t doubled_area(int64_t x0, int64_t y0, int64_t x1, int64_t y1, int64_t x2, int64_t y2) {
  return (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
}

// The pixels whose centre lies in the bounding box of a snapped triangle,
// within a framebuffer of W x H pixels: [px_lo, px_hi] x [py_lo, py_hi],
// empty when a low end is above its high end.
struct CentreBox {
  int64_t px_lo, px_hi, py_lo, py_hi;
  bool empty() const { return px_lo > px_hi || py_lo > py_hi; }
};
CentreBox centre_box(int64_t x0, int64_t y0, int64_t x1, int64_t y1, int64_t x2, int64_t y2, int64_t W, int64_t H) {
  return {std::max<int64_t>(ceil_div(std::min({x0, x1, x2}) - kHalf, kOne), 0),
          std::min(floor_div(std::max({x0, x1, x2}) - kHalf, kOne), W - 1),
          std::max<int64_t>(ceil_div(std::min({y0, y1, y2}) - kHalf, kOne), 0),
          std::min(floor_div(std::max({y0, y1, y2}) - kHalf, kOne), H - 1)};
}

}  // namespace

void FragmentBatch::reset(uint32_t varyings_, uint32_t capacity_) {
  varyings = varyings_;
  capacity = (capacity_ + 3) / 4 * 4;
  count = 0;
  values.assign(size_t(varyings) * 4 * capacity, 0.0f);
  depth.assign(capacity, 0.0f);
  x.assign(capacity, 0);
  y.assign(capacity, 0);
  live.assign(capacity, 0);
  starts.clear();
}

Rasterizer::Rasterizer(const RasterConfig& config, uint32_t varyings, uint32_t batch_lanes, FragmentSink sink)
    : config_(config), varyings_(varyings), sink_(std::move(sink)) {
  if (batch_lanes == 0 || batch_lanes % 4 != 0)
    throw std::invalid_argument("Rasterizer: batch_lanes must be a positive multiple of 4 (got " +
                                std::to_string(batch_lanes) + ")");
  if (config.width > kMaxFramebufferSize || config.height > kMaxFramebufferSize)
    throw std::invalid_argument("Rasterizer: framebuffer " + std::to_string(config.width) + "x" +
                                std::to_string(config.height) + " is larger than " +
                                std::to_string(kMaxFramebufferSize) + " pixels on a side");
  if (config.band_rows == 0 || config.band_rows % 2 != 0 || config.band_count == 0 ||
      config.band_index >= config.band_count)
    throw std::invalid_argument("Rasterizer: band " + std::to_string(config.band_index) + " of " +
                                std::to_string(config.band_count) + " with stripes of " +
                                std::to_string(config.band_rows) +
                                " rows: the stripe height must be even and positive and the band index below the count");
  if ((config.scissor_x0 | config.scissor_y0 | config.scissor_x1 | config.scissor_y1) & 1)
    throw std::invalid_argument("Rasterizer: scissor [" + std::to_string(config.scissor_x0) + ", " +
                                std::to_string(config.scissor_x1) + ") x [" + std::to_string(config.scissor_y0) +
                                ", " + std::to_string(config.scissor_y1) +
                                "): every edge must be even, so quads stay whole");
  batch_.reset(varyings, batch_lanes);
  stride_ = (varyings + 1) * 4;
  if (config.width > 0 && config.height > 0) {
    raster::GuardBand g = raster::guard_band(config.width, config.height);
    guard_x_ = g.gx;
    guard_y_ = g.gy;
  }
  poly_.assign(raster::kMaxClipVertices * stride_, 0.0);
  scratch_.assign(raster::kMaxClipVertices * stride_, 0.0);
  fx_.assign(raster::kMaxClipVertices, 0);
  fy_.assign(raster::kMaxClipVertices, 0);
  inv_w_.assign(raster::kMaxClipVertices, 0.0);
  depth_.assign(raster::kMaxClipVertices, 0.0);
  varying_lanes_.assign(size_t(varyings) * 4 * kVaryingLaneDoubles, 0.0);
  varying_.reserve(size_t(varyings) * 4);
  flat_.reserve(size_t(varyings) * 4);
}

void Rasterizer::triangle(std::span<const float> v0, std::span<const float> v1, std::span<const float> v2) {
  ++stats_.triangles_in;
  const std::span<const float> vs[3] = {v0, v1, v2};
  for (const auto& v : vs)
    if (v.size() < stride_)
      throw std::invalid_argument("Rasterizer::triangle: a vertex has " + std::to_string(v.size()) +
                                  " floats, expected " + std::to_string(stride_) + " ((varyings + 1) x 4)");
  const size_t pos = stride_ - 4;
  // The positions first: a triangle culled before scan conversion (not
  // finite, outside a plane, or facing away: about half of a closed mesh)
  // has no use for its varyings, which are converted to double only for
  // the others. (Loops of four, which the compiler makes vector code.)
  bool finite = true;
  for (size_t i = 0; i < 3; ++i) {
    double* out = &poly_[i * stride_ + pos];
    for (size_t k = 0; k < 4; ++k) out[k] = double(vs[i][pos + k]);
    for (size_t k = 0; k < 4; ++k) finite &= std::isfinite(out[k]);
  }
  if (!finite || config_.width == 0 || config_.height == 0) {
    ++stats_.triangles_culled;
    return;
  }
  const raster::GuardBand g{guard_x_, guard_y_};
  uint32_t codes[3];
  for (size_t i = 0; i < 3; ++i) codes[i] = raster::outcode(&poly_[i * stride_ + pos], g);
  if (codes[0] & codes[1] & codes[2]) {  // all outside one plane
    ++stats_.triangles_culled;
    return;
  }
  const auto convert_varyings = [&] {
    for (size_t i = 0; i < 3; ++i)
      for (size_t k = 0; k < pos; k += 4)  // pos is a multiple of 4
        for (size_t c = 0; c < 4; ++c) poly_[i * stride_ + k + c] = double(vs[i][k + c]);
  };
  bool drawn = false;
  if (const uint32_t planes = codes[0] | codes[1] | codes[2]) {
    ++stats_.triangles_clipped;
    convert_varyings();
    const size_t n = raster::clip_polygon(poly_, scratch_, 3, stride_, planes, g);
    drawn = n >= 3 && raster_clipped(uint32_t(n));
  } else {
    // raster_clipped(3), with the varyings converted once it is known to draw.
    snap(3);
    const int64_t area = snapped_area(3);
    if (faces_drawn(area)) {
      if (!bounding_) convert_varyings();  // bounds() reads only the positions
      drawn = raster_fan(3, area);
    }
  }
  if (drawn)
    ++stats_.triangles_drawn;
  else
    ++stats_.triangles_culled;
}

bool Rasterizer::raster_clipped(uint32_t n) {
  snap(n);
  return raster_fan(n, snapped_area(n));
}

void Rasterizer::snap(uint32_t n) {
  const double width = config_.width, height = config_.height;
  const double scale = double(kOne);
  const size_t pos = stride_ - 4;
  for (uint32_t i = 0; i < n; ++i) {
    const double* p = &poly_[i * stride_ + pos];
    const double inv_w = 1.0 / p[3];
    double xw = (p[0] * inv_w + 1.0) * 0.5 * width;
    double yw = (1.0 - p[1] * inv_w) * 0.5 * height;
    // Clipping keeps these within the guard band up to rounding; the clamp
    // only makes the fixed-point range a guarantee.
    xw = std::clamp(xw, -kGuardBandPixels - 1.0, width + kGuardBandPixels + 1.0);
    yw = std::clamp(yw, -kGuardBandPixels - 1.0, height + kGuardBandPixels + 1.0);
    fx_[i] = round_half_away(xw * scale);
    fy_[i] = round_half_away(yw * scale);
    inv_w_[i] = inv_w;
    depth_[i] = p[2] * inv_w * 0.5 + 0.5;
  }
}

int64_t Rasterizer::snapped_area(uint32_t n) const {
  int64_t total = 0;
  for (uint32_t i = 1; i + 1 < n; ++i)
    total += doubled_area(fx_[0], fy_[0], fx_[i], fy_[i], fx_[i + 1], fy_[i + 1]);
  return total;
}

bool Rasterizer::faces_drawn(int64_t area) const {
  // The facing of the whole (convex) polygon decides culling.
  if (area == 0) return false;
  const bool front = area < 0;  // counter-clockwise on screen (y down)
  return !((config_.cull == CullMode::Back && !front) || (config_.cull == CullMode::Front && front));
}

bool Rasterizer::raster_fan(uint32_t n, int64_t total) {
  // A fan triangle whose snapped area disagrees with the polygon's (a
  // sliver flipped by snapping) or is zero is skipped.
  if (!faces_drawn(total)) return false;
  bool any = false;
  for (uint32_t i = 1; i + 1 < n; ++i) {
    const int64_t a = doubled_area(fx_[0], fy_[0], fx_[i], fy_[i], fx_[i + 1], fy_[i + 1]);
    if (a == 0 || (a < 0) != (total < 0)) continue;
    any = true;
    if (a > 0)
      raster_triangle(0, i, i + 1);
    else
      raster_triangle(0, i + 1, i);
  }
  return any;
}

// Scan conversion is compiled twice, for baseline x86-64 and for AVX2
// (formats/semantics/batch_isa.h), and chosen once by the CPU's features:
// the lane loops then run four doubles at once. The same IEEE operations in
// the same order (no FMA: AVX2 alone, and -ffp-contract=off), so the same
// bits. Explicit variants (below) rather than GCC's target_clones: those
// need an IFUNC resolver, which runs while the dynamic loader relocates the
// program (before ThreadSanitizer's runtime is set up), and Clang takes the
// attribute only on a function's first declaration.
[[gnu::always_inline]] inline void Rasterizer::scan_triangle(uint32_t i0, uint32_t i1, uint32_t i2) {
  const int64_t x0 = fx_[i0], y0 = fy_[i0], x1 = fx_[i1], y1 = fy_[i1], x2 = fx_[i2], y2 = fy_[i2];
  const int64_t area = doubled_area(x0, y0, x1, y1, x2, y2);  // > 0
  const Edge e0(x1, y1, x2, y2), e1(x2, y2, x0, y0), e2(x0, y0, x1, y1);

  // Pixels whose centre lies in the bounding box, clamped to the framebuffer
  // and the scissor (whose even edges keep the quads the unscissored ones).
  const int64_t W = config_.width, H = config_.height;
  const CentreBox box = centre_box(x0, y0, x1, y1, x2, y2, W, H);
  const int64_t px_lo = std::max<int64_t>(box.px_lo, config_.scissor_x0);
  const int64_t py_lo = std::max<int64_t>(box.py_lo, config_.scissor_y0);
  const int64_t px_hi = std::min(box.px_hi, int64_t(config_.scissor_x1) - 1);
  const int64_t py_hi = std::min(box.py_hi, int64_t(config_.scissor_y1) - 1);
  if (px_lo > px_hi || py_lo > py_hi) return;
  const int64_t stripe = config_.band_rows, bands = config_.band_count, band = config_.band_index;
  // This band's first quad row at or after qy (a multiple of 2).
  auto own_row = [&](int64_t qy) {
    const int64_t k = qy / stripe, own = k + (band - k % bands + bands) % bands;
    return own == k ? qy : own * stripe;
  };
  int64_t qy_first = py_lo & ~int64_t(1);
  if (bands > 1) {
    qy_first = own_row(qy_first);
    if (qy_first > py_hi) return;  // no row of this band: skip the set-up too
  }

  const double darea = double(area);
  const double d0 = depth_[i0], d01 = depth_[i1] - d0, d02 = depth_[i2] - d0;
  const double iw0 = inv_w_[i0], iw1 = inv_w_[i1], iw2 = inv_w_[i2];
  // Floor of sum_j b_j / w_j: it is >= min 1/w_j inside the triangle, but a
  // helper beyond the plane's vanishing line would divide by <= 0.
  const double q_floor = std::min({iw0, iw1, iw2}) * 0x1p-8;
  // Interpolation::Planes: the planes' coefficients per edge function.
  const bool planes = config_.interpolation == Interpolation::Planes;
  const double k0 = iw0 / darea, k1 = iw1 / darea, k2 = iw2 / darea;
  const double kd1 = d01 / darea, kd2 = d02 / darea;
  const double* va = &poly_[size_t(i0) * stride_];
  const double* vb = &poly_[size_t(i1) * stride_];
  const double* vc = &poly_[size_t(i2) * stride_];
  const uint32_t comps = varyings_ * 4;
  // The varyings' differences to vertex 0, once per triangle (the same
  // double operations the per-lane formula would repeat).
  // A component equal at the three vertices (the (0, 0, 0, 1) a vertex
  // output of fewer than 4 components unpacks to, a constant colour) is
  // written as that value without the per-lane formula: with r1, r2 finite
  // (q >= q_floor > 0), a + r1 (+-0) + r2 (+-0) is a, except that a = -0
  // gives +0, so -0 takes the formula. Bit for bit what the formula gives.
  varying_.clear();
  flat_.clear();
  for (uint32_t k = 0; k < comps; ++k) {
    const double to1 = vb[k] - va[k], to2 = vc[k] - va[k];
    if (to1 == 0 && to2 == 0 && !(va[k] == 0 && std::signbit(va[k]))) {
      flat_.push_back({k, float(va[k])});
      continue;
    }
    // Each of the formula's three terms as a vector of the quad's lanes,
    // so a quad's component is two multiplies and two adds of memory.
    double* lanes = &varying_lanes_[varying_.size() * kVaryingLaneDoubles];
    std::fill_n(lanes, 4, va[k]);
    std::fill_n(lanes + 4, 4, to1);
    std::fill_n(lanes + 8, 4, to2);
    varying_.push_back(k);
  }
  const uint32_t* const varying_components = varying_.data();
  const double* const varying_lanes = varying_lanes_.data();
  const size_t varying_count = varying_.size();

  // Edge functions step from quad to quad (one pixel is kOne in fixed
  // point). They are integers below 2^50 (see the top), so they are held in
  // double, where the steps are exact too (a step of several quads at once
  // as well): the coverage tests compare the same integers, and the lane
  // arithmetic below needs no conversion. They and the Planes interpolation
  // are vectors of the quad's four lanes.
  const double step[3] = {double(e0.a * kOne), double(e1.a * kOne), double(e2.a * kOne)};
  const double e_min[3] = {double(e0.min), double(e1.min), double(e2.min)};
  const Edge* edges[3] = {&e0, &e1, &e2};
  const int64_t qx_last = px_hi & ~int64_t(1);  // the x of a row's last quad
  const bool whole = config_.whole_quads;
  const uint32_t triangle_number = uint32_t(stats_.triangles_in - 1);
  const int64_t qx0 = px_lo & ~int64_t(1);  // every row's first quad
  // A quad's lanes inside the framebuffer (bit l for lane l): all but on
  // its last column (odd width) or row (odd height).
  const uint32_t x_inside = qx_last + 1 < W ? 0xFu : 0x5u;
  uint64_t quads = 0, live = 0;  // into stats_ at the end
  Lanes4d row_e[3];
  int64_t qy_row = -1;  // the row row_e is for (none yet)
  for (int64_t qy = qy_first; qy <= py_hi; qy += 2) {
    if (bands > 1 && (qy = own_row(qy)) > py_hi) break;
    // e[k][l]: edge k at lane l's pixel centre, for the quad at qx; the
    // row's first quad steps exactly from the last row's (by b per row).
    if (qy_row < 0)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 4; ++l)
          row_e[k][l] = double(edges[k]->at((qx0 + (l & 1)) * kOne + kHalf, (qy + (l >> 1)) * kOne + kHalf));
    else
      for (int k = 0; k < 3; ++k) {
        const double down = double((qy - qy_row) * edges[k]->b * kOne);
        row_e[k] += down;
      }
    qy_row = qy;
    const bool last_row = qy + 1 >= H;
    const uint32_t row_inside = last_row ? x_inside & 0x3u : x_inside;
    // The row's lanes' y (the last row's second clamped to the framebuffer).
    const uint16_t y_top = uint16_t(qy), y_bottom = uint16_t(std::min(qy + 1, H - 1));
    const lanes::Lanes4u16 row_y = {y_top, y_top, y_bottom, y_bottom};
    Lanes4d e[3] = {row_e[0], row_e[1], row_e[2]};
    for (int64_t block_x = qx0; block_x <= px_hi; block_x += 2 * kBlockQuads) {
      // Coverage per block of kBlockQuads quads (one quad row): an edge
      // function is linear, so over the block's pixel centres it is least
      // and greatest at the corners. A block outside an edge at all four is
      // empty and skipped in one step; one inside every edge at all four
      // (and inside the framebuffer) is fully covered and needs no per-lane
      // test. The quads are visited in order, so the emission order is
      // unchanged. e is for the block's first quad.
      const int64_t last = std::min(block_x + 2 * (kBlockQuads - 1), qx_last);
      bool empty = false, full = last + 1 < W && !last_row;
      for (int k = 0; k < 3; ++k) {
        const double right = double(last - block_x) * step[k];
        const double c[4] = {e[k][0], e[k][2], e[k][1] + right, e[k][3] + right};
        const double lo = std::min({c[0], c[1], c[2], c[3]}), hi = std::max({c[0], c[1], c[2], c[3]});
        empty = empty || hi < e_min[k];
        full = full && lo >= e_min[k];
      }
      ++(empty ? stats_.blocks_empty : full ? stats_.blocks_full : stats_.blocks_partial);
      if (empty) {
        for (int k = 0; k < 3; ++k) e[k] += double(2 * kBlockQuads) * step[k];
        continue;
      }
      for (int64_t qx = block_x; qx <= last; qx += 2, e[0] += 2 * step[0], e[1] += 2 * step[1], e[2] += 2 * step[2]) {
        // Bit l: lane l is a live pixel.
        uint32_t covered = 0xF;
        if (!full) {
          // & rather than &&: no branch per test.
          const Lanes4i inside = (e[0] >= e_min[0]) & (e[1] >= e_min[1]) & (e[2] >= e_min[2]);
          covered = uint32_t((inside[0] & 1) | (inside[1] & 2) | (inside[2] & 4) | (inside[3] & 8));
          if (qx == qx_last) covered &= row_inside;  // the framebuffer's last column
          else if (last_row) covered &= 0x3u;
          if (covered == 0) continue;
        }
        const uint32_t ncovered = kLiveLanes[covered];

        // Lane l's depth and perspective-corrected barycentrics, by the
        // configured rule.
        Lanes4d depth_d, r1, r2;
        if (planes) {
          depth_d = d0 + e[1] * kd1 + e[2] * kd2;
          const Lanes4d p1 = e[1] * k1, p2 = e[2] * k2, sum = e[0] * k0 + p1 + p2;
          const Lanes4d q = 1.0 / (sum < q_floor ? q_floor : sum);  // std::max(sum, q_floor)
          r1 = p1 * q;
          r2 = p2 * q;
        } else {
          for (uint32_t l = 0; l < 4; ++l) {
            const double b0 = e[0][l] / darea;
            const double b1 = e[1][l] / darea;
            const double b2 = e[2][l] / darea;
            depth_d[l] = d0 + b1 * d01 + b2 * d02;
            const double p0 = b0 * iw0, p1 = b1 * iw1, p2 = b2 * iw2;
            const double q = std::max(p0 + p1 + p2, q_floor);
            r1[l] = p1 / q;
            r2[l] = p2 / q;
          }
        }
        // std::clamp(d, 0.0, 1.0) per lane (a NaN stays NaN, -0 stays -0).
        const Lanes4f depth = __builtin_convertvector(depth_d < 0.0 ? 0.0 : (1.0 < depth_d ? 1.0 : depth_d), Lanes4f);
        if (!whole && batch_.count + 4 > batch_.capacity) deliver();
        const uint32_t cap = batch_.capacity;
        const uint32_t base = batch_.count;
        if (batch_.starts.empty() || batch_.starts.back().triangle != triangle_number)
          batch_.starts.push_back({base, triangle_number});
        // The batch's arrays, once: a store through uint8_t (live) could
        // otherwise alias the vectors' own pointers.
        float* const out = batch_.values.data() + base;
        uint16_t* const out_x = batch_.x.data() + base;
        uint16_t* const out_y = batch_.y.data() + base;
        uint8_t* const out_live = batch_.live.data() + base;
        float* const out_depth = batch_.depth.data() + base;
        if (whole) {
          // The lanes' x (the last column's right one clamped to the
          // framebuffer), y and live flags four at a time.
          const uint16_t x_left = uint16_t(qx), x_right = uint16_t(std::min(qx + 1, W - 1));
          const lanes::Lanes4u16 quad_x = {x_left, x_right, x_left, x_right};
          std::memcpy(out_x, &quad_x, sizeof quad_x);
          std::memcpy(out_y, &row_y, sizeof row_y);
          std::memcpy(out_live, &kLiveBytes[covered], 4);
          std::memcpy(out_depth, &depth, sizeof depth);
          // The four lanes of a component as one vector.
          for (size_t j = 0; j < varying_count; ++j) {
            const double* lanes = varying_lanes + j * kVaryingLaneDoubles;
            Lanes4d from, to1, to2;
            std::memcpy(&from, lanes, sizeof from);
            std::memcpy(&to1, lanes + 4, sizeof to1);
            std::memcpy(&to2, lanes + 8, sizeof to2);
            const Lanes4f v = __builtin_convertvector(from + r1 * to1 + r2 * to2, Lanes4f);
            std::memcpy(out + size_t(varying_components[j]) * cap, &v, sizeof v);
          }
          for (const Flat& f : flat_) std::fill_n(out + size_t(f.component) * cap, 4, f.value);
        } else {
          // Only the covered lanes, each at the next free lane (the same
          // values: a lane's results do not depend on where it is stored).
          for (uint32_t l = 0, j = 0; l < 4; ++l) {
            if (!(covered >> l & 1)) continue;
            out_x[j] = uint16_t(qx + (l & 1));
            out_y[j] = uint16_t(qy + (l >> 1));
            out_live[j] = 1;
            out_depth[j] = depth[l];
            for (size_t i = 0; i < varying_count; ++i) {
              const double* lanes = varying_lanes + i * kVaryingLaneDoubles;
              out[size_t(varying_components[i]) * cap + j] = float(lanes[0] + r1[l] * lanes[4] + r2[l] * lanes[8]);
            }
            for (const Flat& f : flat_) out[size_t(f.component) * cap + j] = f.value;
            ++j;
          }
        }
        batch_.count += whole ? 4 : ncovered;
        ++quads;
        live += ncovered;
        if (whole && batch_.count == batch_.capacity) deliver();
      }
    }
  }
  stats_.quads += quads;
  stats_.fragments_live += live;
}

void Rasterizer::raster_triangle(uint32_t i0, uint32_t i1, uint32_t i2) {
  if (bounding_) {  // bounds(): the pixels scan conversion would visit
    const CentreBox box = centre_box(fx_[i0], fy_[i0], fx_[i1], fy_[i1], fx_[i2], fy_[i2], config_.width,
                                     config_.height);
    if (box.empty()) return;
    const PixelBox b{uint32_t(box.px_lo), uint32_t(box.py_lo), uint32_t(box.px_hi), uint32_t(box.py_hi)};
    bounds_ = bounds_ ? PixelBox{std::min(bounds_->x0, b.x0), std::min(bounds_->y0, b.y0),
                                 std::max(bounds_->x1, b.x1), std::max(bounds_->y1, b.y1)}
                      : b;
    return;
  }
  namespace isa = formats::math::detail;
  using Variant = void (Rasterizer::*)(uint32_t, uint32_t, uint32_t);
  static const Variant variant = isa::best_batch_isa() == isa::BatchIsa::Avx2 ? &Rasterizer::scan_triangle_avx2
                                                                               : &Rasterizer::scan_triangle_baseline;
  (this->*variant)(i0, i1, i2);
}

void Rasterizer::scan_triangle_baseline(uint32_t i0, uint32_t i1, uint32_t i2) { scan_triangle(i0, i1, i2); }
SMASH_MATH_AVX2 void Rasterizer::scan_triangle_avx2(uint32_t i0, uint32_t i1, uint32_t i2) {
  scan_triangle(i0, i1, i2);
}

std::optional<PixelBox> Rasterizer::bounds(std::span<const float> v0, std::span<const float> v1,
                                           std::span<const float> v2) {
  bounding_ = true;
  struct Restore {  // also when triangle() throws
    bool& bounding;
    ~Restore() { bounding = false; }
  } restore{bounding_};
  bounds_.reset();
  triangle(v0, v1, v2);
  return bounds_;
}

void Rasterizer::deliver() {
  const uint32_t capacity = batch_.capacity;
  if (sink_) sink_(batch_);
  // The sink may have swapped in another batch (reset() gives arrays of the
  // capacity and varyings it records, so those two describe its shape).
  if (batch_.capacity != capacity || batch_.varyings != varyings_) batch_.reset(varyings_, capacity);
  batch_.count = 0;
  batch_.starts.clear();
}

void Rasterizer::flush() {
  if (batch_.count > 0) deliver();
}

}  // namespace smash
