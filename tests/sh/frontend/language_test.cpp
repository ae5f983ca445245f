// The language: types, operators, semantics, attributes, folding and
// hidden attributes, checked on the recorded IR.
#include <gtest/gtest.h>

#include <sh/sh.h>

#include <cmath>
#include <type_traits>

#include "ir_query.h"

using formats::Opcode;
using shtest::count_op;

namespace {

// A vertex shader body must end with its position; this wraps a test body.
template <class F>
ShShader vertex(F&& body) {
  ShShader s = SH_BEGIN_SHADER(0) {
    body();
    ShOutputPoint4f pd;
    pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
  } SH_END_SHADER;
  return s;
}

TEST(Language, DeclarationOrderIsPacketOrder) {
  ShShader s = SH_BEGIN_SHADER(1) {
    ShInputTexCoord2f u("u");
    ShInputColor4ub c("c");
    ShInputParam1f pdz("pdz");
    ShInputParam2us pdxy("pdxy");
    ShOutputColor3f fc("fc");
    ShOutputParam1f fpdz(pdz);
    ShOutputParam2us fpdxy(pdxy);
    fc = c(0, 1, 2) * u(0);
  } SH_END_SHADER;
  const ir::Program& p = s.program();
  ASSERT_EQ(p.input_decls.size(), 4u);
  EXPECT_EQ(p.input_decls[0].name, "u");
  EXPECT_EQ(p.input_decls[0].semantic, formats::Semantic::TexCoord);
  EXPECT_EQ(p.input_decls[1].storage, formats::Storage::U8);
  EXPECT_TRUE(p.input_decls[1].normalized);  // a u8 color unpacks to 0..1
  EXPECT_EQ(p.input_decls[3].storage, formats::Storage::U16);
  EXPECT_FALSE(p.input_decls[3].normalized);  // pixel coordinates
  ASSERT_EQ(p.output_decls.size(), 3u);
  EXPECT_FALSE(p.output_decls[2].normalized);
  // Pass-through outputs are written from their inputs.
  EXPECT_GE(count_op(p, Opcode::Mov), 2);
}

TEST(Language, SemanticsOfPointsAndVectors) {
  ShAttributeAffXform3x4f m("m");
  ShShader s = vertex([&] {
    ShInputPoint3f p;
    ShInputVector3f v;
    ShOutputPoint3f mp;
    ShOutputVector3f mv;
    ShOutputVector3f d;
    mp = m * p;  // a point transforms with translation: DPH
    mv = m * v;  // a vector without: DP3
    auto diff = p - ShPoint3f(1.0, 2.0, 3.0);
    static_assert(std::is_same_v<decltype(diff), ShGeneric<3, formats::Semantic::Vector>>,
                  "Point - Point is a Vector");
    auto moved = p + v;
    static_assert(std::is_same_v<decltype(moved), ShGeneric<3, formats::Semantic::Point>>,
                  "Point + Vector is a Point");
    d = diff;
  });
  EXPECT_EQ(count_op(s.program(), Opcode::Dph), 3);
  EXPECT_EQ(count_op(s.program(), Opcode::Dp3), 3);
}

TEST(Language, RowVectorTimesMatrixUsesRows) {
  ShAttributeAffXform3x4f m("m");
  ShShader s = vertex([&] {
    ShInputNormal3f n;
    ShOutputNormal3f o;
    o = n * inverse(m);  // 5.1.1: normals transform by the inverse, as rows
  });
  EXPECT_EQ(count_op(s.program(), Opcode::Mul), 1);
  EXPECT_EQ(count_op(s.program(), Opcode::Mad), 2);
  ir::ModuleIR mod = sh::assemble_module("rows", {s});
  ASSERT_EQ(mod.attributes.size(), 2u);  // m and the hidden inverse(m)
  EXPECT_EQ(mod.attributes[1].name, "inverse(m)");
  EXPECT_TRUE(mod.attributes[1].hidden);
  EXPECT_EQ(count_op(mod.host, Opcode::Inv), 1);
}

TEST(Language, DotCrossSwizzleAndWriteMask) {
  ShShader s = vertex([&] {
    ShInputVector3f a, b;
    ShOutputParam4f o;
    o(0) = (a | b);
    o(1, 2, 3) = (a & b)(2, 1, 0);
  });
  const ir::Program& p = s.program();
  EXPECT_EQ(count_op(p, Opcode::Dp3), 1);
  EXPECT_EQ(count_op(p, Opcode::Xpd), 1);
  // The swizzled, masked write: o.yzw = cross.zyx.
  bool found = false;
  ir::for_each_instr(p.body, [&](const ir::Instr& in) {
    if (in.op == Opcode::Mov && in.mask == 0xE) {
      found = true;
      EXPECT_EQ(in.src[0].swizzle[1], 2);
      EXPECT_EQ(in.src[0].swizzle[2], 1);
      EXPECT_EQ(in.src[0].swizzle[3], 0);
    }
  });
  EXPECT_TRUE(found);
}

TEST(Language, LiteralsFoldAtDefinition) {
  ShShader s = vertex([&] {
    ShOutputParam1f o;
    ShParam1f a = 2.0;  // a value variable: copied, folded by the optimizer
    o = sqrt(ShGeneric<1, formats::Semantic::Param>(16.0)) * 0.5 + a;
  });
  EXPECT_EQ(count_op(s.program(), Opcode::Sqrt), 0);
  EXPECT_EQ(count_op(s.program(), Opcode::Mul), 0);
}

TEST(Language, OutsideDefinitionsExpressionsEvaluateAtOnce) {
  ShAttributeColor3f c("c", 0.5, 0.25, 1.0);
  ShAttributeParam1f k("k", 4.0);
  auto v = c * k + ShColor3f(1.0, 1.0, 1.0);
  auto x = sh::detail::value_of(v.ref(), {});
  EXPECT_FLOAT_EQ(x[0], 3.0f);
  EXPECT_FLOAT_EQ(x[1], 2.0f);
  EXPECT_FLOAT_EQ(x[2], 5.0f);
  ShAttributeAffXform3x4f m("m");
  m.set({1, 0, 0, 5, 0, 1, 0, 6, 0, 0, 1, 7});
  auto p = m * ShPoint3f(1.0, 1.0, 1.0);
  auto pv = sh::detail::value_of(p.ref(), {});
  EXPECT_FLOAT_EQ(pv[0], 6.0f);
  EXPECT_FLOAT_EQ(pv[2], 8.0f);
  auto minv = inverse(m);
  EXPECT_FLOAT_EQ(minv.value()[3], -5.0f);
}

TEST(Language, TransposeAndAdjointOfMatrices) {
  ShAttributeMatrix4x4f m("m");
  m.set({2, 0, 0, 1, 0, 4, 0, 2, 0, 0, 8, 3, 0, 0, 0, 1});
  // Outside definitions: evaluated at once.
  auto t = transpose(m).value();
  EXPECT_FLOAT_EQ(t[3 * 4 + 0], 1.0f);  // row 3 of the transpose is column 3
  EXPECT_FLOAT_EQ(t[0 * 4 + 3], 0.0f);
  auto adj = adjoint(m).value();  // det(m) * inverse(m); det = 64
  EXPECT_FLOAT_EQ(adj[0], 32.0f);
  EXPECT_FLOAT_EQ(adj[3], -32.0f);
  // Inside: hidden attributes computed by the host program.
  ShShader s = vertex([&] {
    ShInputPoint4f p;
    ShOutputPoint4f a, b;
    a = transpose(m) * p;
    b = adjoint(m) * p;
  });
  ir::ModuleIR mod = sh::assemble_module("mat", {s});
  EXPECT_EQ(count_op(mod.host, Opcode::Trn), 1);
  EXPECT_EQ(count_op(mod.host, Opcode::Adj), 1);
  std::vector<std::string> names;
  for (const auto& a : mod.attributes) names.push_back(a.name);
  EXPECT_EQ(names, (std::vector<std::string>{"m", "transpose(m)", "adjoint(m)"}));
  EXPECT_FLOAT_EQ(mod.attributes[2].value[0], 32.0f);
}

TEST(Language, AttributesSetOutsideReadOnlyInside) {
  ShAttributeColor3f c("c");
  c = ShColor3f(0.1, 0.2, 0.3);
  EXPECT_FLOAT_EQ(c.value()[1], 0.2f);
  c.push();
  c.set(1.0, 1.0, 1.0);
  EXPECT_FLOAT_EQ(c.value()[0], 1.0f);
  c.pop();
  EXPECT_FLOAT_EQ(c.value()[0], 0.1f);
  std::string msg = shtest::definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(0) {
      c = ShColor3f(1.0, 0.0, 0.0);
    } SH_END_SHADER;
  });
  EXPECT_NE(msg.find("language_test.cpp:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("attribute 'c'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("read-only"), std::string::npos) << msg;
  EXPECT_NE(shtest::definition_error([&] { c.pop(); }).find("without a matching push"), std::string::npos);
}

