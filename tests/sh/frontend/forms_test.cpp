// The forms users write (issue 20 items 3 and 4, issue 22 item 4):
//  - DefinitionLines: every definition error names the line of its own
//    statement, found here by __LINE__ on that line;
//  - Numbers: C++ numbers wherever a tuple is expected, with the values
//    checked on the machine (a compiled vertex program) and on the host
//    evaluation path, against arithmetic done here;
//  - IoNames: inputs and outputs named after their C++ variables.
#include <gtest/gtest.h>

#include <formats/manifest.h>
#include <formats/printable.h>
#include <formats/text.h>
#include <sh/sh.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>

#include "../backend/machine_runner.h"
#include "ir_query.h"
#include "paper_listings.h"

namespace {

using shtest::definition_error;

// The fragment interface every fragment shader here has.
#define FRAGMENT_IO          \
  ShInputColor3f c;          \
  ShInputParam1f pdz;        \
  ShInputParam2us pdxy;      \
  ShOutputColor3f fc;        \
  ShOutputParam1f fpdz(pdz); \
  ShOutputParam2us fpdxy(pdxy);

// "forms_test.cpp:LINE:" appears in the message.
::testing::AssertionResult at_line(const std::string& msg, int line) {
  std::string want = "forms_test.cpp:" + std::to_string(line) + ":";
  if (msg.find(want) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected '" << want << "' in: " << (msg.empty() ? "(no error)" : msg);
}

// ---- DefinitionLines ---------------------------------------------------------

TEST(DefinitionLines, SwizzleOutOfRangeNamesItsOwnLine) {
  int line = 0;
  std::string msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      ShRegColor2f u = c(0, 1);
      fc = c;
      line = __LINE__; fc(0) = u(2);
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("swizzle component 2 of a 2-component value"), std::string::npos) << msg;
}

TEST(DefinitionLines, RepeatedWriteMaskNamesItsOwnLine) {
  // A right side of the same type as the masked left side, as a swizzle
  // and as a variable.
  int line = 0;
  std::string msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      ShRegColor2f r = c(0, 1);
      fc = c;
      line = __LINE__; r(1, 1) = c(1, 2);
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("names component 1 twice"), std::string::npos) << msg;
  msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      ShRegColor2f r = c(0, 1);
      ShRegColor2f q = c(1, 2);
      fc = c;
      line = __LINE__; r(0, 0) = q;
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
}

