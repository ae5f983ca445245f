// Loops whose lanes leave at different iterations, in fragment programs
// that read their 2x2 quads (DDX, DDY, lookups with implicit derivatives):
// the machine's results against a per-lane model of SPEC 7.4/7.5 written
// here (a lane that has left a loop writes nothing, and a quad read sees
// what each neighbour's register holds). The interpreter stores some loop
// writes without the execution mask (unmasked_writes); these programs are
// where that must not show. Then the analysis itself, where it still
// applies.
#include <gtest/gtest.h>

#include <array>
#include <span>

#include "unit/program_analysis.h"
#include "unit_test_util.h"

using namespace smash_test;
using smash::Precision;

namespace {

const std::string kConsts = ".const c0 1 0 0 0\n";
const std::string kTextures = ".texture \"image\" 2D 4 t1\n";

// The loop every program here starts with: a counter r0.x that each lane
// increments until it reaches its own limit i0.x, leaving at the BRK in
// the middle of the body; after the BRK, r2 = counter * i1.
const std::string kLoopHead =
    "  MOV r0, c0.y\n"
    "  MOV r3, c0.y\n"
    "  LOOP\n"
    "    ADD r0.x, r0.x, c0.x\n"
    "    SGE r1.x, r0.x, i0.x\n"
    "    BRK r1.x\n"
    "    MUL r2, r0.x, i1\n";

// ---- the per-lane model --------------------------------------------------

Vec4 scaled(float s, const Vec4& v) { return {s * v[0], s * v[1], s * v[2], s * v[3]}; }
// SPEC 7.4 within a quad: lane j of 0..3 (top-left, top-right, bottom-left,
// bottom-right), every lane's value used, active or not.
float ddx(const std::array<Vec4, 4>& v, int j, int c) { return v[size_t(j / 2 * 2 + 1)][c] - v[size_t(j / 2 * 2)][c]; }
float ddy(const std::array<Vec4, 4>& v, int j, int c) { return v[size_t(2 + j % 2)][c] - v[size_t(j % 2)][c]; }

// One quad running kLoopHead. Every iteration calls body(r2, active) after
// the active lanes have written r2; returns r2 after the loop. Registers
// start at 0 (SPEC 7.1); a lane whose limit is reached leaves before it
// writes r2 in that iteration.
template <class Body>
std::array<Vec4, 4> model_loop(const std::array<Regs, 4>& in, Body&& body) {
  std::array<float, 4> counter{};
  std::array<Vec4, 4> r2{};
  std::array<bool, 4> active{true, true, true, true};
  while (active[0] || active[1] || active[2] || active[3]) {
    for (size_t j = 0; j < 4; ++j)
      if (active[j] && (counter[j] += 1) >= in[j][0][0]) active[j] = false;
    for (size_t j = 0; j < 4; ++j)
      if (active[j]) r2[j] = scaled(counter[j], in[j][1]);
    body(r2, active);
  }
  return r2;
}

// Lanes of every quad leave at different iterations (limits 1..5: a limit
// of 1 leaves before any write), with values small enough to be exact in
// binary16, so every precision mode gives the model's numbers.
std::vector<Regs> divergent_lanes(uint32_t count) {
  std::vector<Regs> lanes;
  for (uint32_t l = 0; l < count; ++l) {
    const float limit = float(1 + (l * 7 + l / 4 * 3) % 5);
    lanes.push_back({{limit, 0, 0, 0}, {float(l % 5 + 1), float(l % 3 + 1), 2, float(l % 7)}, {}, {}});
  }
  return lanes;
}

std::array<Regs, 4> quad_of(const std::vector<Regs>& lanes, size_t q) {
  return {lanes[4 * q], lanes[4 * q + 1], lanes[4 * q + 2], lanes[4 * q + 3]};
}

// ---- quad reads inside the loop --------------------------------------------

// DDX/DDY in the body, after the BRK, of the register written after it:
// a neighbour that has left must still hold its last r2.
const std::string kDerivativesInLoop = kLoopHead +
                                       "    DDX r4, r2\n"
                                       "    DDY r5, r2\n"
                                       "    ADD r3.xz, r3, r4\n"
                                       "    ADD r3.yw, r3, r5\n"
                                       "  ENDLOOP\n"
                                       "  MOV o0, r3\n";

std::array<Vec4, 4> model_derivatives_in_loop(const std::array<Regs, 4>& in) {
  std::array<Vec4, 4> sum{};
  model_loop(in, [&](const std::array<Vec4, 4>& r2, const std::array<bool, 4>& active) {
    for (int j = 0; j < 4; ++j)
      if (active[size_t(j)])
        for (int c = 0; c < 4; ++c) sum[size_t(j)][c] += c % 2 == 0 ? ddx(r2, j, c) : ddy(r2, j, c);
  });
  return sum;
}

class LoopMasks : public ::testing::TestWithParam<Precision> {};

TEST_P(LoopMasks, DerivativesInTheLoopSeeWhatLanesThatLeftWrote) {
  formats::Module m = load(fragment_text(kConsts, kDerivativesInLoop, 6));
  smash::ShaderUnit unit(m, 1, "ddx-in-loop", GetParam());
  // Two quads (one lane group), then enough for two chunks of lanes.
  for (uint32_t count : {8u, 2 * smash::kBatchWidth + 16}) {
    const std::vector<Regs> lanes = divergent_lanes(count);
    const auto out = run(unit, m, lanes);
    for (size_t q = 0; q < count / 4; ++q) {
      const std::array<Vec4, 4> expect = model_derivatives_in_loop(quad_of(lanes, q));
      for (size_t j = 0; j < 4; ++j) EXPECT_EQ(out[4 * q + j][0], expect[j]) << "lane " << 4 * q + j;
    }
  }
}

// TEX in the body, with r2 as its coordinate: the implicit derivatives it
// hands to the texture unit.
TEST_P(LoopMasks, ImplicitLodInTheLoopSeesWhatLanesThatLeftWrote) {
  formats::Module m = load(fragment_text(kConsts,
                                         kLoopHead +
                                             "    TEX.2D r4, r2, t1\n"
                                             "    ADD r3, r3, r4\n"
                                             "  ENDLOOP\n"
                                             "  MOV o0, r3\n",
                                         6, kTextures));
  smash::ShaderUnit unit(m, 1, "tex-in-loop", GetParam());
  const std::vector<Regs> lanes = divergent_lanes(16);
  EchoTexture tex;
  run(unit, m, lanes, &tex);
  for (size_t q = 0; q < 4; ++q) {
    size_t call = 0;
    model_loop(quad_of(lanes, q), [&](const std::array<Vec4, 4>& r2, const std::array<bool, 4>& active) {
      if (!(active[0] || active[1] || active[2] || active[3])) return;  // the chunk may still loop
      ASSERT_LT(call, tex.calls.size());
      const EchoTexture::Call& c = tex.calls[call++];
      for (int j = 0; j < 4; ++j) {
        const size_t l = 4 * q + size_t(j);
        ASSERT_EQ(c.active[l], active[size_t(j)] ? 1u : 0u) << "lane " << l << " lookup " << call - 1;
        if (!active[size_t(j)]) continue;
        for (int k = 0; k < 2; ++k) {
          EXPECT_EQ(c.ddx[size_t(k)][l], ddx(r2, j, k)) << "lane " << l << " lookup " << call - 1;
          EXPECT_EQ(c.ddy[size_t(k)][l], ddy(r2, j, k)) << "lane " << l << " lookup " << call - 1;
        }
      }
    });
  }
}

// ---- quad reads after the loop -----------------------------------------------

// The value left by the loop, read by DDX/DDY and as a lookup coordinate
// after it.
TEST_P(LoopMasks, QuadReadsAfterTheLoopSeeEachLanesLastWrite) {
  formats::Module m = load(fragment_text(kConsts,
                                         kLoopHead +
                                             "  ENDLOOP\n"
                                             "  DDX o0.xy, r2\n"
                                             "  DDY o0.zw, r2.xyxy\n"
                                             "  TEX.2D r4, r2, t1\n",
                                         6, kTextures));
  smash::ShaderUnit unit(m, 1, "after-loop", GetParam());
  const std::vector<Regs> lanes = divergent_lanes(16);
  EchoTexture tex;
  const auto out = run(unit, m, lanes, &tex);
  ASSERT_EQ(tex.calls.size(), 1u);
  for (size_t q = 0; q < 4; ++q) {
    const std::array<Vec4, 4> r2 = model_loop(quad_of(lanes, q), [](const auto&, const auto&) {});
    for (int j = 0; j < 4; ++j) {
      const size_t l = 4 * q + size_t(j);
      EXPECT_EQ(out[l][0], (Vec4{ddx(r2, j, 0), ddx(r2, j, 1), ddy(r2, j, 0), ddy(r2, j, 1)})) << "lane " << l;
      for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(tex.calls[0].ddx[size_t(k)][l], ddx(r2, j, k)) << "lane " << l;
        EXPECT_EQ(tex.calls[0].ddy[size_t(k)][l], ddy(r2, j, k)) << "lane " << l;
      }
    }
  }
}

