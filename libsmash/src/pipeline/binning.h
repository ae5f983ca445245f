// Binning: triangles into the framebuffer's tiles, so that each tile can be
// rasterized, shaded and composited on its own (by any thread) with only
// the triangles that may cover it, in primitive order. (Internal.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "smash/raster.h"

namespace smash::detail {

// The framebuffer cut into square tiles of `size` pixels (even, so quads
// stay whole), row-major; the last column and row may reach past the edge.
struct TileGrid {
  uint32_t width = 0, height = 0, size = 64;
  uint32_t columns() const { return (width + size - 1) / size; }
  uint32_t rows() const { return (height + size - 1) / size; }
  uint32_t count() const { return columns() * rows(); }
  // Tile t's pixels: [x0, x1) x [y0, y1), edges even, clipped to nothing.
  struct Rect {
    uint32_t x0, y0, x1, y1;
  };
  Rect rect(uint32_t t) const {
    const uint32_t cx = t % columns(), cy = t / columns();
    return {cx * size, cy * size, (cx + 1) * size, (cy + 1) * size};
  }
};

class Bins {
 public:
  explicit Bins(TileGrid grid) { reset(grid); }
  // Empties every tile, for `grid` (its lists keep their memory, for the
  // next draw). Throws std::invalid_argument for an odd tile size.
  void reset(TileGrid grid);

  // Adds triangle `triangle` (its number, in primitive order) to every tile
  // that holds a pixel of `box`: Rasterizer::bounds, the pixels its scan
  // conversion visits, so each tile gets exactly the triangles that may
  // emit quads there (a tile's even edges keep quads whole).
  void add(uint32_t triangle, const PixelBox& box);

  const TileGrid& grid() const { return grid_; }
  // The triangles of tile t, in the order added.
  std::span<const uint32_t> tile(uint32_t t) const { return bins_[t]; }

 private:
  TileGrid grid_;
  std::vector<std::vector<uint32_t>> bins_;
};

// Binning in parallel: consecutive ranges of the triangles, each added to
// its own Bins (over one grid), `parts` in range order. Tile t's triangles
// are then each part's list for t, one after the other: the list one Bins
// adding every triangle in order would hold. Returns it: the part's own
// list when there is one part, else gathered into `scratch`.
std::span<const uint32_t> gather_tile(std::span<const Bins> parts, uint32_t t, std::vector<uint32_t>& scratch);

}  // namespace smash::detail
