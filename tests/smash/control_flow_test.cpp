// IF/ELSE/ENDIF and LOOP/BRK/ENDLOOP with divergent lanes, the Julia loop,
// and the instruction budget.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "unit_test_util.h"

using namespace smash_test;
using smash::Precision;

namespace {

const std::string kConsts = ".const c0 1 2 3 0\n.const c1 1 0 0 0\n";

class ControlFlow : public ::testing::TestWithParam<Precision> {};

TEST_P(ControlFlow, NestedIfElseWithDivergentLanes) {
  formats::Module m = load(vertex_text(kConsts,
                                       "  MOV r1, c0.w\n"
                                       "  IF i0.x\n"
                                       "    IF i0.y\n"
                                       "      MOV o0.x, c0.x\n"
                                       "    ELSE\n"
                                       "      MOV o0.x, c0.y\n"
                                       "      ADD r1.x, r1.x, c0.x\n"
                                       "    ENDIF\n"
                                       "    ADD r1.y, r1.y, c0.x\n"
                                       "  ELSE\n"
                                       "    MOV o0.x, c0.z\n"
                                       "    IF i0.y\n"
                                       "      MOV o0.y, c0.z\n"
                                       "    ENDIF\n"
                                       "  ENDIF\n"
                                       "  ADD r1.z, r1.z, c0.x\n"
                                       "  MOV o1, r1"));
  smash::ShaderUnit unit(m, 0, "if", GetParam());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Regs> lanes;
  for (uint32_t l = 0; l < 100; ++l)
    lanes.push_back({{l == 50 ? nan : float(l % 4), float(l % 3), 0, 0}, {}, {}});
  auto out = run(unit, m, lanes);
  for (uint32_t l = 0; l < 100; ++l) {
    bool x = l == 50 || l % 4 != 0, y = l % 3 != 0;
    Vec4 o0 = {x ? (y ? 1.0f : 2.0f) : 3.0f, (!x && y) ? 3.0f : 0.0f, 0, 0};
    Vec4 o1 = {(x && !y) ? 1.0f : 0.0f, x ? 1.0f : 0.0f, 1, 0};
    EXPECT_EQ(out[l][0], o0) << l;
    EXPECT_EQ(out[l][1], o1) << l;
  }
}

TEST_P(ControlFlow, IfWithNoActiveLaneIsSkipped) {
  formats::Module m = load(vertex_text(kConsts, "  IF i0.x\n    MOV o0, c0\n  ELSE\n    MOV o0, c1\n  ENDIF"));
  smash::ShaderUnit unit(m, 0, "skip", GetParam());
  smash::Stats st;
  auto out = run(unit, m, std::vector<Regs>(8, Regs{{0, 0, 0, 0}, {}, {}}), nullptr, &st);
  EXPECT_EQ(out[3][0], (Vec4{1, 0, 0, 0}));
  EXPECT_EQ(st.instructions, 4u);  // IF, ELSE, MOV, ENDIF: the IF body was jumped over
  st = {};
  out = run(unit, m, std::vector<Regs>(8, Regs{{1, 0, 0, 0}, {}, {}}), nullptr, &st);
  EXPECT_EQ(out[3][0], (Vec4{1, 2, 3, 0}));
  EXPECT_EQ(st.instructions, 4u);  // IF, MOV, ELSE, ENDIF
}

TEST_P(ControlFlow, LoopWithDivergentTripCounts) {
  formats::Module m = load(vertex_text(kConsts,
                                       "  MOV r0, c0.w\n"
                                       "  LOOP\n"
                                       "    ADD r0.x, r0.x, c1.x\n"
                                       "    SGE r1.x, r0.x, i0.x\n"
                                       "    IF r1.x\n"
                                       "      BRK r1.x\n"
                                       "    ENDIF\n"
                                       "    ADD r0.y, r0.y, c1.x\n"
                                       "  ENDLOOP\n"
                                       "  MOV o0, r0"));
  smash::ShaderUnit unit(m, 0, "loop", GetParam());
  std::vector<Regs> lanes;
  const uint32_t count = smash::kBatchWidth + 6;  // a full chunk and a partial one
  for (uint32_t l = 0; l < count; ++l) lanes.push_back({{float(l % 9), 0, 0, 0}, {}, {}});
  smash::Stats st;
  auto out = run(unit, m, lanes, nullptr, &st);
  for (uint32_t l = 0; l < count; ++l) {
    float n = std::max(1.0f, float(l % 9));
    EXPECT_EQ(out[l][0], (Vec4{n, n - 1, 0, 0})) << l;
  }
  EXPECT_EQ(st.batches, 2u);
}

TEST_P(ControlFlow, NestedLoopsAndBreakAtTop) {
  formats::Module m = load(vertex_text(kConsts,
                                       "  MOV r0, c0.w\n"
                                       "  LOOP\n"
                                       "    SGE r1.x, r0.x, i0.x\n"
                                       "    BRK r1.x\n"
                                       "    ADD r0.x, r0.x, c1.x\n"
                                       "    MOV r0.z, c0.w\n"
                                       "    LOOP\n"
                                       "      SGE r1.y, r0.z, i0.y\n"
                                       "      BRK r1.y\n"
                                       "      ADD r0.z, r0.z, c1.x\n"
                                       "      ADD r0.y, r0.y, c1.x\n"
                                       "    ENDLOOP\n"
                                       "  ENDLOOP\n"
                                       "  MOV o0, r0"));
  smash::ShaderUnit unit(m, 0, "nested", GetParam());
  std::vector<Regs> lanes;
  for (uint32_t l = 0; l < 20; ++l) lanes.push_back({{float(l % 4), float(l % 5), 0, 0}, {}, {}});
  auto out = run(unit, m, lanes);
  for (uint32_t l = 0; l < 20; ++l) {
    float a = float(l % 4), b = float(l % 5);
    EXPECT_EQ(out[l][0], (Vec4{a, a * b, a > 0 ? b : 0, 0})) << l;
  }
}

// Registers a program reads before writing them unconditionally start every
// run at 0, however the previous run of the same unit left them: here an
// accumulator read inside the loop, an output written only under an IF, and
// a temporary's component that only a conditional write reaches.
TEST_P(ControlFlow, RegistersReadBeforeWrittenStartAtZeroEveryRun) {
  formats::Module m = load(vertex_text(kConsts,
                                       "  MOV r2.x, c1.x\n"
                                       "  LOOP\n"
                                       "    SGE r1.x, r0.x, i0.x\n"
                                       "    BRK r1.x\n"
                                       "    ADD r0.x, r0.x, c1.x\n"
                                       "  ENDLOOP\n"
                                       "  IF i0.y\n"
                                       "    MOV o1.y, c0.z\n"
                                       "    MOV r2.y, c0.y\n"
                                       "  ENDIF\n"
                                       "  MOV o0.x, r0.x\n"
                                       "  MOV o0.y, r2.y\n"
                                       "  MOV o0.z, r2.x"));
  smash::ShaderUnit unit(m, 0, "zero", GetParam());
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<Regs> lanes;
    for (uint32_t l = 0; l < 130; ++l)
      lanes.push_back({{float((l + uint32_t(pass) * 5) % 7), float((l + uint32_t(pass)) % 2), 0, 0}, {}, {}});
    auto out = run(unit, m, lanes, nullptr, nullptr, {}, nullptr, 7.0f);
    for (uint32_t l = 0; l < 130; ++l) {
      const float n = lanes[l][0][0];
      const bool y = lanes[l][0][1] != 0.0f;
      EXPECT_EQ(out[l][0], (Vec4{n, y ? 2.0f : 0.0f, 1, 0})) << "pass " << pass << " lane " << l;
      EXPECT_EQ(out[l][1], (Vec4{0, y ? 3.0f : 0.0f, 0, 0})) << "pass " << pass << " lane " << l;
    }
  }
}

