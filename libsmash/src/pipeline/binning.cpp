#include "pipeline/binning.h"

#include <stdexcept>
#include <string>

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

void Bins::add(uint32_t triangle, const PixelBox& box) {
  // The box lies within the framebuffer, so within the grid.
  for (uint32_t cy = box.y0 / grid_.size; cy <= box.y1 / grid_.size; ++cy)
    for (uint32_t cx = box.x0 / grid_.size; cx <= box.x1 / grid_.size; ++cx)
      bins_[size_t(cy) * grid_.columns() + cx].push_back(triangle);
}

}  // namespace smash::detail
