// One answer wherever a value is computed (formats/SPEC.md 7.9, 7.10).
//
// FoldAgreement: for every opcode the compiler may fold, over special and
// random operands, what the folder claims (sh::fold_alu: the value and the
// components where every precision mode agrees) against what the machine
// executes: a one-instruction program run by the shader unit in each mode,
// its operands in constant registers as a folded literal would be. Where the
// folder says the modes agree, every mode must produce exactly the folded
// bits; and it must say so often enough that folding still happens.
//
// ThreeWay: the same expressions written three ways in one shader through
// the language: of literals (folded by the compiler where the modes agree,
// else computed by the host program), of attributes (a hidden attribute the
// host program computes), and of inputs (computed per lane by the shader
// unit), compiled, then run in each mode: the three outputs must be the same
// bits in each mode, at the underflow, overflow, NaN and signed-zero corners.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "formats/isa.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "sh/eval.h"
#include "sh/sh.h"
#include "smash/host_program.h"
#include "smash/shader_unit.h"

namespace {

using formats::Vec4;
using smash::Precision;

constexpr Precision kModes[] = {Precision::Reference, Precision::Accurate, Precision::Fast, Precision::Half};
constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

bool same(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b) || (a != a && b != b); }

// Operands: signed zeros, subnormals, the edges of binary16 and binary32,
// infinities, NaN, integers and halves, and random values of every scale.
std::vector<float> special_values() {
  return {0.0f,     -0.0f,   1.0f,     -1.0f,   0.5f,    2.0f,     3.0f,      -2.5f,    1e-40f,  -1e-40f,
          1e-39f,   6e-8f,   3e-5f,    65504.0f, 65520.0f, -65536.0f, 1e30f,   -1e30f,   3.4e38f, 1.17549435e-38f,
          kInf,     -kInf,   kNaN,     -149.5f, -140.0f, 128.0f,   16.0f,     0.1f,     0.2f,    1e8f,
          3.14159265f, -1e-7f, 1.0000001f, 0.99999994f};
}

Vec4 pick(std::mt19937& rng, const std::vector<float>& specials) {
  Vec4 v{};
  for (float& x : v) {
    const int k = std::uniform_int_distribution<int>(0, 3)(rng);
    if (k < 2) {
      x = specials[size_t(std::uniform_int_distribution<int>(0, int(specials.size()) - 1)(rng))];
    } else {
      const double mag = std::exp2(std::uniform_real_distribution<double>(-30, 30)(rng));
      x = float(k == 2 ? mag : -mag);
    }
  }
  return v;
}

// "OP o0, c0[, c1[, c2]]" with control fields where the opcode has one.
formats::Module one_instruction(const formats::OpInfo& info) {
  std::string srcs;
  int n = 0;
  for (int i = 1; i < info.operand_count; ++i)
    if (info.operands[size_t(i)] == formats::OperandKind::Src) srcs += ", c" + std::to_string(n++);
  std::string text = ".smash 1.0\n.const c0 0 0 0 0\n.const c1 0 0 0 0\n.const c2 0 0 0 0\n\n.level 0 temps 0\n"
                     ".output \"r\" param f32x4\n.output \"pd\" point f32x4\n  " +
                     std::string(info.mnemonic) + " o0" + srcs + "\n";
  formats::Module m = formats::assemble(text, "fold.sasm");
  return formats::read_smb(formats::write_smb(m));
}

