// The machine at the numerical extremes (issue 7, item 3): one named test per
// extreme, each checking the behaviour in every precision mode (Reference,
// Accurate, Fast, Half) and that two runs give the same bits. docs/extremes.md
// describes what each test establishes.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "formats/isa.h"
#include "formats/semantics/math.h"
#include "formats/text.h"
#include "smash/host_program.h"
#include "smash/raster.h"
#include "smash/texture.h"
#include "unit_test_util.h"

using namespace smash_test;
using smash::Precision;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kDen = 1e-40f;  // a float subnormal

std::string mode_str(Precision p) { return std::string(smash::precision_name(p)); }

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

// Bitwise equality of two runs' outputs.
bool same_bits(const std::vector<Regs>& a, const std::vector<Regs>& b) {
  if (a.size() != b.size()) return false;
  for (size_t l = 0; l < a.size(); ++l) {
    if (a[l].size() != b[l].size()) return false;
    for (size_t r = 0; r < a[l].size(); ++r)
      for (int c = 0; c < 4; ++c)
        if (bits(a[l][r][c]) != bits(b[l][r][c])) return false;
  }
  return true;
}

// Runs a vertex-level program (vertex_text layout: inputs i0..i2, outputs
// o0, o1, o2) over `lanes` in `mode` twice, with a fresh unit each time, and
// checks the two runs agree bit for bit. Returns the outputs.
std::vector<Regs> run_mode(const std::string& text, Precision mode, const std::vector<Regs>& lanes,
                           smash::TextureUnits* tex = nullptr) {
  formats::Module m = load(text);
  smash::ShaderUnit u1(m, 0, "extremes", mode);
  std::vector<Regs> r1 = run(u1, m, lanes, tex);
  smash::ShaderUnit u2(m, 0, "extremes", mode);
  std::vector<Regs> r2 = run(u2, m, lanes, tex);
  EXPECT_TRUE(same_bits(r1, r2)) << mode_str(mode) << ": two runs differ";
  return r1;
}

// One instruction writing o0 from i0 (and i1, i2), one lane per input tuple.
std::vector<Regs> op_mode(const std::string& code, Precision mode, const std::vector<Regs>& lanes,
                          const std::string& consts = "") {
  return run_mode(vertex_text(consts, code), mode, lanes);
}

Regs lane(Vec4 a, Vec4 b = {0, 0, 0, 0}, Vec4 c = {0, 0, 0, 0}) { return Regs{a, b, c}; }
Vec4 splat(float v) { return Vec4{v, v, v, v}; }

// Checks `got` is exactly `want` (same value and sign; any NaN matches NaN).
::testing::AssertionResult same(float got, float want) {
  if (std::isnan(want) ? std::isnan(got) : (got == want && std::signbit(got) == std::signbit(want)))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << " (0x" << std::hex << bits(got) << "), want " << want
                                       << " (0x" << bits(want) << ")";
}

// --------------------------------------------------------------- NRM3

// NRM3 of a zero vector is NaN in x, y, z (0/0) and 0 in w in every mode
// (SPEC 7.2). A vector whose squared length is a float subnormal (3e-20,
// 4e-20, 0): length^2 = 2.5e-39 is kept by every mode (fast too: it no
// longer flushes, SPEC 7.1), which return (0.6, 0.8, 0) to float (resp.
// half) precision. A vector of subnormal components (1e-39, 0, 0): its
// square underflows to 0 in every fp32 mode, so Accurate and Fast give
// (+inf, NaN, NaN) (1e-39 / 0, 0 / 0; fast's 1e-39 * (1 / sqrt(0))); Reference (fp64)
// gives (1, 0, 0). Half registers hold binary16 values (SPEC 7.1): both
// vectors are rounded to zero as they are loaded, so both give NaN.
TEST(Extremes, NormalizeZeroAndDenormalLength) {
  const std::vector<Regs> lanes = {lane({0, 0, 0, 5}), lane({-0.0f, 0, -0.0f, 1}), lane({3e-20f, 4e-20f, 0, 0}),
                                   lane({1e-39f, 0, 0, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  NRM3 o0, i0", p, lanes);
    for (int l = 0; l < 2; ++l) {
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isnan(o[size_t(l)][0][size_t(c)])) << "lane " << l << " c " << c;
      EXPECT_TRUE(same(o[size_t(l)][0][3], 0.0f));
    }
    const Vec4 d = o[2][0];
    if (p == Precision::Half) {
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isnan(d[size_t(c)])) << c;
    } else {
      EXPECT_NEAR(d[0], 0.6f, 1e-6f);
      EXPECT_NEAR(d[1], 0.8f, 1e-6f);
      EXPECT_TRUE(same(d[2], 0.0f));
    }
    const Vec4 e = o[3][0];
    if (p == Precision::Reference) {
      EXPECT_TRUE(same(e[0], 1.0f));
      EXPECT_TRUE(same(e[1], 0.0f));
      EXPECT_TRUE(same(e[2], 0.0f));
    } else if (p == Precision::Half) {
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isnan(e[size_t(c)])) << c;
    } else {
      EXPECT_TRUE(same(e[0], kInf));
      EXPECT_TRUE(std::isnan(e[1]));
      EXPECT_TRUE(std::isnan(e[2]));
    }
  }
}

// --------------------------------------------------------------- RSQ/RCP of zeros

