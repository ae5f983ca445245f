#include "pipeline/binning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "smash/raster.h"

namespace smash::detail {

void Bins::reset(TileGrid grid) {
  if (grid.size == 0 || grid.size % 2 != 0)
    throw std::invalid_argument("Bins: tiles of " + std::to_string(grid.size) + " pixels; the size must be even");
  grid_ = grid;
  bins_.resize(grid.count());
  for (std::vector<uint32_t>& b : bins_) b.clear();
}

std::span<const uint32_t> gather_tile(std::span<const Bins> parts, uint32_t t, std::vector<uint32_t>& scratch) {
  if (parts.size() == 1) return parts[0].tile(t);
  scratch.clear();
  for (const Bins& p : parts) scratch.insert(scratch.end(), p.tile(t).begin(), p.tile(t).end());
  return scratch;
}

void Bins::add(uint32_t triangle, const float* p0, const float* p1, const float* p2) {
  const float* ps[3] = {p0, p1, p2};
  bool bounded = true;
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (const float* p : ps) {
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[3]) && double(p[3]) >= kMinW)) {
      bounded = false;
      break;
    }
    // The rasterizer's mapping to window coordinates (smash/raster.h).
    const double inv_w = 1.0 / double(p[3]);
    const double xw = (double(p[0]) * inv_w + 1.0) * 0.5 * grid_.width;
    const double yw = (1.0 - double(p[1]) * inv_w) * 0.5 * grid_.height;
    lo_x = std::min(lo_x, xw);
    hi_x = std::max(hi_x, xw);
    lo_y = std::min(lo_y, yw);
    hi_y = std::max(hi_y, yw);
  }
  uint32_t cx0 = 0, cy0 = 0, cx1 = grid_.columns(), cy1 = grid_.rows();  // tiles [c0, c1)
  if (bounded) {
    // Pixels whose centre may be inside, a pixel wider on every side.
    const double px_lo = std::floor(lo_x) - 1, px_hi = std::ceil(hi_x) + 1;
    const double py_lo = std::floor(lo_y) - 1, py_hi = std::ceil(hi_y) + 1;
    if (px_hi < 0 || py_hi < 0 || px_lo >= grid_.width || py_lo >= grid_.height) return;  // covers no pixel
    auto column = [&](double px) { return uint32_t(std::clamp(px, 0.0, double(grid_.width - 1))) / grid_.size; };
    auto row = [&](double py) { return uint32_t(std::clamp(py, 0.0, double(grid_.height - 1))) / grid_.size; };
    cx0 = column(px_lo);
    cx1 = column(px_hi) + 1;
    cy0 = row(py_lo);
    cy1 = row(py_hi) + 1;
  }
  for (uint32_t cy = cy0; cy < cy1; ++cy)
    for (uint32_t cx = cx0; cx < cx1; ++cx) bins_[size_t(cy) * grid_.columns() + cx].push_back(triangle);
}

}  // namespace smash::detail
