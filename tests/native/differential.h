// What the native engine's differential test and fuzz target share:
// programs (random valid ones), batches with special values and helper
// lanes, a texture that mixes every lookup argument into its answer, and
// the comparison of both engines bit for bit.
#pragma once

#include <bit>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "formats/semantics/math.h"
#include "native_test_util.h"

namespace native_test {

using smash::Precision;


inline constexpr Precision kModes[] = {Precision::Reference, Precision::Accurate, Precision::Fast, Precision::Half};

// Lookups answer with a mix of every argument of the lane, so a difference
// in coordinates, derivatives, bias, activity or mode shows in the outputs.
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
        v += 11.0f * float(int(a.precision));  // the mode, which chooses the LOD rule (SPEC 7.6)
        // Canonical: which NaN a sum of two NaNs gives depends on operand
        // order, which differs between this loop's vector and scalar paths
        // (the engines call it with different lane counts).
        a.out[c][l] = formats::math::canonical_nan(v);
      }
    }
  }
};

inline const std::string kTextures = ".texture \"ramp\" 1D 4 t0\n.texture \"image\" 2D 4 t1\n.texture \"vol\" 3D 4 t2\n"
                              ".texture \"sky\" CUBE 4 t3\n";
inline const std::string kConsts =
    ".const c0 -1.25 2.75 -0.5 3\n.const c1 1.5 0 0.25 -0\n.const c2 0 1 0.5 0.25\n.const c3 4 2 0.5 8\n"
    ".const c4 1e-40 -1e-42 65504 70000\n.const c5 inf -inf nan 1e30\n.const c6 0.1 0.5 3 0.75\n"
    ".const c7 -2 5 1e-7 -0.001\n";

inline std::string fragment_module(const std::string& code, int temps = 6) {
  return ".smash 1.0\n" + kConsts + kTextures +
         "\n.level 0 temps 0\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n"
         ".output \"a\" param f32x4\n.output \"b\" param f32x4\n.output \"pd\" point f32x4\n"
         "  MOV o0, i0\n  MOV o1, i1\n  MOV o2, i0\n"
         "\n.level 1 temps " + std::to_string(temps) +
         "\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n.input \"pdz\" param f32x1\n"
         ".input \"pdxy\" param f32x2\n.output \"fc\" color f32x4\n.output \"fpdz\" param f32x1\n"
         ".output \"fpdxy\" param f32x2\n" + code + "\n";
}
inline std::string vertex_module(const std::string& code, int temps = 6) {
  return ".smash 1.0\n" + kConsts + kTextures + "\n.level 0 temps " + std::to_string(temps) +
         "\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n"
         ".output \"r\" param f32x4\n.output \"s\" param f32x4\n.output \"pd\" point f32x4\n" + code + "\n";
}

// Inputs: special values (zeros, subnormals, infinities, NaN, half range
// edges) mixed with ordinary ones, different per lane and component.
inline float input_value(std::mt19937& rng) {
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

inline Outcome run(smash::LevelWorker& w, const formats::Module& m, const smash::Batch& in, MixTextures& tex) {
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

inline smash::Batch make_batch(const smash::LevelShape& s, uint32_t count, std::mt19937& rng, bool helpers) {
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

// Both engines on the same batches of 1, 13 and 200 lanes (a partial
// gang, a chunk and a half); "" when they agree bit for bit (outputs,
// killed flags, the per-lane statistics), else the first difference.
inline std::string compare_engines(const formats::Module& m, uint32_t level, Precision p, const fs::path& object,
                                   const std::string& suffix, uint32_t seed) {
  smash::UnitOptions options;
  options.instruction_budget = 1u << 16;
  auto interp = smash::make_level_engine(smash::EngineKind::Interpreter, m, level, "test", p, options);
  auto native = native_engine(m, level, p, object, suffix, options);
  if (native->kind() != smash::EngineKind::Native) return "not the native engine";
  auto wi = interp->make_worker();
  auto wn = native->make_worker();
  std::mt19937 rng(seed);
  for (uint32_t count : {1u, 13u, 200u}) {
    const smash::Batch b = make_batch(interp->shape(), count, rng, level >= 1 && count > 1);
    MixTextures ti, tn;
    const Outcome a = run(*wi, m, b, ti), n = run(*wn, m, b, tn);
    const std::string where = std::string(smash::precision_name(p)) + ", " + std::to_string(count) + " lanes: ";
    // These programs' loops end well within the budget, so neither may
    // stop (near it, one engine may stop where the other does not:
    // docs/engine.md).
    if (!a.error.empty() || !n.error.empty())
      return where + "interpreter error '" + a.error + "', native error '" + n.error + "'";
    if (a.outputs.size() != n.outputs.size()) return where + "output sizes differ";
    for (size_t k = 0; k < a.outputs.size(); ++k)
      if (a.outputs[k] != n.outputs[k]) {
        std::ostringstream d;
        d << where << "output row " << k / count << " lane " << k % count << ": interpreter "
          << std::bit_cast<float>(a.outputs[k]) << " (0x" << std::hex << a.outputs[k] << "), native "
          << std::bit_cast<float>(n.outputs[k]) << " (0x" << n.outputs[k] << ")";
        return d.str();
      }
    if (a.killed != n.killed) return where + "killed flags differ";
    if (a.stats.lanes != n.stats.lanes || a.stats.lane_instructions != n.stats.lane_instructions ||
        a.stats.lanes_killed != n.stats.lanes_killed || a.stats.texture_lookups != n.stats.texture_lookups)
      return where + "per-lane statistics differ: lane_instructions " + std::to_string(a.stats.lane_instructions) +
             " vs " + std::to_string(n.stats.lane_instructions) + ", lookups " +
             std::to_string(a.stats.texture_lookups) + " vs " + std::to_string(n.stats.texture_lookups);
  }
  return "";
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

}  // namespace native_test