// A loop that keeps only a few lanes, scattered over the batch (some 8-lane
// groups with one lane left, some with none), with source modifiers and a
// swizzle that reads what the instruction writes: every lane's result is its
// own scalar computation.
TEST_P(ControlFlow, FewLanesLeftInALoopComputeExactly) {
  formats::Module m = load(vertex_text(kConsts,
                                       "  MOV r0, c0.w\n"
                                       "  MOV r3, i1\n"
                                       "  LOOP\n"
                                       "    SGE r1.x, r0.x, i0.x\n"
                                       "    BRK r1.x\n"
                                       "    ADD r0.x, r0.x, c1.x\n"
                                       "    ADD r0.y, r0.y, -|i1.x|\n"
                                       "    MOV r3.xy, r3.yx\n"
                                       "    MAD r3.zw, r3, c0.y, -r3.xyxy\n"
                                       "  ENDLOOP\n"
                                       "  MOV o0, r0\n"
                                       "  MOV o1, r3"));
  smash::ShaderUnit unit(m, 0, "few", GetParam());
  std::vector<Regs> lanes;
  auto trips = [](uint32_t l) { return l % 13 == 3 ? float(5 + l % 4) : float(l % 3); };
  for (uint32_t l = 0; l < 150; ++l)
    lanes.push_back({{trips(l), 0, 0, 0}, {-float(l % 5) * 0.25f, float(l % 3), 0.5f, -1.0f}, {}});
  auto out = run(unit, m, lanes);
  for (uint32_t l = 0; l < 150; ++l) {
    const int n = int(trips(l));
    Vec4 r3 = lanes[l][1];
    for (int k = 0; k < n; ++k) {
      std::swap(r3[0], r3[1]);
      r3[2] = r3[2] * 2.0f - r3[0];
      r3[3] = r3[3] * 2.0f - r3[1];
    }
    const float y = -float(n) * std::fabs(lanes[l][1][0]);
    EXPECT_EQ(out[l][0][0], float(n)) << l;
    EXPECT_FLOAT_EQ(out[l][0][1], y) << l;
    EXPECT_EQ(out[l][1], r3) << l;
  }
}

