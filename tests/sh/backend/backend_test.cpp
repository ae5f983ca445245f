// The backend end to end: modules built by hand, compiled, run on libsmash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ir_builder.h"
#include "machine_runner.h"
#include "sh/backend.h"
#include "formats/text.h"
#include "sh/error.h"

namespace {

using namespace sh_test;

// SH_BACKEND_DUMP=1 prints the artifacts and messages the tests look at.
void dump(const std::string& what) {
  if (std::getenv("SH_BACKEND_DUMP")) std::printf("%s\n", what.c_str());
}
using formats::Semantic;
using formats::Storage;

sh::CompileOptions no_opt() {
  sh::CompileOptions o;
  o.optimize = false;  // the backend alone, whatever the passes do
  return o;
}

sh::Target target_with(unsigned temps, bool noise = true, bool branching = true) {
  sh::Target t = sh::default_target();
  for (auto& l : t.levels) {
    l.temps = temps;
    l.noise = noise;
    l.branching = branching;
  }
  return t;
}

// A vertex + fragment module: attributes "unused_attr", "mvp" (matrix),
// "tint", "scale2" (hidden: tint * 2) and "unused_hidden" (hidden, from
// unused_attr); textures "unused_tex" and "albedo".
ModuleIR triangle_module() {
  ModuleIR m;
  m.name = "tri";
  m.attributes.push_back(tuple_attr("unused_attr", 4, {9, 9, 9, 9}));
  AttributeInfo mvp;
  mvp.name = "mvp";
  mvp.kind = formats::AttributeKind::Matrix;
  mvp.components = 4;
  mvp.value = {2, 0, 0, 1, 0, 3, 0, 0, 0, 0, 1, 0, 0, 0, 0.5f, 1};
  m.attributes.push_back(mvp);
  m.attributes.push_back(tuple_attr("tint", 3, {0.5f, 0.25f, 1, 0}, Semantic::Color));
  AttributeInfo scale2 = tuple_attr("scale2", 3, {0, 0, 0, 0});
  scale2.hidden = true;
  m.attributes.push_back(scale2);
  AttributeInfo unused_hidden = tuple_attr("unused_hidden", 4, {0, 0, 0, 0});
  unused_hidden.hidden = true;
  m.attributes.push_back(unused_hidden);
  TextureInfo t0;
  t0.name = "unused_tex";
  m.textures.push_back(t0);
  TextureInfo t1;
  t1.name = "albedo";
  t1.channels = 3;
  m.textures.push_back(t1);

  {
    ProgramBuilder h(kHostLevel, "tri");
    h.op(Opcode::Mul, h.uniform(3, 0, 3), "xyz", {o(h.uniform(2, 0, 3)), o(h.lit(2))}, 5);
    h.op(Opcode::Mul, h.uniform(4), "xyzw", {o(h.uniform(0)), o(h.lit(3))}, 6);
    m.host = h.p;
  }
  {
    ProgramBuilder v(0, "tri_vs", 10);
    ValueId pos = v.input("pos", 3, Semantic::Point);
    ValueId col = v.input("col", 3, Semantic::Color);
    ValueId col_out = v.output("col", 3, Semantic::Color);
    ValueId pos_out = v.output("pd", 4, Semantic::Point);
    ValueId p4 = v.temp(4, "p4", 11);
    v.op(Opcode::Mov, p4, "xyz", {o(pos)}, 11);
    v.op(Opcode::Mov, p4, "w", {o(v.lit(1))}, 12);
    for (uint8_t r = 0; r < 4; ++r)
      v.op(Opcode::Dp4, pos_out, r == 0 ? "x" : r == 1 ? "y" : r == 2 ? "z" : "w", {o(v.uniform(1, r)), o(p4)}, 13);
    v.op(Opcode::Mul, col_out, "xyz", {o(col), o(v.uniform(3, 0, 3))}, 14);
    m.levels.push_back(v.p);
  }
  {
    ProgramBuilder f(1, "tri_fs", 20);
    ValueId col = f.input("col", 3, Semantic::Color);
    ValueId depth = f.input("depth", 1);
    ValueId xy = f.input("xy", 2, Semantic::Param, Storage::U16, false);
    ValueId color = f.output("color", 3, Semantic::Color);
    ValueId depth_out = f.output("depth", 1);
    ValueId xy_out = f.output("xy", 2, Semantic::Param, Storage::U16, false);
    ValueId t = f.temp(4, "albedo_texel", 21);
    f.op(Opcode::Tex, t, "xyzw", {o(f.lit(0.5f, 0.5f, 0, 0))}, 21, uint8_t(formats::TextureTarget::Tex2D), f.tex(1));
    f.op(Opcode::Mul, color, "xyz", {o(col), o(t)}, 22);
    f.op(Opcode::Mov, depth_out, "x", {o(depth)}, 23);
    f.op(Opcode::Mov, xy_out, "xy", {o(xy)}, 24);
    m.levels.push_back(f.p);
  }
  return m;
}

TEST(Backend, VertexFragmentModuleRunsOnTheMachine) {
  sh::Artifact a = sh::compile_module(triangle_module(), sh::default_target(), no_opt());
  const formats::Module& mod = a.module;
  dump(formats::disassemble(mod));
  EXPECT_EQ(mod.producer.name, "libsh");
  EXPECT_EQ(mod.producer.version, SH_PROJECT_VERSION);  // the VERSION file
  // Exactly the used attributes, compacted: mvp c0..c3, tint c4, scale2 c5.
  ASSERT_EQ(mod.attributes.size(), 3u);
  EXPECT_EQ(mod.attributes[0].name, "mvp");
  EXPECT_EQ(mod.attributes[0].slot, 0u);
  EXPECT_EQ(mod.attributes[1].name, "tint");
  EXPECT_EQ(mod.attributes[1].slot, 4u);
  EXPECT_EQ(mod.attributes[1].components, 3u);
  EXPECT_EQ(mod.attributes[2].name, "scale2");
  EXPECT_TRUE(mod.attributes[2].hidden);
  EXPECT_EQ(mod.constants[1], (formats::Vec4{0, 3, 0, 0}));  // matrix rows
  ASSERT_EQ(mod.textures.size(), 1u);
  EXPECT_EQ(mod.textures[0].name, "albedo");
  EXPECT_EQ(mod.textures[0].unit, 0u);
  EXPECT_EQ(mod.host.code.size(), 1u);  // the unused hidden attribute's code is gone

  // The manifest lists exactly the used attributes and textures.
  std::vector<std::string> attr_names, tex_names;
  for (const auto& x : a.manifest.at("attributes")) attr_names.push_back(x.at("name").get<std::string>());
  for (const auto& x : a.manifest.at("textures")) tex_names.push_back(x.at("name").get<std::string>());
  EXPECT_EQ(attr_names, (std::vector<std::string>{"mvp", "tint", "scale2"}));
  EXPECT_EQ(tex_names, (std::vector<std::string>{"albedo"}));
  EXPECT_EQ(a.manifest.dump().find("unused"), std::string::npos) << a.manifest.dump();

  // Level 0: pd = mvp * (pos, 1), col = col * tint * 2.
  std::vector<Regs> lanes = {{{1, 2, 3, 0}, {1, 1, 1, 0}}, {{-1, 0.5f, 2, 0}, {0.5f, 2, 4, 0}}};
  auto out = run_level(a, 0, lanes);
  for (size_t l = 0; l < lanes.size(); ++l) {
    const auto& p = lanes[l][0];
    EXPECT_FLOAT_EQ(out[l][1][0], 2 * p[0] + 1);
    EXPECT_FLOAT_EQ(out[l][1][1], 3 * p[1]);
    EXPECT_FLOAT_EQ(out[l][1][2], p[2]);
    EXPECT_FLOAT_EQ(out[l][1][3], 0.5f * p[2] + 1);
    EXPECT_FLOAT_EQ(out[l][0][0], lanes[l][1][0] * 1.0f);
    EXPECT_FLOAT_EQ(out[l][0][1], lanes[l][1][1] * 0.5f);
    EXPECT_FLOAT_EQ(out[l][0][2], lanes[l][1][2] * 2.0f);
  }
  // Level 1 with a 1x1 albedo texture (0.5, 0.25, 2).
  smash::TextureBindings tb;
  smash::Texture tex = smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::F32, 3, 1, 1);
  tex.set_texel(0, 0, 0, {0.5f, 0.25f, 2, 1});
  tb.bind(0, tex, {});
  std::vector<Regs> frags(4, Regs{{0.5f, 1, 2, 0}, {0.75f, 0, 0, 0}, {3, 4, 0, 0}});
  auto fout = run_level(a, 1, frags, &tb);
  EXPECT_FLOAT_EQ(fout[0][0][0], 0.25f);
  EXPECT_FLOAT_EQ(fout[0][0][1], 0.25f);
  EXPECT_FLOAT_EQ(fout[0][0][2], 4.0f);
  EXPECT_FLOAT_EQ(fout[0][1][0], 0.75f);
  EXPECT_FLOAT_EQ(fout[0][2][0], 3.0f);
  EXPECT_FLOAT_EQ(fout[0][2][1], 4.0f);