TEST(Language, ExactlyTheUsedAttributesAndTexturesAreBound) {
  ShAttributeColor3f used("used"), unused("unused");
  ShAttributeProjXform4x4f proj("proj");
  ShAttributeAffXform3x4f mv("mv");
  ShTexture2DColor3f tex("tex"), other("other");
  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputPoint3f pm;
    ShOutputTexCoord2f uv;
    ShOutputPoint4f pd;
    uv = pm(0, 1);
    pd = (proj * mv) * pm;  // 5.4.1: the product is computed on the host
  } SH_END_SHADER;
  ShShader f = SH_BEGIN_SHADER(1) {
    ShInputTexCoord2f u;
    ShInputParam1f pdz;
    ShInputParam2us pdxy;
    ShOutputColor3f fc;
    ShOutputParam1f fpdz(pdz);
    ShOutputParam2us fpdxy(pdxy);
    fc = tex[u] * used;
  } SH_END_SHADER;
  ir::ModuleIR m = sh::assemble_module("bound", {v, f});
  std::vector<std::string> names;
  for (auto& a : m.attributes) names.push_back(a.name);
  EXPECT_EQ(names, (std::vector<std::string>{"proj", "mv", "proj*mv", "used"}));
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_EQ(m.textures[0].name, "tex");
  EXPECT_EQ(count_op(m.host, Opcode::Mmul), 1);
  // The hidden attribute's default is the product of the defaults.
  EXPECT_FLOAT_EQ(m.attributes[2].value[0], 1.0f);
}