// ---- with KIL ------------------------------------------------------------------

// Lanes killed before the loop (i0.y < 0) and inside it (when the counter
// reaches i0.z), derivatives in the loop, then an unconditional write after
// it and DDX of what it wrote. This machine demotes a killed lane
// (smash/shader_unit.h): it goes on executing, so its neighbours'
// derivatives read what it computes, and only its outputs are dropped.
TEST_P(LoopMasks, KilledLanesInAQuadThatReadsItself) {
  formats::Module m = load(fragment_text(kConsts,
                                         "  KIL i0.y\n" + kLoopHead +
                                             "    SGE r1.x, r0.x, i0.z\n"
                                             "    KIL -r1.x\n"
                                             "    DDX r4, r2\n"
                                             "    DDY r5, r2\n"
                                             "    ADD r3.xz, r3, r4\n"
                                             "    ADD r3.yw, r3, r5\n"
                                             "  ENDLOOP\n"
                                             "  MOV r2.x, i1.w\n"
                                             "  DDX r3.z, r2.x\n"
                                             "  MOV o0, r3\n",
                                         6));
  smash::ShaderUnit unit(m, 1, "kil-loop", GetParam());
  std::vector<Regs> lanes = divergent_lanes(32);
  for (uint32_t l = 0; l < lanes.size(); ++l) {
    lanes[l][0][1] = l % 6 == 1 ? -1.0f : 0.0f;          // killed before the loop
    lanes[l][0][2] = l % 5 == 2 ? 2.0f : 100.0f;          // killed in its second iteration
  }
  std::vector<uint8_t> killed;
  const Vec4 kUntouched = {7, 7, 7, 7};  // what the outputs held before the run
  const auto out = run(unit, m, lanes, nullptr, nullptr, {}, &killed, kUntouched[0]);
  for (size_t q = 0; q < lanes.size() / 4; ++q) {
    const std::array<Regs, 4> in = quad_of(lanes, q);
    std::array<Vec4, 4> sum = model_derivatives_in_loop(in);
    for (int j = 0; j < 4; ++j) {
      const size_t l = 4 * q + size_t(j);
      // Killed in the loop: active when the counter reached i0.z.
      const bool dies_in_loop = in[size_t(j)][0][0] > in[size_t(j)][0][2];
      const bool dies = in[size_t(j)][0][1] < 0 || dies_in_loop;
      EXPECT_EQ(killed[l], dies ? 1u : 0u) << "lane " << l;
      sum[size_t(j)][2] = in[size_t(j / 2 * 2 + 1)][1][3] - in[size_t(j / 2 * 2)][1][3];
      EXPECT_EQ(out[l][0], dies ? kUntouched : sum[size_t(j)]) << "lane " << l;
    }
  }
}

