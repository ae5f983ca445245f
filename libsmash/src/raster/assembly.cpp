// Primitive assembly: the triangles of a vertex sequence (raster/assembly.h).
#include "raster/assembly.h"

#include <array>
#include <cstdint>
#include <vector>

#include "smash/raster.h"

namespace smash {

std::vector<std::array<uint32_t, 3>> assemble_triangles(formats::PrimitiveMode mode, uint32_t vertex_count) {
  std::vector<std::array<uint32_t, 3>> tris;
  tris.reserve(raster::triangle_count(mode, vertex_count));
  raster::for_each_triangle(mode, vertex_count, [&](uint32_t a, uint32_t b, uint32_t c) { tris.push_back({a, b, c}); });
  return tris;
}

}  // namespace smash
