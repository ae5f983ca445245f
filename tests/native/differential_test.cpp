// The native engine against the interpreter (docs/native.md, issue 17's
// bit-identity): the same batches through both, compared bit for bit:
// outputs, killed flags, the per-lane statistics and the arguments of every
// lookup. Programs: every opcode with source modifiers, swizzles and write
// masks under mask patterns (all lanes, none, one, alternating, lanes
// leaving a loop at different iterations, KIL, derivatives and implicit-LOD
// lookups after loops), and 500 random valid programs, in every precision
// mode, with batches that end in a partial gang and that hold helper lanes.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "formats/semantics/math.h"
#include "native_test_util.h"

namespace {

using namespace native_test;
using smash::Precision;

constexpr Precision kModes[] = {Precision::Reference, Precision::Accurate, Precision::Fast, Precision::Half};

// Lookups answer with a mix of every argument of the lane, so a difference
// in coordinates, derivatives, bias or activity shows in the outputs.
class MixTextures : public smash::TextureUnits {
 public:
  uint64_t calls = 0;
  void sample(uint32_t unit, formats::TextureTarget target, const smash::LookupArgs& a) override {
    ++calls;
    for (uint32_t l = 0; l < a.lanes; ++l) {
      if (!a.active[l]) continue;
      for (int c = 0; c < 4; ++c) {
        float v = a.coord[c][l] + float(unit) * 10.0f + float(int(target));
        if (a.ddx[c]) v += 3.0f * a.ddx[c][l] + 5.0f * a.ddy[c][l];
        if (a.bias) v += 7.0f * a.bias[l];
        if (a.explicit_derivatives) v = -v;
        // Canonical: which NaN a sum of two NaNs gives depends on operand
        // order, which differs between this loop's vector and scalar paths
        // (the engines call it with different lane counts).
        a.out[c][l] = formats::math::canonical_nan(v);
      }
    }
  }
};

const std::string kTextures = ".texture \"ramp\" 1D 4 t0\n.texture \"image\" 2D 4 t1\n.texture \"vol\" 3D 4 t2\n"
                              ".texture \"sky\" CUBE 4 t3\n";
const std::string kConsts =
    ".const c0 -1.25 2.75 -0.5 3\n.const c1 1.5 0 0.25 -0\n.const c2 0 1 0.5 0.25\n.const c3 4 2 0.5 8\n"
    ".const c4 1e-40 -1e-42 65504 70000\n.const c5 inf -inf nan 1e30\n.const c6 0.1 0.5 3 0.75\n"
    ".const c7 -2 5 1e-7 -0.001\n";

std::string fragment_module(const std::string& code, int temps = 6) {
  return ".smash 1.0\n" + kConsts + kTextures +
         "\n.level 0 temps 0\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n"
         ".output \"a\" param f32x4\n.output \"b\" param f32x4\n.output \"pd\" point f32x4\n"
         "  MOV o0, i0\n  MOV o1, i1\n  MOV o2, i0\n"
         "\n.level 1 temps " + std::to_string(temps) +
         "\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n.input \"pdz\" param f32x1\n"
         ".input \"pdxy\" param f32x2\n.output \"fc\" color f32x4\n.output \"fpdz\" param f32x1\n"
         ".output \"fpdxy\" param f32x2\n" + code + "\n";
}
std::string vertex_module(const std::string& code, int temps = 6) {
  return ".smash 1.0\n" + kConsts + kTextures + "\n.level 0 temps " + std::to_string(temps) +
         "\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n"
         ".output \"r\" param f32x4\n.output \"s\" param f32x4\n.output \"pd\" point f32x4\n" + code + "\n";
}

// Inputs: special values (zeros, subnormals, infinities, NaN, half range
// edges) mixed with ordinary ones, different per lane and component.
float input_value(std::mt19937& rng) {
  static const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f, -2.0f, 1e-40f, -1e-40f, FLT_MIN,
                                  3e38f, -3e38f, 65504.0f, 65520.0f, 6e-8f,
                                  std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                                  std::numeric_limits<float>::quiet_NaN(), 8388607.5f, 1e7f};
  const uint32_t pick = uint32_t(rng() % 64);
  if (pick < std::size(special)) return special[pick];
  return std::uniform_real_distribution<float>(-4.0f, 4.0f)(rng);
}

