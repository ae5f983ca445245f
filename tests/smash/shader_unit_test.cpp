// Every ALU opcode, operand modifiers, write masks, tail lanes, precision
// modes, derivatives, KIL, texture lookups, NOISE and statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "formats/semantics/math.h"
#include "unit_test_util.h"

using namespace smash_test;
using smash::Precision;

namespace {

const std::string kConsts =
    ".const c0 -1.25 2.75 -0.5 3\n"
    ".const c1 1.5 0 0.25 0\n"
    ".const c2 0 1 0.5 0.25\n"
    ".const c3 4 2 0.5 8\n"
    ".const c4 3 0 4 7\n"
    ".const c5 0.1 0.5 3 0.75\n"
    ".const c6 1e-20 0 0 0\n"
    ".const c7 0 0 -2 5\n";

const Regs kIn = {{1.5f, -2.0f, 0.25f, 4.0f}, {0.5f, 3.0f, -1.0f, 2.0f}, {2.0f, 0.5f, 4.0f, -3.0f}};

struct OpCase {
  const char* name;
  const char* code;
  Vec4 expect;  // o0
};

// Hand-computed; every value is exact in binary16, so all modes agree.
const OpCase kExact[] = {
    {"MOV", "MOV o0, i0", {1.5f, -2, 0.25f, 4}},
    {"ADD", "ADD o0, i0, i1", {2, 1, -0.75f, 6}},
    {"MUL", "MUL o0, i0, i1", {0.75f, -6, -0.25f, 8}},
    {"MAD", "MAD o0, i0, i1, i2", {2.75f, -5.5f, 3.75f, 5}},
    {"DP2", "DP2 o0, i0, i1", {-5.25f, -5.25f, -5.25f, -5.25f}},
    {"DP3", "DP3 o0, i0, i1", {-5.5f, -5.5f, -5.5f, -5.5f}},
    {"DP4", "DP4 o0, i0, i1", {2.5f, 2.5f, 2.5f, 2.5f}},
    {"DPH", "DPH o0, i0, i1", {-3.5f, -3.5f, -3.5f, -3.5f}},
    {"XPD", "XPD o0, i0, i1", {1.25f, 1.625f, 5.5f, 0}},
    {"MIN", "MIN o0, i0, i1", {0.5f, -2, -1, 2}},
    {"MAX", "MAX o0, i0, i1", {1.5f, 3, 0.25f, 4}},
    {"ABS", "ABS o0, i0", {1.5f, 2, 0.25f, 4}},
    {"FLR", "FLR o0, c0", {-2, 2, -1, 3}},
    {"FRC", "FRC o0, c0", {0.75f, 0.75f, 0.5f, 0}},
    {"SLT", "SLT o0, i0, i1", {0, 1, 0, 0}},
    {"SGE", "SGE o0, i0, i1", {1, 0, 1, 1}},
    {"SEQ", "SEQ o0, i0, c1", {1, 0, 1, 0}},
    {"SNE", "SNE o0, i0, c1", {0, 1, 0, 1}},
    {"CMP", "CMP o0, i1, i0, i2", {2, 0.5f, 0.25f, -3}},
    {"LRP", "LRP o0, c2, i0, i1", {0.5f, -2, -0.375f, 2.5f}},
    {"RCP", "RCP o0, i1.w", {0.5f, 0.5f, 0.5f, 0.5f}},
    {"NRM3", "NRM3 o0, c7", {0, 0, -1, 0}},
    // modifiers, swizzles and masks
    {"neg-swizzle-abs", "ADD o0, -i0.wzyx, |i1|", {-3.5f, 2.75f, 3, 0.5f}},
    {"neg-abs", "MOV o0, -|i0.yyxw|", {-2, -2, -1.5f, -4}},
    {"mask", "MOV o0.xz, i0", {1.5f, 0, 0.25f, 0}},
    {"scalar-mask", "RCP o0.yw, i1.w", {0, 0.5f, 0, 0.5f}},
    {"swap-in-place", "MOV r0, i0\n  MOV r0.xy, r0.yx\n  MOV o0, r0", {-2, 1.5f, 0.25f, 4}},
    {"rotate-in-place", "MOV r0, i0\n  MOV r0, r0.yzwx\n  MOV o0, r0", {-2, 0.25f, 4, 1.5f}},
    {"xpd-in-place", "MOV r0, i0\n  XPD r0.xyz, r0, i1\n  MOV o0, r0", {1.25f, 1.625f, 5.5f, 4}},
    {"dp4-in-place", "MOV r0, i0\n  DP4 r0, r0, i1\n  MOV o0, r0", {2.5f, 2.5f, 2.5f, 2.5f}},
    {"add-in-place", "MOV r0, i0\n  ADD r0, r0, r0\n  MOV o0, r0", {3, -4, 0.5f, 8}},
    {"neg-in-place", "MOV r0, i0\n  MAD r0.xy, -r0.yxzw, r0.x, r0\n  MOV o0, r0", {4.5f, -4.25f, 0.25f, 4}},
};

class ExactOps : public ::testing::TestWithParam<Precision> {};

TEST_P(ExactOps, EveryOpcodeMatchesHandComputedValues) {
  for (const OpCase& c : kExact) {
    SCOPED_TRACE(c.name);
    formats::Module m = load(vertex_text(kConsts, std::string("  ") + c.code));
    smash::ShaderUnit unit(m, 0, c.name, GetParam());
    auto out = run(unit, m, {kIn, kIn, kIn});
    for (const Regs& lane : out)
      for (int k = 0; k < 4; ++k) EXPECT_EQ(lane[0][k], c.expect[k]) << "component " << k;
  }
}

TEST_P(ExactOps, ComparisonsWithNanAndInfinity) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  formats::Module m = load(vertex_text(kConsts, "  SLT o0, i0, i1\n  SNE o1, i0, i1"));
  smash::ShaderUnit unit(m, 0, "cmp", GetParam());
  auto out = run(unit, m, {{{nan, inf, -inf, 1}, {1, 1, 1, nan}, {}}});
  EXPECT_EQ(out[0][0], (Vec4{0, 0, 1, 0}));
  EXPECT_EQ(out[0][1], (Vec4{1, 1, 1, 1}));
}