TEST(DefinitionLines, AssignmentsNameTheirOwnLine) {
  int line = 0;
  // To a negation, from a variable.
  std::string msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      ShRegColor3f x = c;
      fc = x;
      line = __LINE__; -x = c;
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  // To a host value: from a register, from a number.
  ShColor3f host(1.0, 0.0, 0.0);
  ShParam1f host1 = 2.0;
  msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      ShRegColor3f k = c;
      fc = k;
      line = __LINE__; host = k;
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("defined outside this shader definition"), std::string::npos) << msg;
  msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      fc = c;
      line = __LINE__; host1 = 1.0;
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  // To an attribute.
  ShAttributeColor3f tint("tint");
  msg = definition_error([&] {
    ShShader s = SH_BEGIN_SHADER(1) {
      FRAGMENT_IO
      fc = c;
      line = __LINE__; tint = c;
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
}

// A variable of a definition that has ended, read by the next one: through
// an operator, a function, a constructor, a compound assignment, discard and
// a control keyword, each on its own line.
TEST(DefinitionLines, ForeignVariablesNameTheStatementThatReadsThem) {
  std::optional<ShGeneric<3, Semantic::Color>> kept3;
  std::optional<ShGeneric<1, Semantic::Color>> kept1;
  ShShader first = SH_BEGIN_SHADER(1) {
    FRAGMENT_IO
    kept3.emplace(c);
    kept1.emplace(c(0));
    fc = c;
  } SH_END_SHADER;
  int line = 0;
  using Statement = std::function<void(ShOutputColor3f&, const ShInputColor3f&)>;
#define STATEMENT [&]([[maybe_unused]] ShOutputColor3f& fc, [[maybe_unused]] const ShInputColor3f& c)
  auto in_next = [&](const Statement& statement) {
    return definition_error([&] {
      ShShader s = SH_BEGIN_SHADER(1) {
        FRAGMENT_IO
        fc = c;
        statement(fc, c);
      } SH_END_SHADER;
    });
  };
  // The message first: `line` is set while it is made.
  auto expect_at_line = [&](const Statement& statement) {
    std::string msg = in_next(statement);
    EXPECT_TRUE(at_line(msg, line));
  };
  const auto& k3 = *kept3;
  const auto& k1 = *kept1;
  expect_at_line(STATEMENT { line = __LINE__; fc = k3 * 2.0 + c; });
  expect_at_line(STATEMENT { line = __LINE__; fc = normalize(k3); });
  expect_at_line(STATEMENT { line = __LINE__; ShColor2f p(k1, 1.0); });
  expect_at_line(STATEMENT { line = __LINE__; ShColor3f y = k3; });
  expect_at_line(STATEMENT { line = __LINE__; fc += k3; });
  expect_at_line(STATEMENT { line = __LINE__; fc = k3; });
  std::string msg = in_next(STATEMENT {
    line = __LINE__; SH_IF(k1 > 0.5) {
      fc = c;
    } SH_ENDIF
  });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("another shader definition"), std::string::npos) << msg;
#undef STATEMENT
}

TEST(DefinitionLines, InterfaceMismatchAtTheInputsDeclaration) {
  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputPoint4f p;
    ShOutputColor3f tint;
    ShOutputPoint4f pd;
    tint = ShColor3f(1.0, 0.5, 0.25);
    pd = p;
  } SH_END_SHADER;
  int line = 0;
  ShShader f = SH_BEGIN_SHADER(1) {
    line = __LINE__; ShInputColor4f shade;
    ShInputParam1f pdz;
    ShInputParam2us pdxy;
    ShOutputColor4f fc;
    ShOutputParam1f fpdz(pdz);
    ShOutputParam2us fpdxy(pdxy);
    fc = shade;
  } SH_END_SHADER;
  std::string msg = definition_error([&] { sh::compile("m", {v, f}); });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("fragment input 0 'shade' f32x4 does not match vertex output 0 'tint' f32x3"),
            std::string::npos)
      << msg;
}

// ---- Numbers -----------------------------------------------------------------

// Compiles a vertex program and runs it on one lane: inputs x (1 component)
// and v (3); returns the outputs.
sh_test::Regs run_vertex(const ShShader& s, float x, std::array<float, 3> v) {
  sh::Artifact a = sh::compile("numbers", {s});
  return sh_test::run_level(a, 0, {{{x, 0, 0, 0}, {v[0], v[1], v[2], 0}}})[0];
}

// out[r] is (a, b, c, d) within float rounding of single operations.
void expect4(const sh_test::Regs& out, size_t r, std::array<float, 4> want) {
  ASSERT_LT(r, out.size());
  for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(out[r][k], want[k], 1e-5f * (1.0f + std::fabs(want[k]))) << "output " << r << " component " << k;
}

TEST(Numbers, AssignmentsAndConstructors) {
  ShShader s = SH_BEGIN_SHADER(0) {
    ShInputParam1f x;
    ShInputVector3f v;
    ShOutputParam4f o0, o1, o2, o3;
    ShOutputParam1f o4;
    ShOutputPoint4f pd;
    ShRegParam1f s1;
    s1 = 1.0;  // a number to an existing 1-component variable
    ShRegParam1f s2 = 2;
    s2 = 3;  // an int
    ShRegParam1f s3 = x;
    s3 += 1.0;
    o0 = ShParam4f(s1, s2, s3, 1.0);  // tuples and numbers mixed
    ShRegColor3f k;
    k = 0.5;  // a number broadcast to every component
    o1 = ShParam4f(k(0), k(1), k(2), x);
    ShRegParam4f w = 0.25;
    w(1) = 4.0;  // a number through a write mask
    w(2, 3) = 7;
    o2 = w;
    o3 = ShParam4f(v(0), 2, v(2), 0.5f);
    o3(3) = x;
    o4 = 9.0;  // a number to an output
    pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
  } SH_END_SHADER;
  const float x = 1.5f;
  auto out = run_vertex(s, x, {2.0f, -3.0f, 0.25f});
  expect4(out, 0, {1.0f, 3.0f, x + 1.0f, 1.0f});
  expect4(out, 1, {0.5f, 0.5f, 0.5f, x});
  expect4(out, 2, {0.25f, 4.0f, 7.0f, 7.0f});
  expect4(out, 3, {2.0f, 2.0f, 0.25f, x});
  EXPECT_FLOAT_EQ(out[4][0], 9.0f);
}

