// Primitive assembly: the triangles of a vertex sequence.
#include <array>
#include <cstdint>
#include <vector>

#include "smash/raster.h"

namespace smash {

std::vector<std::array<uint32_t, 3>> assemble_triangles(formats::PrimitiveMode mode, uint32_t vertex_count) {
  std::vector<std::array<uint32_t, 3>> tris;
  switch (mode) {
    case formats::PrimitiveMode::Triangles:
      // Groups of three; leftover vertices are ignored.
      tris.reserve(vertex_count / 3);
      for (uint32_t i = 0; i + 3 <= vertex_count; i += 3) tris.push_back({i, i + 1, i + 2});
      break;
    case formats::PrimitiveMode::TriangleStrip:
      // Triangle i is (i, i+1, i+2); odd ones swap their first two vertices
      // so every triangle of the strip keeps the first one's winding.
      if (vertex_count >= 3) tris.reserve(vertex_count - 2);
      for (uint32_t i = 0; i + 3 <= vertex_count; ++i) {
        if (i % 2 == 0)
          tris.push_back({i, i + 1, i + 2});
        else
          tris.push_back({i + 1, i, i + 2});
      }
      break;
    case formats::PrimitiveMode::TriangleFan:
      // (0, i+1, i+2): every triangle shares vertex 0.
      if (vertex_count >= 3) tris.reserve(vertex_count - 2);
      for (uint32_t i = 0; i + 3 <= vertex_count; ++i) tris.push_back({0, i + 1, i + 2});
      break;
  }
  return tris;
}

}  // namespace smash