INSTANTIATE_TEST_SUITE_P(AllModes, ExactOps, ::testing::ValuesIn(kAllModes),
                         [](const auto& p) { return std::string(smash::precision_name(p.param)); });

struct TransCase {
  const char* code;
  double expect;  // hand-computed / libm
};

TEST(Transcendentals, ReferenceAccurateFastHalfAgreeWithinTolerance) {
  const TransCase cases[] = {
      {"RSQ o0, c3.x", 0.5},       {"SQRT o0, c3.x", 2.0},      {"EX2 o0, c4.x", 8.0},
      {"LG2 o0, c3.w", 3.0},       {"POW o0, c3.y, c4.x", 8.0}, {"SIN o0, c5.y", std::sin(0.5)},
      {"COS o0, c5.y", std::cos(0.5)}, {"RCP o0, c4.x", 1.0 / 3.0}, {"SIN o0, c5.z", std::sin(3.0)},
      {"COS o0, c5.z", std::cos(3.0)}, {"EX2 o0, c5.w", std::exp2(0.75)},
      {"LG2 o0, c5.x", std::log2(double(0.1f))}, {"POW o0, c5.w, c5.x", std::pow(0.75, double(0.1f))},
  };
  for (const TransCase& c : cases) {
    SCOPED_TRACE(c.code);
    formats::Module m = load(vertex_text(kConsts, std::string("  ") + c.code));
    for (Precision p : kAllModes) {
      SCOPED_TRACE(std::string(smash::precision_name(p)));
      smash::ShaderUnit unit(m, 0, "t", p);
      auto out = run(unit, m, {kIn});
      double tol = p == Precision::Reference ? 1e-7
                   : p == Precision::Accurate ? 1e-6
                   : p == Precision::Half     ? 2e-3
                                              : 1e-2;
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(out[0][0][k], c.expect, tol * std::max(1.0, std::fabs(c.expect)));
    }
  }
}