// libsh's `while (a && b)` (SLT, SLT, MIN, SEQ, BRK) and a body after it.
// Lanes leave at different iterations, some at once (a NaN bound makes SLT
// false), some at a second BRK whose condition is NaN (NaN counts as true).
// `reads_later` also reads the second SLT's temporary after the loop, so an
// interpreter that fuses the condition or drops dead writes must keep that
// one. Outputs and Stats must be those of the scalar program run in
// lock-step, instruction by instruction.
void check_while_loop(Precision precision, bool reads_later) {
  formats::Module m = load(vertex_text(kConsts, std::string("  MOV r0.x, c0.w\n"
                                                            "  MOV r1.x, c0.w\n"
                                                            "  LOOP\n"
                                                            "    SLT r2.x, r0.x, i0.x\n"
                                                            "    SLT r3.x, r1.x, i0.y\n"
                                                            "    MIN r2.x, r2.x, r3.x\n"
                                                            "    SEQ r2.x, r2.x, c0.w\n"
                                                            "    BRK r2.x\n"
                                                            "    ADD r0.x, r0.x, c1.x\n"
                                                            "    ADD r1.x, r1.x, c0.y\n"
                                                            "    MUL r1.y, r0.x, i0.z\n"
                                                            "    BRK r1.y\n"
                                                            "  ENDLOOP\n"
                                                            "  MOV o0.x, r0.x\n"
                                                            "  MOV o0.y, r1.x\n") +
                                                (reads_later ? "  MOV o0.z, r3.x\n" : "")));
  smash::ShaderUnit unit(m, 0, "while", precision);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Regs> lanes;
  for (uint32_t l = 0; l < 64; ++l)
    lanes.push_back({{l == 5 ? nan : float(l % 23), float(l % 17) * 3, l % 29 == 28 ? nan : 0.0f, 0}, {}, {}});
  smash::Stats st;
  auto out = run(unit, m, lanes, nullptr, &st);

  // The scalar program per lane, and its lock-step counts.
  uint64_t instructions = 3, lane_instructions = 3 * lanes.size();  // MOV, MOV, LOOP
  std::vector<float> i(lanes.size(), 0), acc(lanes.size(), 0), r3(lanes.size(), 0);
  std::vector<bool> in(lanes.size(), true);
  for (uint32_t active = uint32_t(lanes.size()); active > 0;) {
    instructions += 5, lane_instructions += 5 * active;
    for (size_t l = 0; l < lanes.size(); ++l)
      if (in[l]) {
        r3[l] = acc[l] < lanes[l][0][1] ? 1.0f : 0.0f;
        if (!(i[l] < lanes[l][0][0] && r3[l] != 0)) in[l] = false, --active;
      }
    if (active == 0) break;
    instructions += 4, lane_instructions += 4 * active;
    for (size_t l = 0; l < lanes.size(); ++l)
      if (in[l]) {
        i[l] += 1, acc[l] += 2;
        if (i[l] * lanes[l][0][2] != 0) in[l] = false, --active;
      }
    if (active > 0) instructions += 1, lane_instructions += active;  // ENDLOOP back
  }
  instructions += 1;  // the ENDLOOP that ends the loop (no lane active)
  const uint32_t tail = reads_later ? 3 : 2;
  instructions += tail, lane_instructions += tail * lanes.size();
  for (size_t l = 0; l < lanes.size(); ++l) {
    EXPECT_EQ(out[l][0][0], i[l]) << l;
    EXPECT_EQ(out[l][0][1], acc[l]) << l;
    EXPECT_EQ(out[l][0][2], reads_later ? r3[l] : 0.0f) << l;
  }
  EXPECT_EQ(st.instructions, instructions);
  EXPECT_EQ(st.lane_instructions, lane_instructions);
}