// RSQ(+0) = +inf, RSQ(-0) = -inf, RCP(+0) = +inf, RCP(-0) = -inf in every
// mode (SPEC 7.3); in Half a subnormal input rounds to a zero of its sign
// on load; the fp32 modes (fast too, since it stopped flushing) take it as
// the number it is.
TEST(Extremes, RsqRcpOfSignedZeros) {
  const std::vector<Regs> lanes = {lane({0.0f, 0, 0, 0}), lane({-0.0f, 0, 0, 0}), lane({kDen, 0, 0, 0}),
                                   lane({-kDen, 0, 0, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  RSQ o0, i0\n  RCP o1, i0", p, lanes);
    EXPECT_TRUE(same(o[0][0][0], kInf));
    EXPECT_TRUE(same(o[1][0][0], -kInf));
    EXPECT_TRUE(same(o[0][1][0], kInf));
    EXPECT_TRUE(same(o[1][1][0], -kInf));
    for (int c = 1; c < 4; ++c) EXPECT_TRUE(same(o[1][0][size_t(c)], -kInf)) << "scalar replicated";
    if (p == Precision::Half) {
      EXPECT_TRUE(same(o[2][0][0], kInf));
      EXPECT_TRUE(same(o[3][0][0], -kInf));
      EXPECT_TRUE(same(o[2][1][0], kInf));
      EXPECT_TRUE(same(o[3][1][0], -kInf));
    } else {
      // 1/sqrt(1e-40) = 1e20 (finite, float range); 1/1e-40 = 1e40
      // overflows float: inf; RSQ of a negative is NaN.
      EXPECT_NEAR(double(o[2][0][0]) / (1.0 / std::sqrt(double(kDen))), 1.0, 1e-6) << o[2][0][0];
      EXPECT_TRUE(std::isnan(o[3][0][0]));
      EXPECT_TRUE(same(o[2][1][0], kInf));
      EXPECT_TRUE(same(o[3][1][0], -kInf));
    }
  }
}

// --------------------------------------------------------------- POW

// POW(0, 0) = 1 (also POW(NaN, 0), POW(-0, -0), POW(1, NaN)); POW of a
// negative base with a non-integer exponent is NaN; overflow gives +inf
// (-inf for a negative base and an odd integer exponent); underflow gives
// +0. In every mode. Half additionally overflows at 65520: POW(2, 20) is
// +inf there and 1048576 elsewhere.
TEST(Extremes, PowZeroNegativeOverflow) {
  const std::vector<std::pair<Vec4, float>> cases = {
      {{0, 0, 0, 0}, 1.0f},           {{-0.0f, -0.0f, 0, 0}, 1.0f},  {{kNaN, 0, 0, 0}, 1.0f},
      {{1, kNaN, 0, 0}, 1.0f},        {{-2, 0.5f, 0, 0}, kNaN},      {{-8, 1.0f / 3.0f, 0, 0}, kNaN},
      {{-1e-3f, 2.5f, 0, 0}, kNaN},   {{10, 100, 0, 0}, kInf},       {{-10, 101, 0, 0}, -kInf},
      {{-10, 100, 0, 0}, kInf},       {{2, 128, 0, 0}, kInf},        {{0.5f, 200, 0, 0}, 0.0f},
      {{0, -1, 0, 0}, kInf},          {{-0.0f, -1, 0, 0}, -kInf},    {{2, 20, 0, 0}, 1048576.0f},
  };
  std::vector<Regs> lanes;
  for (auto& c : cases) lanes.push_back(lane({c.first[0], 0, 0, 0}, {c.first[1], 0, 0, 0}));
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  POW o0, i0, i1", p, lanes);
    for (size_t i = 0; i < cases.size(); ++i) {
      float want = cases[i].second;
      if (p == Precision::Half && want == 1048576.0f) want = kInf;
      EXPECT_TRUE(same(o[i][0][0], want)) << "POW(" << cases[i].first[0] << ", " << cases[i].first[1] << ")";
    }
  }
}

// --------------------------------------------------------------- LG2, EX2

// LG2(+-0) = -inf, LG2(x < 0) = NaN (-1, -inf, -FLT_MIN), LG2(+inf) = +inf in
// every mode; Half rounds a subnormal (and -FLT_MIN, to -0) to 0 on load
// (-inf); the other modes, fast included since it stopped flushing, take
// its logarithm (log2(1e-40) = -132.877).
TEST(Extremes, Lg2OfZeroAndNegatives) {
  const std::vector<Regs> lanes = {lane({0.0f, 0, 0, 0}),     lane({-0.0f, 0, 0, 0}), lane({-1, 0, 0, 0}),
                                   lane({-kInf, 0, 0, 0}),    lane({-FLT_MIN, 0, 0, 0}), lane({kInf, 0, 0, 0}),
                                   lane({kDen, 0, 0, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  LG2 o0, i0", p, lanes);
    EXPECT_TRUE(same(o[0][0][0], -kInf));
    EXPECT_TRUE(same(o[1][0][0], -kInf));
    EXPECT_TRUE(std::isnan(o[2][0][0]));
    EXPECT_TRUE(std::isnan(o[3][0][0]));
    if (p == Precision::Half)
      EXPECT_TRUE(same(o[4][0][0], -kInf));
    else
      EXPECT_TRUE(std::isnan(o[4][0][0]));
    EXPECT_TRUE(same(o[5][0][0], kInf));
    if (p == Precision::Half)
      EXPECT_TRUE(same(o[6][0][0], -kInf));
    else
      EXPECT_NEAR(o[6][0][0], -132.877f, 0.05f);
  }
}

// EX2(+large) = +inf (x >= 128; in Half already for x >= 16), EX2(-large) =
// +0 (x < -149), EX2(+-inf) = +inf / +0 in every mode. EX2(-140) = 2^-140
// is a float subnormal: kept in Reference, Accurate and Fast (which
// stopped flushing, SPEC 7.1) and rounded to 0 in Half (below the smallest
// half subnormal, 2^-24).
TEST(Extremes, Ex2OfLargeMagnitudes) {
  const std::vector<Regs> lanes = {lane({200, 0, 0, 0}),  lane({128, 0, 0, 0}),    lane({-200, 0, 0, 0}),
                                   lane({-150, 0, 0, 0}), lane({kInf, 0, 0, 0}),   lane({-kInf, 0, 0, 0}),
                                   lane({-140, 0, 0, 0}), lane({16, 0, 0, 0}),     lane({1e30f, 0, 0, 0}),
                                   lane({-1e30f, 0, 0, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  EX2 o0, i0", p, lanes);
    EXPECT_TRUE(same(o[0][0][0], kInf));
    EXPECT_TRUE(same(o[1][0][0], kInf));
    EXPECT_TRUE(same(o[2][0][0], 0.0f));
    EXPECT_TRUE(same(o[3][0][0], 0.0f));
    EXPECT_TRUE(same(o[4][0][0], kInf));
    EXPECT_TRUE(same(o[5][0][0], 0.0f));
    EXPECT_TRUE(same(o[8][0][0], kInf));
    EXPECT_TRUE(same(o[9][0][0], 0.0f));
    const float tiny = std::ldexp(1.0f, -140);
    if (p != Precision::Half)
      EXPECT_TRUE(same(o[6][0][0], tiny));
    else
      EXPECT_TRUE(same(o[6][0][0], 0.0f));
    EXPECT_TRUE(same(o[7][0][0], p == Precision::Half ? kInf : 65536.0f));
  }
}

// --------------------------------------------------------------- NaN and inf through every opcode

// The SPEC 7.2/7.3 formula of an ALU opcode, evaluated in double on special
// values (IEEE double propagates NaN and inf exactly as the rules say):
// the expected result of component c.
double spec_alu(formats::Opcode op, const Vec4& a, const Vec4& b, const Vec4& c3, int c) {
  using formats::Opcode;
  auto A = [&](int k) { return double(a[size_t(k)]); };
  auto B = [&](int k) { return double(b[size_t(k)]); };
  auto C = [&](int k) { return double(c3[size_t(k)]); };
  auto mn = [](double x, double y) {
    if (std::isnan(x)) return y;
    if (std::isnan(y)) return x;
    if (x == y) return std::signbit(x) ? x : y;
    return y < x ? y : x;
  };
  auto mx = [](double x, double y) {
    if (std::isnan(x)) return y;
    if (std::isnan(y)) return x;
    if (x == y) return std::signbit(x) ? y : x;
    return x < y ? y : x;
  };
  switch (op) {
    case Opcode::Mov: return A(c);
    case Opcode::Add: return A(c) + B(c);
    case Opcode::Mul: return A(c) * B(c);
    case Opcode::Mad: return A(c) * B(c) + C(c);
    case Opcode::Dp2: return A(0) * B(0) + A(1) * B(1);
    case Opcode::Dp3: return A(0) * B(0) + A(1) * B(1) + A(2) * B(2);
    case Opcode::Dp4: return A(0) * B(0) + A(1) * B(1) + A(2) * B(2) + A(3) * B(3);
    case Opcode::Dph: return A(0) * B(0) + A(1) * B(1) + A(2) * B(2) + B(3);
    case Opcode::Xpd:
      if (c == 0) return A(1) * B(2) - A(2) * B(1);
      if (c == 1) return A(2) * B(0) - A(0) * B(2);
      if (c == 2) return A(0) * B(1) - A(1) * B(0);
      return 0.0;
    case Opcode::Min: return mn(A(c), B(c));
    case Opcode::Max: return mx(A(c), B(c));
    case Opcode::Abs: return std::fabs(A(c));
    case Opcode::Flr: return std::floor(A(c));
    case Opcode::Frc: return A(c) - std::floor(A(c));
    case Opcode::Slt: return A(c) < B(c) ? 1.0 : 0.0;
    case Opcode::Sge: return A(c) >= B(c) ? 1.0 : 0.0;
    case Opcode::Seq: return A(c) == B(c) ? 1.0 : 0.0;
    case Opcode::Sne: return A(c) != B(c) ? 1.0 : 0.0;
    case Opcode::Cmp: return A(c) < 0 ? B(c) : C(c);
    case Opcode::Lrp: return A(c) * B(c) + (1.0 - A(c)) * C(c);
    case Opcode::Rcp: return 1.0 / A(0);
    case Opcode::Rsq: return A(0) == 0 ? std::copysign(INFINITY, A(0)) : 1.0 / std::sqrt(A(0));
    case Opcode::Sqrt: return std::sqrt(A(0));
    case Opcode::Ex2: return std::exp2(A(0));
    case Opcode::Lg2: return std::log2(A(0));
    case Opcode::Pow: return std::pow(A(0), B(0));
    case Opcode::Sin: return std::sin(A(0));
    case Opcode::Cos: return std::cos(A(0));
    case Opcode::Nrm3: {
      if (c == 3) return 0.0;
      const double len = std::sqrt(A(0) * A(0) + A(1) * A(1) + A(2) * A(2));
      return A(c) / len;
    }
    default: return NAN;
  }
}

// Every level ALU opcode of the ISA table (formats::op_table_begin..end)
// with NaN, +inf and -inf in each source operand in turn (all components;
// the other operands 1.5, or (1.5, -0.5, 2, 0.25) per component) gives, in
// every mode, the class (NaN, +inf, -inf, or the finite value, within the
// mode's precision) that SPEC's formula gives: NaN in gives NaN out except
// MIN/MAX (the other operand), the comparisons SLT/SGE/SEQ/SNE (0 or 1, SNE
// true), CMP (a NaN or inf selector chooses an operand; an unselected NaN is
// dropped), POW(NaN, 0) = 1, and FRC/SIN/COS of inf (NaN). The opcodes that
// are not plain ALU operations are checked by the other tests here (named
// in kCoveredElsewhere); a new opcode fails this test until it is covered.
TEST(Extremes, NaNAndInfinityThroughEveryOpcode) {
  using formats::Opcode;
  const std::set<Opcode> kCoveredElsewhere = {
      Opcode::Ddx,   Opcode::Ddy,  Opcode::Tex,  Opcode::Txp,   Opcode::Txb,  Opcode::Txd,
      Opcode::Noise, Opcode::Kil,  Opcode::If,   Opcode::Else,  Opcode::Endif, Opcode::Loop,
      Opcode::Brk,   Opcode::Endloop, Opcode::Mmul, Opcode::Trn, Opcode::Inv, Opcode::Adj, Opcode::Det};
  const float specials[] = {kNaN, kInf, -kInf};
  const Vec4 others[] = {splat(1.5f), Vec4{1.5f, -0.5f, 2.0f, 0.25f}};
  int alu_ops = 0;
  for (const formats::OpInfo* info = formats::op_table_begin(); info != formats::op_table_end(); ++info) {
    if (kCoveredElsewhere.count(info->opcode)) continue;
    ASSERT_TRUE(info->has(formats::kLevel) && !info->has(formats::kTexture) && info->has_dst())
        << info->mnemonic << " is neither an ALU opcode nor covered by another extremes test";
    const int srcs = info->operand_count - 1;
    ++alu_ops;
    std::string code = "  " + std::string(info->mnemonic) + " o0";
    for (int s = 0; s < srcs; ++s) code += ", i" + std::to_string(s);
    // Lanes: for each operand s, each special, each filler: operand s = the
    // special in every component, the others the filler.
    std::vector<Regs> lanes;
    for (int s = 0; s < srcs; ++s)
      for (float sp : specials)
        for (const Vec4& f : others) {
          Regs r = {f, f, f};
          r[size_t(s)] = splat(sp);
          lanes.push_back(r);
        }
    for (Precision p : kAllModes) {
      auto o = op_mode(code, p, lanes);
      for (size_t l = 0; l < lanes.size(); ++l)
        for (int c = 0; c < 4; ++c) {
          const double want = spec_alu(info->opcode, lanes[l][0], lanes[l][1], lanes[l][2], c);
          const float got = o[l][0][size_t(c)];
          const std::string where = std::string(info->mnemonic) + " " + mode_str(p) + " lane " +
                                    std::to_string(l) + " component " + std::to_string(c);
          if (std::isnan(want)) {
            EXPECT_TRUE(std::isnan(got)) << where << ": got " << got << ", want NaN";
          } else if (std::isinf(want)) {
            EXPECT_EQ(got, float(want)) << where;
          } else {
            // Finite: the value to the mode's precision (Half stores binary16).
            const double tol = (p == Precision::Half ? 1e-3 : 1e-6) * std::max(1.0, std::fabs(want));
            EXPECT_NEAR(double(got), want, tol) << where;
          }
        }
    }
  }
  EXPECT_EQ(alu_ops, 29);  // MOV..NRM3: the ALU rows of SPEC section 6
}

// MIN and MAX follow SPEC 7.2 (the machine used to compute y < x ? y : x,
// giving MIN(NaN, 1) = NaN and MIN(+0, -0) = +0): if exactly one operand is
// NaN the result is the other; both NaN give NaN; min(+-0, -+0) = -0 and
// max(+-0, -+0) = +0, whichever order. Every mode.
TEST(Extremes, MinMaxNaNAndSignedZero) {
  const std::vector<Regs> lanes = {lane(splat(kNaN), splat(1)),        lane(splat(1), splat(kNaN)),
                                   lane(splat(0.0f), splat(-0.0f)),    lane(splat(-0.0f), splat(0.0f)),
                                   lane(splat(kNaN), splat(kNaN)),     lane(splat(-kInf), splat(kNaN)),
                                   lane(splat(2), splat(-3))};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  MIN o0, i0, i1\n  MAX o1, i0, i1", p, lanes);
    for (int c = 0; c < 4; ++c) {
      const size_t k = size_t(c);
      EXPECT_TRUE(same(o[0][0][k], 1.0f));
      EXPECT_TRUE(same(o[0][1][k], 1.0f));
      EXPECT_TRUE(same(o[1][0][k], 1.0f));
      EXPECT_TRUE(same(o[1][1][k], 1.0f));
      EXPECT_TRUE(same(o[2][0][k], -0.0f));
      EXPECT_TRUE(same(o[2][1][k], 0.0f));
      EXPECT_TRUE(same(o[3][0][k], -0.0f));
      EXPECT_TRUE(same(o[3][1][k], 0.0f));
      EXPECT_TRUE(std::isnan(o[4][0][k]));
      EXPECT_TRUE(std::isnan(o[4][1][k]));
      EXPECT_TRUE(same(o[5][0][k], -kInf));
      EXPECT_TRUE(same(o[5][1][k], -kInf));
      EXPECT_TRUE(same(o[6][0][k], -3.0f));
      EXPECT_TRUE(same(o[6][1][k], 2.0f));
    }
  }
}

// The host program's MIN and MAX follow the same rules (fp64, SPEC 7.2).
TEST(Extremes, HostMinMaxNaNAndSignedZero) {
  formats::Module m = load(
      ".smash 1.0\n.const c0 nan 1 0 -0\n.const c1 1 nan -0 0\n.const c2 0 0 0 0\n.const c3 0 0 0 0\n"
      "\n.host temps 0\n  MIN c2, c0, c1\n  MAX c3, c0, c1\n"
      "\n.level 0 temps 0\n.input \"p\" point f32x4\n.output \"pd\" point f32x4\n  MOV o0, i0\n");
  std::vector<Vec4> k = m.constants;
  for (int run = 0; run < 2; ++run) {
    k = m.constants;
    EXPECT_TRUE(smash::run_host_program(m, k).warnings.empty());
    EXPECT_TRUE(same(k[2][0], 1.0f));
    EXPECT_TRUE(same(k[2][1], 1.0f));
    EXPECT_TRUE(same(k[2][2], -0.0f));
    EXPECT_TRUE(same(k[2][3], -0.0f));
    EXPECT_TRUE(same(k[3][0], 1.0f));
    EXPECT_TRUE(same(k[3][1], 1.0f));
    EXPECT_TRUE(same(k[3][2], 0.0f));
    EXPECT_TRUE(same(k[3][3], 0.0f));
  }
}

// Control flow and NOISE with non-finite operands: IF and BRK take a NaN
// condition as true (SPEC 7.5), so a loop broken on NaN ends; NOISE of a NaN
// or infinite coordinate is NaN in every component (SPEC 7.7). Every mode.
TEST(Extremes, NaNThroughControlFlowAndNoise) {
  const std::string code =
      "  MOV o0, c0.y\n  IF i0.x\n    MOV o0, c0.x\n  ENDIF\n"
      "  MOV r0, c0.y\n  LOOP\n    ADD r0.x, r0.x, c0.x\n    BRK i0.x\n  ENDLOOP\n  MOV o1.x, r0.x\n"
      "  NOISE.3D o1.yzw, i1";
  const std::vector<Regs> lanes = {lane(splat(kNaN), {kNaN, 0.5f, 0.5f, 0}), lane(splat(kInf), {0.5f, kInf, 0.5f, 0}),
                                   lane(splat(-kInf), {0.5f, 0.5f, -kInf, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = run_mode(vertex_text(".const c0 1 0 0 0\n", code), p, lanes);
    for (size_t l = 0; l < lanes.size(); ++l) {
      EXPECT_TRUE(same(o[l][0][0], 1.0f)) << l;  // IF taken
      EXPECT_TRUE(same(o[l][1][0], 1.0f)) << l;  // one trip round the loop
      for (int c = 1; c < 4; ++c) EXPECT_TRUE(std::isnan(o[l][1][size_t(c)])) << l << " " << c;
    }
  }
}

// DDX and DDY of a quad with a NaN in one lane: NaN in the lanes of the row
// (DDX) or column (DDY) that reads it, the exact difference elsewhere; +inf
// in one lane gives +-inf where it is read. Every mode.
TEST(Extremes, NaNAndInfinityThroughDerivatives) {
  const std::string text = fragment_text("", "  DDX o0.x, i0.x\n  DDY o0.y, i0.x\n  MOV o0.zw, i0.x");
  formats::Module m = load(text);
  for (float sp : {kNaN, kInf}) {
    // quad: lane 0 (top-left) special, lanes 1..3 = 1, 2, 4
    const std::vector<Regs> lanes = {Regs{splat(sp)}, Regs{splat(1)}, Regs{splat(2)}, Regs{splat(4)}};
    for (Precision p : kAllModes) {
      SCOPED_TRACE(mode_str(p));
      smash::ShaderUnit u(m, 1, "ddx", p);
      auto o = run(u, m, lanes);
      smash::ShaderUnit u2(m, 1, "ddx", p);
      EXPECT_TRUE(same_bits(o, run(u2, m, lanes)));
      // DDX: row 0 = lane1 - lane0 = 1 - sp; row 1 = 4 - 2 = 2.
      EXPECT_TRUE(same(o[0][0][0], 1 - sp));
      EXPECT_TRUE(same(o[1][0][0], 1 - sp));
      EXPECT_TRUE(same(o[2][0][0], 2.0f));
      EXPECT_TRUE(same(o[3][0][0], 2.0f));
      // DDY: column 0 = lane2 - lane0 = 2 - sp; column 1 = 4 - 1 = 3.
      EXPECT_TRUE(same(o[0][0][1], 2 - sp));
      EXPECT_TRUE(same(o[2][0][1], 2 - sp));
      EXPECT_TRUE(same(o[1][0][1], 3.0f));
      EXPECT_TRUE(same(o[3][0][1], 3.0f));
    }
  }
}

// --------------------------------------------------------------- texture coordinates

// A 4x4 f32 texture with texel (x, y) = (x, y, x + 4y, 1) / 4 (exact in
// half), sampled through TEX.2D at the vertex level (level of detail 0) and
// TXP.2D, nearest and linear, in each wrap mode. A NaN coordinate reads like
// coordinate 0; +-inf reads like 0 in Repeat and Mirror, and like 1 (+inf,
// the last texel) or 0 (-inf, the first) in Clamp; TXP by a zero divisor
// gives those coordinates (1/0 = inf, 0/0 = NaN). Every result is finite and
// equal, bit for bit, to the lookup at the stated finite coordinate. Every
// mode; never a crash.
TEST(Extremes, NaNAndInfinityThroughTextureCoordinates) {
  using smash::Wrap;
  smash::Texture t = smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::F32, 4, 4, 4);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, y, 0, {float(x) / 4.0f, float(y) / 4.0f, float(x + 4 * y) / 4.0f, 1.0f});
  const std::string text = vertex_text("", "  TEX.2D o0, i0, t0\n  TXP.2D o1, i1, t0", 4, ".texture \"t\" 2D 4 t0\n");
  // (coordinate, the finite coordinate it must read like, per wrap mode)
  struct Case {
    float s;
    float like_repeat, like_clamp;
  };
  const Case cases[] = {{kNaN, 0, 0}, {kInf, 0, 1}, {-kInf, 0, 0}, {1e30f, 0, 1}, {-1e30f, 0, 0}};
  for (Wrap w : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror})
    for (smash::Filter f : {smash::Filter::Nearest, smash::Filter::Linear}) {
      smash::TextureBindings tb;
      smash::Sampler smp;
      smp.mag = smp.min = f;
      smp.wrap = {w, w, w};
      tb.bind(0, t, smp);
      std::vector<Regs> lanes, like;
      for (const Case& c : cases) {
        const float l = w == Wrap::Clamp ? c.like_clamp : c.like_repeat;
        // s special, t = 0.3; then t special, s = 0.3.
        lanes.push_back(lane({c.s, 0.3f, 0, 0}));
        like.push_back(lane({l, 0.3f, 0, 0}));
        lanes.push_back(lane({0.3f, c.s, 0, 0}));
        like.push_back(lane({0.3f, l, 0, 0}));
      }
      lanes.push_back(lane({0, 0, 0, 0}, {1, -1, 0, 0}));  // TXP: (1/0, -1/0) = (inf, -inf)
      like.push_back(lane({0, 0, 0, 0}, {w == Wrap::Clamp ? 1.0f : 0.0f, 0, 1, 0}));
      lanes.push_back(lane({0, 0, 0, 0}, {0, 0, 0, 0}));  // TXP: 0/0 = NaN
      like.push_back(lane({0, 0, 0, 0}, {0, 0, 1, 0}));
      for (Precision p : kAllModes) {
        SCOPED_TRACE(mode_str(p) + " wrap " + std::to_string(int(w)) + " filter " + std::to_string(int(f)));
        auto o = run_mode(text, p, lanes, &tb);
        auto e = run_mode(text, p, like, &tb);
        for (size_t l = 0; l < lanes.size(); ++l)
          for (size_t r = 0; r < 2; ++r) {
            if (r == 1 && l + 2 < lanes.size()) continue;  // TXP: only the last two lanes
            for (size_t c = 0; c < 4; ++c) {
              EXPECT_TRUE(std::isfinite(o[l][r][c])) << "lane " << l << " reg " << r;
              EXPECT_EQ(bits(o[l][r][c]), bits(e[l][r][c])) << "lane " << l << " reg " << r << " c " << c;
            }
          }
      }
    }
}

// --------------------------------------------------------------- positions through the rasterizer

constexpr uint32_t kFb = 64;

struct Drawn {
  smash::RasterStats stats;
  std::vector<std::array<uint16_t, 2>> live;  // live pixels
  bool sane = true;                          // depth in [0, 1], varyings finite and within the vertices' range
  std::vector<float> frag_bits;              // every live fragment's depth and varyings (for determinism)
};

// Runs the vertex program "MOV o0, i1; MOV o1, i1; MOV o2, i0" (position =
// i0, varyings = i1) over the triangle's vertices in `mode`, then rasterizes
// the outputs into a kFb x kFb framebuffer.
Drawn draw(Precision mode, const std::vector<std::array<Vec4, 3>>& tris) {
  const std::string text = vertex_text("", "  MOV o0, i1\n  MOV o1, i1\n  MOV o2, i0");
  formats::Module m = load(text);
  smash::ShaderUnit u(m, 0, "positions", mode);
  Drawn d;
  smash::RasterConfig cfg;
  cfg.width = cfg.height = kFb;
  double vmin = 1e30, vmax = -1e30;
  smash::Rasterizer r(cfg, 2, 64, [&](const smash::FragmentBatch& b) {
    for (uint32_t l = 0; l < b.count; ++l) {
      if (!b.live[l]) continue;
      d.live.push_back({b.x[l], b.y[l]});
      const float z = b.depth[l];
      if (!(z >= 0.0f && z <= 1.0f)) d.sane = false;
      d.frag_bits.push_back(z);
      for (uint32_t v = 0; v < 2; ++v)
        for (uint32_t c = 0; c < 4; ++c) {
          const float x = b.values[(size_t(v) * 4 + c) * b.capacity + l];
          if (!std::isfinite(x) || x < vmin - 1e-3 || x > vmax + 1e-3) d.sane = false;
          d.frag_bits.push_back(x);
        }
    }
  });
  for (const auto& t : tris) {
    std::vector<Regs> lanes;
    vmin = 1e30;
    vmax = -1e30;
    for (int k = 0; k < 3; ++k) {
      const Vec4 var = {float(k), float(10 * k), -float(k), 0.5f};
      for (float x : var) {
        vmin = std::min<double>(vmin, x);
        vmax = std::max<double>(vmax, x);
      }
      lanes.push_back(lane(t[size_t(k)], var));
    }
    auto o = run(u, m, lanes);
    std::vector<float> v[3];
    for (int k = 0; k < 3; ++k)
      for (int reg = 0; reg < 3; ++reg)
        for (int c = 0; c < 4; ++c) v[k].push_back(o[size_t(k)][size_t(reg)][size_t(c)]);
    r.triangle(v[0], v[1], v[2]);
    r.flush();
  }
  d.stats = r.stats();
  return d;
}

// Draws twice and checks the fragments are the same bits and sane, and that
// no pixel is covered twice by one triangle.
Drawn draw_checked(Precision mode, const std::vector<std::array<Vec4, 3>>& tris) {
  Drawn a = draw(mode, tris), b = draw(mode, tris);
  EXPECT_EQ(a.live, b.live);
  EXPECT_EQ(a.frag_bits.size(), b.frag_bits.size());
  for (size_t i = 0; i < std::min(a.frag_bits.size(), b.frag_bits.size()); ++i)
    EXPECT_EQ(bits(a.frag_bits[i]), bits(b.frag_bits[i])) << i;
  EXPECT_TRUE(a.sane) << "a fragment with depth outside [0, 1] or a varying outside the vertices' range";
  if (tris.size() == 1) {
    std::set<std::array<uint16_t, 2>> seen(a.live.begin(), a.live.end());
    EXPECT_EQ(seen.size(), a.live.size()) << "a pixel covered twice";
  }
  return a;
}

// A triangle with a vertex at +-inf or NaN in any component of its position
// (x, y, z or w) is culled (RasterStats::triangles_culled, no fragment) in
// every mode: the rasterizer checks positions before clipping, so nothing
// hangs or divides. In Half a position beyond 65504 is stored as inf and the
// triangle is culled the same way, while the fp32 modes clip it (a finite
// 1e5 is drawn).
TEST(Extremes, NonFinitePositionsAreCulled) {
  const Vec4 a = {-0.5f, -0.5f, 0, 1}, b = {0.5f, -0.5f, 0, 1};
  const float sp[] = {kInf, -kInf, kNaN};
  std::vector<std::array<Vec4, 3>> tris;
  for (float s : sp)
    for (int c = 0; c < 4; ++c) {
      Vec4 v = {0, 0.5f, 0, 1};
      v[size_t(c)] = s;
      tris.push_back({a, b, v});
    }
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    Drawn d = draw_checked(p, tris);
    EXPECT_EQ(d.stats.triangles_in, tris.size());
    EXPECT_EQ(d.stats.triangles_culled, tris.size());
    EXPECT_EQ(d.stats.triangles_drawn, 0u);
    EXPECT_TRUE(d.live.empty());
    // 1e5 in y: finite in float (clipped by the guard band, drawn), inf in half (culled).
    Drawn big = draw_checked(p, {{a, b, Vec4{0, 1e5f, 0, 1}}});
    if (p == Precision::Half) {
      EXPECT_EQ(big.stats.triangles_culled, 1u);
      EXPECT_TRUE(big.live.empty());
    } else {
      EXPECT_EQ(big.stats.triangles_drawn, 1u);
      EXPECT_EQ(big.stats.triangles_clipped, 1u);
      EXPECT_FALSE(big.live.empty());
    }
  }
}

// A triangle entirely at w <= 0 (behind the eye, or w = 0 exactly) is
// clipped away by the plane w >= kMinW: culled, no fragment. One crossing
// w = 0 (one vertex at w = -1, or exactly 0: a point at infinity) is
// clipped: it is drawn and covers at least one pixel, its depths lie in
// [0, 1], its varyings within the vertices' range, and no pixel is covered
// twice. Every mode.
TEST(Extremes, TrianglesWithNonPositiveW) {
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    const std::vector<std::array<Vec4, 3>> behind = {
        {Vec4{-0.5f, -0.5f, 0, -1}, Vec4{0.5f, -0.5f, 0, -1}, Vec4{0, 0.5f, 0, -1}},
        {Vec4{-0.5f, -0.5f, 0, 0}, Vec4{0.5f, -0.5f, 0, 0}, Vec4{0, 0.5f, 0, 0}},
        {Vec4{-0.5f, -0.5f, 0, -0.0f}, Vec4{0.5f, -0.5f, 0, 0}, Vec4{0, 0.5f, 0, -1e-30f}}};
    Drawn d = draw_checked(p, behind);
    EXPECT_EQ(d.stats.triangles_culled, 3u);
    EXPECT_TRUE(d.live.empty());
    for (float w2 : {-1.0f, 0.0f}) {
      Drawn c = draw_checked(p, {{Vec4{-0.5f, -0.5f, 0, 1}, Vec4{0.5f, -0.5f, 0, 1}, Vec4{0, 2, 0, w2}}});
      EXPECT_EQ(c.stats.triangles_clipped, 1u) << w2;
      EXPECT_EQ(c.stats.triangles_drawn, 1u) << w2;
      EXPECT_FALSE(c.live.empty()) << w2;
    }
  }
}

// Slivers: a triangle of zero area (collinear vertices) is culled; one of
// 1/1000 pixel height across the screen covers at most one pixel per column
// (at most kFb pixels); one 0.5 pixel wide covers no more than its area plus
// a pixel per row. A triangle a million pixels wide in window coordinates
// (x up to +-32768 in NDC: 1e6 pixels on a 64-pixel screen), clipped by the
// guard band, covers exactly the pixels whose centres lie on its side of
// the screen diagonal (those on the diagonal go either way); one at
// +-1e38 covering the whole screen covers each of its 4096 pixels once in the
// fp32 modes and is culled in Half (1e38 is inf in half). Every mode.
TEST(Extremes, SliversAndHugeTriangles) {
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    Drawn z = draw_checked(p, {{Vec4{-1, -1, 0, 1}, Vec4{0, 0, 0, 1}, Vec4{1, 1, 0, 1}}});
    EXPECT_EQ(z.stats.triangles_culled, 1u);
    EXPECT_TRUE(z.live.empty());
    const float h = 2.0f / kFb / 1000.0f;  // 1/1000 pixel in NDC
    Drawn s = draw_checked(p, {{Vec4{-1, 0.01f, 0, 1}, Vec4{1, 0.01f, 0, 1}, Vec4{1, 0.01f + h, 0, 1}}});
    EXPECT_LE(s.live.size(), size_t(kFb));
    std::set<uint16_t> cols;
    for (auto& px : s.live) EXPECT_TRUE(cols.insert(px[0]).second) << "two pixels in column " << px[0];
    const float half_px = 1.0f / kFb;  // 0.5 pixel in NDC
    Drawn v = draw_checked(p, {{Vec4{0.1f, -1, 0, 1}, Vec4{0.1f + half_px, -1, 0, 1}, Vec4{0.1f, 1, 0, 1}}});
    EXPECT_LE(v.live.size(), size_t(kFb / 4 + kFb));
    EXPECT_GE(v.live.size(), size_t(kFb / 8));

    // The diagonal from NDC (-1, 1) (window (0, 0)) to (K, -K) and a third
    // vertex far below-left: the lower-left half of the screen.
    const float K = 32768.0f;
    Drawn g = draw_checked(p, {{Vec4{-1, 1, 0, 1}, Vec4{K, -K, 0, 1}, Vec4{-K, -K, 0, 1}}});
    EXPECT_EQ(g.stats.triangles_drawn, 1u);
    EXPECT_EQ(g.stats.triangles_clipped, 1u);
    std::set<std::array<uint16_t, 2>> cov(g.live.begin(), g.live.end());
    size_t diag = 0;
    for (uint16_t y = 0; y < kFb; ++y)
      for (uint16_t x = 0; x < kFb; ++x) {
        const bool in = cov.count({x, y}) != 0;
        if (x == y) diag += in;
        else EXPECT_EQ(in, y > x) << "pixel " << x << "," << y;
      }
    EXPECT_TRUE(diag == 0 || diag == kFb) << diag;

    Drawn f = draw_checked(p, {{Vec4{-1e38f, -1e38f, 0, 1}, Vec4{1e38f, -1e38f, 0, 1}, Vec4{0, 1e38f, 0, 1}}});
    if (p == Precision::Half) {
      EXPECT_EQ(f.stats.triangles_culled, 1u);
      EXPECT_TRUE(f.live.empty());
    } else {
      EXPECT_EQ(f.live.size(), size_t(kFb * kFb));
    }
  }
}