  // Debug info: every instruction here has a line.
  ASSERT_TRUE(mod.debug.has_value());
  ASSERT_EQ(mod.debug->files.size(), 1u);
  EXPECT_EQ(mod.debug->files[0], kFile);
  EXPECT_EQ(mod.debug->locations.size(), mod.host.code.size() + mod.levels[0].program.code.size() +
                                              mod.levels[1].program.code.size());
  bool line13 = false;
  for (const auto& d : mod.debug->locations) line13 = line13 || (d.level == 0 && d.line == 13);
  EXPECT_TRUE(line13);
  sh::CompileOptions nodebug = no_opt();
  nodebug.debug_info = false;
  EXPECT_FALSE(sh::compile_module(triangle_module(), sh::default_target(), nodebug).module.debug.has_value());
}

TEST(Backend, CompilesWithTheOptimizerToo) {
  sh::Artifact a = sh::compile_module(triangle_module(), sh::default_target());
  std::vector<Regs> lanes = {{{1, 2, 3, 0}, {1, 1, 1, 0}}};
  auto out = run_level(a, 0, lanes);
  EXPECT_FLOAT_EQ(out[0][1][0], 3.0f);
  EXPECT_FLOAT_EQ(out[0][0][1], 0.5f);
}

TEST(Backend, InterfaceMismatchIsAnError) {
  ModuleIR m = triangle_module();
  m.levels[1].input_decls[0].components = 2;
  try {
    sh::compile_module(m, sh::default_target(), no_opt());
    FAIL();
  } catch (const sh::DefinitionError& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("tri_fs"), std::string::npos) << w;
    EXPECT_NE(w.find("component"), std::string::npos) << w;
  }
}