TEST(FoldAgreement, EveryFoldableOpcodeInEveryMode) {
  const std::vector<float> specials = special_values();
  size_t opcodes = 0;
  for (const formats::OpInfo* info = formats::op_table_begin(); info != formats::op_table_end(); ++info) {
    if (!info->foldable || !info->has(formats::kLevel)) continue;
    ++opcodes;
    const formats::Module m = one_instruction(*info);
    std::vector<smash::ShaderUnit> units;
    for (Precision p : kModes) units.emplace_back(m, 0, "fold", p);
    std::mt19937 rng(0xf01du + unsigned(info->opcode));
    size_t folded = 0, components = 0;
    for (int trial = 0; trial < 300; ++trial) {
      std::array<Vec4, 3> src{pick(rng, specials), pick(rng, specials), pick(rng, specials)};
      const sh::FoldResult f = sh::fold_alu(info->opcode, 0, src);
      std::vector<Vec4> constants(src.begin(), src.end());
      for (size_t u = 0; u < units.size(); ++u) {
        smash::Batch b(1, units[u].input_count(), units[u].output_count());
        units[u].run(b, constants);
        for (uint32_t k = 0; k < 4; ++k) {
          if (!(f.agree >> k & 1)) continue;
          ASSERT_TRUE(same(b.out(0, k, 0), f.value[k]))
              << info->mnemonic << " in " << smash::precision_name(kModes[u]) << " component " << k << ": folded "
              << f.value[k] << ", executed " << b.out(0, k, 0) << "; sources (" << src[0][0] << ", " << src[0][1]
              << ", " << src[0][2] << ", " << src[0][3] << ") (" << src[1][0] << ", " << src[1][1] << ", "
              << src[1][2] << ", " << src[1][3] << ") (" << src[2][0] << ", ...)";
        }
      }
      for (uint32_t k = 0; k < 4; ++k) folded += f.agree >> k & 1;
      components += 4;
    }
    // Exact opcodes fold on most operands; the transcendentals at least on
    // their special values (+-0, inf, NaN).
    const size_t least = info->cls == formats::OpClass::Scalar ? components / 100 : components / 10;
    EXPECT_GT(folded, least) << info->mnemonic << " is almost never folded";
  }
  EXPECT_GE(opcodes, 29u);
}

// The modes disagree on these, so the folder must not claim they agree.
TEST(FoldAgreement, RefusesWhatTheModesComputeDifferently) {
  auto agree = [](formats::Opcode op, Vec4 a, Vec4 b = {}) { return sh::fold_alu(op, 0, {a, b, Vec4{}}).agree; };
  EXPECT_EQ(agree(formats::Opcode::Sin, {1, 1, 1, 1}) & 1, 0);           // fast's polynomial
  EXPECT_EQ(agree(formats::Opcode::Add, {0.1f, 0, 0, 0}, {0.2f, 0, 0, 0}) & 1, 0);  // half rounds
  EXPECT_EQ(agree(formats::Opcode::Mul, {1e-20f, 0, 0, 0}, {1e-20f, 0, 0, 0}) & 1, 0);  // fast flushes
  EXPECT_EQ(agree(formats::Opcode::Ex2, {-149.5f, 0, 0, 0}) & 1, 0);     // reference keeps 2^-149.5
  EXPECT_EQ(agree(formats::Opcode::Mov, {1e5f, 0, 0, 0}) & 1, 0);         // beyond binary16
  EXPECT_EQ(agree(formats::Opcode::Add, {1, 0, 0, 0}, {2, 0, 0, 0}) & 1, 1);  // exact everywhere
  EXPECT_EQ(agree(formats::Opcode::Rcp, {-0.0f, 0, 0, 0}) & 1, 1);        // -inf everywhere
}

// ---- ThreeWay -----------------------------------------------------------------

using G4 = ShGeneric<4, sh::Semantic::Param>;
struct Case {
  const char* name;
  Vec4 x, y;
  std::function<G4(const G4&, const G4&)> f;
  // More than one operation: in reference, a host-program intermediate is
  // rounded to binary32 in the constant table (SPEC 7.10).
  bool chained = false;
};