struct Outcome {
  std::vector<uint32_t> outputs;
  std::vector<uint8_t> killed;
  smash::Stats stats;
  std::string error;
};

Outcome run(smash::LevelWorker& w, const formats::Module& m, const smash::Batch& in, MixTextures& tex) {
  Outcome o;
  smash::Batch b = in;
  try {
    w.run(b, m.constants, &tex, &o.stats);
  } catch (const smash::MachineError& e) {
    o.error = e.what();
    return o;
  }
  for (float f : b.outputs) o.outputs.push_back(std::bit_cast<uint32_t>(f));
  o.killed = b.killed;
  return o;
}

smash::Batch make_batch(const smash::LevelShape& s, uint32_t count, std::mt19937& rng, bool helpers) {
  smash::Batch b(count, s.inputs, s.outputs);
  for (float& v : b.inputs) v = input_value(rng);
  for (float& v : b.outputs) v = -7.0f;  // what helper and killed lanes must keep
  if (helpers) {
    b.live.assign(count, 1);
    for (uint32_t l = 0; l < count; ++l)
      if (rng() % 5 == 0) b.live[l] = 0;
  }
  return b;
}

// Both engines on the same batches; every difference is a failure.
void expect_same(const formats::Module& m, uint32_t level, Precision p, const fs::path& object,
                 const std::string& suffix, uint32_t seed, const std::string& what) {
  smash::UnitOptions options;
  options.instruction_budget = 1u << 16;
  auto interp = smash::make_level_engine(smash::EngineKind::Interpreter, m, level, "test", p, options);
  auto native = native_engine(m, level, p, object, suffix, options);
  ASSERT_EQ(native->kind(), smash::EngineKind::Native);
  auto wi = interp->make_worker();
  auto wn = native->make_worker();
  std::mt19937 rng(seed);
  // 1 lane, a partial gang, a full chunk plus a partial one.
  for (uint32_t count : {1u, 13u, 200u}) {
    const smash::Batch b = make_batch(interp->shape(), count, rng, level >= 1 && count > 1);
    MixTextures ti, tn;
    const Outcome a = run(*wi, m, b, ti), n = run(*wn, m, b, tn);
    const std::string where = what + " (" + std::string(smash::precision_name(p)) + ", " + std::to_string(count) +
                              " lanes)";
    if (!a.error.empty() || !n.error.empty()) {
      // These programs' loops end well within the budget, so neither may
      // stop (near it, one engine may stop where the other does not:
      // docs/engine.md).
      EXPECT_EQ(a.error, "") << where;
      EXPECT_EQ(n.error, "") << where;
      continue;
    }
    ASSERT_EQ(a.outputs.size(), n.outputs.size());
    size_t diffs = 0, first = 0;
    for (size_t k = 0; k < a.outputs.size(); ++k)
      if (a.outputs[k] != n.outputs[k] && diffs++ == 0) first = k;
    EXPECT_EQ(diffs, 0u) << where << ": first at output row " << first / count << " lane " << first % count
                         << ": interpreter " << std::bit_cast<float>(a.outputs[first]) << ", native "
                         << std::bit_cast<float>(n.outputs[first]);
    EXPECT_EQ(a.killed, n.killed) << where;
    EXPECT_EQ(a.stats.lanes, n.stats.lanes) << where;
    EXPECT_EQ(a.stats.lane_instructions, n.stats.lane_instructions) << where;
    EXPECT_EQ(a.stats.lanes_killed, n.stats.lanes_killed) << where;
    EXPECT_EQ(a.stats.texture_lookups, n.stats.texture_lookups) << where;
    if (diffs) return;
  }
}

// ---- programs ------------------------------------------------------------------

class ProgramWriter {
 public:
  ProgramWriter(uint32_t seed, bool fragment) : rng_(seed), fragment_(fragment) {}