// One vertex level: inputs a, b (f32x4); outputs r (f32x4) and the position.
struct Vertex {
  ProgramBuilder b{0, "chain", 100};
  ValueId a = b.input("a", 4);
  ValueId in_b = b.input("b", 4);
  ValueId r = b.output("r", 4);
  ValueId pd = b.output("pd", 4, Semantic::Point);
  ModuleIR module(const char* name = "single") {
    ModuleIR m;
    m.name = name;
    m.levels.push_back(b.p);
    return m;
  }
};

TEST(Backend, LongChainFitsInTwoTemps) {
  Vertex v;
  // Fibonacci-like: x_{n+1} = x_n + x_{n-1}; two values live at each step.
  ValueId prev = v.b.def(Opcode::Mov, 4, {o(v.a)}, 101, "x0");
  ValueId cur = v.b.def(Opcode::Mov, 4, {o(v.in_b)}, 102, "x1");
  for (int i = 0; i < 30; ++i) {
    ValueId next = v.b.def(Opcode::Add, 4, {o(prev), o(cur)}, uint32_t(103 + i));
    prev = cur;
    cur = next;
  }
  v.b.op(Opcode::Mov, v.r, "xyzw", {o(cur)}, 140);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(prev)}, 141);
  sh::Artifact a = sh::compile_module(v.module(), target_with(2), no_opt());
  EXPECT_EQ(a.module.levels[0].program.temp_count, 2u);
  auto out = run_level(a, 0, {{{1, 0, 2, 0.5f}, {0, 1, 1, 0.25f}}});
  // x_n = F(n-1) a + F(n) b; x_31 = F(30) a + F(31) b.
  double f30 = 832040, f31 = 1346269;
  EXPECT_FLOAT_EQ(out[0][0][0], float(f30));
  EXPECT_FLOAT_EQ(out[0][0][1], float(f31));
  EXPECT_FLOAT_EQ(out[0][0][2], float(2 * f30 + f31));
}