// --------------------------------------------------------------- INV in the host program

// INV of a singular matrix (determinant exactly 0) gives the zero matrix
// and the warning "host instruction #N (INV cD, cS): the matrix is singular
// (determinant 0); the result is its adjoint scaled by 0 (all zeros)" (SPEC
// 7.8, host_program.h). A nearly singular matrix is inverted (ADJ / DET in
// fp64, rounded to float once) and, when its condition number in the
// infinity norm exceeds 2^24 (float precision lost), the host program warns
// "... is ill-conditioned (condition number C); its inverse has no
// significant float digits"; a well-conditioned one gives no warning. The
// host program has no precision mode (always fp64); the inverse is then used
// by a vertex program in every mode.
TEST(Extremes, InverseOfSingularAndNearlySingularMatrix) {
  auto host = [](const std::string& m4) {
    return load(".smash 1.0\n" + m4 +
                ".const c4 0 0 0 0\n.const c5 0 0 0 0\n.const c6 0 0 0 0\n.const c7 0 0 0 0\n"
                "\n.host temps 0\n  INV c4, c0\n"
                "\n.level 0 temps 0\n.input \"p\" point f32x4\n.output \"q\" param f32x4\n.output \"pd\" point f32x4\n"
                "  DP4 o0.x, c4, i0\n  DP4 o0.y, c5, i0\n  DP4 o0.z, c6, i0\n  DP4 o0.w, c7, i0\n  MOV o1, i0\n");
  };
  // Singular: row 1 = 2 * row 0.
  formats::Module s = host(".const c0 1 2 3 4\n.const c1 2 4 6 8\n.const c2 0 0 1 0\n.const c3 0 0 0 1\n");
  std::vector<Vec4> ks = s.constants;
  auto rs = smash::run_host_program(s, ks);
  ASSERT_EQ(rs.warnings.size(), 1u);
  EXPECT_EQ(rs.warnings[0],
            "host instruction #0 (INV c4, c0): the matrix is singular (determinant 0); the result is its adjoint "
            "scaled by 0 (all zeros)");
  for (int r = 4; r < 8; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(ks[size_t(r)][size_t(c)], 0.0f) << r << " " << c;  // +0 or -0

  // Nearly singular: [[1, 1], [1, 1 + 2^-23]] (and 1s on the rest of the
  // diagonal); its inverse 2^23 [[1 + 2^-23, -1], [-1, 1]] is exact in float;
  // condition number ~ 2^25.
  formats::Module n = host(".const c0 1 1 0 0\n.const c1 1 1.0000001 0 0\n.const c2 0 0 1 0\n.const c3 0 0 0 1\n");
  std::vector<Vec4> kn = n.constants;
  auto rn = smash::run_host_program(n, kn);
  ASSERT_EQ(rn.warnings.size(), 1u);
  EXPECT_EQ(rn.warnings[0].rfind("host instruction #0 (INV c4, c0): the matrix is ill-conditioned (condition number ", 0),
            0u)
      << rn.warnings[0];
  EXPECT_NE(rn.warnings[0].find("e+07"), std::string::npos) << rn.warnings[0];
  EXPECT_EQ(kn[4], (Vec4{8388609.0f, -8388608.0f, 0, 0}));
  EXPECT_EQ(kn[5], (Vec4{-8388608.0f, 8388608.0f, 0, 0}));
  EXPECT_EQ(kn[6], (Vec4{0, 0, 1, 0}));
  EXPECT_EQ(kn[7], (Vec4{0, 0, 0, 1}));

  // Moderately conditioned (2^-20 instead of 2^-23): no warning.
  formats::Module w = host(".const c0 1 1 0 0\n.const c1 1 1.00000095 0 0\n.const c2 0 0 1 0\n.const c3 0 0 0 1\n");
  std::vector<Vec4> kw = w.constants;
  EXPECT_TRUE(smash::run_host_program(w, kw).warnings.empty());

  s.constants = ks;  // the vertex programs read the host program's results
  n.constants = kn;
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    smash::ShaderUnit us(s, 0, "inv", p), un(n, 0, "inv", p);
    auto os = run(us, s, {Regs{Vec4{1, 2, 3, 1}}});
    for (int c = 0; c < 4; ++c) EXPECT_EQ(os[0][0][size_t(c)], 0.0f);
    // M^-1 (1, 1, 0, 0) = (1, 0, 0, 0): exact in the fp32 modes and fp64. In
    // Half the constants are loaded as binary16: 2^23 is beyond 65504, so
    // they are +-inf and the dot product is inf - inf = NaN.
    auto on = run(un, n, {Regs{Vec4{1, 1, 0, 0}}});
    if (p == Precision::Half) {
      EXPECT_TRUE(std::isnan(on[0][0][0]));
    } else {
      EXPECT_TRUE(same(on[0][0][0], 1.0f));
      EXPECT_TRUE(same(on[0][0][1], 0.0f));
    }
  }
}