std::vector<Case> cases() {
  return {
      {"exp2", {-149.5f, -140.0f, 128.0f, 16.0f}, {}, [](const G4& x, const G4&) { return exp2(x); }},
      {"exp2 small", {-0.0f, -kInf, kNaN, -24.5f}, {}, [](const G4& x, const G4&) { return exp2(x); }},
      {"log2", {0.0f, -0.0f, 1e-40f, kInf}, {}, [](const G4& x, const G4&) { return log2(x); }},
      {"log2 neg", {-1.0f, -1.17549435e-38f, 3e-5f, 65520.0f}, {}, [](const G4& x, const G4&) { return log2(x); }},
      {"rcp", {0.0f, -0.0f, 1e-40f, -kInf}, {}, [](const G4& x, const G4&) { return rcp(x); }},
      {"rsqrt", {0.0f, -0.0f, -1.0f, 1e-39f}, {}, [](const G4& x, const G4&) { return rsqrt(x); }},
      {"sqrt", {-0.0f, 2.0f, -1.0f, 1e-40f}, {}, [](const G4& x, const G4&) { return sqrt(x); }},
      {"sin", {1e8f, kInf, -0.0f, 3.14159265f}, {}, [](const G4& x, const G4&) { return sin(x); }},
      {"cos", {1e8f, -kInf, 0.5f, 1e-40f}, {}, [](const G4& x, const G4&) { return cos(x); }},
      {"pow", {0.0f, -8.0f, -0.0f, 2.0f}, {0.0f, 0.33333334f, -1.0f, 20.0f},
       [](const G4& x, const G4& y) { return pow(x, y); }},
      {"mul", {1e30f, 1e-20f, -0.0f, 300.0f}, {1e30f, 1e-20f, 5.0f, 300.0f},
       [](const G4& x, const G4& y) { return x * y; }},
      {"add", {0.1f, -0.0f, kInf, 1e-40f}, {0.2f, -0.0f, -kInf, 1e-40f},
       [](const G4& x, const G4& y) { return x + y; }},
      {"min max", {-0.0f, kNaN, 0.0f, 1e-40f}, {0.0f, 1.0f, -0.0f, -1e-40f},
       [](const G4& x, const G4& y) { return min(x, y) + max(x, y) * 0.5; }, true},
      {"frac floor", {-1e-8f, -0.5f, 1e8f, -kInf}, {}, [](const G4& x, const G4&) { return frac(x) + floor(x); }, true},
      {"division", {1.0f, -1.0f, 0.0f, 7.0f}, {0.0f, 0.0f, 0.0f, 3.0f},
       [](const G4& x, const G4& y) { return x / y; }, true},
      {"composite", {0.7f, 1e-3f, 2.0f, -3.0f}, {1e-2f, 0.3f, 1e-20f, 2.0f},
       [](const G4& x, const G4& y) { return exp2(log2(abs(x)) * y) - sin(x * y); }, true},
  };
}

TEST(ThreeWay, LiteralHostProgramAndShaderUnitAgreeInEveryMode) {
  const std::vector<Case> all = cases();
  for (size_t ci = 0; ci < all.size(); ++ci) {
    const Case& c = all[ci];
    SCOPED_TRACE(c.name);
    ShAttributeParam4f ax("ax", c.x[0], c.x[1], c.x[2], c.x[3]);
    ShAttributeParam4f ay("ay", c.y[0], c.y[1], c.y[2], c.y[3]);
    ShShader s = SH_BEGIN_SHADER(0) {
      ShInputParam4f x("x");
      ShInputParam4f y("y");
      ShOutputParam4f from_literal("from_literal");
      ShOutputParam4f from_attribute("from_attribute");
      ShOutputParam4f from_input("from_input");
      ShOutputPoint4f pd;
      from_literal = c.f(ShParam4f(c.x[0], c.x[1], c.x[2], c.x[3]), ShParam4f(c.y[0], c.y[1], c.y[2], c.y[3]));
      from_attribute = c.f(ax, ay);
      from_input = c.f(x, y);
      pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
    } SH_END_SHADER;
    const sh::Artifact a = sh::compile("agree_" + std::to_string(ci), {s});
    const formats::Module m = formats::read_smb(a.smb);
    for (Precision p : kModes) {
      SCOPED_TRACE(smash::precision_name(p));
      std::vector<Vec4> constants = m.constants;
      smash::run_host_program(m, constants, p);
      smash::ShaderUnit unit(m, 0, "agree", p);
      smash::Batch b(1, unit.input_count(), unit.output_count());
      for (uint32_t k = 0; k < 4; ++k) {
        b.in(0, k, 0) = c.x[k];
        b.in(1, k, 0) = c.y[k];
      }
      unit.run(b, constants);
      for (uint32_t k = 0; k < 4; ++k) {
        const float lit = b.out(0, k, 0), attr = b.out(1, k, 0), run = b.out(2, k, 0);
        EXPECT_TRUE(same(lit, run)) << "component " << k << ": literal " << lit << ", input " << run << "\n"
                                    << formats::disassemble(m);
        if (p == Precision::Reference && c.chained) {
          // Each host result was rounded to binary32 once: within a few
          // float ULPs of the per-lane fp64 chain, never another value.
          const float tol = 4.0f * std::fabs(run) * std::numeric_limits<float>::epsilon();
          EXPECT_TRUE(same(attr, run) || std::fabs(attr - run) <= tol)
              << "component " << k << ": attribute " << attr << ", input " << run;
        } else {
          EXPECT_TRUE(same(attr, run)) << "component " << k << ": attribute " << attr << ", input " << run << "\n"
                                       << formats::disassemble(m);
        }
      }
    }
  }
}

}  // namespace