TEST(Language, ExpressionsOfAttributesBecomeHidden) {
  ShAttributeParam2f jc("jc", 0.5, 0.25);
  ShShader s = vertex([&] {
    ShInputParam1f x;
    ShOutputParam1f o;
    o = x * (jc(1) * 2.0);
  });
  ir::ModuleIR m = sh::assemble_module("hidden", {s});
  ASSERT_EQ(m.attributes.size(), 2u);
  EXPECT_TRUE(m.attributes[1].hidden);
  EXPECT_FLOAT_EQ(m.attributes[1].value[0], 0.5f);
  EXPECT_EQ(count_op(m.host, Opcode::Mul), 1);
  EXPECT_EQ(count_op(s.program(), Opcode::Mul), 1);
}

TEST(Language, HostLoopsUnrollAndIsaSpecializes) {
  ShTextureColor3f maps[3] = {ShTexture2DColor3f("a"), ShTextureCubeColor3f("b"), ShTexture2DColor3f("c")};
  ShShader s = vertex([&] {
    ShInputVector3f d;
    ShOutputColor3f o;
    o = ShColor3f(0.0, 0.0, 0.0);
    for (auto& t : maps) {
      if (t.isa(SH_TEXTURE_2D)) o += t[d];  // 2D with 3 components: projective
      else o += t[d];
    }
  });
  EXPECT_EQ(count_op(s.program(), Opcode::Txp), 2);
  EXPECT_EQ(count_op(s.program(), Opcode::Tex), 1);
}

TEST(Language, TurbulenceSynthesizesOctaves) {
  ShAttributeParam4f a4("a4");
  ShAttributeParam4f a8[2] = {ShAttributeParam4f("a80"), ShAttributeParam4f("a81")};
  ShShader four = vertex([&] {
    ShInputPoint4f x;
    ShOutputParam1f t;
    t = turbulence(a4, x);
  });
  ShShader eight = vertex([&] {
    ShInputPoint4f x;
    ShOutputParam1f t;
    t = turbulence(a8, x);
  });
  EXPECT_EQ(count_op(four.program(), Opcode::Noise), 1);
  EXPECT_EQ(count_op(four.program(), Opcode::Dp4), 1);
  EXPECT_EQ(count_op(eight.program(), Opcode::Noise), 2);
  EXPECT_EQ(count_op(eight.program(), Opcode::Dp4), 2);
  // The second group of octaves reads the coordinate scaled by 2^4.
  int scaled = 0;
  sh::ir::for_each_instr(eight.program().body, [&](const sh::ir::Instr& in) {
    if (in.op == Opcode::Mul)
      for (int i = 0; i < in.src_count; ++i) {
        const auto& v = eight.program().values[in.src[size_t(i)].value];
        if (v.kind == sh::ir::ValueKind::Constant && eight.program().literals[v.index][0] == 16.0f) ++scaled;
      }
  });
  EXPECT_EQ(scaled, 1);
}

TEST(Language, TargetIntrospectionWhileDefining) {
  sh::Target t = sh::current_target();
  EXPECT_TRUE(sh::current_target().has_noise(1));
  sh::Target no_noise = t;
  no_noise.levels[1].noise = false;
  sh::set_current_target(no_noise);
  EXPECT_FALSE(sh::current_target().has_noise(1));
  sh::set_current_target(t);
}

}  // namespace