TEST(Transcendentals, Nrm3WithinTolerance) {
  formats::Module m = load(vertex_text(kConsts, "  NRM3 o0, c4"));
  for (Precision p : kAllModes) {
    smash::ShaderUnit unit(m, 0, "nrm", p);
    Vec4 o = run(unit, m, {kIn})[0][0];
    double tol = p == Precision::Reference ? 1e-7 : p == Precision::Fast ? 1e-2 : 1e-3;
    EXPECT_NEAR(o[0], 0.6, tol);
    EXPECT_EQ(o[1], 0.0f);
    EXPECT_NEAR(o[2], 0.8, tol);
    EXPECT_EQ(o[3], 0.0f);
    if (p == Precision::Reference) {
      EXPECT_EQ(o[0], 0.6f);
    }
  }
}

TEST(Precision, HalfRoundsWrittenValuesFastKeepsDenormals) {
  formats::Module m = load(vertex_text(kConsts, "  MOV o0.x, c5.x\n  MUL o0.y, c6.x, c6.x\n  ADD o0.z, c5.x, c5.x"));
  auto get = [&](Precision p) {
    smash::ShaderUnit unit(m, 0, "p", p);
    return run(unit, m, {kIn})[0][0];
  };
  Vec4 ref = get(Precision::Reference), acc = get(Precision::Accurate), fast = get(Precision::Fast),
       half = get(Precision::Half);
  EXPECT_EQ(acc[0], 0.1f);
  EXPECT_EQ(ref[0], 0.1f);
  EXPECT_EQ(half[0], formats::math::round_to_half(0.1f));
  EXPECT_NE(half[0], 0.1f);
  EXPECT_EQ(acc[1], 1e-20f * 1e-20f);  // a float denormal
  EXPECT_NE(acc[1], 0.0f);
  EXPECT_EQ(ref[1], static_cast<float>(double(1e-20f) * double(1e-20f)));
  EXPECT_EQ(fast[1], acc[1]);  // fast keeps subnormals (SPEC 7.1)
  EXPECT_EQ(half[1], 0.0f);  // below the smallest half subnormal
  EXPECT_EQ(acc[2], 0.1f + 0.1f);
  EXPECT_EQ(half[2], formats::math::round_to_half(0.1f + 0.1f));
}

// Fast loads and stores as accurate does: a subnormal input is copied as
// it is, sign and all (SPEC 7.1).
TEST(Precision, FastLoadsSubnormalsAsTheyAre) {
  for (float x : {0.0f, -0.0f, 1e-40f, -1e-40f, 1.17549435e-38f, 1.0f, -3.5f}) {
    formats::Module m = load(vertex_text(kConsts, "  MOV o0, i0"));
    smash::ShaderUnit unit(m, 0, "f", Precision::Fast);
    float got = run(unit, m, {{{x, 0, 0, 0}, {}, {}}})[0][0][0];
    EXPECT_EQ(std::bit_cast<uint32_t>(got), std::bit_cast<uint32_t>(x));
  }
}