// --------------------------------------------------------------- NOISE at large coordinates

// NOISE.3D and NOISE.1D at coordinates from 1e4 to 1e8 (with fractional
// parts where float has them) are finite, |n| <= 1 and the same bits on every
// run, in every mode. A float >= 2^24 is an integer, so a point whose
// coordinates (times 2^k for component k) are all >= 2^24 is a lattice point
// and its noise is exactly +-0 in every mode. A coordinate computed in the
// program (p * 1.1 into a temporary) differs by mode: Reference keeps it in
// fp64 with its fraction (noise not 0), Accurate and Fast round it to an
// integer float (noise 0). Half registers hold binary16 values, where
// anything above 65504 is inf: every input coordinate from 1e5 on is
// loaded as inf, so the noise is NaN there (SPEC 7.7: NaN for a non-finite
// coordinate), and the lattice-point property is not observable.
TEST(Extremes, NoiseAtLargeCoordinates) {
  std::vector<Regs> lanes;
  for (double e = 4.0; e <= 8.0; e += 0.125) {
    const double x = std::pow(10.0, e);
    lanes.push_back(lane({float(x + 0.37), float(x * 1.31 + 0.71), float(x * 0.77 + 0.13), 0}));
  }
  const std::string code = "  NOISE.3D o0, i0\n  NOISE.1D o1, i0\n  MUL r0, i0, c0.x\n  NOISE.3D o2.x, r0";
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode(code, p, lanes, ".const c0 1.1 0 0 0\n");
    int nonzero_small = 0, product_nonzero = 0, product_nan = 0, large = 0;
    for (size_t l = 0; l < lanes.size(); ++l) {
      if (p == Precision::Half && std::fmax(lanes[l][0][0], std::fmax(lanes[l][0][1], lanes[l][0][2])) > 65504.0f) {
        EXPECT_TRUE(std::isnan(o[l][0][0])) << "lane " << l;  // NOISE.3D reads x, y, z
        EXPECT_TRUE(std::isnan(o[l][2][0])) << "lane " << l;
        if (lanes[l][0][0] > 65504.0f) {  // NOISE.1D reads x alone
          EXPECT_TRUE(std::isnan(o[l][1][0])) << "lane " << l;
        }
        continue;
      }
      for (size_t r = 0; r < 2; ++r)
        for (size_t c = 0; c < 4; ++c) {
          const float v = o[l][r][c];
          EXPECT_TRUE(std::isfinite(v) && std::fabs(v) <= 1.0f) << "lane " << l << ": " << v;
        }
      const bool big = lanes[l][0][0] >= 16777216.0f && lanes[l][0][1] >= 16777216.0f && lanes[l][0][2] >= 16777216.0f;
      if (big) {
        ++large;
        for (size_t c = 0; c < 4; ++c) EXPECT_TRUE(same(std::fabs(o[l][0][c]), 0.0f)) << "lane " << l;
        product_nonzero += o[l][2][0] != 0.0f && !std::isnan(o[l][2][0]);
        product_nan += std::isnan(o[l][2][0]);
      }
      nonzero_small += lanes[l][0][0] < 1e6f && o[l][0][0] != 0.0f;
    }
    if (p == Precision::Half) continue;
    ASSERT_GT(large, 5);
    EXPECT_GT(nonzero_small, 10);  // below 2^23 the noise is not stuck at 0
    if (p == Precision::Reference) {
      EXPECT_GT(product_nonzero, large / 2);
      EXPECT_EQ(product_nan, 0);
    } else if (p == Precision::Half) {
      EXPECT_EQ(product_nan, large);
    } else {
      EXPECT_EQ(product_nonzero + product_nan, 0);
    }
  }
}

