// The vertex stage: Vertex packets in (the host stream, payloads packed by
// level 0's input layout), shaded vertices out (level 0's outputs as the
// rasterizer unpacks them from the vertex -> rasterizer stream). Each
// packet is one vertex invocation; how often a vertex is referenced is the
// primitive assembly's business (primitive_assembly.h). (Internal.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "formats/packet.h"
#include "pipeline/packet_trace.h"
#include "pipeline/stage.h"
#include "pipeline/thread_pool.h"
#include "smash/context.h"
#include "smash/shader_unit.h"
#include "smash/stream.h"

namespace smash::detail {

// Every vertex's outputs, in the order of the Vertex packets.
struct ShadedVertices {
  uint32_t registers = 0;  // output registers per vertex
  uint32_t count = 0;      // vertices
  // Vertex v, register r, component c: values[(v * registers + r) * 4 + c].
  std::vector<float> values;
  std::span<const float> vertex(uint32_t v) const {
    return std::span<const float>(values).subspan(size_t(v) * registers * 4, size_t(registers) * 4);
  }
};

// What one run of the stage counted.
struct VertexCounters {
  LevelStats level;        // level 0: invocations = vertices shaded
  StreamStats to_raster;  // the vertex -> rasterizer stream
};

class VertexStage {
 public:
  // Vertices per work item: a pool thread shades this many in one batch.
  static constexpr uint32_t kChunk = 256;

  explicit VertexStage(const formats::Level& level0);

  // Shades the Vertex packets of `host` across `pool`, work items of pool
  // worker w on units.workers[w], into `out`. Adds to `counters` when given;
  // records the vertex -> rasterizer stream into `trace` when given.
  void run(const PacketStream& host, const LevelUnits& units, ThreadPool& pool, const ProgramInputs& in,
           ShadedVertices& out, VertexCounters* counters, PacketTrace* trace);

 private:
  formats::PacketLayout inputs_, outputs_;
  formats::LayoutPlan in_plan_, out_plan_;
  bool in_f32_, out_f32_;
  // Per pool worker, kept from run to run so their memory is reused.
  std::vector<Batch> batches_;
};

}  // namespace smash::detail
