// Lowering for targets without NOISE or branching, run on libsmash against
// the same programs compiled for a target that has them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "ir_builder.h"
#include "machine_runner.h"
#include "sh/backend.h"
#include "formats/text.h"
#include "sh/error.h"

namespace {

using namespace sh_test;
using formats::Semantic;

// SH_BACKEND_DUMP=1 prints the artifacts the tests compare.
void dump(const formats::Module& m) {
  if (std::getenv("SH_BACKEND_DUMP")) std::printf("%s\n", formats::disassemble(m).c_str());
}

sh::CompileOptions no_opt() {
  sh::CompileOptions o;
  o.optimize = false;
  return o;
}

sh::Target target_with(bool noise, bool branching) {
  sh::Target t = sh::default_target();
  t.name = std::string("test-") + (noise ? "noise" : "nonoise") + (branching ? "-branch" : "-nobranch");
  for (auto& l : t.levels) {
    l.noise = noise;
    l.branching = branching;
  }
  return t;
}

bool has_opcode(const formats::Module& m, Opcode op) {
  for (const auto& l : m.levels)
    for (const auto& i : l.program.code)
      if (i.op == op) return true;
  return false;
}

struct Vertex {
  ProgramBuilder b{0, "lowered", 200};
  ValueId a = b.input("a", 4);
  ValueId in_b = b.input("b", 4);
  ValueId r = b.output("r", 4);
  ValueId pd = b.output("pd", 4, Semantic::Point);
  ModuleIR module() {
    ModuleIR m;
    m.name = "lowered";
    m.levels.push_back(b.p);
    return m;
  }
};

std::vector<Regs> random_lanes(uint32_t n, float lo, float hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<Regs> lanes(n, Regs(2));
  for (auto& l : lanes)
    for (auto& r : l)
      for (auto& c : r) c = d(rng);
  return lanes;
}

class NoiseLowering : public ::testing::TestWithParam<int> {};

TEST_P(NoiseLowering, MatchesTheMachinesNoise) {
  const int dim = GetParam();
  Vertex v;
  v.b.op(Opcode::Noise, v.r, "xyzw", {o(v.a)}, 201, uint8_t(dim));
  v.b.op(Opcode::Noise, v.pd, "yw", {o(v.in_b, "zyxw")}, 202, uint8_t(dim));
  sh::Artifact native = sh::compile_module(v.module(), target_with(true, true), no_opt());
  sh::Artifact lowered = sh::compile_module(v.module(), target_with(false, true), no_opt());
  if (dim == 3) dump(lowered.module);
  std::printf("noise %dD lowered: %zu instructions, %u temps, %zu constants\n", dim,
              lowered.module.levels[0].program.code.size(), lowered.module.levels[0].program.temp_count,
              lowered.module.constants.size());
  EXPECT_TRUE(has_opcode(native.module, Opcode::Noise));
  EXPECT_FALSE(has_opcode(lowered.module, Opcode::Noise));
  EXPECT_TRUE(native.generated_textures.empty());
  ASSERT_EQ(lowered.generated_textures.size(), 1u);
  const sh::GeneratedTexture& g = lowered.generated_textures[0];
  EXPECT_EQ(g.name, "sh_noise_hash");
  EXPECT_EQ(g.width, 512u);
  EXPECT_EQ(g.channels, 1u);
  EXPECT_FLOAT_EQ(g.texels[0] * 255, 151.0f);
  EXPECT_NE(lowered.manifest.dump().find("sh_noise_hash"), std::string::npos);
  ASSERT_EQ(lowered.module.textures.size(), 1u);
  EXPECT_EQ(lowered.module.textures[0].target, formats::TextureTarget::Tex1D);

  std::vector<Regs> lanes = random_lanes(512, -40, 40, 7u + uint32_t(dim));
  auto big = random_lanes(64, -3000, 3000, 99);
  lanes.insert(lanes.end(), big.begin(), big.end());
  lanes.push_back({{0, 0, 0, 0}, {1, 2, 3, 0}});  // lattice points: 0
  for (smash::Precision prec : {smash::Precision::Accurate, smash::Precision::Reference}) {
    for (smash::Filter f : {smash::Filter::Linear, smash::Filter::Nearest}) {
      smash::TextureBindings tb;
      smash::Sampler s;
      s.mag = s.min = f;
      bind_generated(lowered, tb, s);
      auto want = run_level(native, 0, lanes, nullptr, prec);
      auto got = run_level(lowered, 0, lanes, &tb, prec);
      double max_diff = 0;
      for (size_t l = 0; l < lanes.size(); ++l)
        for (int reg = 0; reg < 2; ++reg)
          for (int c = 0; c < 4; ++c) {
            double d = std::fabs(double(want[l][size_t(reg)][size_t(c)]) - got[l][size_t(reg)][size_t(c)]);
            max_diff = std::max(max_diff, d);
            ASSERT_LE(d, 1e-4) << "lane " << l << " reg " << reg << " comp " << c << " want "
                               << want[l][size_t(reg)][size_t(c)] << " got " << got[l][size_t(reg)][size_t(c)];
          }
      std::printf("noise %dD %s %s filtering: max |native - lowered| = %.3g over %zu lanes x 6 values\n", dim,
                  prec == smash::Precision::Accurate ? "accurate" : "reference",
                  f == smash::Filter::Linear ? "linear" : "nearest", max_diff, lanes.size());
    }
  }
  // Noise is not trivially zero here.
  auto want = run_level(native, 0, lanes);
  double sum = 0;
  for (const auto& l : want) sum += std::fabs(l[0][0]) + std::fabs(l[0][3]);
  EXPECT_GT(sum / double(want.size()), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Dimensions, NoiseLowering, ::testing::Values(1, 2, 3));

TEST(NoiseLoweringErrors, HashTableNeedsATextureUnit) {
  Vertex v;
  v.b.op(Opcode::Noise, v.r, "x", {o(v.a)}, 210, 2);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 211);
  sh::Target t = target_with(false, true);
  t.levels[0].texture_units = 0;
  try {
    sh::compile_module(v.module(), t, no_opt());
    FAIL();
  } catch (const sh::DefinitionError& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("sh_noise_hash"), std::string::npos) << w;
    EXPECT_NE(w.find("texture units"), std::string::npos) << w;
  }
}