  std::string program() {
    std::ostringstream out;
    const int n = 6 + int(rng_() % 18);
    // Every temporary written once first, as the compiler's output would.
    for (int t = 0; t < kTemps; ++t) out << "  MOV r" << t << ", " << source() << "\n";
    for (int k = 0; k < n; ++k) statement(out, 0);
    out << "  MOV o0, " << source() << "\n";
    if (fragment_) out << "  MOV o1.x, i2.x\n  MOV o2.xy, i3\n";
    else out << "  MOV o1, " << source() << "\n  MOV o2, " << source() << "\n";
    return out.str();
  }

 private:
  static constexpr int kTemps = 6;
  uint32_t pick(uint32_t n) { return uint32_t(rng_() % n); }

  std::string reg() {
    const uint32_t k = pick(10);
    if (k < 2) return "i" + std::to_string(k);
    if (k < 4) return "c" + std::to_string(pick(8));
    return "r" + std::to_string(pick(kTemps));
  }
  std::string swizzle() {
    if (pick(3) == 0) return "";
    static const char* const kLetters = "xyzw";
    std::string s = ".";
    const int len = pick(2) ? 4 : 1;
    for (int i = 0; i < len; ++i) s += kLetters[pick(4)];
    return s;
  }
  std::string source() {
    std::string s = reg() + swizzle();
    if (pick(5) == 0) s = "|" + s + "|";
    if (pick(4) == 0) s = "-" + s;
    return s;
  }
  std::string dest() {
    const std::string r = pick(8) == 0 ? "o0" : "r" + std::to_string(pick(kTemps));
    const uint32_t mask = 1 + pick(15);
    if (mask == 15) return r;
    std::string s = r + ".";
    for (int c = 0; c < 4; ++c)
      if (mask >> c & 1) s += "xyzw"[c];
    return s;
  }

  void statement(std::ostringstream& out, int depth) {
    const uint32_t k = pick(depth < 2 ? 24 : 20);
    if (k < 20) {
      arithmetic(out);
    } else if (k < 22) {
      out << "  IF " << source() << "\n";
      for (int i = 0, n = 1 + int(pick(3)); i < n; ++i) statement(out, depth + 1);
      if (pick(2)) {
        out << "  ELSE\n";
        for (int i = 0, n = 1 + int(pick(3)); i < n; ++i) statement(out, depth + 1);
      }
      out << "  ENDIF\n";
    } else {
      // A counter the loop breaks on, so every lane leaves (lanes leave at
      // different iterations when the limit comes from the inputs).
      const std::string counter = "r" + std::to_string(kTemps + depth);  // no statement writes it
      out << "  MOV " << counter << ".w, c2.x\n  LOOP\n";
      for (int i = 0, n = 1 + int(pick(3)); i < n; ++i) statement(out, depth + 1);
      out << "  ADD " << counter << ".w, " << counter << ".w, c2.y\n"
          << "  SGE r5.z, " << counter << ".w, c3.x\n  BRK r5.z\n";
      if (pick(2)) out << "  SGE r5.z, |" << reg() << swizzle() << "|, c2.z\n  BRK r5.z\n";
      out << "  ENDLOOP\n";
    }
  }