TEST(Numbers, OperatorsOnEitherSide) {
  ShShader s = SH_BEGIN_SHADER(0) {
    ShInputParam1f x;
    ShInputVector3f v;
    ShOutputVector3f a0, a1, a2, a3, a4, a5, a6, a7;
    ShOutputParam3f c0, c1, c2, c3, c4, c5;
    ShOutputParam4f d0;
    ShOutputVector3f e0;
    ShOutputPoint4f pd;
    a0 = 2.0 * v;
    a1 = v * 2;
    a2 = v - 1;
    a3 = 1 - v;
    a4 = v / 4.0;
    a5 = 2.0 / v;
    a6 = 0.5f + v;
    a7 = v + x * 3;
    c0 = v < 0.5;
    c1 = 0.5 < v;
    c2 = v >= 2;
    c3 = 2.0 <= v;
    c4 = v == 2.0;
    c5 = (v != 2.0) && (v > -10.0);
    d0 = ShParam4f((v | 1.0), (2.0 | v), x < 2, 1.0 > x);
    e0 = (v & 1.0);
    pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
  } SH_END_SHADER;
  const float x = 1.5f, v0 = 2.0f, v1 = -3.0f, v2 = 0.25f;
  auto out = run_vertex(s, x, {v0, v1, v2});
  auto e3 = [](float a, float b, float c) { return std::array<float, 4>{a, b, c, 0.0f}; };
  auto cmp = [](bool a, bool b, bool c) { return std::array<float, 4>{float(a), float(b), float(c), 0.0f}; };
  auto row = [&](size_t r, std::array<float, 4> w) {
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(out[r][k], w[k], 1e-5f * (1.0f + std::fabs(w[k]))) << r << "." << k;
  };
  row(0, e3(2 * v0, 2 * v1, 2 * v2));
  row(1, e3(v0 * 2, v1 * 2, v2 * 2));
  row(2, e3(v0 - 1, v1 - 1, v2 - 1));
  row(3, e3(1 - v0, 1 - v1, 1 - v2));
  row(4, e3(v0 / 4, v1 / 4, v2 / 4));
  row(5, e3(2 / v0, 2 / v1, 2 / v2));
  row(6, e3(0.5f + v0, 0.5f + v1, 0.5f + v2));
  row(7, e3(v0 + x * 3, v1 + x * 3, v2 + x * 3));
  row(8, cmp(v0 < 0.5f, v1 < 0.5f, v2 < 0.5f));
  row(9, cmp(0.5f < v0, 0.5f < v1, 0.5f < v2));
  row(10, cmp(v0 >= 2, v1 >= 2, v2 >= 2));
  row(11, cmp(2 <= v0, 2 <= v1, 2 <= v2));
  row(12, cmp(v0 == 2, v1 == 2, v2 == 2));
  row(13, cmp(v0 != 2 && v0 > -10, v1 != 2 && v1 > -10, v2 != 2 && v2 > -10));
  expect4(out, 14, {v0 + v1 + v2, 2 * (v0 + v1 + v2), float(x < 2), float(1 > x)});
  // v x (1, 1, 1)
  row(15, e3(v1 - v2, v2 - v0, v0 - v1));
}