TEST(Backend, RegisterOverflowNamesShaderAndLiveValues) {
  Vertex v;
  ValueId x = v.b.def(Opcode::Mul, 4, {o(v.a), o(v.a)}, 110, "xsq");
  ValueId y = v.b.def(Opcode::Mul, 4, {o(v.in_b), o(v.in_b)}, 111, "ysq");
  ValueId z = v.b.def(Opcode::Add, 4, {o(v.a), o(v.in_b)}, 112, "zsum");
  ValueId s = v.b.def(Opcode::Add, 4, {o(x), o(y)}, 113);
  v.b.op(Opcode::Add, v.r, "xyzw", {o(s), o(z)}, 114);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 115);
  try {
    sh::compile_module(v.module(), target_with(2), no_opt());
    FAIL() << "expected an overflow";
  } catch (const sh::DefinitionError& e) {
    std::string w = e.what();
    dump(w);
    EXPECT_NE(w.find("'chain'"), std::string::npos) << w;
    EXPECT_NE(w.find(std::string(kFile) + ":100"), std::string::npos) << w;  // Program::loc
    EXPECT_NE(w.find("2 temporary registers"), std::string::npos) << w;
    EXPECT_NE(w.find("xsq"), std::string::npos) << w;
    EXPECT_NE(w.find("ysq"), std::string::npos) << w;
    EXPECT_NE(w.find("zsum"), std::string::npos) << w;
    EXPECT_NE(w.find(std::string(kFile) + ":112"), std::string::npos) << w;
    EXPECT_EQ(e.where().line, 100u);
  }
  // Three temps are enough.
  EXPECT_NO_THROW(sh::compile_module(v.module(), target_with(3), no_opt()));
}

