// sh::eval_alu against the machine (libsmash ShaderUnit, Reference mode:
// fp64 registers, host libm, each output rounded to float) on random inputs
// for every ALU opcode, plus SPEC 7.2/7.3 special values and the matrix
// functions.
//
// Tolerances (eval_alu computes in float, the machine in double):
//  - MOV ABS FLR FRC MIN MAX SLT SGE SEQ SNE CMP ADD MUL RCP SQRT: exact
//    (a single IEEE operation; double rounding of + * / sqrt from double to
//    float is innocuous).
//  - RSQ EX2 LG2 POW SIN COS: <= 1 ULP (eval_alu calls the same double libm
//    and rounds once, so in practice they agree bit for bit).
//  - MAD DP2 DP3 DP4 DPH XPD LRP NRM3 (several float roundings vs one):
//    |diff| <= 4 * FLT_EPSILON * (sum of |terms|), i.e. a few ULP of the
//    largest term (a plain ULP bound is meaningless under cancellation).
//  - NOISE (float vs double Perlin noise): |diff| <= 2e-5 absolute.
// Against the Accurate mode (fp32 like eval_alu) the float arithmetic ops
// and NOISE must agree bit for bit. MIN/MAX special values are checked
// against SPEC 7.2 only: the machine's MIN/MAX (y < x ? y : x) return NaN
// for a NaN first operand and the first operand for (+-0, -+0).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "formats/smb.h"
#include "formats/text.h"
#include "sh/error.h"
#include "sh/eval.h"
#include "smash/shader_unit.h"

