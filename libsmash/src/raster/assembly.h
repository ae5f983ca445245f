// Primitive assembly, one triangle at a time: what assemble_triangles
// (smash/raster.h) returns as a list, without the list, for the pipeline's
// primitive assembly (pipeline/primitive_assembly.h). (Internal.)
#pragma once

#include <cstdint>

#include "formats/packet.h"

namespace smash::raster {

// Calls f(a, b, c) with the positions in the vertex sequence of each
// triangle of `mode` over `vertex_count` vertices, in order.
template <typename F>
void for_each_triangle(formats::PrimitiveMode mode, uint32_t vertex_count, F&& f) {
  switch (mode) {
    case formats::PrimitiveMode::Triangles:
      // Groups of three; leftover vertices are ignored.
      for (uint32_t i = 0; i + 3 <= vertex_count; i += 3) f(i, i + 1, i + 2);
      break;
    case formats::PrimitiveMode::TriangleStrip:
      // Triangle i is (i, i+1, i+2); odd ones swap their first two vertices
      // so every triangle of the strip keeps the first one's winding.
      for (uint32_t i = 0; i + 3 <= vertex_count; ++i) {
        if (i % 2 == 0)
          f(i, i + 1, i + 2);
        else
          f(i + 1, i, i + 2);
      }
      break;
    case formats::PrimitiveMode::TriangleFan:
      // (0, i+1, i+2): every triangle shares vertex 0.
      for (uint32_t i = 0; i + 3 <= vertex_count; ++i) f(0, i + 1, i + 2);
      break;
  }
}

// How many triangles for_each_triangle makes.
inline uint32_t triangle_count(formats::PrimitiveMode mode, uint32_t vertex_count) {
  if (mode == formats::PrimitiveMode::Triangles) return vertex_count / 3;
  return vertex_count >= 3 ? vertex_count - 2 : 0;
}

}  // namespace smash::raster