TEST(Backend, LiteralsArePackedAndDeduplicated) {
  Vertex v;
  ValueId t1 = v.b.def(Opcode::Mul, 4, {o(v.a), o(v.b.lit(2))}, 120);
  ValueId t2 = v.b.def(Opcode::Add, 4, {o(t1), o(v.b.lit(0.5f))}, 121);
  ValueId t3 = v.b.def(Opcode::Mad, 4, {o(t2), o(v.b.lit(3)), o(v.b.lit(1, 2, 3, 4))}, 122);
  ValueId t4 = v.b.def(Opcode::Add, 4, {o(t3), o(v.b.lit(0.5f, 0.5f, 0.5f, 0.5f))}, 123);  // same as 0.5
  ValueId t5 = v.b.def(Opcode::Rcp, 1, {o(v.b.lit(4, 0, 0, 0), "x")}, 124);                  // reads 4 only
  v.b.op(Opcode::Mul, v.r, "xyzw", {o(t4), o(t5, "x")}, 125);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.b.lit(2, 1, 2, 1))}, 126);
  sh::Artifact a = sh::compile_module(v.module(), sh::default_target(), no_opt());
  dump(formats::disassemble(a.module));
  // Distinct scalars: 1 2 3 4 0.5; {1 2 3 4} takes one register, {2 1 2 1}
  // is inside it, and 0.5 shares the second register with nothing else to add.
  EXPECT_EQ(a.module.constants.size(), 2u);
  auto out = run_level(a, 0, {{{1, 2, 3, 4}, {}}});
  for (int c = 0; c < 4; ++c) {
    float av = float(c + 1);
    float expect = (((av * 2) + 0.5f) * 3 + float(c + 1) + 0.5f) * 0.25f;
    EXPECT_FLOAT_EQ(out[0][0][c], expect) << c;
  }
  EXPECT_FLOAT_EQ(out[0][1][0], 2);
  EXPECT_FLOAT_EQ(out[0][1][1], 1);
  EXPECT_FLOAT_EQ(out[0][1][3], 1);
}

TEST(Backend, AssignedInputsAndReadOutputsAreLegalized) {
  Vertex v;
  // a = a * 2 (an input assigned); r = a; r = r + b (an output read).
  v.b.op(Opcode::Mul, v.a, "xyzw", {o(v.a), o(v.b.lit(2))}, 130);
  v.b.op(Opcode::Mov, v.r, "xyzw", {o(v.a)}, 131);
  v.b.op(Opcode::Add, v.r, "xy", {o(v.r), o(v.in_b)}, 132);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.r, "wzyx")}, 133);
  sh::Artifact a = sh::compile_module(v.module(), sh::default_target(), no_opt());
  auto out = run_level(a, 0, {{{1, 2, 3, 4}, {10, 20, 30, 40}}});
  EXPECT_EQ(out[0][0], (formats::Vec4{12, 24, 6, 8}));
  EXPECT_EQ(out[0][1], (formats::Vec4{8, 6, 24, 12}));
}

TEST(Backend, LoopRunsWithBranching) {
  Vertex v;
  // i = 0; acc = 0; loop { acc += a; i += 1; brk (i >= b.x) }
  ValueId i = v.b.temp(1, "i", 150);
  ValueId acc = v.b.temp(4, "acc", 151);
  v.b.op(Opcode::Mov, i, "x", {o(v.b.lit(0))}, 150);
  v.b.op(Opcode::Mov, acc, "xyzw", {o(v.b.lit(0))}, 151);
  v.b.begin_loop(152);
  v.b.op(Opcode::Add, acc, "xyzw", {o(acc), o(v.a)}, 153);
  v.b.op(Opcode::Add, i, "x", {o(i), o(v.b.lit(1))}, 154);
  ValueId done = v.b.def(Opcode::Sge, 1, {o(i, "x"), o(v.in_b, "x")}, 155);
  v.b.brk(o(done, "x"), 156);
  v.b.end_loop();
  v.b.op(Opcode::Mov, v.r, "xyzw", {o(acc)}, 157);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 158);
  sh::Artifact a = sh::compile_module(v.module(), target_with(3), no_opt());
  auto out = run_level(a, 0, {{{1, 2, 3, 4}, {5, 0, 0, 0}}, {{1, 1, 1, 1}, {2, 0, 0, 0}}});
  EXPECT_EQ(out[0][0], (formats::Vec4{5, 10, 15, 20}));
  EXPECT_EQ(out[1][0], (formats::Vec4{2, 2, 2, 2}));
  // i and acc are live around the whole loop (carried), so the SGE result
  // cannot take i's register: 2 temps are too few.
  EXPECT_THROW(sh::compile_module(v.module(), target_with(2), no_opt()), sh::DefinitionError);
}