namespace {

using formats::Opcode;
using sh::Vec4;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

formats::Module load(const std::string& code) {
  std::string text =
      ".smash 1.0\n\n.level 0 temps 1\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n"
      ".input \"c\" param f32x4\n.output \"r\" param f32x4\n.output \"pd\" point f32x4\n  " +
      code + "\n";
  formats::Module m = formats::assemble(text, "eval_test.sasm");
  std::vector<uint8_t> bytes = formats::write_smb(m);
  return formats::read_smb(bytes);
}

// Runs `code` (reading i0..i2, writing o0) on every lane of `in`.
std::vector<Vec4> machine(const std::string& code, const std::vector<std::array<Vec4, 3>>& in,
                          smash::Precision precision = smash::Precision::Reference) {
  formats::Module m = load(code);
  smash::ShaderUnit unit(m, 0, "eval_test", precision);
  smash::Batch b(uint32_t(in.size()), unit.input_count(), unit.output_count());
  for (uint32_t l = 0; l < in.size(); ++l)
    for (uint32_t r = 0; r < 3; ++r)
      for (uint32_t c = 0; c < 4; ++c) b.in(r, c, l) = in[l][r][c];
  unit.run(b, m.constants);
  std::vector<Vec4> out(in.size());
  for (uint32_t l = 0; l < in.size(); ++l)
    for (uint32_t c = 0; c < 4; ++c) out[l][c] = b.out(0, c, l);
  return out;
}

int64_t ordered(float x) {
  int32_t i;
  std::memcpy(&i, &x, 4);
  return i < 0 ? int64_t(INT32_MIN) - i : int64_t(i);
}
int64_t ulp_diff(float a, float b) {
  if (std::isnan(a) && std::isnan(b)) return 0;
  if (std::isnan(a) || std::isnan(b)) return INT64_MAX;
  if (a == b) return 0;  // +0 == -0 handled by exact checks where it matters
  int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

enum class Tol { Exact, Ulp1, Terms, Noise };

struct Case {
  Opcode op;
  const char* code;
  Tol tol;
  float lo, hi;  // input range
  uint8_t control = 0;
};

// Magnitude of the terms an op sums (for the Terms tolerance).
float term_scale(Opcode op, const std::array<Vec4, 3>& s, size_t k) {
  const Vec4 &a = s[0], &b = s[1], &c = s[2];
  auto sum_prod = [&](int n) {
    float t = 0;
    for (size_t i = 0; i < size_t(n); ++i) t += std::fabs(a[i] * b[i]);
    return t;
  };
  switch (op) {
    case Opcode::Mad: return std::fabs(a[k] * b[k]) + std::fabs(c[k]);
    case Opcode::Dp2: return sum_prod(2);
    case Opcode::Dp3: return sum_prod(3);
    case Opcode::Dp4: return sum_prod(4);
    case Opcode::Dph: return sum_prod(3) + std::fabs(b[3]);
    case Opcode::Xpd: {
      float t = 0;
      for (size_t i = 0; i < 3; ++i)
        for (size_t j = 0; j < 3; ++j) t += std::fabs(a[i] * b[j]);
      return t;
    }
    case Opcode::Lrp: return std::fabs(a[k] * b[k]) + std::fabs((1 - a[k]) * c[k]);
    case Opcode::Nrm3: return 1.0f;
    default: return 0;
  }
}

const Case kCases[] = {
    {Opcode::Mov, "MOV o0, i0", Tol::Exact, -100, 100},
    {Opcode::Add, "ADD o0, i0, i1", Tol::Exact, -100, 100},
    {Opcode::Mul, "MUL o0, i0, i1", Tol::Exact, -100, 100},
    {Opcode::Mad, "MAD o0, i0, i1, i2", Tol::Terms, -100, 100},
    {Opcode::Dp2, "DP2 o0, i0, i1", Tol::Terms, -100, 100},
    {Opcode::Dp3, "DP3 o0, i0, i1", Tol::Terms, -100, 100},
    {Opcode::Dp4, "DP4 o0, i0, i1", Tol::Terms, -100, 100},
    {Opcode::Dph, "DPH o0, i0, i1", Tol::Terms, -100, 100},
    {Opcode::Xpd, "XPD o0, i0, i1", Tol::Terms, -100, 100},
    {Opcode::Min, "MIN o0, i0, i1", Tol::Exact, -100, 100},
    {Opcode::Max, "MAX o0, i0, i1", Tol::Exact, -100, 100},
    {Opcode::Abs, "ABS o0, i0", Tol::Exact, -100, 100},
    {Opcode::Flr, "FLR o0, i0", Tol::Exact, -100, 100},
    {Opcode::Frc, "FRC o0, i0", Tol::Exact, -100, 100},
    {Opcode::Slt, "SLT o0, i0, i1", Tol::Exact, -2, 2},
    {Opcode::Sge, "SGE o0, i0, i1", Tol::Exact, -2, 2},
    {Opcode::Seq, "SEQ o0, i0, i1", Tol::Exact, -2, 2},
    {Opcode::Sne, "SNE o0, i0, i1", Tol::Exact, -2, 2},
    {Opcode::Cmp, "CMP o0, i0, i1, i2", Tol::Exact, -100, 100},
    {Opcode::Lrp, "LRP o0, i0, i1, i2", Tol::Terms, -2, 2},
    {Opcode::Rcp, "RCP o0, i0.y", Tol::Exact, -100, 100},
    {Opcode::Rsq, "RSQ o0, i0.z", Tol::Ulp1, -1, 1000},
    {Opcode::Sqrt, "SQRT o0, i0.w", Tol::Exact, -1, 1000},
    {Opcode::Ex2, "EX2 o0, i0.x", Tol::Ulp1, -130, 130},
    {Opcode::Lg2, "LG2 o0, i0.y", Tol::Ulp1, -1, 1000},
    {Opcode::Pow, "POW o0, i0.x, i1.y", Tol::Ulp1, -4, 8},
    {Opcode::Sin, "SIN o0, i0.z", Tol::Ulp1, -100, 100},
    {Opcode::Cos, "COS o0, i0.w", Tol::Ulp1, -100, 100},
    {Opcode::Nrm3, "NRM3 o0, i0", Tol::Terms, -100, 100},
    {Opcode::Noise, "NOISE.1D o0, i0", Tol::Noise, -50, 50, 1},
    {Opcode::Noise, "NOISE.2D o0, i0", Tol::Noise, -50, 50, 2},
    {Opcode::Noise, "NOISE.3D o0, i0", Tol::Noise, -50, 50, 3},
};

// The swizzle a case's text applies to i0 (scalar ops read one component).
Vec4 apply_text_swizzle(const std::string& code, const Vec4& v, int which) {
  const std::string key = "i" + std::to_string(which) + ".";
  size_t at = code.find(key);
  if (at == std::string::npos) return v;
  int comp = std::string("xyzw").find(code[at + key.size()]) == std::string::npos
                 ? 0
                 : int(std::string("xyzw").find(code[at + key.size()]));
  float x = v[size_t(comp)];
  return {x, x, x, x};
}

TEST(EvalAlu, MatchesMachineOnRandomInputs) {
  std::mt19937 rng(12345);
  const size_t kLanes = 512;
  for (const Case& cs : kCases) {
    SCOPED_TRACE(cs.code);
    std::uniform_real_distribution<float> dist(cs.lo, cs.hi);
    std::vector<std::array<Vec4, 3>> in(kLanes);
    for (size_t l = 0; l < kLanes; ++l)
      for (auto& v : in[l])
        for (float& x : v) {
          x = dist(rng);
          // Comparisons: make equality likely.
          if (cs.lo == -2 && cs.op != Opcode::Lrp) x = std::round(x * 2) / 2;
        }
    std::vector<Vec4> ref = machine(cs.code, in);
    size_t nonzero = 0;  // guards against comparing two all-zero results
    for (const Vec4& v : ref)
      for (float x : v) nonzero += (x != 0);
    EXPECT_GT(nonzero, kLanes / 8);
    int failures = 0;
    for (size_t l = 0; l < kLanes && failures < 5; ++l) {
      std::array<Vec4, 3> s = in[l];
      std::string code = cs.code;
      for (int w = 0; w < 3; ++w) s[size_t(w)] = apply_text_swizzle(code, in[l][size_t(w)], w);
      Vec4 got = sh::eval_alu(cs.op, cs.control, s);
      for (size_t k = 0; k < 4; ++k) {
        const float e = ref[l][k], g = got[k];
        bool ok = false;
        switch (cs.tol) {
          case Tol::Exact: ok = (std::isnan(e) && std::isnan(g)) || std::memcmp(&e, &g, 4) == 0; break;
          case Tol::Ulp1: ok = ulp_diff(e, g) <= 1; break;
          case Tol::Terms:
            ok = (std::isnan(e) && std::isnan(g)) ||
                 std::fabs(e - g) <= 4 * FLT_EPSILON * term_scale(cs.op, s, k) + FLT_MIN;
            break;
          case Tol::Noise: ok = std::fabs(e - g) <= 2e-5f; break;
        }
        if (!ok) {
          ++failures;
          ADD_FAILURE() << "lane " << l << " component " << k << ": machine " << e << " eval " << g
                        << " (inputs " << s[0][0] << " " << s[0][1] << " " << s[0][2] << " "
                        << s[0][3] << " / " << s[1][0] << " " << s[1][1] << ")";
        }
      }
    }
  }
}

float eval1(Opcode op, float x, float y = 0) {
  return sh::eval_alu(op, 0, {Vec4{x, x, x, x}, Vec4{y, y, y, y}, Vec4{}})[0];
}
bool same_bits(float a, float b) { return std::memcmp(&a, &b, 4) == 0; }

TEST(EvalAlu, SpecialValues) {
  EXPECT_TRUE(same_bits(eval1(Opcode::Rcp, 0.0f), kInf));
  EXPECT_TRUE(same_bits(eval1(Opcode::Rcp, -0.0f), -kInf));
  EXPECT_TRUE(same_bits(eval1(Opcode::Rcp, kInf), 0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Rcp, -kInf), -0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Rsq, 0.0f), kInf));
  EXPECT_TRUE(same_bits(eval1(Opcode::Rsq, -0.0f), -kInf));
  EXPECT_TRUE(std::isnan(eval1(Opcode::Rsq, -1.0f)));
  EXPECT_TRUE(same_bits(eval1(Opcode::Rsq, kInf), 0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Sqrt, -0.0f), -0.0f));
  EXPECT_TRUE(std::isnan(eval1(Opcode::Sqrt, -2.0f)));
  EXPECT_EQ(eval1(Opcode::Sqrt, kInf), kInf);
  EXPECT_EQ(eval1(Opcode::Ex2, 200.0f), kInf);
  EXPECT_TRUE(same_bits(eval1(Opcode::Ex2, -kInf), 0.0f));
  EXPECT_EQ(eval1(Opcode::Ex2, 0.0f), 1.0f);
  EXPECT_EQ(eval1(Opcode::Lg2, 0.0f), -kInf);
  EXPECT_EQ(eval1(Opcode::Lg2, -0.0f), -kInf);
  EXPECT_TRUE(std::isnan(eval1(Opcode::Lg2, -1.0f)));
  EXPECT_EQ(eval1(Opcode::Lg2, kInf), kInf);
  EXPECT_TRUE(same_bits(eval1(Opcode::Lg2, 1.0f), 0.0f));
  EXPECT_EQ(eval1(Opcode::Pow, kNaN, 0.0f), 1.0f);
  EXPECT_EQ(eval1(Opcode::Pow, kNaN, -0.0f), 1.0f);
  EXPECT_EQ(eval1(Opcode::Pow, 1.0f, kNaN), 1.0f);
  EXPECT_EQ(eval1(Opcode::Pow, 0.0f, 0.0f), 1.0f);
  EXPECT_TRUE(std::isnan(eval1(Opcode::Pow, -2.0f, 0.5f)));
  EXPECT_TRUE(same_bits(eval1(Opcode::Pow, -0.0f, -3.0f), -kInf));
  EXPECT_TRUE(same_bits(eval1(Opcode::Pow, -0.0f, -2.0f), kInf));
  EXPECT_TRUE(same_bits(eval1(Opcode::Pow, -0.0f, 3.0f), -0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Pow, -0.0f, 2.0f), 0.0f));
  EXPECT_EQ(eval1(Opcode::Pow, 10.0f, 100.0f), kInf);
  EXPECT_EQ(eval1(Opcode::Pow, -8.0f, 3.0f), -512.0f);
  EXPECT_TRUE(same_bits(eval1(Opcode::Sin, -0.0f), -0.0f));
  EXPECT_TRUE(std::isnan(eval1(Opcode::Sin, kInf)));
  EXPECT_TRUE(std::isnan(eval1(Opcode::Cos, -kInf)));
  EXPECT_TRUE(std::isnan(eval1(Opcode::Sin, kNaN)));
  // MIN/MAX: NaN gives the other operand; signed zeros.
  EXPECT_EQ(eval1(Opcode::Min, kNaN, 2.0f), 2.0f);
  EXPECT_EQ(eval1(Opcode::Min, 2.0f, kNaN), 2.0f);
  EXPECT_EQ(eval1(Opcode::Max, kNaN, 2.0f), 2.0f);
  EXPECT_TRUE(same_bits(eval1(Opcode::Min, 0.0f, -0.0f), -0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Min, -0.0f, 0.0f), -0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Max, -0.0f, 0.0f), 0.0f));
  EXPECT_TRUE(same_bits(eval1(Opcode::Max, 0.0f, -0.0f), 0.0f));
  // FLR / FRC
  EXPECT_TRUE(same_bits(eval1(Opcode::Flr, -0.0f), -0.0f));
  EXPECT_EQ(eval1(Opcode::Flr, -kInf), -kInf);
  EXPECT_TRUE(std::isnan(eval1(Opcode::Frc, kInf)));
  EXPECT_EQ(eval1(Opcode::Frc, -1e-10f), 1.0f);  // rounds to 1 for tiny negatives
  // comparisons with NaN / signed zero
  EXPECT_EQ(eval1(Opcode::Slt, kNaN, 1.0f), 0.0f);
  EXPECT_EQ(eval1(Opcode::Sge, kNaN, 1.0f), 0.0f);
  EXPECT_EQ(eval1(Opcode::Seq, kNaN, kNaN), 0.0f);
  EXPECT_EQ(eval1(Opcode::Sne, kNaN, kNaN), 1.0f);
  EXPECT_EQ(eval1(Opcode::Seq, -0.0f, 0.0f), 1.0f);
  // CMP: -0 and NaN select c
  Vec4 cmp = sh::eval_alu(Opcode::Cmp, 0, {Vec4{-0.0f, kNaN, -1.0f, 1.0f}, Vec4{1, 1, 1, 1}, Vec4{2, 2, 2, 2}});
  EXPECT_EQ(cmp, (Vec4{2, 2, 1, 2}));
  // NRM3 of zero: NaN in xyz, w = 0
  Vec4 n = sh::eval_alu(Opcode::Nrm3, 0, {Vec4{0, 0, 0, 5}, Vec4{}, Vec4{}});
  EXPECT_TRUE(std::isnan(n[0]) && std::isnan(n[1]) && std::isnan(n[2]));
  EXPECT_EQ(n[3], 0.0f);
  // A NaN is written as the canonical quiet NaN, whatever its sign and
  // payload (SPEC 7.1), MOV's too.
  const uint32_t canonical = 0x7fc00000u;
  float q;
  std::memcpy(&q, &canonical, 4);
  for (uint32_t payload : {0x7fc01234u, 0xffc00000u, 0x7f800001u}) {
    float p;
    std::memcpy(&p, &payload, 4);
    Vec4 mv = sh::eval_alu(Opcode::Mov, 0, {Vec4{p, 0, 0, 0}, Vec4{}, Vec4{}});
    EXPECT_TRUE(same_bits(mv[0], q)) << std::hex << payload;
    Vec4 sum = sh::eval_alu(Opcode::Add, 0, {Vec4{p, 0, 0, 0}, Vec4{p, 0, 0, 0}, Vec4{}});
    EXPECT_TRUE(same_bits(sum[0], q)) << std::hex << payload;
  }
  // XPD w = 0, scalar ops replicate
  EXPECT_EQ(sh::eval_alu(Opcode::Xpd, 0, {Vec4{1, 0, 0, 7}, Vec4{0, 1, 0, 7}, Vec4{}}), (Vec4{0, 0, 1, 0}));
  EXPECT_EQ(sh::eval_alu(Opcode::Rcp, 0, {Vec4{4, 2, 1, 8}, Vec4{}, Vec4{}}), (Vec4{0.25f, 0.25f, 0.25f, 0.25f}));
  // NOISE: lattice points give 0, non-finite gives NaN, bad dimension throws
  Vec4 nz = sh::eval_alu(Opcode::Noise, 3, {Vec4{3, -7, 12, 0}, Vec4{}, Vec4{}});
  for (float v : nz) EXPECT_EQ(v, 0.0f);
  EXPECT_TRUE(std::isnan(sh::eval_alu(Opcode::Noise, 2, {Vec4{kInf, 0, 0, 0}, Vec4{}, Vec4{}})[0]));
  EXPECT_THROW(sh::eval_alu(Opcode::Noise, 0, {Vec4{}, Vec4{}, Vec4{}}), sh::InternalError);
  EXPECT_THROW(sh::eval_alu(Opcode::Tex, 0, {Vec4{}, Vec4{}, Vec4{}}), sh::InternalError);
  EXPECT_THROW(sh::eval_alu(Opcode::Kil, 0, {Vec4{}, Vec4{}, Vec4{}}), sh::InternalError);
}