TEST(Batches, TailLanesAndSizesThatAreNotMultiplesOfTheWidth) {
  formats::Module m = load(vertex_text(kConsts, "  MAD o0, i0, i1, c3\n  ADD r0.x, i0.x, c3.y\n  MOV o1.yw, r0.x"));
  for (Precision p : kAllModes)
    for (uint32_t n : {1u, 3u, 63u, 64u, 65u, 130u, 200u}) {
      SCOPED_TRACE(n);
      smash::ShaderUnit unit(m, 0, "tail", p);
      std::vector<Regs> lanes(n);
      for (uint32_t l = 0; l < n; ++l)
        lanes[l] = {{float(l), float(l) * 0.5f, -float(l), 1}, {2, 1, 0.5f, float(l % 7)}, {}};
      auto out = run(unit, m, lanes, nullptr, nullptr, {}, nullptr, 9.0f);
      for (uint32_t l = 0; l < n; ++l) {
        float x = float(l);
        ASSERT_EQ(out[l][0], (Vec4{x * 2 + 4, x * 0.5f + 2, -x * 0.5f + 0.5f, float(l % 7) + 8})) << l;
        ASSERT_EQ(out[l][1], (Vec4{0, x + 2, 0, x + 2})) << l;  // unwritten components are 0
      }
    }
}

TEST(Batches, StatisticsOnRequest) {
  formats::Module m = load(vertex_text(kConsts, "  ADD o0, i0, i1\n  MOV o1, i0"));
  smash::ShaderUnit unit(m, 0, "stats", Precision::Accurate);
  smash::Stats st;
  // One full chunk and a partial one.
  const uint32_t lanes = smash::kBatchWidth + 6;
  run(unit, m, std::vector<Regs>(lanes, kIn), nullptr, &st);
  EXPECT_EQ(st.batches, 2u);
  EXPECT_EQ(st.lanes, lanes);
  EXPECT_EQ(st.instructions, 4u);
  EXPECT_EQ(st.lane_instructions, 2u * lanes);
  EXPECT_EQ(st.lanes_killed, 0u);
}

TEST(Batches, ShapeMismatchIsRefused) {
  formats::Module m = load(vertex_text(kConsts, "  MOV o0, i0"));
  smash::ShaderUnit unit(m, 0, "shape", Precision::Accurate);
  smash::Batch b(4, 2, 3);
  EXPECT_THROW(unit.run(b, m.constants), std::invalid_argument);
  EXPECT_THROW(smash::ShaderUnit(m, 1, "nolevel", Precision::Accurate), std::invalid_argument);
}

// ---- fragment quads ----

std::vector<Regs> quad_lanes(const std::vector<Vec4>& a, const std::vector<Vec4>& b = {}) {
  std::vector<Regs> lanes(a.size());
  for (size_t l = 0; l < a.size(); ++l) lanes[l] = {a[l], b.empty() ? Vec4{} : b[l], {}, {}};
  return lanes;
}

TEST(Quads, DdxDdyWithinEachQuad) {
  formats::Module m = load(fragment_text(kConsts, "  DDX o0.xy, i0\n  DDY o0.zw, i0.zzxy"));
  for (Precision p : kAllModes) {
    smash::ShaderUnit unit(m, 1, "deriv", p);
    std::vector<Vec4> a = {{1, 0, 0, 0}, {4, 1, 0, 0}, {10, 2, 0, 0}, {20, 5, 0, 0},
                           {0, 0, 0, 0}, {0, 0, 0, 0}, {-1, 3, 0, 0}, {1, 3, 0, 0}};
    auto out = run(unit, m, quad_lanes(a));
    const Vec4 expect[8] = {{3, 1, 9, 2},   {3, 1, 16, 4},  {10, 3, 9, 2},  {10, 3, 16, 4},
                            {0, 0, -1, 3},  {0, 0, 1, 3},   {2, 0, -1, 3},  {2, 0, 1, 3}};
    for (int l = 0; l < 8; ++l) EXPECT_EQ(out[size_t(l)][0], expect[l]) << l;
  }
}

