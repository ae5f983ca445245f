// The vertex stage (pipeline/vertex_stage.h): one invocation per Vertex
// packet, outputs as the rasterizer unpacks them, the same bits for every
// thread count, and the counters and trace of the vertex -> rasterizer
// stream.
#include <gtest/gtest.h>

#include "pipeline/thread_pool.h"
#include "pipeline/vertex_stage.h"
#include "pipeline_test_util.h"

using namespace smash_test;
using smash::detail::LevelUnits;
using smash::detail::ShadedVertices;
using smash::detail::ThreadPool;
using smash::detail::VertexCounters;
using smash::detail::VertexStage;

namespace {

// o0 = i0 + i1, o1 = i1 * c0, o2 (the position) = i2.
const std::string kProgram = "  ADD o0, i0, i1\n  MUL o1, i1, c0\n  MOV o2, i2\n";
const std::string kConsts = ".const c0 0.5 2 -1 3\n";

std::vector<Regs> vertices(uint32_t n) {
  std::vector<Regs> v;
  for (uint32_t i = 0; i < n; ++i)
    v.push_back({{float(i), 1, 2, 3}, {0.25f * float(i % 5), -float(i % 3), 1.0f / float(1 + i), 4}, {1, 2, 3, 1}});
  return v;
}

LevelUnits units_of(const formats::Module& m, uint32_t threads) {
  LevelUnits u;
  u.engine = smash::make_level_engine(smash::EngineKind::Interpreter, m, 0, "test", smash::Precision::Accurate);
  for (uint32_t t = 0; t < threads; ++t) u.workers.push_back(u.engine->make_worker());
  return u;
}

struct StageRun {
  ShadedVertices out;
  VertexCounters counted;
  smash::detail::PacketTrace trace;
};

StageRun run(const formats::Module& m, const std::vector<Regs>& in, uint32_t threads, bool trace = false) {
  LevelUnits units = units_of(m, threads);
  ThreadPool pool(threads);
  VertexStage stage(m.levels[0]);
  StageRun r;
  r.trace.set_limit(1000000);
  stage.run(host_stream(m.levels[0].inputs, in), units, pool, {m.constants, nullptr}, r.out, &r.counted,
            trace ? &r.trace : nullptr);
  return r;
}

}  // namespace

TEST(VertexStage, ShadesEveryVertexPacketOnce) {
  const formats::Module m = load(vertex_text(kConsts, kProgram));
  const uint32_t n = 2 * VertexStage::kChunk + 37;  // several work items, the last one partial
  const std::vector<Regs> in = vertices(n);
  const StageRun r = run(m, in, 1);
  ASSERT_EQ(r.out.count, n);
  ASSERT_EQ(r.out.registers, 3u);
  for (uint32_t v = 0; v < n; ++v) {
    std::span<const float> o = r.out.vertex(v);
    for (uint32_t c = 0; c < 4; ++c) {
      ASSERT_EQ(o[c], in[v][0][c] + in[v][1][c]) << v;
      ASSERT_EQ(o[4 + c], in[v][1][c] * m.constants[0][c]) << v;
      ASSERT_EQ(o[8 + c], in[v][2][c]) << v;
    }
  }
  EXPECT_EQ(r.counted.level.invocations, n);
  EXPECT_EQ(r.counted.level.instructions, 3u * n);  // every lane runs all three
  EXPECT_EQ(r.counted.level.texture_lookups, 0u);
  EXPECT_EQ(r.counted.to_raster.packets, n);
  EXPECT_EQ(r.counted.to_raster.words, n * (1u + 12u));  // a header and three f32x4
}

TEST(VertexStage, OutputsAreTheSameBitsForEveryThreadCount) {
  const formats::Module m = load(vertex_text(kConsts, kProgram));
  const std::vector<Regs> in = vertices(3 * VertexStage::kChunk + 1);
  const StageRun one = run(m, in, 1);
  for (uint32_t threads : {2u, 3u, 5u}) {
    const StageRun many = run(m, in, threads);
    EXPECT_TRUE(same_bits(many.out.values, one.out.values)) << threads << " threads";
    EXPECT_EQ(many.counted.level.instructions, one.counted.level.instructions) << threads << " threads";
  }
}

TEST(VertexStage, OutputsGoThroughTheirStorage) {
  // o0 stored as normalized u8 with 2 components: clamped to [0, 1], rounded
  // to a code, the missing components (0, 1) as unpacking gives them.
  std::string text = vertex_text(kConsts, kProgram);
  const std::string f32 = ".output \"r\" param f32x4";
  text.replace(text.find(f32), f32.size(), ".output \"r\" param u8x2");
  const formats::Module m = load(text);
  const std::vector<Regs> in = {{{0.3f, -2, 9, 9}, {0, 0, 0, 0}, {0, 0, 0, 1}}};
  const StageRun r = run(m, in, 1, true);
  std::span<const float> o = r.out.vertex(0);
  EXPECT_EQ(o[0], formats::storage_round_trip(0.3f, formats::Storage::U8, true));
  EXPECT_EQ(o[1], 0.0f);  // -2 clamped
  EXPECT_EQ(o[2], 0.0f);
  EXPECT_EQ(o[3], 1.0f);
  // One header and 1 + 4 + 4 payload words (the u8x2 takes a word).
  EXPECT_EQ(r.counted.to_raster.words, 10u);
}

TEST(VertexStage, TracesTheStreamItSends) {
  const formats::Module m = load(vertex_text(kConsts, kProgram));
  const StageRun r = run(m, vertices(3), 2, true);
  const std::string& t = r.trace.text();
  EXPECT_EQ(t.rfind("vertex -> rasterizer\nVERTEX [12 words] r=(", 0), 0u) << t;
  size_t lines = 0;
  for (size_t at = t.find("VERTEX ["); at != std::string::npos; at = t.find("VERTEX [", at + 1)) ++lines;
  EXPECT_EQ(lines, 3u);
  // Without a trace the stage records nothing and gives the same outputs.
  const StageRun plain = run(m, vertices(3), 2);
  EXPECT_TRUE(plain.trace.text().empty());
  EXPECT_TRUE(same_bits(plain.out.values, r.out.values));
}

TEST(VertexStage, PacketsOtherThanVerticesAreNotShaded) {
  const formats::Module m = load(vertex_text(kConsts, kProgram));
  smash::PacketStream s = host_stream(m.levels[0].inputs, vertices(4));
  const uint32_t word = 0;
  s.push({formats::PacketType::BeginPrimitive, 1, false, 0}, std::span(&word, 1));
  s.push({formats::PacketType::EndPrimitive, 0, false, 0}, {});
  LevelUnits units = units_of(m, 1);
  ThreadPool pool(1);
  VertexStage stage(m.levels[0]);
  ShadedVertices out;
  VertexCounters counted;
  stage.run(s, units, pool, {m.constants, nullptr}, out, &counted, nullptr);
  EXPECT_EQ(out.count, 4u);
  EXPECT_EQ(counted.level.invocations, 4u);
}
