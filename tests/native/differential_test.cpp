// The native engine against the interpreter (docs/native.md, issue 17's
// bit-identity): the same batches through both, compared bit for bit:
// outputs, killed flags, the per-lane statistics and (through the texture's
// answers) the arguments of every lookup. Programs: every opcode with source
// modifiers, swizzles and write masks under mask patterns (all lanes, none,
// one, alternating, lanes leaving a loop at different iterations, KIL,
// derivatives and implicit-LOD lookups after loops; pairwise over opcode,
// pattern and precision mode), and 500 random valid programs, in every
// precision mode, with batches that end in a partial gang
// and that hold helper lanes.
#include <gtest/gtest.h>

#include <stdexcept>

#include "differential.h"

namespace {

using namespace native_test;

// The mask patterns of opcode_programs, in its order: every lane; none;
// one; alternating; after a loop.
constexpr size_t kMaskPatterns = 5;

// Each opcode alone with a modifier, a swizzle and a partial write mask,
// then under the mask patterns of its level: program k is opcode
// k / kMaskPatterns under pattern k % kMaskPatterns.
std::vector<std::string> opcode_programs(bool fragment) {
  std::vector<std::string> ops = {"MOV r0.xzw, -i0.yxwz",       "ADD r0.y, |i0|, -c1",
                                  "MUL r0, i0.xxyy, c5",         "MAD r0.xw, i0, -i1.w, |c4|",
                                  "DP2 r0.xy, i0, i1",           "DP3 r0.z, -i0, c0",
                                  "DP4 r0, i0.wzyx, |i1|",       "DPH r0.w, i0, i1",
                                  "XPD r0.xyw, i0, -i1.yzxw",    "MIN r0, i0, c1",
                                  "MAX r0, -i0, c1.wwww",        "ABS r0.yz, i1",
                                  "FLR r0, i0",                  "FRC r0, -i1",
                                  "SLT r0, i0, i1",              "SGE r0, i0, c5",
                                  "SEQ r0, i0, -i0",             "SNE r0, i0, i0",
                                  "CMP r0, i0, i1, c0",          "LRP r0, i0, i1, c6",
                                  "RCP r0.xy, i0.y",             "RSQ r0, |i0.z|",
                                  "SQRT r0.w, i0.x",             "EX2 r0, i0.w",
                                  "LG2 r0.zw, i1.x",             "POW r0, |i0.x|, i1.y",
                                  "SIN r0, i0.z",                "COS r0, -i1.w",
                                  "NRM3 r0, i0",                 "NOISE.1D r0, i0",
                                  "NOISE.2D r0.xz, -i1",         "NOISE.3D r0, i0.zyxw",
                                  "TEX.2D r0, i0, t1",           "TXP.3D r0, i1, t2",
                                  "TXB.CUBE r0, i0, i1.z, t3",   "TXD.1D r0.yw, i0, i1, c6, t0"};
  if (fragment) {
    for (const char* f : {"DDX r0, i0.xyzz", "DDY r0.yw, -i1", "KIL i0", "KIL -i1.zzzz"}) ops.push_back(f);
  }
  // The patterns: every lane; none (IF on a constant 0); one (IF on a
  // lane's own test); alternating (the sign of an input); after a loop
  // whose lanes leave at different iterations.
  const std::vector<std::pair<std::string, std::string>> patterns = {
      {"", ""},
      {"  IF c2.x\n", "  ENDIF\n"},
      {"  SEQ r1.x, i0.x, c1.x\n  IF r1.x\n", "  ENDIF\n"},
      {"  SLT r1.x, i1.y, c2.x\n  IF r1.x\n", "  ELSE\n  MOV r0, c7\n  ENDIF\n"},
      {"  MOV r2.x, c2.x\n  MUL r3.x, |i0.x|, c3.x\n  LOOP\n  ADD r2.x, r2.x, c2.y\n  SGE r1.x, r2.x, r3.x\n"
       "  BRK r1.x\n  SGE r1.y, r2.x, c3.w\n  BRK r1.y\n  ENDLOOP\n",
       ""},
  };
  if (patterns.size() != kMaskPatterns) throw std::logic_error("kMaskPatterns is not the number of mask patterns");
  std::vector<std::string> out;
  for (const std::string& op : ops)
    for (const auto& [before, after] : patterns)
      out.push_back("  MOV r0, c7\n  MOV r1, c2\n  MOV r2, c2\n  MOV r3, c2\n" + before + "  " + op + "\n" + after +
                    "  ADD o0, r0, r1\n" + (fragment ? "  MOV o1.x, i2.x\n  MOV o2.xy, i3\n" : "  MOV o1, r0\n  MOV o2, i1\n"));
  return out;
}

// Compiles `texts` (modules) into objects of `per_object` programs each
// (the objects' compilers in parallel; only the level compared, the
// fragment level of a fragment program) and compares both engines on
// every module, in the modes `modes_of` gives.
void check_programs(const std::vector<std::string>& texts, bool fragment, size_t per_object,
                    uint32_t (*modes_of)(size_t), const std::string& what) {
  TempDir dir;
  const uint32_t level = fragment ? 1 : 0;
  std::vector<formats::Module> modules;
  std::vector<uint32_t> modes;
  for (size_t k = 0; k < texts.size(); ++k) {
    modules.push_back(load(fragment ? fragment_module(texts[k], 8) : vertex_module(texts[k], 8)));
    modes.push_back(modes_of(k));
  }
  std::vector<std::pair<std::string, fs::path>> objects;
  for (size_t first = 0; first < texts.size(); first += per_object) {
    const size_t end = std::min(texts.size(), first + per_object);
    objects.emplace_back(many_source({modules.begin() + long(first), modules.begin() + long(end)},
                                     {modes.begin() + long(first), modes.begin() + long(end)}, 1u << level),
                         dir.path / ("o" + std::to_string(first) + ".so"));
  }
  compile_all(objects);
  for (size_t k = 0; k < texts.size(); ++k) {
    for (int mode = 0; mode < 4; ++mode) {
      if (!(modes[k] >> mode & 1)) continue;
      const std::string diff = compare_engines(modules[k], level, kModes[mode], objects[k / per_object].second,
                                               "_" + std::to_string(k % per_object), uint32_t(k * 7 + 1));
      ASSERT_EQ(diff, "") << what << " #" << k << ":\n" << texts[k];
    }
  }
}

uint32_t one_mode(size_t k) { return 1u << (k % 4); }

// Pairwise over opcode, mask pattern and precision mode: every opcode in
// every mode with all lanes active, and every opcode under every other
// pattern in one mode, the modes taken in turn along the opcodes, so that
// each pattern also meets each mode (about ten opcodes apiece). Every mode
// for every pair cost 2.5 times the compiler time, and the test's time is
// nearly all the compiler's.
uint32_t opcode_modes(size_t k) {
  const size_t op = k / kMaskPatterns, pattern = k % kMaskPatterns;
  return pattern == 0 ? 0xFu : 1u << ((op + pattern) % 4);
}

TEST(NativeDifferential, EveryOpcodeUnderEveryMaskPatternAtTheFragmentLevel) {
  check_programs(opcode_programs(true), true, 60, opcode_modes, "opcode program");
}

TEST(NativeDifferential, EveryOpcodeUnderEveryMaskPatternAtTheVertexLevel) {
  check_programs(opcode_programs(false), false, 60, opcode_modes, "opcode program");
}

// 500 random valid programs (400 fragment, 100 vertex), each in one mode
// (the modes in turn), so every mode sees 125.
TEST(NativeDifferential, FiveHundredRandomPrograms) {
  std::vector<std::string> fragment, vertex;
  for (uint32_t s = 0; s < 400; ++s) fragment.push_back(ProgramWriter(1000 + s, true).program());
  for (uint32_t s = 0; s < 100; ++s) vertex.push_back(ProgramWriter(5000 + s, false).program());
  check_programs(fragment, true, 50, one_mode, "random fragment program");
  check_programs(vertex, false, 50, one_mode, "random vertex program");
}

// Lanes that leave a loop at scattered iterations, in full gangs and a
// partial one, in the two forms the emitter writes a loop's BRK in: a
// loop of lane-local instructions only runs by sub-gangs, one pass over
// the lanes per iteration through the BRK (emit.cpp, emit_lane_loop); in
// any other loop (here an RCP, a batch call, in the body) a BRK after a
// run of lane-local instructions is fused into the run's loop over the
// lanes (emit_fused). Each lane's results are checked against the same
// float arithmetic in C++ and against the interpreter, in accurate and
// fast; the instructions the gangs dispatch against the count of a gang
// that goes round while any of its lanes is in the loop.
TEST(NativeDifferential, LanesLeavingALoopThroughAFusedBreakKeepTheirOwnResults) {
  struct Form {
    const char* name;
    const char* extra;  // in the loop's body, after the BRK
    const char* marker;
    bool lane_loop;
  };
  const Form forms[] = {
      {"lane loop", "", "ENDLOOP, by sub-gangs of", true},
      {"fused break", "  RCP r3.x, c2.y\n", "g.mask[i] &= ~leave;\n            still0 += g.lane_update(i);", false},
  };
  for (const Form& form : forms) {
    SCOPED_TRACE(form.name);
    TempDir dir;
    const formats::Module m = load(vertex_module(
        std::string("  MOV r2, c2.xxxx\n  MOV r5, c2.xxxx\n  MUL r4.x, |i0.x|, c3.w\n  LOOP\n  SGE r1.x, r2.x, r4.x\n"
                    "  BRK r1.x\n") +
        form.extra +
        "  ADD r2.x, r2.x, c2.y\n  MUL r5.x, r5.x, c2.z\n  ADD r5.x, r5.x, i1.y\n  ENDLOOP\n"
        "  MOV o0.x, r2.x\n  MOV o0.y, r5.x\n  MOV o0.zw, i0\n  MOV o1, i1\n  MOV o2, i0\n"));
    const std::string source = smash::native::generate_source(m, best_isa(), "break");
    ASSERT_NE(source.find(form.marker), std::string::npos) << "the loop is not in the form of " << form.name;
    ASSERT_EQ(source.find("ENDLOOP, by sub-gangs of") != std::string::npos, form.lane_loop);
    compile(source, dir.path / "break.so");
    // Per gang of 64 lanes whose lanes go round at most T times: the 3
    // instructions before the LOOP, the LOOP, T full iterations (SGE, BRK,
    // the body after it, ENDLOOP), the last SGE, BRK and ENDLOOP, and the 5
    // MOVs after.
    const uint64_t after_break = form.lane_loop ? 3 : 4;
    for (Precision p : {Precision::Accurate, Precision::Fast}) {
      auto interp = smash::make_level_engine(smash::EngineKind::Interpreter, m, 0, "test", p, {});
      auto native = native_engine(m, 0, p, dir.path / "break.so", {}, {});
      auto wi = interp->make_worker(), wn = native->make_worker();
      for (uint32_t count : {256u, 150u}) {
        smash::Batch b(count, interp->shape().inputs, interp->shape().outputs);
        std::vector<int> trips(count);
        std::vector<float> y(count);
        uint64_t dispatched = 0;
        for (uint32_t l = 0; l < count; ++l) {
          trips[l] = int(l * 37 % 61);  // scattered: neighbours leave far apart
          y[l] = 1.0f + float(l) * 0.001f;
          b.inputs[0 * count + l] = float(trips[l]) / 8.0f;  // i0.x: |x| * 8 iterations
          b.inputs[5 * count + l] = y[l];                    // i1.y
        }
        for (uint32_t base = 0; base < count; base += 64) {
          int most = 0;
          for (uint32_t l = base; l < std::min(count, base + 64); ++l) most = std::max(most, trips[l]);
          dispatched += 4 + uint64_t(most) * (3 + after_break) + 3 + 5;
        }
        smash::Batch bi = b, bn = b;
        smash::Stats si, sn;
        wi->run(bi, m.constants, nullptr, &si);
        wn->run(bn, m.constants, nullptr, &sn);
        for (uint32_t l = 0; l < count; ++l) {
          float acc = 0.0f;
          for (int k = 0; k < trips[l]; ++k) acc = acc * 0.5f + y[l];
          ASSERT_EQ(bn.outputs[0 * count + l], float(trips[l])) << "lane " << l << " of " << count;
          ASSERT_EQ(std::bit_cast<uint32_t>(bn.outputs[1 * count + l]), std::bit_cast<uint32_t>(acc))
              << "lane " << l << " of " << count;
        }
        for (size_t k = 0; k < bn.outputs.size(); ++k)
          ASSERT_EQ(std::bit_cast<uint32_t>(bn.outputs[k]), std::bit_cast<uint32_t>(bi.outputs[k])) << "row/lane " << k;
        EXPECT_EQ(sn.lane_instructions, si.lane_instructions) << count << " lanes";
        EXPECT_EQ(sn.instructions, dispatched) << count << " lanes";
      }
    }
  }
}

// shc native splits an object's modes over several compilers where cores
// would idle (smash/native.h, generate_sources): each mode's run function
// in a translation unit of its own, the table in the first, linked into
// one object, runs every mode as the interpreter does. A loop, a lookup
// and the math the runtime supplies (gang.h), which every unit includes.
TEST(NativeBuild, AnObjectInPartsRunsEveryModeAsTheInterpreter) {
  TempDir dir;
  const formats::Module m = load(fragment_module(
      "  MOV r0, c2\n  MOV r2.x, c2.x\n  MUL r3.x, |i0.x|, c3.x\n  LOOP\n  ADD r2.x, r2.x, c2.y\n"
      "  MAD r0, r0, i1, c6\n  SGE r1.x, r2.x, r3.x\n  BRK r1.x\n  SGE r1.y, r2.x, c3.w\n  BRK r1.y\n  ENDLOOP\n"
      "  SIN r0.x, r0.x\n  EX2 r0.y, i0.y\n  NOISE.3D r0.z, i0\n  TEX.2D r4, r0, t1\n  ADD o0, r0, r4\n"
      "  MOV o1.x, i2.x\n  MOV o2.xy, i3\n"));
  const std::vector<std::string> sources = smash::native::generate_sources(m, best_isa(), "parts", 4);
  ASSERT_EQ(sources.size(), 4u);
  for (size_t k = 1; k < sources.size(); ++k)
    EXPECT_EQ(sources[k].find("kLevels"), std::string::npos) << "part " << k << " holds a table";
  compile_parts(sources, dir.path / "parts.so");
  for (int mode = 0; mode < 4; ++mode)
    for (uint32_t level : {0u, 1u})
      EXPECT_EQ(compare_engines(m, level, kModes[mode], dir.path / "parts.so", {}, 11 + level), "")
          << smash::precision_name(kModes[mode]) << ", level " << level;
}

// An instruction budget stops a loop that never ends in both engines.
TEST(NativeDifferential, ALoopThatNeverEndsExceedsTheBudget) {
  TempDir dir;
  const formats::Module m = load(vertex_module("  LOOP\n  ADD r0, r0, c2.y\n  ENDLOOP\n  MOV o0, r0\n"));
  compile(smash::native::generate_source(m, best_isa(), "loop"), dir.path / "loop.so");
  smash::UnitOptions o;
  o.instruction_budget = 1000;
  auto e = native_engine(m, 0, Precision::Accurate, dir.path / "loop.so", {}, o);
  auto w = e->make_worker();
  smash::Batch b(20, e->shape().inputs, e->shape().outputs);
  try {
    w->run(b, m.constants);
    FAIL() << "the loop ran to completion";
  } catch (const smash::MachineError& err) {
    EXPECT_NE(std::string(err.what()).find("instruction budget exceeded at instruction #2 (ENDLOOP"),
              std::string::npos)
        << err.what();
  }
}

}  // namespace