// --------------------------------------------------------------- Julia near the boundary

// The Julia iteration z <- z^2 + c, c = (-0.8, 0.156) (examples/asm/
// julia.sasm's loop, at the vertex level), from 64 starting points on a
// segment crossing the boundary of the filled Julia set, up to 256
// iterations: the iteration counts are the same on every run in each mode,
// some points escape early and some never (the segment does cross the
// boundary), and every count is in [0, 256]. How many points differ from
// Reference is printed (chaos near the boundary: the modes may differ).
TEST(Extremes, JuliaNearTheBoundary) {
  const std::string code =
      "  MOV r0.xy, i0\n  MOV r1.x, c15.x\n  LOOP\n    DP2 r2.x, r0, r0\n    SLT r2.y, r2.x, c15.z\n"
      "    SLT r2.z, r1.x, c12.x\n    MUL r2.w, r2.y, r2.z\n    SEQ r2.w, r2.w, c15.x\n    BRK r2.w\n"
      "    MUL r3.x, r0.x, r0.x\n    MAD r3.x, -r0.y, r0.y, r3.x\n    ADD r3.x, r3.x, c13.x\n"
      "    MUL r3.y, r0.x, r0.y\n    MUL r3.y, r3.y, c15.z\n    ADD r3.y, r3.y, c13.y\n    MOV r0.xy, r3\n"
      "    ADD r1.x, r1.x, c15.y\n  ENDLOOP\n  MOV o0.x, r1.x\n  MOV o0.yz, r0.xy";
  std::string consts;
  for (int k = 0; k < 12; ++k) consts += ".const c" + std::to_string(k) + " 0 0 0 0\n";
  consts += ".const c12 256 0 0 0\n.const c13 -0.8 0.156 0 0\n.const c14 0 0 0 0\n.const c15 0 1 2 0\n";
  std::vector<Regs> lanes;
  for (int i = 0; i < 64; ++i) lanes.push_back(lane({-1.6f + 3.2f * float(i) / 63.0f, 0.05f, 0, 0}));
  std::vector<float> ref;
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode(code, p, lanes, consts);
    int escaped_early = 0, bounded = 0, differ = 0;
    for (size_t l = 0; l < lanes.size(); ++l) {
      const float n = o[l][0][0];
      EXPECT_GE(n, 0.0f);
      EXPECT_LE(n, 256.0f);
      escaped_early += n < 16;
      bounded += n == 256;
      if (p == Precision::Reference) ref.push_back(n);
      else differ += n != ref[l];
    }
    EXPECT_GT(escaped_early, 0);
    EXPECT_GT(bounded, 0);
    std::printf("julia %-9s: %d early escapes, %d bounded, %d of 64 counts differ from reference\n",
                mode_str(p).c_str(), escaped_early, bounded, differ);
  }
}