// A batch whose count is not a multiple of 4 ends in a partial quad: its
// missing lanes never execute and read as zeros (Batch::live), not as what
// an earlier run of the same unit left in the temporaries.
TEST(Quads, APartialLastQuadReadsZerosNotAnEarlierRun) {
  formats::Module m = load(fragment_text("", "  ADD r0, i0, i0\n  DDY o0, r0\n  DDX o1, r0.x"));
  for (Precision p : kAllModes) {
    smash::ShaderUnit unit(m, 1, "partial", p);
    std::vector<Vec4> full(8), part(6);
    for (size_t l = 0; l < full.size(); ++l) full[l] = {float(100 + l), 0, 0, 0};
    for (size_t l = 0; l < part.size(); ++l) part[l] = {float(l + 1), 0, 0, 0};
    run(unit, m, quad_lanes(full));  // leaves r0 = 200.. in every lane
    auto out = run(unit, m, quad_lanes(part));
    // Lanes 4 and 5 are the top row of quad 1; its bottom row is missing.
    EXPECT_EQ(out[4][0][0], 0.0f - 10.0f) << "DDY of lane 4 in " << smash::precision_name(p);
    EXPECT_EQ(out[5][0][0], 0.0f - 12.0f) << "DDY of lane 5 in " << smash::precision_name(p);
    EXPECT_EQ(out[4][1][0], 12.0f - 10.0f);
    EXPECT_EQ(out[0][0][0], 6.0f - 2.0f);  // a whole quad is unaffected
  }
}

TEST(Quads, KilWithHelpersAndDerivativesFromKilledLanes) {
  formats::Module m = load(fragment_text(kConsts, "  KIL i0\n  DDX r0, i1\n  MOV o0, r0\n  MOV o1.x, c4.x"));
  smash::ShaderUnit unit(m, 1, "kil", Precision::Accurate);
  std::vector<Vec4> a = {{-1, 1, 1, 1}, {1, -1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, -0.5f},
                         {1, 1, 1, 1},  {1, 1, 1, 1},  {1, 1, 1, 1}, {0, 0, 0, 0}};
  std::vector<Vec4> b = {{1, 0, 0, 0}, {4, 0, 0, 0}, {10, 0, 0, 0}, {20, 0, 0, 0},
                         {1, 0, 0, 0}, {2, 0, 0, 0}, {3, 0, 0, 0},  {5, 0, 0, 0}};
  std::vector<uint8_t> live = {1, 0, 1, 1, 1, 1, 1, 1};
  std::vector<uint8_t> killed;
  smash::Stats st;
  auto out = run(unit, m, quad_lanes(a, b), nullptr, &st, live, &killed, 7.0f);
  EXPECT_EQ(killed, (std::vector<uint8_t>{1, 0, 0, 1, 0, 0, 0, 0}));
  EXPECT_EQ(st.lanes_killed, 2u);
  for (int l : {0, 1, 3}) EXPECT_EQ(out[size_t(l)][0], (Vec4{7, 7, 7, 7})) << l;  // never written
  EXPECT_EQ(out[2][0], (Vec4{10, 0, 0, 0}));  // from killed lane 3
  EXPECT_EQ(out[2][1][0], 3.0f);
  EXPECT_EQ(out[4][0], (Vec4{1, 0, 0, 0}));
  EXPECT_EQ(out[7][0], (Vec4{2, 0, 0, 0}));
}