TEST(Numbers, FunctionsAndCompoundAssignments) {
  ShShader s = SH_BEGIN_SHADER(0) {
    ShInputParam1f x;
    ShInputVector3f v;
    ShOutputVector3f f0, f1, f2, f3, f4, f5, f6, f7;
    ShOutputParam4f f8;
    ShOutputVector3f g0;
    ShOutputParam1f g1;
    ShOutputVector3f h0, h1;
    ShOutputPoint4f pd;
    f0 = max(v, 0.0);
    f1 = max(0, v);
    f2 = min(v, 1);
    f3 = pow(abs(v), 2.0);
    f4 = pow(2.0, v);
    f5 = clamp(v, 0.0, 1.0);
    f6 = mix(v, 1.0, 0.25);
    f7 = mix(0.0, v, x);
    f8 = ShParam4f(dot(v, 1.0), dot(0.5, v), min(x, 1.0), max(2, x));
    ShRegVector3f w = v;
    w += 1.0;
    w -= 2;
    w *= 3.0;
    w /= 2;
    w *= x;
    g0 = w;
    ShRegParam1f t = x;
    t *= 2;
    t -= 0.5;
    g1 = t;
    h0 = smoothstep(x, 4.0, v);  // one edge a tuple, the other a number
    h1 = smoothstep(-4.0, x, v);
    pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
  } SH_END_SHADER;
  const float x = 0.75f;
  const std::array<float, 3> v = {2.0f, -3.0f, 0.25f};
  auto out = run_vertex(s, x, v);
  auto row = [&](size_t r, auto f) {
    for (size_t k = 0; k < 3; ++k) {
      float want = f(v[k]);
      EXPECT_NEAR(out[r][k], want, 1e-4f * (1.0f + std::fabs(want))) << r << "." << k;
    }
  };
  row(0, [](float a) { return std::max(a, 0.0f); });
  row(1, [](float a) { return std::max(0.0f, a); });
  row(2, [](float a) { return std::min(a, 1.0f); });
  row(3, [](float a) { return a * a; });
  row(4, [](float a) { return std::exp2(a); });
  row(5, [](float a) { return std::min(std::max(a, 0.0f), 1.0f); });
  row(6, [](float a) { return a * 0.75f + 0.25f; });
  row(7, [&](float a) { return a * x; });
  expect4(out, 8, {v[0] + v[1] + v[2], 0.5f * (v[0] + v[1] + v[2]), std::min(x, 1.0f), std::max(2.0f, x)});
  row(9, [&](float a) { return (a + 1.0f - 2.0f) * 3.0f / 2.0f * x; });
  EXPECT_NEAR(out[10][0], x * 2 - 0.5f, 1e-6f);
  auto smooth = [](float e0, float e1, float a) {
    float t = std::min(std::max((a - e0) / (e1 - e0), 0.0f), 1.0f);
    return t * t * (3 - 2 * t);
  };
  row(11, [&](float a) { return smooth(x, 4.0f, a); });
  row(12, [&](float a) { return smooth(-4.0f, x, a); });
}