// A vertex program with nested IF/ELSE writing temps, partial masks and an
// output only inside a branch.
ModuleIR nested_if_module() {
  Vertex v;
  auto& b = v.b;
  ValueId t = b.def(Opcode::Mov, 4, {o(v.a)}, 220, "t");
  ValueId c1 = b.def(Opcode::Slt, 1, {o(v.a, "x"), o(b.lit(0.5f))}, 221);
  b.begin_if(o(c1, "x"), 222);
  {
    b.op(Opcode::Mul, t, "xyzw", {o(t), o(b.lit(2))}, 223);
    b.op(Opcode::Mov, v.r, "x", {o(v.in_b, "x")}, 224);
    ValueId c2 = b.def(Opcode::Slt, 1, {o(b.lit(0)), o(v.in_b, "y")}, 225);
    b.begin_if(o(c2, "x"), 226);
    {
      b.op(Opcode::Add, t, "y", {o(t), o(b.lit(10))}, 227);
      ValueId u = b.def(Opcode::Add, 4, {o(t), o(v.in_b)}, 228, "u");  // local to this branch
      b.op(Opcode::Mov, v.r, "zw", {o(u, "xxxy")}, 229);
    }
    b.begin_else();
    b.op(Opcode::Mov, t, "z", {o(b.lit(-1))}, 230);
    b.end_if();
  }
  b.begin_else();
  {
    b.op(Opcode::Add, t, "xyzw", {o(t), o(v.in_b)}, 231);
    b.begin_if(o(v.in_b, "w"), 232);  // raw value: true where != 0
    b.op(Opcode::Mov, t, "w", {o(b.lit(7))}, 233);
    b.end_if();
  }
  b.end_if();
  b.op(Opcode::Add, v.r, "y", {o(t, "x"), o(t, "y")}, 234);
  b.op(Opcode::Mov, v.pd, "xyzw", {o(t)}, 235);
  return v.module();
}

TEST(IfLowering, SelectsGiveTheSameOutputsAsBranches) {
  sh::Artifact branch = sh::compile_module(nested_if_module(), target_with(true, true), no_opt());
  sh::Artifact flat = sh::compile_module(nested_if_module(), target_with(true, false), no_opt());
  dump(flat.module);
  EXPECT_TRUE(has_opcode(branch.module, Opcode::If));
  EXPECT_FALSE(has_opcode(flat.module, Opcode::If));
  EXPECT_FALSE(has_opcode(flat.module, Opcode::Else));
  std::vector<Regs> lanes = random_lanes(256, -2, 2, 5);
  for (size_t l = 0; l < lanes.size(); l += 4) lanes[l][1][3] = 0;  // the raw condition false too
  auto want = run_level(branch, 0, lanes);
  auto got = run_level(flat, 0, lanes);
  int taken[4] = {0, 0, 0, 0};
  for (size_t l = 0; l < lanes.size(); ++l) {
    EXPECT_EQ(want[l], got[l]) << "lane " << l;
    taken[(lanes[l][0][0] < 0.5f ? 2 : 0) + (lanes[l][1][1] > 0 ? 1 : 0)]++;
  }
  for (int k : taken) EXPECT_GT(k, 0);  // every path ran
}