// --------------------------------------------------------------- denormals

// Denormals: no mode flushes them (fast did until SPEC 7.1 redefined it to
// keep accurate's storage). A subnormal result (1e-20 * 1e-20 = 1e-40,
// -1e-20 * 1e-20, 2^-126 / 2, a subnormal input moved, added to 0 or
// through MAD) is kept by Reference (fp64, then rounded to float: still
// subnormal), Accurate and Fast. Half keeps the subnormals of binary16
// (1e-3 * 1e-2 = 1e-5 < 2^-14 stays ~1.0014e-5 in Half; the others keep it
// as a normal float) and rounds float subnormals to 0 (they are below
// 2^-24, the smallest half), which is rounding, not a flush.
TEST(Extremes, DenormalsKeptInEveryFp32Mode) {
  const std::vector<Regs> lanes = {lane(splat(1e-20f), splat(1e-20f)), lane(splat(-1e-20f), splat(1e-20f)),
                                   lane(splat(FLT_MIN), splat(0.5f)), lane(splat(kDen), splat(1.0f)),
                                   lane(splat(1e-3f), splat(1e-2f))};
  const std::string code = "  MUL o0, i0, i1\n  MOV o1, i0\n  ADD o1.y, i0, c0.x\n  MAD o1.z, i0, i1, c0.x";
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode(code, p, lanes, ".const c0 0 0 0 0\n");
    const float prod[] = {1e-20f * 1e-20f, -1e-20f * 1e-20f, FLT_MIN * 0.5f, kDen, 1e-3f * 1e-2f};
    for (size_t l = 0; l < 4; ++l) {
      const float pr = prod[l];
      ASSERT_TRUE(std::fpclassify(pr) == FP_SUBNORMAL);
      const float want = p == Precision::Half ? std::copysign(0.0f, pr) : pr;
      if (p == Precision::Reference && l < 2)
        EXPECT_NEAR(o[l][0][0], pr, 1e-45f);  // fp64 product rounded to float once
      else
        EXPECT_TRUE(same(o[l][0][0], want)) << "lane " << l;
    }
    // A subnormal input (lane 3: 1e-40) moved, added to +0 and through MAD.
    const float in = kDen;
    const float want_in = p == Precision::Half ? 0.0f : in;
    EXPECT_TRUE(same(o[3][1][0], want_in));
    EXPECT_TRUE(same(o[3][1][1], want_in));
    EXPECT_TRUE(same(o[3][1][2], want_in));
    // Half subnormal 1e-5: kept in Half (to half precision), normal elsewhere.
    if (p == Precision::Half)
      EXPECT_NEAR(o[4][0][0], 1e-5f, 1e-7f);
    else
      EXPECT_NEAR(o[4][0][0], 1e-5f, 1e-11f);
    EXPECT_NE(o[4][0][0], 0.0f);
  }
}


// --------------------------------------------------------------- issue 21: more extremes

// Runs a fragment-level program (fragment_text layout) over quads of lanes
// in `mode` twice with fresh units; checks both runs give the same outputs
// and the same killed flags bit for bit. Returns the outputs; `killed`
// receives the flags.
std::vector<Regs> run_fragment_twice(const std::string& text, Precision mode, const std::vector<Regs>& lanes,
                                     smash::TextureUnits* tex = nullptr, std::vector<uint8_t>* killed = nullptr) {
  formats::Module m = load(text);
  std::vector<uint8_t> k1, k2;
  smash::ShaderUnit u1(m, 1, "extremes", mode);
  std::vector<Regs> r1 = run(u1, m, lanes, tex, nullptr, {}, &k1);
  smash::ShaderUnit u2(m, 1, "extremes", mode);
  std::vector<Regs> r2 = run(u2, m, lanes, tex, nullptr, {}, &k2);
  EXPECT_TRUE(same_bits(r1, r2)) << mode_str(mode) << ": two runs differ";
  EXPECT_EQ(k1, k2) << mode_str(mode) << ": two runs kill different lanes";
  if (killed) *killed = k1;
  return r1;
}

// KIL discards a lane where any of x, y, z, w is < 0 (SPEC 7.5): NaN and
// -0 are not < 0, so KIL of NaN, of -0, of -NaN (a negated NaN operand) and
// of -|0| keeps the lane, in every mode. A tiny negative is < 0 where the
// mode keeps it: -1e-40 (a float subnormal) kills in reference, accurate
// and fast (which keeps subnormals), but loads as -0 in half (rounded) and
// so keeps the lane; -1e-30 is a normal float (kills in fast) but below half's
// smallest subnormal (keeps the lane in half).
TEST(Extremes, KilOfNaNAndNegativeZero) {
  const std::string text = fragment_text("", "  KIL i0\n  KIL -i1\n  KIL -|i1.y|\n  MOV o0, i0");
  const float nz = -0.0f;
  const std::vector<Regs> lanes = {
      lane(splat(kNaN), splat(kNaN)),             lane(splat(nz), splat(0.0f)),
      lane({nz, kNaN, 0, 1}, {kNaN, 0, 0, 0}),    lane(splat(kInf), splat(nz)),
      lane({1, 1, 1, -kDen}, splat(0.0f)),        lane({1, 1, 1, -1e-30f}, splat(0.0f)),
      lane({1, 1, 1, -kInf}, splat(0.0f)),        lane(splat(1.0f), {0, 0, 0, 1e-30f})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    std::vector<uint8_t> killed;
    auto o = run_fragment_twice(text, p, lanes, nullptr, &killed);
    ASSERT_EQ(killed.size(), lanes.size());
    for (size_t l = 0; l < 4; ++l) EXPECT_EQ(killed[l], 0) << "lane " << l << " (NaN / -0) was killed";
    const bool keeps_subnormal = p != Precision::Half;
    EXPECT_EQ(killed[4] != 0, keeps_subnormal) << "KIL of -1e-40";
    EXPECT_EQ(killed[5] != 0, p != Precision::Half) << "KIL of -1e-30";
    EXPECT_NE(killed[6], 0) << "KIL of -inf";
    // KIL -i1 with i1.w = 1e-30: -1e-30 < 0 except in half (loads as +0, negated -0).
    EXPECT_EQ(killed[7] != 0, p != Precision::Half) << "KIL -i1 of 1e-30";
    EXPECT_TRUE(std::isnan(o[0][0][0]));  // the program goes on after KIL
  }
}

// An 8x8 RGBA texture of a pattern that is not linear in x and y (so its
// box-filtered MIP levels differ from a bilinear read of level 0 and the
// level of detail is visible): ((5x + 3y) mod 8 / 8, (x xor y) / 8, x y / 49, 1).
smash::Texture lod_test_texture() {
  smash::Texture t = smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::F32, 4, 8, 8);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x)
      t.set_texel(x, y, 0, {float((5 * x + 3 * y) % 8) / 8.0f, float(x ^ y) / 8.0f, float(x * y) / 49.0f, 1.0f});
  return t;
}

smash::Sampler trilinear_sampler() {
  smash::Sampler s;
  s.mag = s.min = smash::Filter::Linear;
  s.mip = smash::MipFilter::Linear;
  return s;
}

// TXB with a NaN or infinite bias and TXD with NaN or infinite derivatives,
// at the vertex level (lambda = bias; TXD: lambda = log2 rho), trilinear
// filtering of an 8x8 texture with its MIP chain: a NaN lambda reads as 0
// (SPEC 7.6), so a NaN bias reads like bias 0 and a NaN derivative like zero
// derivatives (lambda -inf: magnification); +inf reads like a huge finite
// value (the last level), -inf like a huge negative one (level 0). Every
// result is finite and equal bit for bit to that lookup, in every mode.
TEST(Extremes, TxbTxdWithNonFiniteBiasAndDerivatives) {
  const std::string text = vertex_text("", "  TXB.2D o0, i0, i1.x, t0\n  TXD.2D o1, i0, i1.yzww, i2, t0", 4,
                                       ".texture \"t\" 2D 4 t0\n");
  smash::TextureBindings tb;
  tb.bind(0, lod_test_texture(), trilinear_sampler());
  // i1.x = bias; i1.yz = d(coord)/dx; i2.xy = d(coord)/dy.
  struct Case {
    float bias, like_bias;
    Vec4 dx, dy, like_dx, like_dy;
  };
  const Vec4 z = {0, 0, 0, 0}, big = {1000, 0, 0, 0};
  const Case cases[] = {
      {kNaN, 0, {0, kNaN, 0, 0}, z, z, z},
      {kInf, 1000, {0, kInf, 0, 0}, z, {0, 1000, 0, 0}, z},
      {-kInf, -1000, z, {kNaN, kNaN, 0, 0}, z, z},
      {kNaN, 0, z, {kInf, 0, 0, 0}, z, big},
      {2.5f, 2.5f, {0, kInf, -kInf, 0}, z, {0, 1000, 1000, 0}, z},
      {-kInf, -1000, {0, kNaN, kInf, 0}, z, z, z},
  };
  std::vector<Regs> lanes, like;
  for (const Case& c : cases) {
    lanes.push_back(lane({0.3f, 0.6f, 0, 0}, {c.bias, c.dx[1], c.dx[2], 0}, c.dy));
    like.push_back(lane({0.3f, 0.6f, 0, 0}, {c.like_bias, c.like_dx[1], c.like_dx[2], 0}, c.like_dy));
  }
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = run_mode(text, p, lanes, &tb);
    auto e = run_mode(text, p, like, &tb);
    for (size_t l = 0; l < lanes.size(); ++l)
      for (size_t r = 0; r < 2; ++r)
        for (size_t c = 0; c < 4; ++c) {
          EXPECT_TRUE(std::isfinite(o[l][r][c])) << "lane " << l << " reg " << r;
          EXPECT_EQ(bits(o[l][r][c]), bits(e[l][r][c])) << "lane " << l << " reg " << r << " c " << c;
        }
    // The bias does select levels: +inf (the last level, a constant colour)
    // differs from bias 0 (level 0, bilinear).
    EXPECT_NE(bits(o[1][0][0]), bits(o[0][0][0]));
  }
}