// Tuples built from parts: tuples and numbers whose sizes add up to the
// tuple's (ShPoint4f(p3, 1.0)), each component checked against the inputs.
TEST(Numbers, ConcatenatingConstructors) {
  ShShader s = SH_BEGIN_SHADER(0) {
    ShInputParam1f x;
    ShInputVector3f v;
    ShOutputPoint4f o0;
    ShOutputVector4f o1;
    ShOutputColor4f o2;
    ShOutputParam4f o3, o4, o5;
    ShOutputParam3f o6;
    ShOutputPoint4f pd;
    ShPoint3f p3 = ShPoint3f(v);
    o0 = ShPoint4f(p3, 1.0);                    // 3 + 1
    ShVector2f v2 = ShVector2f(v(0, 1)), v2b = ShVector2f(v(2, 0));
    o1 = ShVector4f(v2, v2b);                   // 2 + 2
    ShColor3f c3 = ShColor3f(v(2, 1, 0));
    o2 = ShColor4f(1.0, c3);                    // 1 + 3
    ShAttrib2f yz = ShAttrib2f(v(1, 2));
    o3 = ShAttrib4f(x, yz, 1.0);                // 1 + 2 + 1, a semantic of its own
    o4 = ShParam4f(2, v(0, 1), x);              // an int, a swizzle, a 1-tuple
    o5 = ShParam4f(ShParam2f(0.5, 0.25), 3.0, 4);  // numbers only: one literal
    o6 = ShParam3f(-v(0), v(1, 2) * 2.0);       // expressions as parts
    pd = ShPoint4f(ShPoint3f(0.0, 0.0, 0.0), 1.0);
  } SH_END_SHADER;
  const float x = 1.5f, v0 = 2.0f, v1 = -3.0f, v2 = 0.25f;
  auto out = run_vertex(s, x, {v0, v1, v2});
  expect4(out, 0, {v0, v1, v2, 1.0f});
  expect4(out, 1, {v0, v1, v2, v0});
  expect4(out, 2, {1.0f, v2, v1, v0});
  expect4(out, 3, {x, v1, v2, 1.0f});
  expect4(out, 4, {2.0f, v0, v1, x});
  expect4(out, 5, {0.5f, 0.25f, 3.0f, 4.0f});
  for (size_t k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(out[6][k], (std::array<float, 3>{-v0, v1 * 2, v2 * 2})[k]) << k;
  expect4(out, 7, {0.0f, 0.0f, 0.0f, 1.0f});
  // Outside definitions they evaluate at once.
  ShPoint3f hp(1.0, 2.0, 3.0);
  ShColor2f hc(5.0, 6.0);
  auto value = [](const auto& e) { return sh::detail::value_of(e.ref(), {}); };
  EXPECT_EQ(value(ShPoint4f(hp, 1.0)), (std::array<float, 4>{1.0f, 2.0f, 3.0f, 1.0f}));
  EXPECT_EQ(value(ShColor4f(hc(1), hp(2), hc)), (std::array<float, 4>{6.0f, 3.0f, 5.0f, 6.0f}));
  const std::array<float, 4> h3 = value(ShAttrib3f(hc, 7));
  EXPECT_EQ((std::array<float, 3>{h3[0], h3[1], h3[2]}), (std::array<float, 3>{5.0f, 6.0f, 7.0f}));
}

// Outside definitions the same forms evaluate at once.
TEST(Numbers, HostValues) {
  ShColor3f h(1.0, 2.0, 4);
  ShParam1f s = 0.5;
  s = 3;
  auto value = [](const auto& e) { return sh::detail::value_of(e.ref(), {}); };
  EXPECT_FLOAT_EQ(value(2.0 * h)[2], 8.0f);
  EXPECT_FLOAT_EQ(value(h - 1)[1], 1.0f);
  EXPECT_FLOAT_EQ(value(1 - h)[2], -3.0f);
  EXPECT_FLOAT_EQ(value(max(h, 2.0))[0], 2.0f);
  EXPECT_FLOAT_EQ(value(h >= 2)[0], 0.0f);
  EXPECT_FLOAT_EQ(value(h >= 2)[1], 1.0f);
  EXPECT_FLOAT_EQ(value(s)[0], 3.0f);
  ShParam4f mixed(s, h(2), 1.0, 2);
  auto m = value(mixed);
  EXPECT_FLOAT_EQ(m[0], 3.0f);
  EXPECT_FLOAT_EQ(m[1], 4.0f);
  EXPECT_FLOAT_EQ(m[2], 1.0f);
  EXPECT_FLOAT_EQ(m[3], 2.0f);
  ShColor3f b = 0.25;
  EXPECT_FLOAT_EQ(value(b)[1], 0.25f);
}

// ---- IoNames ---------------------------------------------------------------

std::vector<std::string> names(const std::vector<formats::ParamDecl>& decls) {
  std::vector<std::string> out;
  for (const auto& d : decls) out.push_back(d.name);
  return out;
}
using Names = std::vector<std::string>;

#define DECLARE_NORMAL_AND_PARAM \
  ShInputNormal3f n;             \
  ShInputParam1f q;

TEST(IoNames, FromTheVariablesOrTheirSemanticAndPosition) {
  ShShader s = SH_BEGIN_SHADER(0) {
    ShInputTexCoord2f ui;
    ShInputVector3f a, b;
    ShInputColor3f given("albedo");
    DECLARE_NORMAL_AND_PARAM  // one spot declares two: the fallback
    ShInput<2, Semantic::Param> generic_form;
    ShOutputTexCoord2f uo(ui);
    ShOutputVector3f sum;
    ShOutputPoint4f pd;
    sum = a + b + given + n * q + generic_form(0);
    pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
  } SH_END_SHADER;
  EXPECT_EQ(names(s.program().input_decls), (Names{"ui", "a", "b", "albedo", "normal4", "input5", "generic_form"}));
  EXPECT_EQ(names(s.program().output_decls), (Names{"uo", "sum", "pd"}));
}

TEST(IoNames, UniqueWithinEachPacket) {
  ShShader s = SH_BEGIN_SHADER(0) {
    { ShInputColor3f c; }
    ShInputColor3f c;
    ShInputColor3f c_1("c_1");
    ShOutputColor3f out;
    ShOutputPoint4f pd;
    out = c;
    pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
  } SH_END_SHADER;
  EXPECT_EQ(names(s.program().input_decls), (Names{"c", "c_2", "c_1"}));
  // Given names must be distinct already.
  int line = 0;
  std::string msg = definition_error([&] {
    ShShader t = SH_BEGIN_SHADER(0) {
      ShInputColor3f first("rgb");
      line = __LINE__; ShInputColor3f second("rgb");
      ShOutputPoint4f pd;
      pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("two inputs of this shader are named 'rgb'"), std::string::npos) << msg;
  msg = definition_error([&] {
    ShShader t = SH_BEGIN_SHADER(0) {
      line = __LINE__; ShInputColor3f bad("tab\there");
    } SH_END_SHADER;
  });
  EXPECT_TRUE(at_line(msg, line));
  EXPECT_NE(msg.find("not printable text"), std::string::npos) << msg;
}

// Every listing of the paper: each parameter named, by its variable, under
// the SPEC's string rules, once per packet; and the names are what the
// disassembly (shc dis) and the manifest (shc info) show.
TEST(IoNames, PaperListingsInTheArtifact) {
  listings::Globals g;
  auto phong = listings::phong(g);
  sh::CompileOptions o;
  o.debug_info = false;
  sh::Artifact a = sh::compile("phong", {phong.vertex, phong.fragment}, sh::default_target(), o);
  EXPECT_EQ(names(a.module.levels[0].inputs.params), (Names{"ui", "nm", "pm"}));
  EXPECT_EQ(names(a.module.levels[1].outputs.params), (Names{"fc", "fpdz", "fpdxy"}));
  std::string dis = formats::disassemble(a.module);
  EXPECT_NE(dis.find(".input \"nm\" normal f32x3"), std::string::npos) << dis;
  EXPECT_EQ(a.manifest["levels"][0]["outputs"]["params"][1]["name"], "uo") << a.manifest.dump();
  listings::Brdf b;
  auto julia = listings::julia(g);
  for (const sh::Artifact& art :
       {a, sh::compile("julia", {julia.vertex, julia.fragment}, sh::default_target(), o),
        sh::compile("brdf", {listings::brdf_vertex(g), listings::brdf_fragment_unrolled(b)}, sh::default_target(), o)})
    for (const auto& level : art.module.levels)
      for (const auto* layout : {&level.inputs, &level.outputs}) {
        std::set<std::string> seen;
        for (const auto& p : layout->params) {
          EXPECT_FALSE(p.name.empty()) << art.name;
          EXPECT_FALSE(formats::text_problem(p.name).has_value()) << p.name;
          EXPECT_TRUE(seen.insert(p.name).second) << art.name << ": " << p.name << " twice";
        }
      }
}

}  // namespace