  void arithmetic(std::ostringstream& out) {
    static const char* const kUnary[] = {"MOV", "ABS", "FLR", "FRC", "RCP", "RSQ", "SQRT", "EX2", "LG2", "SIN",
                                         "COS", "NRM3"};
    static const char* const kBinary[] = {"ADD", "MUL", "DP2", "DP3", "DP4", "DPH", "XPD", "MIN",
                                          "MAX", "SLT", "SGE", "SEQ", "SNE", "POW"};
    static const char* const kTernary[] = {"MAD", "CMP", "LRP"};
    const uint32_t k = pick(fragment_ ? 40 : 34);
    if (k < 12) {
      out << "  " << kUnary[pick(std::size(kUnary))] << " " << dest() << ", " << source() << "\n";
    } else if (k < 24) {
      out << "  " << kBinary[pick(std::size(kBinary))] << " " << dest() << ", " << source() << ", " << source() << "\n";
    } else if (k < 28) {
      out << "  " << kTernary[pick(std::size(kTernary))] << " " << dest() << ", " << source() << ", " << source()
          << ", " << source() << "\n";
    } else if (k < 30) {
      out << "  NOISE." << 1 + pick(3) << "D " << dest() << ", " << source() << "\n";
    } else if (k < 34) {
      static const char* const kTargets[] = {"1D", "2D", "3D", "CUBE"};
      const uint32_t t = pick(4);
      const uint32_t form = t == 3 ? pick(2) * 2 : pick(4);  // TXP takes no cube map
      const std::string unit = ", t" + std::to_string(t);
      if (form == 0) out << "  TEX." << kTargets[t] << " " << dest() << ", " << source() << unit << "\n";
      if (form == 1) out << "  TXP." << kTargets[t] << " " << dest() << ", " << source() << unit << "\n";
      if (form == 2)
        out << "  TXB." << kTargets[t] << " " << dest() << ", " << source() << ", " << source() << unit << "\n";
      if (form == 3)
        out << "  TXD." << kTargets[t] << " " << dest() << ", " << source() << ", " << source() << ", " << source()
            << unit << "\n";
    } else if (k < 38) {
      out << "  " << (pick(2) ? "DDX " : "DDY ") << dest() << ", " << source() << "\n";
    } else {
      out << "  KIL " << source() << "\n";
    }
  }

  std::mt19937 rng_;
  bool fragment_;
};

// Each opcode alone with a modifier, a swizzle and a partial write mask,
// then under the mask patterns of its level.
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
  std::vector<std::string> out;
  for (const std::string& op : ops)
    for (const auto& [before, after] : patterns)
      out.push_back("  MOV r0, c7\n  MOV r1, c2\n  MOV r2, c2\n  MOV r3, c2\n" + before + "  " + op + "\n" + after +
                    "  ADD o0, r0, r1\n" + (fragment ? "  MOV o1.x, i2.x\n  MOV o2.xy, i3\n" : "  MOV o1, r0\n  MOV o2, i1\n"));
  return out;
}

// Compiles `texts` (modules) into objects of `per_object` programs each and
// compares both engines on every module, in the modes `modes_of` gives.
void check_programs(const std::vector<std::string>& texts, bool fragment, size_t per_object,
                    uint32_t (*modes_of)(size_t), const std::string& what) {
  TempDir dir;
  for (size_t first = 0; first < texts.size(); first += per_object) {
    std::vector<formats::Module> modules;
    std::vector<uint32_t> modes;
    for (size_t k = first; k < std::min(texts.size(), first + per_object); ++k) {
      modules.push_back(load(fragment ? fragment_module(texts[k], 8) : vertex_module(texts[k], 8)));
      modes.push_back(modes_of(k));
    }
    const fs::path object = dir.path / ("o" + std::to_string(first) + ".so");
    compile_many(modules, modes, object);
    for (size_t j = 0; j < modules.size(); ++j) {
      const size_t k = first + j;
      for (int mode = 0; mode < 4; ++mode) {
        if (!(modes[j] >> mode & 1)) continue;
        expect_same(modules[j], fragment ? 1 : 0, kModes[mode], object, "_" + std::to_string(j), uint32_t(k * 7 + 1),
                    what + " #" + std::to_string(k) + ":\n" + texts[k]);
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
}

uint32_t all_modes(size_t) { return 0xF; }
uint32_t one_mode(size_t k) { return 1u << (k % 4); }

TEST(NativeDifferential, EveryOpcodeUnderEveryMaskPatternAtTheFragmentLevel) {
  check_programs(opcode_programs(true), true, 60, all_modes, "opcode program");
}

TEST(NativeDifferential, EveryOpcodeUnderEveryMaskPatternAtTheVertexLevel) {
  check_programs(opcode_programs(false), false, 60, all_modes, "opcode program");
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