// A loop's temporaries, written each trip with a value that depends on the
// trip (10 * i), seen after the loop in every way the shader unit must treat
// as a read: directly, inside an IF, after a write inside an IF (which
// reaches only the lanes that take it), inside a later LOOP, and a write inside the loop's
// own IF. Lanes leave after 1 to 9 trips, so the 8 lanes of a group diverge:
// a write that stored the lanes already gone (no blend) would overwrite
// their value with a later trip's. r1.y is overwritten after the loop before
// it is read, so its writes may skip the blend; its result must not change.
TEST_P(ControlFlow, LoopTemporariesReadAfterTheLoopKeepEveryLanesValue) {
  formats::Module m = load(vertex_text(".const c0 1 2 3 0\n.const c1 1 10 0 0\n",
                                       "  MOV r0, c0.w\n"
                                       "  MOV r3, c0.w\n"
                                       "  LOOP\n"
                                       "    ADD r0.x, r0.x, c1.x\n"
                                       "    MUL r1.x, r0.x, c1.y\n"
                                       "    MUL r1.y, r0.x, c1.y\n"
                                       "    MUL r1.z, r0.x, c1.y\n"
                                       "    MUL r1.w, r0.x, c1.y\n"
                                       "    MUL r2.x, r0.x, c1.y\n"
                                       "    SGE r0.y, r0.x, i0.x\n"
                                       "    IF r0.y\n"
                                       "      MUL r3.x, r0.x, c1.y\n"
                                       "    ENDIF\n"
                                       "    BRK r0.y\n"
                                       "  ENDLOOP\n"
                                       "  MOV r1.y, c0.y\n"        // overwritten before any read
                                       "  MOV o0.x, r1.x\n"        // read directly
                                       "  MOV o0.y, r1.y\n"
                                       "  IF i0.y\n"               // taken by every other lane
                                       "    MOV o0.z, r1.z\n"      // read inside an IF
                                       "    MOV r1.w, c0.x\n"      // a conditional write does not end the value
                                       "  ENDIF\n"
                                       "  MOV o0.w, r1.w\n"
                                       "  LOOP\n"
                                       "    MOV o1.x, r2.x\n"      // read inside a later loop
                                       "    BRK c1.x\n"
                                       "  ENDLOOP\n"
                                       "  MOV o1.y, r3.x\n"));    // written inside the loop's IF
  smash::ShaderUnit unit(m, 0, "temporaries", GetParam());
  std::vector<Regs> lanes;
  const uint32_t count = smash::kBatchWidth + 13;
  for (uint32_t l = 0; l < count; ++l) lanes.push_back({{float(1 + (l * 5) % 9), float(l % 2), 0, 0}, {}, {}});
  auto out = run(unit, m, lanes);
  for (uint32_t l = 0; l < count; ++l) {
    const float trips = float(1 + (l * 5) % 9), last = 10 * trips;
    const bool taken = l % 2 != 0;
    EXPECT_EQ(out[l][0], (Vec4{last, 2, taken ? last : 0, taken ? 1 : last})) << l;
    EXPECT_EQ(out[l][1], (Vec4{last, last, 0, 0})) << l;
  }
}