// A fragment-level TEX.2D whose quad has a NaN coordinate in lane 0 (the
// top-left pixel): lane 0 reads coordinate 0; every lane whose implicit
// derivatives (SPEC 7.4) read lane 0 has a NaN derivative, so its level of
// detail is NaN and reads as lambda 0 (magnification, level 0), whichever
// of d/dx and d/dy is the NaN one; lane 3 reads neither and minifies by its
// finite derivatives. Each lane equals, bit for bit, a vertex-level TXD
// with the derivatives stated (zero for a NaN LOD), in every mode.
TEST(Extremes, FragmentLookupWithNaNCoordinate) {
  const std::string tex = ".texture \"t\" 2D 4 t0\n";
  const std::string frag = fragment_text("", "  TEX.2D o0, i0, t0", 4, tex);
  const std::string vert = vertex_text("", "  TXD.2D o0, i0, i1, i2, t0", 4, tex);
  smash::TextureBindings tb;
  tb.bind(0, lod_test_texture(), trilinear_sampler());
  const float d = 0.5f;  // 4 texels of level 0: lambda 2
  const float b = 0.3f;
  const std::vector<Regs> quad = {lane({kNaN, b, 0, 0}), lane({b + d, b, 0, 0}), lane({b, b + d, 0, 0}),
                                  lane({b + d, b + d, 0, 0})};
  const Vec4 z = {0, 0, 0, 0};
  // The lanes' own coordinates (NaN read as 0) with the derivatives that
  // give their LOD: lanes 0..2 lambda 0 (no minification), lane 3 ddx =
  // lane3 - lane2 = (d, 0), ddy = lane3 - lane1 = (0, d).
  const std::vector<Regs> like = {lane({0, b, 0, 0}, z, z), lane(quad[1][0], z, z), lane(quad[2][0], z, z),
                                  lane(quad[3][0], {d, 0, 0, 0}, {0, d, 0, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = run_fragment_twice(frag, p, quad, &tb);
    auto e = run_mode(vert, p, like, &tb);
    // The level of detail is visible at these coordinates: lanes 1 and 2
    // minified by their one finite derivative, lane 3 not minified, read
    // otherwise.
    std::vector<Regs> other = like;
    other[1][2] = {0, d, 0, 0};
    other[2][1] = {d, 0, 0, 0};
    other[3][1] = other[3][2] = z;
    auto x = run_mode(vert, p, other, &tb);
    for (size_t l = 1; l < 4; ++l) EXPECT_NE(bits(x[l][0][0]), bits(e[l][0][0])) << "lane " << l;
    for (size_t l = 0; l < 4; ++l)
      for (size_t c = 0; c < 4; ++c) {
        EXPECT_TRUE(std::isfinite(o[l][0][c])) << "lane " << l;
        EXPECT_EQ(bits(o[l][0][c]), bits(e[l][0][c])) << "lane " << l << " c " << c;
      }
  }
}

// Repeat and mirror wraps at the end of float's fractions: 8388607.5 (the
// largest float with a fraction, 2^23 - 0.5) and 2^23 + 1 (an odd integer),
// and their negatives, read like the coordinate reduced exactly: repeat
// (period 1) 0.5 and 0, mirror (period 2, [1, 2) read mirrored) 1.5 or 0.5
// and 1 (the far edge), 2^23 like 0 and 4194303.75 like 0.75 (repeat) or 1.75;
// nearest and linear, in the fp32 modes and reference. In half these
// coordinates are beyond 65504 and load as +-inf, which read like 0 (docs/
// extremes.md, texture coordinates).
TEST(Extremes, RepeatAndMirrorWrapsAtTwoToThe23) {
  using smash::Wrap;
  smash::Texture t = smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::F32, 4, 4, 4);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, y, 0, {float(x) / 4.0f, float(y) / 4.0f, float(x + 4 * y) / 16.0f, 1});
  const std::string text = vertex_text("", "  TEX.2D o0, i0, t0", 4, ".texture \"t\" 2D 4 t0\n");
  struct Case {
    float s, like_repeat, like_mirror;
  };
  const Case cases[] = {{8388607.5f, 0.5f, 1.5f},   {-8388607.5f, 0.5f, 0.5f}, {8388609.0f, 0.0f, 1.0f},
                        {-8388609.0f, 0.0f, 1.0f},  {8388608.0f, 0.0f, 0.0f},  {4194303.75f, 0.75f, 1.75f}};
  for (Wrap w : {Wrap::Repeat, Wrap::Mirror})
    for (smash::Filter f : {smash::Filter::Nearest, smash::Filter::Linear}) {
      smash::TextureBindings tb;
      smash::Sampler smp;
      smp.mag = smp.min = f;
      smp.wrap = {w, w, w};
      tb.bind(0, t, smp);
      for (Precision p : kAllModes) {
        SCOPED_TRACE(mode_str(p) + (w == Wrap::Repeat ? " repeat" : " mirror") + " filter " + std::to_string(int(f)));
        std::vector<Regs> lanes, like;
        for (const Case& c : cases) {
          const float l = p == Precision::Half ? 0.0f : (w == Wrap::Repeat ? c.like_repeat : c.like_mirror);
          lanes.push_back(lane({c.s, 0.3f, 0, 0}));
          like.push_back(lane({l, 0.3f, 0, 0}));
          lanes.push_back(lane({0.3f, c.s, 0, 0}));
          like.push_back(lane({0.3f, l, 0, 0}));
        }
        auto o = run_mode(text, p, lanes, &tb);
        auto e = run_mode(text, p, like, &tb);
        for (size_t l = 0; l < lanes.size(); ++l)
          for (size_t c = 0; c < 4; ++c)
            EXPECT_EQ(bits(o[l][0][c]), bits(e[l][0][c])) << "lane " << l << " (" << lanes[l][0][0] << ", "
                                                          << lanes[l][0][1] << ") c " << c;
      }
    }
}

// NRM3 of a vector whose squared length overflows binary32 (components
// above about 1.8e19): the formula of SPEC 7.2 in fp32 gives x / inf = 0
// (the machine does not rescale, as GPU normalize does not); an infinite
// component gives inf / inf = NaN. Reference computes in fp64 and returns
// the unit vector. In half the components load as inf (above 65504).
TEST(Extremes, Nrm3OfOverflowingSquaredLength) {
  const std::vector<Regs> lanes = {lane({2e19f, 0, 0, 0}), lane({-1.5e19f, 1.5e19f, 1.5e19f, 7}),
                                   lane({1e19f, 1e19f, 1e19f, 0}), lane({kInf, 1, 0, 0})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  NRM3 o0, i0", p, lanes);
    for (size_t l = 0; l < lanes.size(); ++l) EXPECT_TRUE(same(o[l][0][3], 0.0f)) << "w of lane " << l;
    if (p == Precision::Reference) {
      EXPECT_TRUE(same(o[0][0][0], 1.0f));
      EXPECT_NEAR(o[1][0][0], -0.57735f, 1e-6f);
      EXPECT_NEAR(o[1][0][2], 0.57735f, 1e-6f);
    } else if (p == Precision::Half) {
      EXPECT_TRUE(std::isnan(o[0][0][0]));  // inf / inf
      EXPECT_TRUE(same(o[0][0][1], 0.0f));  // 0 / inf
      EXPECT_TRUE(std::isnan(o[1][0][0]));
    } else {
      // (2e19)^2 = 4e38 > FLT_MAX: +inf, so x / inf = 0, keeping the sign.
      EXPECT_TRUE(same(o[0][0][0], 0.0f));
      EXPECT_TRUE(same(o[0][0][1], 0.0f));
      EXPECT_TRUE(same(o[1][0][0], -0.0f));  // each square 2.25e38 fits, their sum does not
      EXPECT_TRUE(same(o[1][0][1], 0.0f));
    }
    // 3e38 still fits binary32: normalized in every fp32 mode.
    if (p != Precision::Half) {
      EXPECT_NEAR(o[2][0][0], 0.57735f, 1e-6f);
    }
    EXPECT_TRUE(std::isnan(o[3][0][0]));  // inf / inf
    EXPECT_TRUE(same(o[3][0][1], 0.0f));  // 1 / inf
  }
}