TEST(EvalAlu, SpecialValuesAgreeWithMachine) {
  const float specials[] = {0.0f, -0.0f, kInf, -kInf, kNaN, 1.0f, -1.0f, 0.5f, -2.5f, 3.0f};
  const char* ops[] = {"RCP o0, i0.x", "RSQ o0, i0.x", "SQRT o0, i0.x", "EX2 o0, i0.x",
                       "LG2 o0, i0.x", "SIN o0, i0.x", "COS o0, i0.x", "POW o0, i0.x, i1.x",
                       "FLR o0, i0", "FRC o0, i0", "ABS o0, i0", "CMP o0, i0, i1, i2"};
  const Opcode codes[] = {Opcode::Rcp, Opcode::Rsq, Opcode::Sqrt, Opcode::Ex2, Opcode::Lg2, Opcode::Sin,
                          Opcode::Cos, Opcode::Pow, Opcode::Flr, Opcode::Frc, Opcode::Abs, Opcode::Cmp};
  std::vector<std::array<Vec4, 3>> in;
  for (float x : specials)
    for (float y : specials) in.push_back({Vec4{x, x, x, x}, Vec4{y, y, y, y}, Vec4{7, 7, 7, 7}});
  for (size_t o = 0; o < std::size(ops); ++o) {
    SCOPED_TRACE(ops[o]);
    std::vector<Vec4> ref = machine(ops[o], in);
    for (size_t l = 0; l < in.size(); ++l) {
      Vec4 got = sh::eval_alu(codes[o], 0, in[l]);
      const float e = ref[l][0], g = got[0];
      EXPECT_TRUE((std::isnan(e) && std::isnan(g)) || same_bits(e, g))
          << "x=" << in[l][0][0] << " y=" << in[l][1][0] << ": machine " << e << " eval " << g;
    }
  }
}