// ---- lookups helper lanes do not need -------------------------------------------

// A lookup whose result is another lookup's coordinate runs in every lane
// of the mask, helper and killed lanes included: their results are what
// the second lookup's quad derivatives read. The second lookup's result
// goes only to the output, so it is made for the live lanes not killed,
// and the others' result is 0 (lookups_for_live_lanes).
TEST_P(LoopMasks, HelperLanesLookUpOnlyWhatTheirNeighboursRead) {
  formats::Module m = load(fragment_text(kConsts,
                                         "  KIL i0.y\n"
                                         "  TEX.2D r1, i1, t1\n"
                                         "  TEX.2D r2, r1, t1\n"
                                         "  MOV o0, r2\n",
                                         4, kTextures));
  smash::ShaderUnit unit(m, 1, "dependent-lookup", GetParam());
  std::vector<Regs> lanes;
  std::vector<uint8_t> live;
  for (uint32_t l = 0; l < 16; ++l) {
    const float killed = l % 5 == 3 ? -1.0f : 0.0f;
    lanes.push_back({{0, killed, 0, 0}, {float(l * l % 7), float(l % 3) * 2.0f, 1, 0}});
    live.push_back(l % 4 == 1 || l == 10 ? 0 : 1);  // helper lanes
  }
  EchoTexture tex;
  smash::Stats stats;
  std::vector<uint8_t> killed;
  const auto out = run(unit, m, lanes, &tex, &stats, live, &killed);
  ASSERT_EQ(tex.calls.size(), 2u);
  uint64_t used = 0;
  for (uint32_t l = 0; l < 16; ++l) {
    const bool dead = !live[l] || lanes[l][0][1] < 0;
    EXPECT_EQ(tex.calls[0].active[l], 1u) << "lane " << l;  // every lane: the second lookup's quads read it
    EXPECT_EQ(tex.calls[1].active[l], dead ? 0u : 1u) << "lane " << l;
    used += dead ? 0 : 1;
    if (dead) continue;
    EXPECT_EQ(killed[l], 0u);
    // The echo of the echo (unit 1 adds 10 per lookup), and the quad
    // derivatives of the first echo, helper and killed neighbours included.
    for (int c = 0; c < 2; ++c) EXPECT_EQ(out[l][0][c], lanes[l][1][c] + 20.0f) << "lane " << l;
    const uint32_t q = l / 4 * 4, j = l % 4;
    const auto first = [&](uint32_t k, int c) { return lanes[q + k][1][c] + 10.0f; };
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(tex.calls[1].ddx[size_t(c)][l], first(j / 2 * 2 + 1, c) - first(j / 2 * 2, c)) << "lane " << l;
      EXPECT_EQ(tex.calls[1].ddy[size_t(c)][l], first(2 + j % 2, c) - first(j % 2, c)) << "lane " << l;
    }
  }
  EXPECT_EQ(stats.texture_lookups, 16 + used);
}

