// Helpers of the pipeline stage tests: host streams of vertex packets and
// the modules of unit_test_util.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "formats/packet.h"
#include "smash/stream.h"
#include "unit_test_util.h"

namespace smash_test {

// A host stream: BeginPrimitive(mode), one Vertex packet per entry of
// `vertices` (each register's 4-tuple, packed by `layout`), EndPrimitive.
inline smash::PacketStream host_stream(const formats::PacketLayout& layout, const std::vector<Regs>& vertices,
                                       formats::PrimitiveMode mode = formats::PrimitiveMode::Triangles) {
  smash::PacketStream s;
  const uint32_t word = uint32_t(mode);
  s.push({formats::PacketType::BeginPrimitive, 1, false, 0}, std::span(&word, 1));
  const formats::LayoutPlan plan = formats::plan_layout(layout);
  std::vector<uint32_t> payload(plan.words);
  for (const Regs& v : vertices) {
    formats::pack_packet(layout, plan, v, payload);
    s.push({formats::PacketType::Vertex, uint8_t(payload.size()), false, 0}, payload);
  }
  s.push({formats::PacketType::EndPrimitive, 0, false, 0}, {});
  return s;
}

inline bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace smash_test