// The float arithmetic (and NOISE, which both compute in float there) is
// bit-identical to the machine's Accurate mode.
TEST(EvalAlu, BitExactWithAccurateMode) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<float> dist(-300, 300);
  std::vector<std::array<Vec4, 3>> in(512);
  for (auto& l : in)
    for (auto& v : l)
      for (float& x : v) x = dist(rng);
  const struct {
    const char* code;
    Opcode op;
    uint8_t control;
  } cases[] = {{"NOISE.1D o0, i0", Opcode::Noise, 1}, {"NOISE.2D o0, i0", Opcode::Noise, 2},
               {"NOISE.3D o0, i0", Opcode::Noise, 3}, {"MAD o0, i0, i1, i2", Opcode::Mad, 0},
               {"DP4 o0, i0, i1", Opcode::Dp4, 0},    {"DPH o0, i0, i1", Opcode::Dph, 0},
               {"XPD o0, i0, i1", Opcode::Xpd, 0},    {"LRP o0, i0, i1, i2", Opcode::Lrp, 0},
               {"NRM3 o0, i0", Opcode::Nrm3, 0},      {"FRC o0, i0", Opcode::Frc, 0}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.code);
    std::vector<Vec4> ref = machine(c.code, in, smash::Precision::Accurate);
    int bad = 0;
    for (size_t l = 0; l < in.size() && bad < 5; ++l) {
      Vec4 got = sh::eval_alu(c.op, c.control, in[l]);
      for (size_t k = 0; k < 4; ++k)
        if (std::memcmp(&got[k], &ref[l][k], 4) != 0) {
          ++bad;
          ADD_FAILURE() << "lane " << l << " component " << k << ": machine " << ref[l][k] << " eval "
                        << got[k];
        }
    }
  }
}