INSTANTIATE_TEST_SUITE_P(AllModes, LoopMasks, ::testing::ValuesIn(kAllModes));

// ---- the analysis --------------------------------------------------------------

std::vector<formats::Instruction> level_code(const formats::Module& m, uint32_t level) {
  for (const formats::Level& l : m.levels)
    if (l.level == level) return l.program.code;
  return {};
}

// Instruction indices in kLoopHead (after its two MOVs: LOOP at 2).
constexpr size_t kCounterWrite = 3, kR2Write = 6;

TEST(MaskAnalysis, QuadReadRegistersKeepTheMaskOthersDoNot) {
  const auto code = level_code(load(fragment_text(kConsts, kDerivativesInLoop, 6)), 1);
  const std::vector<bool> unmasked = smash::interpreter::unmasked_writes(code, true);
  EXPECT_FALSE(unmasked[kR2Write]);      // DDX/DDY read it: the neighbours' values matter
  EXPECT_TRUE(unmasked[kCounterWrite]);  // read only by its own lane, inside the loop
  EXPECT_TRUE(unmasked[kCounterWrite + 1]);
}

TEST(MaskAnalysis, WithoutQuadsLoopTemporariesStoreEveryLane) {
  // The same body with the lookup at level 0, where it reads no quad.
  const std::string code = kLoopHead + "    TEX.2D r4, r2, t1\n    ADD r3, r3, r4\n  ENDLOOP\n  MOV o0, r3\n";
  const auto vertex = level_code(load(vertex_text(kConsts, code, 6, kTextures)), 0);
  const std::vector<bool> v = smash::interpreter::unmasked_writes(vertex, false);
  EXPECT_TRUE(v[kR2Write]);
  EXPECT_TRUE(v[kR2Write + 1]);  // the lookup's result
  EXPECT_FALSE(v[kR2Write + 2]);  // r3: read after the loop
  const auto fragment = level_code(load(fragment_text(kConsts, code, 6, kTextures)), 1);
  EXPECT_FALSE(smash::interpreter::unmasked_writes(fragment, true)[kR2Write]);  // the coordinate of a quad read
  EXPECT_TRUE(smash::interpreter::unmasked_writes(fragment, true)[kCounterWrite]);
}

