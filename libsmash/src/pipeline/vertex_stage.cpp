#include "pipeline/vertex_stage.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace smash::detail {

using formats::PacketHeader;
using formats::PacketType;
using formats::Vec4;

VertexStage::VertexStage(const formats::Level& level0)
    : inputs_(level0.inputs),
      outputs_(level0.outputs),
      in_plan_(formats::plan_layout(level0.inputs)),
      out_plan_(formats::plan_layout(level0.outputs)),
      // All-f32 layouts (the common case) move words as they are: packing
      // an f32 is its bit pattern, and unpacking gives the missing
      // components (0, 0, 0, 1), which is all the round trip through a
      // packet changes.
      in_f32_(all_f32(level0.inputs, 0, level0.inputs.params.size())),
      out_f32_(all_f32(level0.outputs, 0, level0.outputs.params.size())) {}

void VertexStage::run(const PacketStream& host, const LevelUnits& units, ThreadPool& pool, const ProgramInputs& in,
                      ShadedVertices& out, VertexCounters* counters, PacketTrace* trace) {
  const uint32_t nin = uint32_t(inputs_.params.size()), nout = uint32_t(outputs_.params.size());
  std::vector<const uint32_t*> packets;
  host.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) {
    if (h.type == PacketType::Vertex) packets.push_back(p.data());
  });
  const uint32_t n = uint32_t(packets.size());
  out.registers = nout;
  out.count = n;
  out.values.resize(size_t(n) * nout * 4);  // every element is written below
  // The trace shows the packed words, so it takes the packing path.
  const bool out_f32 = out_f32_ && !trace;
  std::vector<uint32_t> out_words(trace ? size_t(n) * out_plan_.words : 0);
  const uint32_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<Stats> unit_stats(pool.size());
  batches_.resize(pool.size());
  pool.parallel_for(chunks, [&](uint32_t chunk, uint32_t worker) {
    const uint32_t first = chunk * kChunk, count = std::min(kChunk, n - first);
    // Every input of every lane is written below, and run() writes every
    // output of a vertex level's lanes (all live, none killed).
    Batch& b = batches_[worker];
    b.reshape(count, nin, nout);
    std::vector<Vec4> values(nin);
    for (uint32_t v = 0; v < count; ++v) {
      if (in_f32_) {
        const uint32_t* words = packets[first + v];
        for (uint32_t r = 0; r < nin; ++r) {
          const uint32_t comps = inputs_.params[r].components, at = in_plan_.params[r].byte_offset / 4;
          for (uint32_t c = 0; c < 4; ++c)
            b.in(r, c, v) = c < comps ? std::bit_cast<float>(words[at + c]) : (c == 3 ? 1.0f : 0.0f);
        }
        continue;
      }
      formats::unpack_packet(inputs_, in_plan_, std::span(packets[first + v], in_plan_.words), values);
      for (uint32_t r = 0; r < nin; ++r)
        for (uint32_t c = 0; c < 4; ++c) b.in(r, c, v) = values[r][c];
    }
    units.workers[worker]->run(b, in.constants, in.textures, counters ? &unit_stats[worker] : nullptr);
    std::vector<Vec4> outs(nout);
    std::vector<uint32_t> words(out_plan_.words);
    for (uint32_t v = 0; v < count; ++v) {
      float* dst = &out.values[(size_t(first) + v) * nout * 4];
      if (out_f32) {
        for (uint32_t r = 0; r < nout; ++r) {
          const uint32_t comps = outputs_.params[r].components;
          for (uint32_t c = 0; c < 4; ++c) dst[4 * r + c] = c < comps ? b.out(r, c, v) : (c == 3 ? 1.0f : 0.0f);
        }
        continue;
      }
      for (uint32_t r = 0; r < nout; ++r)
        for (uint32_t c = 0; c < 4; ++c) outs[r][c] = b.out(r, c, v);
      // Through the packet the rasterizer receives (storage quantization).
      formats::pack_packet(outputs_, out_plan_, outs, words);
      formats::unpack_packet(outputs_, out_plan_, words, outs);
      if (trace) std::copy(words.begin(), words.end(), out_words.begin() + (size_t(first) + v) * out_plan_.words);
      for (uint32_t r = 0; r < nout; ++r) std::memcpy(dst + 4 * r, outs[r].data(), 16);
    }
  });
  if (trace) {
    trace->heading("vertex -> rasterizer");
    for (uint32_t v = 0; v < n; ++v)
      trace->packet({PacketType::Vertex, uint8_t(out_plan_.words), false, 0},
                    std::span<const uint32_t>(&out_words[size_t(v) * out_plan_.words], out_plan_.words), &outputs_);
  }
  if (counters) {
    counters->level.invocations += n;
    for (const Stats& s : unit_stats) {
      counters->level.instructions += s.lane_instructions;
      counters->level.texture_lookups += s.texture_lookups;
    }
    counters->to_raster.packets += n;
    counters->to_raster.words += uint64_t(n) * (1 + out_plan_.words);
  }
}

}  // namespace smash::detail