TEST(EvalMatrix, Operations) {
  const sh::Mat4 m = {2, 0, 0, 1, 0, 3, 0, 2, 0, 0, 4, 3, 0, 0, 0, 1};
  const sh::Mat4 id = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_EQ(sh::mat_mul(m, id), m);
  EXPECT_EQ(sh::mat_mul(id, m), m);
  EXPECT_FLOAT_EQ(sh::mat_det(m), 24.0f);
  sh::Mat4 t = sh::mat_transpose(m);
  EXPECT_EQ(t[3], 0.0f);
  EXPECT_EQ(t[12], 1.0f);
  sh::Mat4 inv = sh::mat_inverse(m);
  sh::Mat4 p = sh::mat_mul(m, inv);
  for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(p[i], id[i], 1e-6) << i;
  // adj = det * inverse
  sh::Mat4 adj = sh::mat_adjoint(m);
  for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(adj[i], 24.0f * inv[i], 1e-5) << i;
  // mat_mul: row-major, P[r][c] = sum_k A[r][k] B[k][c]
  const sh::Mat4 a = {1, 2, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const sh::Mat4 b = {1, 0, 0, 0, 3, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  sh::Mat4 ab = sh::mat_mul(a, b);
  EXPECT_EQ(ab[0], 7.0f);
  EXPECT_EQ(ab[1], 2.0f);
  // Singular: SPEC 7.8, the adjoint scaled by 0: the zero matrix, as the
  // machine's host program computes it (never inf/NaN).
  const sh::Mat4 s = {1, 2, 3, 4, 2, 4, 6, 8, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_EQ(sh::mat_det(s), 0.0f);
  EXPECT_NE(sh::mat_adjoint(s), sh::Mat4{});  // the zeros are the scaling's, not the adjoint's
  for (float v : sh::mat_inverse(s)) EXPECT_EQ(v, 0.0f);
  const sh::Mat4 zero{};
  for (float v : sh::mat_inverse(zero)) EXPECT_EQ(v, 0.0f);
}

}  // namespace