TEST(MaskAnalysis, QuadReadsAfterAnOverwriteStillKeepTheMask) {
  // r2 is overwritten after the loop before DDX reads it: a lane that does
  // not run that write (padding lanes of a partial quad; under SPEC 7.5 a
  // killed lane) still shows its neighbours what the loop left.
  const auto code =
      level_code(load(fragment_text(kConsts, kLoopHead + "  ENDLOOP\n  MOV r2, i1\n  DDX o0, r2\n", 6)), 1);
  EXPECT_FALSE(smash::interpreter::unmasked_writes(code, true)[kR2Write]);
  EXPECT_TRUE(smash::interpreter::unmasked_writes(code, true)[kCounterWrite]);
  // Without the quad read the overwrite makes the loop's value dead.
  const auto plain =
      level_code(load(fragment_text(kConsts, kLoopHead + "  ENDLOOP\n  MOV r2, i1\n  MOV o0, r2\n", 6)), 1);
  EXPECT_TRUE(smash::interpreter::unmasked_writes(plain, true)[kR2Write]);
}

TEST(MaskAnalysis, LoopsThatReadQuadsKeepTheirLanesInPlace) {
  const auto quads = level_code(load(fragment_text(kConsts, kDerivativesInLoop, 6)), 1);
  const std::vector<bool> in_place = smash::interpreter::compacting_loops(quads, true);
  EXPECT_FALSE(in_place[2]);
  const std::string plain = kLoopHead + "    ADD r3, r3, r2\n  ENDLOOP\n  MOV o0, r3\n";
  const auto code = level_code(load(fragment_text(kConsts, plain, 6)), 1);
  const std::vector<bool> compact = smash::interpreter::compacting_loops(code, true);
  ASSERT_EQ(compact.size(), code.size());
  EXPECT_TRUE(compact[2]);                 // LOOP
  EXPECT_TRUE(compact[code.size() - 2]);   // ENDLOOP
  EXPECT_FALSE(compact[kR2Write]);
}