// Lanes that stay long in a loop are regrouped at its back edge (their
// state moved to the holes of other groups) and put back when it ends. Trip
// counts from 1 to 23 over two chunks, a second exit inside an IF taken by
// every third lane, inputs read and outputs written in the loop: every lane
// must end with its own values, as the scalar program computes them (small
// integers and halves: exact in every mode).
TEST_P(ControlFlow, LanesRegroupedInALoopKeepTheirOwnState) {
  formats::Module m = load(vertex_text(kConsts,
                                       "  MOV r0, c0.w\n"
                                       "  LOOP\n"
                                       "    ADD r0.x, r0.x, c1.x\n"
                                       "    MAD r0.y, r0.x, i0.y, r0.y\n"
                                       "    SGE r1.x, r0.x, i0.x\n"
                                       "    IF i0.z\n"
                                       "      ADD r0.z, r0.z, c1.x\n"
                                       "      SGE r1.y, r0.z, i0.w\n"
                                       "      BRK r1.y\n"
                                       "    ENDIF\n"
                                       "    MOV o1, i0\n"
                                       "    BRK r1.x\n"
                                       "  ENDLOOP\n"
                                       "  MOV o0, r0"));
  smash::ShaderUnit unit(m, 0, "regrouped", GetParam());
  const uint32_t count = smash::kBatchWidth + 37;
  std::vector<Regs> lanes;
  for (uint32_t l = 0; l < count; ++l)
    lanes.push_back({{float(1 + (l * 7) % 23), float(l % 5) * 0.5f, l % 3 == 0 ? 1.0f : 0.0f, float(2 + l % 11)},
                     {},
                     {}});
  smash::Stats st;
  auto out = run(unit, m, lanes, nullptr, &st);
  uint64_t lane_instructions = 0;
  for (uint32_t l = 0; l < count; ++l) {
    const Vec4 in = lanes[l][0];
    float i = 0, acc = 0, z = 0;
    lane_instructions += 2 + 1;  // MOV, LOOP, the final MOV
    for (;;) {
      i += 1;
      acc = i * in[1] + acc;
      lane_instructions += 4;  // ADD, MAD, SGE, IF
      if (in[2] != 0) {
        z += 1;
        lane_instructions += 3;  // ADD, SGE, BRK
        if (z >= in[3]) break;
        lane_instructions += 1;  // ENDIF (it counts the lanes of the IF's body)
      }
      lane_instructions += 2;  // MOV, BRK
      if (i >= in[0]) break;
      lane_instructions += 1;  // ENDLOOP
    }
    EXPECT_EQ(out[l][0], (Vec4{i, acc, z, 0})) << l;
    EXPECT_EQ(out[l][1], in) << l;
  }
  EXPECT_EQ(st.lane_instructions, lane_instructions);
}

// A fragment program that takes derivatives after such a loop sees every
// quad as it was: DDX of the trip count is the right lane's count minus the
// left one's, in each row of the quad.
TEST_P(ControlFlow, QuadsAreWholeAgainAfterARegroupedLoop) {
  formats::Module m = load(fragment_text(kConsts,
                                         "  MOV r0, c0.w\n"
                                         "  LOOP\n"
                                         "    ADD r0.x, r0.x, c1.x\n"
                                         "    SGE r1.x, r0.x, i0.x\n"
                                         "    BRK r1.x\n"
                                         "  ENDLOOP\n"
                                         "  DDX r2.x, r0.x\n"
                                         "  DDY r2.y, r0.x\n"
                                         "  MOV o0.xy, r2\n"
                                         "  MOV o0.z, r0.x"));
  smash::ShaderUnit unit(m, 1, "quads", GetParam());
  const uint32_t count = 2 * smash::kBatchWidth;
  std::vector<Regs> lanes;
  auto trips = [](uint32_t l) { return float(1 + (l * 13) % 29); };
  for (uint32_t l = 0; l < count; ++l) lanes.push_back({{trips(l), 0, 0, 0}, {}, {}, {}});
  auto out = run(unit, m, lanes, nullptr, nullptr, std::vector<uint8_t>(count, 1));
  for (uint32_t l = 0; l < count; ++l) {
    const uint32_t q = l & ~3u, x = l & 1, y = (l >> 1) & 1;
    const float dx = trips(q + 2 * y + 1) - trips(q + 2 * y), dy = trips(q + 2 + x) - trips(q + x);
    EXPECT_EQ(out[l][0], (Vec4{dx, dy, trips(l), 0})) << l;
  }
}

