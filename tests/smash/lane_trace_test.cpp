// The interpreter's lane tracer (unit/lane_trace.h, smash/shader_trace.h):
// for one lane of a quad, every instruction dispatched with whether the lane
// was active, the IF arm it took, its loop iterations and its KIL, and the
// outputs, which equal the untraced run's bits.
#include <gtest/gtest.h>

#include <cstring>

#include "unit/lane_trace.h"
#include "unit_test_util.h"

namespace {

using namespace smash_test;

// Lanes with i0.x != 0 take the IF (o0 = c0) and the others the ELSE
// (o0 = c1); the loop runs i0.y times; i0.z < 0 kills the lane.
const std::string kProgram = fragment_text(".const c0 1 2 3 4\n.const c1 5 6 7 8\n.const c2 1 0 0 0\n",
                                           "  IF i0.x\n"
                                           "    MOV o0, c0\n"
                                           "  ELSE\n"
                                           "    MOV o0, c1\n"
                                           "  ENDIF\n"
                                           "  MOV r0.x, i0.y\n"
                                           "  LOOP\n"
                                           "    SLT r1.x, r0.x, c2.x\n"  // leave once r0.x < 1
                                           "    BRK r1.x\n"
                                           "    ADD r0.x, r0.x, -c2.x\n"
                                           "  ENDLOOP\n"
                                           "  KIL i0.zzzz\n"
                                           "  MOV o1, i2\n  MOV o2, i3\n");

smash::Batch quad() {
  smash::Batch b(4, 4, 3);
  const float x[4] = {1, 0, 1, 0}, y[4] = {0, 3, 1, 2}, z[4] = {1, 1, -1, 1};
  for (uint32_t l = 0; l < 4; ++l) {
    b.in(0, 0, l) = x[l];
    b.in(0, 1, l) = y[l];
    b.in(0, 2, l) = z[l];
  }
  b.live.assign(4, 1);
  return b;
}

TEST(LaneTrace, ArmsLoopsKillsAndOutputsOfOneLane) {
  const formats::Module m = load(kProgram);
  for (smash::Precision p : kAllModes) {
    SCOPED_TRACE(std::string(smash::precision_name(p)));
    auto tracer = smash::interpreter::make_lane_tracer(m, 1, "test", p, {});
    smash::ShaderUnit unit(m, 1, "test", p);
    smash::Batch plain = quad();
    unit.run(plain, m.constants);
    const auto& code = m.levels[1].program.code;
    for (uint32_t lane = 0; lane < 4; ++lane) {
      SCOPED_TRACE(lane);
      smash::Batch b = quad();
      const smash::ProgramTrace t = tracer->trace(b, m.constants, nullptr, lane);
      const bool takes_if = lane == 0 || lane == 2;
      bool saw_if = false, saw_else_mov = false;
      for (const smash::TraceStep& s : t.steps) {
        const formats::Instruction& in = code[s.pc];
        if (in.op == formats::Opcode::If) {
          saw_if = true;
          EXPECT_TRUE(s.active);
          EXPECT_EQ(s.active_after, takes_if);
        }
        // The MOVs of the two arms: the lane is active in its own arm only
        // (every arm runs: some lane of the quad takes each).
        if (in.op == formats::Opcode::Mov && in.dst.file == formats::RegFile::Output && in.dst.index == 0) {
          const bool then_arm = in.src[0].index == 0;
          EXPECT_EQ(s.active, then_arm == takes_if);
          if (!then_arm) saw_else_mov = true;
          if (s.active) {
            EXPECT_EQ(s.values[0], then_arm ? 1.0 : 5.0);
          }
        }
        if (in.op == formats::Opcode::Kil) {
          EXPECT_EQ(s.killed_after, lane == 2);
        }
      }
      EXPECT_TRUE(saw_if);
      EXPECT_TRUE(saw_else_mov);
      ASSERT_EQ(t.loops.size(), 1u);
      EXPECT_EQ(t.loops[0].iterations, uint32_t(quad().in(0, 1, lane)));
      EXPECT_EQ(t.killed, lane == 2);
      EXPECT_EQ(t.inputs.at(0).name, "a");
      EXPECT_EQ(t.outputs.at(0).name, "fc");
      // The traced outputs are the untraced run's bits (a killed lane's
      // are not written by either).
      if (lane != 2)
        for (uint32_t r = 0; r < 3; ++r)
          for (uint32_t c = 0; c < 4; ++c) {
            const float traced = float(t.outputs[r].value[c]), ran = plain.out(r, c, lane);
            EXPECT_EQ(std::memcmp(&traced, &ran, sizeof(float)), 0) << r << "." << c;
          }
    }
  }
}

TEST(LaneTrace, RefusesALaneOutsideTheBatch) {
  const formats::Module m = load(kProgram);
  auto tracer = smash::interpreter::make_lane_tracer(m, 1, "test", smash::Precision::Accurate, {});
  smash::Batch b = quad();
  EXPECT_THROW(tracer->trace(b, m.constants, nullptr, 4), std::invalid_argument);
}

}  // namespace