// Lookups whose results reach nothing a helper lane's neighbours or its own
// control flow read are marked; the others, lookups inside loops and every
// lookup at level 0 are not.
TEST(MaskAnalysis, LookupsForLiveLanesAreThoseNoQuadReadOrBranchNeeds) {
  const std::string code =
      "  TEX.2D r0, i1, t1\n"    // 0: DDX reads it, through the ADD
      "  ADD r1, r0, i0\n"       // 1
      "  DDX r2, r1\n"           // 2
      "  TEX.2D r3, i1, t1\n"    // 3: the IF reads it
      "  IF r3.x\n"              // 4
      "    TEX.2D r4, r2, t1\n"  // 5: only an output reads it: marked
      "  ENDIF\n"                // 6
      "  TEX.2D r5.xy, i0, t1\n" // 7: its x is KIL's, through the MUL
      "  MUL r5.z, r5.x, i0.x\n" // 8
      "  KIL r5\n"               // 9: reads xyzw
      "  TEX.2D r5.w, i1, t1\n"  // 10: KIL reads its w
      "  LOOP\n"                 // 11
      "    TEX.2D r6, i1, t1\n"  // 12: inside a loop
      "    BRK c0.x\n"           // 13
      "  ENDLOOP\n"              // 14
      "  TEX.2D r7, i1, t1\n"    // 15: marked
      "  ADD r6, r4, r6\n"
      "  ADD o0, r6, r7\n";
  const auto fragment = level_code(load(fragment_text(kConsts, code, 8, kTextures)), 1);
  const std::vector<bool> marked = smash::interpreter::lookups_for_live_lanes(fragment, true);
  ASSERT_EQ(marked.size(), fragment.size());
  for (size_t pc = 0; pc < marked.size(); ++pc) EXPECT_EQ(marked[pc], pc == 5 || pc == 15) << "instruction " << pc;
  const std::string vertex_code = "  TEX.2D r0, i1, t1\n  MOV o0, r0\n  MOV o1, r0\n  MOV o2, r0\n";
  const auto vertex = level_code(load(vertex_text(kConsts, vertex_code, 2, kTextures)), 0);
  for (bool m : smash::interpreter::lookups_for_live_lanes(vertex, false)) EXPECT_FALSE(m);
}

// What a run clears (SPEC 7.1's zeros where they can be seen) follows the
// components each instruction reads, isa.def's reads column: a DP2 reads
// x and y of its sources, a MOV to .w reads the swizzle's w; a lookup
// hands its coordinate to the texture unit whole.
TEST(MaskAnalysis, ComponentsToClearFollowTheReadsColumn) {
  using formats::RegFile;
  const auto code = level_code(load(fragment_text(kConsts,
                                                  "  DP2 r1.x, r0, r2.yxzw\n"
                                                  "  TEX.2D r3, r4, t1\n"
                                                  "  MOV o0, r1\n"
                                                  "  MOV o0.w, r5.z\n",
                                                  6, kTextures)),
                               1);
  const auto clear = smash::interpreter::components_to_clear(code, 3, 6);
  auto cleared = [&](RegFile f, uint32_t index, uint32_t c) {
    for (const auto& rc : clear)
      if (rc.file == f && rc.index == index && rc.component == c) return true;
    return false;
  };
  for (uint32_t c = 0; c < 4; ++c) {
    EXPECT_EQ(cleared(RegFile::Temp, 0, c), c < 2) << c;
    EXPECT_EQ(cleared(RegFile::Temp, 2, c), c < 2) << c;
    EXPECT_TRUE(cleared(RegFile::Temp, 4, c)) << c;
    EXPECT_EQ(cleared(RegFile::Temp, 5, c), c == 2) << c;
    EXPECT_EQ(cleared(RegFile::Temp, 1, c), c != 0) << c;  // x written (DP2) before MOV reads all four
    EXPECT_FALSE(cleared(RegFile::Output, 0, c)) << c;
    EXPECT_TRUE(cleared(RegFile::Output, 1, c)) << c;  // never written: reported as 0
    EXPECT_TRUE(cleared(RegFile::Output, 2, c)) << c;
  }
}

}  // namespace
