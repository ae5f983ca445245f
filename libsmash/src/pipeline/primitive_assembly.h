// Primitive assembly: the primitives of the host stream to triangles (the
// numbers of their vertices, in primitive order) for binning and the
// rasterizer, which clips them (raster/clip.h). The triangles of a mode are
// assemble_triangles' (smash/raster.h), made one at a time
// (raster/assembly.h). (Internal to libsmash.)
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/packet.h"
#include "raster/assembly.h"
#include "smash/raster.h"
#include "smash/stream.h"

namespace smash::detail {

// One BeginPrimitive .. EndPrimitive of the host stream.
struct Primitive {
  formats::PrimitiveMode mode = formats::PrimitiveMode::Triangles;
  // Its vertices: the Vertex packets first .. first + count - 1 of the stream.
  uint32_t first = 0, count = 0;
  // The vertices it references, in order, each relative to `first`
  // (draw_elements, which sends each distinct index once); empty: every
  // vertex once, in order.
  std::vector<uint32_t> elements;
  // How many vertex references the primitive's mode assembles.
  uint32_t references() const { return elements.empty() ? count : uint32_t(elements.size()); }
};

// The primitives of `host`, in order. `elements` (may be empty) become the
// element list of the last one: the primitive draw_elements sent. Throws
// std::invalid_argument for an element naming no vertex of that primitive.
std::vector<Primitive> read_primitives(const PacketStream& host, std::vector<uint32_t> elements);

// Calls sink(v0, v1, v2) with the vertex numbers (in the vertex stage's
// order, ShadedVertices::vertex) of each triangle, the primitives in order
// and each one's triangles in the order its mode makes them.
template <typename Sink>
void assemble(std::span<const Primitive> primitives, Sink&& sink) {
  for (const Primitive& p : primitives) {
    auto vertex = [&](uint32_t reference) { return p.first + (p.elements.empty() ? reference : p.elements[reference]); };
    raster::for_each_triangle(p.mode, p.references(),
                              [&](uint32_t a, uint32_t b, uint32_t c) { sink(vertex(a), vertex(b), vertex(c)); });
  }
}

// How many triangles assemble hands on.
inline uint64_t triangle_count(std::span<const Primitive> primitives) {
  uint64_t n = 0;
  for (const Primitive& p : primitives) n += raster::triangle_count(p.mode, p.references());
  return n;
}

}  // namespace smash::detail