TEST(Quads, KilInsideIfKillsOnlyTheBranchLanes) {
  formats::Module m = load(fragment_text(kConsts, "  IF i1.x\n    KIL i0\n  ENDIF\n  MOV o0, i0"));
  smash::ShaderUnit unit(m, 1, "kilif", Precision::Reference);
  std::vector<Vec4> a = {{-1, 0, 0, 0}, {-1, 0, 0, 0}, {1, 0, 0, 0}, {-1, 0, 0, 0}};
  std::vector<Vec4> b = {{1, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  std::vector<uint8_t> killed;
  run(unit, m, quad_lanes(a, b), nullptr, nullptr, {}, &killed);
  EXPECT_EQ(killed, (std::vector<uint8_t>{1, 0, 0, 1}));
}

// ---- textures ----

const std::string kTextures = ".texture \"ramp\" 1D 4 t0\n.texture \"image\" 2D 4 t1\n.texture \"vol\" 3D 4 t2\n";

TEST(Textures, TexPassesCoordinatesAndQuadDerivatives) {
  formats::Module m = load(fragment_text(kConsts, "  TEX.2D o0, i0, t1", 4, kTextures));
  for (Precision p : kAllModes) {
    smash::ShaderUnit unit(m, 1, "tex", p);
    EXPECT_TRUE(unit.uses_textures());
    EchoTexture tex;
    smash::Stats st;
    std::vector<Vec4> a = {{0, 0, 0, 1}, {0.25f, 0, 0, 1}, {0, 0.5f, 0, 1}, {0.25f, 0.5f, 0, 1}};
    auto out = run(unit, m, quad_lanes(a), &tex, &st);
    ASSERT_EQ(tex.calls.size(), 1u);
    const auto& c = tex.calls[0];
    EXPECT_EQ(c.unit, 1u);
    EXPECT_EQ(c.target, formats::TextureTarget::Tex2D);
    ASSERT_TRUE(c.has_derivatives);
    EXPECT_FALSE(c.explicit_derivatives);
    EXPECT_FALSE(c.has_bias);
    EXPECT_EQ(c.precision, p);  // the mode chooses the LOD rule (SPEC 7.6)
    for (int l = 0; l < 4; ++l) {
      EXPECT_EQ(c.ddx[0][size_t(l)], 0.25f);
      EXPECT_EQ(c.ddx[1][size_t(l)], 0.0f);
      EXPECT_EQ(c.ddy[0][size_t(l)], 0.0f);
      EXPECT_EQ(c.ddy[1][size_t(l)], 0.5f);
      EXPECT_EQ(c.active[size_t(l)], 1u);
      EXPECT_EQ(out[size_t(l)][0], (Vec4{a[size_t(l)][0] + 10, a[size_t(l)][1] + 10, 10, 11}));
    }
    EXPECT_EQ(c.active[4], 0u);  // tail lanes are inactive
    EXPECT_EQ(st.texture_lookups, 4u);
  }
}

TEST(Textures, TxpDividesByTheComponentAfterTheCoordinate) {
  formats::Module m =
      load(fragment_text(kConsts, "  TXP.2D o0, i0, t1\n  TXP.1D r0, i0.xwzy, t0\n  TXP.3D r1, i0, t2\n"
                                  "  ADD o0.zw, r0.xxxy, r1.xxxz",
                         4, kTextures));
  smash::ShaderUnit unit(m, 1, "txp", Precision::Accurate);
  EchoTexture tex;
  std::vector<Vec4> a = {{2, 4, 2, 8}, {3, 4, 2, 8}, {2, 5, 2, 8}, {2, 4, 4, 8}};
  auto out = run(unit, m, quad_lanes(a), &tex);
  ASSERT_EQ(tex.calls.size(), 3u);
  // 2D: x/z, y/z; z and w as given
  EXPECT_EQ(tex.calls[0].coord[0][0], 1.0f);
  EXPECT_EQ(tex.calls[0].coord[1][0], 2.0f);
  EXPECT_EQ(tex.calls[0].coord[2][0], 2.0f);
  EXPECT_EQ(tex.calls[0].ddx[0][0], 0.5f);   // (3/2 - 2/2)
  EXPECT_EQ(tex.calls[0].ddy[1][0], 0.5f);   // (5/2 - 4/2)
  EXPECT_EQ(tex.calls[0].ddy[0][1], -1.0f);  // column 1: lane 3 (2/4) - lane 1 (3/2)
  // 1D on xwzy: x / w(=8)
  EXPECT_EQ(tex.calls[1].coord[0][0], 0.25f);
  // 3D: xyz / w
  EXPECT_EQ(tex.calls[2].coord[0][0], 0.25f);
  EXPECT_EQ(tex.calls[2].coord[1][0], 0.5f);
  EXPECT_EQ(tex.calls[2].coord[2][0], 0.25f);
  EXPECT_EQ(out[0][0][0], 11.0f);
  EXPECT_EQ(out[0][0][2], 0.25f + 0.25f + 20.0f);
}

TEST(Textures, TxbBiasAndTxdExplicitDerivativesAndVertexLevel) {
  formats::Module m = load(fragment_text(kConsts, "  TXB.2D r0, i0, c5.y, t1\n  TXD.3D o0, i0, i1, c4, t2", 4,
                                         kTextures));
  smash::ShaderUnit unit(m, 1, "txbd", Precision::Reference);
  EchoTexture tex;
  std::vector<Vec4> a(4, Vec4{0.5f, 0.25f, 0.125f, 1});
  std::vector<Vec4> b(4, Vec4{1, 2, 3, 4});
  auto out = run(unit, m, quad_lanes(a, b), &tex);
  ASSERT_EQ(tex.calls.size(), 2u);
  EXPECT_TRUE(tex.calls[0].has_bias);
  EXPECT_EQ(tex.calls[0].bias[2], 0.5f);
  EXPECT_TRUE(tex.calls[0].has_derivatives);
  EXPECT_TRUE(tex.calls[1].explicit_derivatives);
  EXPECT_EQ(tex.calls[1].ddx[2][0], 3.0f);
  EXPECT_EQ(tex.calls[1].ddy[2][0], 4.0f);
  EXPECT_EQ(tex.calls[1].target, formats::TextureTarget::Tex3D);
  EXPECT_EQ(out[1][0], (Vec4{20.5f, 20.25f, 20.125f, 21}));

  formats::Module v = load(vertex_text(kConsts, "  TEX.2D o0, i0, t1", 4, kTextures));
  smash::ShaderUnit vunit(v, 0, "vtex", Precision::Accurate);
  EchoTexture vtex;
  run(vunit, v, {kIn}, &vtex);
  ASSERT_EQ(vtex.calls.size(), 1u);
  EXPECT_FALSE(vtex.calls[0].has_derivatives);
  smash::Batch batch(1, 3, 3);
  EXPECT_THROW(vunit.run(batch, v.constants, nullptr), smash::MachineError);
}

// ---- noise ----

TEST(Noise, OctavesScaleTheCoordinate) {
  formats::Module m = load(vertex_text(kConsts, "  NOISE.2D o0, i0\n  NOISE.1D o1.xz, i1"));
  const Vec4 p0 = {0.3f, 0.7f, 0.2f, 0}, p1 = {1.37f, 5, 5, 5}, p2 = {1, 2, -3, 0};
  for (Precision prec : kAllModes) {
    smash::ShaderUnit unit(m, 0, "noise", prec);
    auto out = run(unit, m, {{p0, p1, p2}})[0];
    for (int c = 0; c < 4; ++c) {
      float s = float(1 << c);
      double expect2, expect1;
      if (prec == Precision::Reference) {
        expect2 = formats::math::perlin_noise(double(s) * p0[0], double(s) * p0[1], 0.0);
        expect1 = formats::math::perlin_noise(double(s) * p1[0], 0.0, 0.0);
      } else {
        expect2 = formats::math::perlin_noise(s * p0[0], s * p0[1], 0.0f);
        expect1 = formats::math::perlin_noise(s * p1[0], 0.0f, 0.0f);
      }
      double tol = prec == Precision::Half ? 2e-3 : 1e-7;
      EXPECT_NEAR(out[0][size_t(c)], expect2, tol) << c;
      if (c == 0 || c == 2) {
        EXPECT_NEAR(out[1][size_t(c)], expect1, tol) << c;
      }
    }
    EXPECT_EQ(out[1][1], 0.0f);
  }
  formats::Module z = load(vertex_text(kConsts, "  NOISE.3D o0, i2"));
  smash::ShaderUnit unit(z, 0, "lattice", Precision::Accurate);
  EXPECT_EQ(run(unit, z, {{p0, p1, p2}})[0][0], (Vec4{0, 0, 0, 0}));
}

}  // namespace
