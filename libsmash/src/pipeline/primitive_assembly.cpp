#include "pipeline/primitive_assembly.h"

namespace smash::detail {

using formats::PacketHeader;
using formats::PacketType;

std::vector<Primitive> read_primitives(const PacketStream& host, std::vector<uint32_t> elements) {
  std::vector<Primitive> prims;
  uint32_t vertices = 0;
  host.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) {
    if (h.type == PacketType::Vertex) {
      ++vertices;
    } else if (h.type == PacketType::BeginPrimitive) {
      prims.push_back({formats::PrimitiveMode(p[0]), vertices, 0, {}});
    } else if (h.type == PacketType::EndPrimitive && !prims.empty()) {
      prims.back().count = vertices - prims.back().first;
    }
  });
  if (elements.empty()) return prims;
  if (prims.empty()) throw std::invalid_argument("read_primitives: elements given for a stream without a primitive");
  Primitive& last = prims.back();
  for (uint32_t e : elements)
    if (e >= last.count)
      throw std::invalid_argument("read_primitives: element " + std::to_string(e) + " names no vertex of the " +
                                  std::to_string(last.count) + " the primitive sent");
  last.elements = std::move(elements);
  return prims;
}

}  // namespace smash::detail