TEST_P(ControlFlow, WhileConditionLoopRunsInLockStep) { check_while_loop(GetParam(), false); }
TEST_P(ControlFlow, WhileConditionTemporaryReadAfterTheLoop) { check_while_loop(GetParam(), true); }

INSTANTIATE_TEST_SUITE_P(AllModes, ControlFlow, ::testing::ValuesIn(kAllModes),
                         [](const auto& p) { return std::string(smash::precision_name(p.param)); });

TEST(Budget, InfiniteLoopStopsWithANamedError) {
  formats::Module m = load(vertex_text(kConsts, "  LOOP\n    BRK c0.w\n  ENDLOOP"));
  smash::UnitOptions opts;
  opts.instruction_budget = 11 - 1;
  smash::ShaderUnit unit(m, 0, "spin.smb", Precision::Accurate, opts);
  smash::Batch b(5, 3, 3);
  try {
    unit.run(b, m.constants);
    FAIL() << "no error";
  } catch (const smash::MachineError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("'spin.smb'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("level 0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("instruction #2 (ENDLOOP"), std::string::npos) << msg;
    EXPECT_NE(msg.find("10 instructions"), std::string::npos) << msg;
  }
  // The default budget also ends it.
  smash::ShaderUnit unit2(m, 0, "spin", Precision::Fast);
  EXPECT_THROW(unit2.run(b, m.constants), smash::MachineError);
}

// ---- Julia (examples/asm/julia.sasm level 1) ----

class RampTexture : public smash::TextureUnits {
 public:
  void sample(uint32_t, formats::TextureTarget, const smash::LookupArgs& a) override {
    for (uint32_t l = 0; l < a.lanes; ++l) {
      a.out[0][l] = a.coord[0][l];
      a.out[1][l] = 0;
      a.out[2][l] = 0;
      a.out[3][l] = 1;
    }
  }
};

template <class T>
T julia_hand(T x, T y) {
  T n = 0;
  const T cr = T(-0.8f), ci = T(0.156f);
  for (;;) {
    T d = x * x + y * y;
    if (!(d < T(2) && n < T(256))) break;
    T nx = x * x;
    T yy = -y * y;
    nx = yy + nx;
    nx = nx + cr;
    T ny = x * y;
    ny = ny * T(2);
    ny = ny + ci;
    x = nx;
    y = ny;
    n = n + T(1);
  }
  return n * T(0.00390625);
}

TEST(Julia, LoopMatchesAHandComputation) {
  std::ifstream f(std::string(SH_SOURCE_DIR) + "/examples/asm/julia.sasm");
  ASSERT_TRUE(f) << "examples/asm/julia.sasm";
  std::stringstream ss;
  ss << f.rdbuf();
  formats::Module m = load(ss.str());
  const float pts[8][2] = {{0, 0},    {0.5f, 0.5f}, {1.5f, 1.5f}, {-0.2f, 0.3f},
                           {0.1f, 0}, {-1, 0.2f},   {0.3f, -0.4f}, {0.9f, 0.9f}};
  for (Precision p : {Precision::Reference, Precision::Accurate}) {
    smash::ShaderUnit unit(m, 1, "julia", p);
    RampTexture tex;
    std::vector<Regs> lanes;
    for (auto& q : pts) lanes.push_back({{q[0], q[1], 0, 0}, {0.5f, 0, 0, 0}, {3, 4, 0, 0}});
    auto out = run(unit, m, lanes, &tex);
    for (size_t l = 0; l < 8; ++l) {
      float expect = p == Precision::Reference
                         ? static_cast<float>(julia_hand<double>(double(pts[l][0]), double(pts[l][1])))
                         : julia_hand<float>(pts[l][0], pts[l][1]);
      EXPECT_EQ(out[l][0][0], expect) << l;
      EXPECT_EQ(out[l][1][0], 0.5f);
      EXPECT_EQ(out[l][2][1], 4.0f);
    }
    EXPECT_EQ(out[2][0][0], 0.0f);                     // escapes at once
    EXPECT_GT(out[3][0][0], out[2][0][0]);             // divergent trip counts
  }
}

}  // namespace