// inf * 0 is NaN inside MAD and the dot products (SPEC 7.2: no fused or
// reordered arithmetic hides it): MAD(inf, 0, 1), MAD(-0, inf, -inf), DP2,
// DP3, DP4 with one inf * 0 term, DPH whose a.w (never read) is inf while
// b.w is finite (finite result) and DPH with b.w = inf (inf), in every mode.
TEST(Extremes, InfTimesZeroInsideDotAndMad) {
  const std::string code =
      "  MAD o0.x, i0.x, i1.x, i2.x\n  MAD o0.y, i1.x, i0.x, -i2.y\n  DP2 o0.z, i0, i1\n  DP3 o0.w, i1, i0\n"
      "  DP4 o1.x, i0, i1\n  DPH o1.y, i2.zwww, i1\n  DPH o1.z, i1, i2.yyyy\n  MUL o1.w, i0.x, -i1.x";
  // i0 = (inf, 1, 2, 3); i1 = (0, 1, 1, 1) (or -0); i2 = (1, inf, 1, inf)
  const std::vector<Regs> lanes = {lane({kInf, 1, 2, 3}, {0, 1, 1, 1}, {1, kInf, 1, kInf}),
                                   lane({-kInf, 1, 2, 3}, {-0.0f, 1, 1, 1}, {1, kInf, 1, kInf})};
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode(code, p, lanes);
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE("lane " + std::to_string(l));
      for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isnan(o[l][0][size_t(c)])) << "o0." << "xyzw"[c];
      EXPECT_TRUE(std::isnan(o[l][1][0])) << "DP4";
      // DPH (1, inf, inf).(0, 1, 1) + 1: a = i2.zww = (1, inf, inf): 1*0 + inf + inf + 1 = inf.
      EXPECT_TRUE(same(o[l][1][1], kInf)) << "DPH with infinite terms";
      // DPH i1.(inf, inf, inf, inf) = 0*inf + ... = NaN.
      EXPECT_TRUE(std::isnan(o[l][1][2])) << "DPH with b.w = inf";
      EXPECT_TRUE(std::isnan(o[l][1][3])) << "MUL inf * -0";
    }
  }
}

// FRC (SPEC 7.2: x - floor(x), rounded) at its extremes, every mode: a tiny
// negative rounds to 1.0 (-1e-10: 1 - 1e-10 is nearer 1 than any float
// below it; -1e-40 likewise where the subnormal is kept: every fp32 mode;
// half loads both as -0); FRC(-0) = -0 - (-0) = +0; FRC(+-0) is +0; every float
// >= 2^23 in magnitude is an integer, so FRC is +0 there (8388608, 1e30,
// -1e30); 8388607.5 gives 0.5. In half, 1 - 1e-4 rounds to 1.0 (half's
// spacing below 1 is 2^-11) and values beyond 65504 load as inf (NaN).
TEST(Extremes, FrcOfTinyNegativesZeroAndLarge) {
  const float in[] = {-1e-10f, -kDen, -0.0f, 0.0f, 8388608.0f, 1e30f, -1e30f, 8388607.5f, -1e-4f, 100.75f};
  std::vector<Regs> lanes;
  for (float x : in) lanes.push_back(lane(splat(x)));
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  FRC o0, i0", p, lanes);
    const bool half = p == Precision::Half, keeps_subnormal = !half;
    for (size_t l = 0; l < lanes.size(); ++l)
      for (int c = 1; c < 4; ++c) EXPECT_EQ(bits(o[l][0][size_t(c)]), bits(o[l][0][0])) << "per component";
    EXPECT_TRUE(same(o[0][0][0], half ? 0.0f : 1.0f)) << "FRC(-1e-10)";  // half loads it as -0
    EXPECT_TRUE(same(o[1][0][0], keeps_subnormal ? 1.0f : 0.0f)) << "FRC(-1e-40)";
    EXPECT_TRUE(same(o[2][0][0], 0.0f)) << "FRC(-0) is +0";
    EXPECT_TRUE(same(o[3][0][0], 0.0f)) << "FRC(+0)";
    if (half) {
      for (size_t l : {size_t(4), size_t(5), size_t(6), size_t(7)})
        EXPECT_TRUE(std::isnan(o[l][0][0])) << "lane " << l << ": loaded as inf";
    } else {
      EXPECT_TRUE(same(o[4][0][0], 0.0f));
      EXPECT_TRUE(same(o[5][0][0], 0.0f));
      EXPECT_TRUE(same(o[6][0][0], 0.0f));
      EXPECT_TRUE(same(o[7][0][0], 0.5f));
    }
    EXPECT_TRUE(same(o[8][0][0], half ? 1.0f : 1.0f - 1e-4f)) << "FRC(-1e-4)";
    EXPECT_TRUE(same(o[9][0][0], 0.75f));
  }
}

// SIN and COS of huge arguments through the opcode, every mode. Reference
// is the host's fp64 libm; accurate reduces exactly (Payne-Hanek) and is
// within an ULP of sin(double(x)) rounded; fast is within its absolute bound
// 2^-22 (docs/precision.md) of it; half loads arguments beyond 65504 as inf
// (NaN) and is within 2^-11 of sin of the half-rounded argument below. Every
// finite result lies in [-1, 1].
TEST(Extremes, SinCosOfHugeArguments) {
  const float in[] = {1e30f, -1e30f, FLT_MAX, -FLT_MAX, 8388607.5f, 16777217.0f, 1e10f, 65504.0f, -40000.5f, 3.0e4f};
  std::vector<Regs> lanes;
  for (float x : in) lanes.push_back(lane(splat(x)));
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  SIN o0, i0\n  COS o1, i0", p, lanes);
    for (size_t l = 0; l < lanes.size(); ++l) {
      const float x = p == Precision::Half ? formats::math::round_to_half(in[l]) : in[l];
      for (size_t r = 0; r < 2; ++r) {
        const float got = o[l][r][0];
        if (std::isinf(x)) {
          EXPECT_TRUE(std::isnan(got)) << "lane " << l;
          continue;
        }
        const double want = r == 0 ? std::sin(double(x)) : std::cos(double(x));
        ASSERT_TRUE(std::isfinite(got)) << "lane " << l << " " << in[l];
        EXPECT_LE(std::fabs(got), 1.0f);
        const double tol = p == Precision::Half   ? 0x1p-11
                           : p == Precision::Fast ? 0x1p-22
                                                  : std::ldexp(1.0, std::ilogb(want) - 23);  // 1 ULP
        EXPECT_LE(std::fabs(double(got) - want), tol) << (r ? "COS(" : "SIN(") << x << ") = " << got << ", want " << want;
      }
    }
  }
}

// Results in binary16's subnormal range [2^-24, 2^-14): half rounds each to
// the nearest multiple of 2^-24, ties to even, keeping the sign of a zero:
// 2^-10 * 2^-10 = 2^-20 (exact), 2^-12 * 2^-13 = 2^-25 (a tie: +0),
// -2^-12 * 2^-13 (-0), 3*2^-13 * 2^-13 = 0.75*2^-24 (2^-24), 1.5*2^-24 (a
// tie: 2^-23), 2^-14 * (1 - 2^-11) = 2^-14 - 2^-25 (a tie: 2^-14); an input
// 3e-6 loads as 50 * 2^-24, 2^-24 + 2^-24 = 2^-23. The fp32 modes keep
// every one exactly (all are normal floats).
TEST(Extremes, ResultsInHalfSubnormalRange) {
  const float t24 = 0x1p-24f;
  struct Case {
    float a, b, half;
  };
  const Case cases[] = {{0x1p-10f, 0x1p-10f, 0x1p-20f}, {0x1p-12f, 0x1p-13f, 0.0f},     {-0x1p-12f, 0x1p-13f, -0.0f},
                        {3 * 0x1p-13f, 0x1p-13f, t24},  {1.5f, t24, 2 * t24},         {0x1p-14f, 1 - 0x1p-11f, 0x1p-14f}};
  std::vector<Regs> lanes;
  for (const Case& c : cases) lanes.push_back(lane(splat(c.a), splat(c.b), splat(3e-6f)));
  const std::string code = "  MUL o0, i0, i1\n  MOV o1, i2\n  ADD o1.y, c0.x, c0.x";
  const std::string consts = ".const c0 5.9604644775390625e-08 0 0 0\n";  // 2^-24
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode(code, p, lanes, consts);
    for (size_t l = 0; l < lanes.size(); ++l) {
      const float want = p == Precision::Half ? cases[l].half : cases[l].a * cases[l].b;
      for (size_t c = 0; c < 4; ++c) EXPECT_TRUE(same(o[l][0][c], want)) << "lane " << l << " c " << c;
      EXPECT_TRUE(same(o[l][1][0], p == Precision::Half ? 50 * t24 : 3e-6f));
      EXPECT_TRUE(same(o[l][1][1], 2 * t24));
    }
  }
}

// POW with infinite operands through the opcode, every mode: the C17
// Annex F.10.4.4 values that SPEC 7.3 names, here taken from the host's
// double pow (which implements Annex F): pow(+-inf, y), pow(x, +-inf) for
// |x| < 1, = 1 and > 1, pow(-1, +-inf) = 1, pow(+-0, -inf) = +inf, and NaN
// with an infinite partner.
TEST(Extremes, PowWithInfiniteOperands) {
  const std::pair<float, float> cases[] = {
      {kInf, 2},      {kInf, -2},     {-kInf, 3},    {-kInf, 2},    {-kInf, -3},   {-kInf, -2},   {-kInf, 0.5f},
      {2, kInf},      {0.5f, kInf},   {2, -kInf},    {0.5f, -kInf}, {-2, kInf},    {-0.5f, kInf}, {-1, kInf},
      {-1, -kInf},    {1, kInf},      {0, -kInf},    {-0.0f, -kInf}, {0, kInf},    {kInf, 0},     {-kInf, -0.0f},
      {kInf, kInf},   {kInf, -kInf},  {-kInf, kInf}, {kNaN, kInf},  {kInf, kNaN},  {-kInf, -0.5f}, {1, -kInf}};
  std::vector<Regs> lanes;
  for (auto& c : cases) lanes.push_back(lane(splat(c.first), splat(c.second)));
  for (Precision p : kAllModes) {
    SCOPED_TRACE(mode_str(p));
    auto o = op_mode("  POW o0, i0, i1", p, lanes);
    for (size_t i = 0; i < std::size(cases); ++i) {
      const float want = float(std::pow(double(cases[i].first), double(cases[i].second)));
      for (size_t c = 0; c < 4; ++c)
        EXPECT_TRUE(same(o[i][0][c], want)) << "POW(" << cases[i].first << ", " << cases[i].second << ")";
    }
  }
}

}  // namespace