TEST(IfLowering, LoopWithoutBranchingIsAClearError) {
  Vertex v;
  ValueId i = v.b.temp(1, "i", 240);
  v.b.op(Opcode::Mov, i, "x", {o(v.b.lit(0))}, 240);
  v.b.begin_loop(241);
  v.b.op(Opcode::Add, i, "x", {o(i), o(v.b.lit(1))}, 242);
  ValueId done = v.b.def(Opcode::Sge, 1, {o(i, "x"), o(v.a, "x")}, 243);
  v.b.brk(o(done, "x"), 244);
  v.b.end_loop();
  v.b.op(Opcode::Mov, v.r, "xyzw", {o(i, "x")}, 245);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 246);
  try {
    sh::compile_module(v.module(), target_with(true, false), no_opt());
    FAIL();
  } catch (const sh::DefinitionError& e) {
    std::string w = e.what();
    EXPECT_EQ(e.where().line, 241u);
    EXPECT_NE(w.find(std::string(kFile) + ":241"), std::string::npos) << w;
    EXPECT_NE(w.find("'lowered'"), std::string::npos) << w;
    EXPECT_NE(w.find("no branching"), std::string::npos) << w;
    EXPECT_NE(w.find("trip count"), std::string::npos) << w;
    EXPECT_NE(w.find("Unroll"), std::string::npos) << w;
  }
}

// Fragment-level KIL inside an IF, with and without branching.
ModuleIR kill_module() {
  ModuleIR m;
  m.name = "killer";
  ProgramBuilder v(0, "killer_vs", 300);
  ValueId a = v.input("a", 4);
  ValueId ao = v.output("a", 4);
  ValueId pd = v.output("pd", 4, Semantic::Point);
  v.op(Opcode::Mov, ao, "xyzw", {o(a)}, 301);
  v.op(Opcode::Mov, pd, "xyzw", {o(a)}, 302);
  m.levels.push_back(v.p);
  ProgramBuilder f(1, "killer_fs", 310);
  ValueId fa = f.input("a", 4);
  ValueId depth = f.input("depth", 1);
  ValueId xy = f.input("xy", 2);
  ValueId color = f.output("color", 4, Semantic::Color);
  ValueId depth_o = f.output("depth", 1);
  ValueId xy_o = f.output("xy", 2);
  ValueId c = f.def(Opcode::Slt, 1, {o(f.lit(0)), o(fa, "x")}, 311);
  f.begin_if(o(c, "x"), 312);
  f.op(Opcode::Kil, 0, "xyzw", {o(fa, "yyyy")}, 313);
  f.end_if();
  f.op(Opcode::Mov, color, "xyzw", {o(fa)}, 314);
  f.op(Opcode::Mov, depth_o, "x", {o(depth)}, 315);
  f.op(Opcode::Mov, xy_o, "xy", {o(xy)}, 316);
  m.levels.push_back(f.p);
  return m;
}

TEST(IfLowering, KillInsideAnIf) {
  sh::Artifact branch = sh::compile_module(kill_module(), target_with(true, true), no_opt());
  sh::Artifact flat = sh::compile_module(kill_module(), target_with(true, false), no_opt());
  EXPECT_FALSE(has_opcode(flat.module, Opcode::If));
  std::vector<Regs> lanes;
  for (float x : {-1.0f, 1.0f})
    for (float y : {-1.0f, 1.0f}) lanes.push_back({{x, y, 0, 0}, {0.5f, 0, 0, 0}, {0, 0, 0, 0}});
  std::vector<uint8_t> k1, k2;
  run_level(branch, 1, lanes, nullptr, smash::Precision::Accurate, &k1);
  run_level(flat, 1, lanes, nullptr, smash::Precision::Accurate, &k2);
  EXPECT_EQ(k1, k2);
  EXPECT_EQ(k1, (std::vector<uint8_t>{0, 0, 1, 0}));  // only x > 0 and y < 0
  sh::Target nokill = sh::default_target();
  nokill.levels[1].kill = false;
  try {
    sh::compile_module(kill_module(), nokill, no_opt());
    FAIL();
  } catch (const sh::DefinitionError& e) {
    EXPECT_EQ(e.where().line, 313u);
    EXPECT_NE(std::string(e.what()).find("killer_fs"), std::string::npos);
  }
}

}  // namespace