TEST(Backend, HostMatrixOperationsComputeHiddenAttributes) {
  ModuleIR m;
  m.name = "inv";
  AttributeInfo mv;
  mv.name = "modelview";
  mv.kind = formats::AttributeKind::AffineXform;
  mv.value = {2, 0, 0, 1, 0, 4, 0, 2, 0, 0, 8, 3, 7, 7, 7, 7};  // row 3 is stored as 0 0 0 1
  m.attributes.push_back(mv);
  AttributeInfo inv;
  inv.name = "inverse(modelview)";
  inv.kind = formats::AttributeKind::Matrix;
  inv.hidden = true;
  m.attributes.push_back(inv);
  ProgramBuilder h(kHostLevel, "inv");
  h.op(Opcode::Inv, h.uniform(1), "xyzw", {o(h.uniform(0))}, 400);
  m.host = h.p;
  Vertex v;
  ValueId p4 = v.b.temp(4, "p4");
  v.b.op(Opcode::Mov, p4, "xyzw", {o(v.a)}, 401);
  for (uint8_t r = 0; r < 4; ++r)
    v.b.op(Opcode::Dp4, v.r, r == 0 ? "x" : r == 1 ? "y" : r == 2 ? "z" : "w", {o(v.b.uniform(1, r)), o(p4)}, 402);
  v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 403);
  m.levels.push_back(v.b.p);
  sh::Artifact a = sh::compile_module(m, sh::default_target(), no_opt());
  dump(formats::disassemble(a.module));
  ASSERT_EQ(a.module.attributes.size(), 2u);
  EXPECT_EQ(a.module.constants[3], (formats::Vec4{0, 0, 0, 1}));
  ASSERT_EQ(a.module.host.code.size(), 1u);
  EXPECT_EQ(a.module.host.code[0].op, Opcode::Inv);
  EXPECT_EQ(a.module.host.code[0].dst.index, 4u);
  EXPECT_EQ(a.module.host.code[0].src[0].index, 0u);
  // inverse(modelview) * (modelview * p) = p: feed modelview * (1, 1, 1, 1).
  auto out = run_level(a, 0, {{{3, 6, 11, 1}, {}}});
  EXPECT_FLOAT_EQ(out[0][0][0], 1);
  EXPECT_FLOAT_EQ(out[0][0][1], 1);
  EXPECT_FLOAT_EQ(out[0][0][2], 1);
  EXPECT_FLOAT_EQ(out[0][0][3], 1);
}

TEST(Backend, TargetLimitsAreErrorsNamingTheShader) {
  {
    Vertex v;
    for (int k = 0; k < 10; ++k) v.b.op(Opcode::Add, v.r, "xyzw", {o(v.a), o(v.b.lit(float(k)))}, 160);
    v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 161);
    sh::Target t = sh::default_target();
    t.levels[0].instructions = 5;
    try {
      sh::compile_module(v.module(), t, no_opt());
      FAIL();
    } catch (const sh::DefinitionError& e) {
      EXPECT_NE(std::string(e.what()).find("'chain'"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("instructions"), std::string::npos);
    }
    t = sh::default_target();
    t.levels[0].constants = 2;
    EXPECT_THROW(sh::compile_module(v.module(), t, no_opt()), sh::DefinitionError);
    t = sh::default_target();
    t.levels[0].inputs = 1;
    EXPECT_THROW(sh::compile_module(v.module(), t, no_opt()), sh::DefinitionError);
  }
  {
    Vertex v;  // DDX in the vertex level
    v.b.op(Opcode::Ddx, v.r, "xyzw", {o(v.a)}, 170);
    v.b.op(Opcode::Mov, v.pd, "xyzw", {o(v.a)}, 171);
    try {
      sh::compile_module(v.module(), sh::default_target(), no_opt());
      FAIL();
    } catch (const sh::DefinitionError& e) {
      EXPECT_EQ(e.where().line, 170u);
      EXPECT_NE(std::string(e.what()).find("derivatives"), std::string::npos);
    }
  }
}

}  // namespace
