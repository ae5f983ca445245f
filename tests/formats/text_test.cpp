// The text form: looser spellings, canonical printing, and parse errors that
// name line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "formats/text.h"
#include "test_util.h"

using namespace formats;

namespace {
Instruction one(const std::string& line) {
  Module m = assemble(".smash 1.0\n.host temps 0\n" + line + "\n");
  EXPECT_EQ(m.host.code.size(), 1u);
  return m.host.code.at(0);
}
FormatError bad(const std::string& text) {
  return test_util::expect_format_error([&] { assemble(text, "bad.sasm"); });
}
}  // namespace

TEST(Text, SwizzleShortFormsRepeatTheLastLetter) {
  EXPECT_EQ(one("MOV r0, r1.x").src[0].swizzle, 0x00);          // xxxx
  EXPECT_EQ(one("MOV r0, r1.xy").src[0].swizzle, 0x54);         // x y y y
  EXPECT_EQ(one("MOV r0, r1.xyz").src[0].swizzle, 0xA4);        // x y z z
  EXPECT_EQ(one("MOV r0, r1").src[0].swizzle, kIdentitySwizzle);
  EXPECT_EQ(format_instruction(one("MOV r0, r1.xyzz")), "MOV r0, r1.xyz");
  EXPECT_EQ(format_instruction(one("MOV r0, r1.xyzw")), "MOV r0, r1");
  EXPECT_EQ(format_instruction(one("MOV r0, r1.wwww")), "MOV r0, r1.w");
}

TEST(Text, ModifiersAndMasks) {
  Instruction i = one("  MAD   r2.xw ,-|c1.zyx| , c0,r3 ; a comment");
  EXPECT_EQ(i.dst.mask, 0x9);
  EXPECT_TRUE(i.src[0].negate);
  EXPECT_TRUE(i.src[0].abs);
  EXPECT_EQ(i.src[0].file, RegFile::Constant);
  EXPECT_EQ(format_instruction(i), "MAD r2.xw, -|c1.zyx|, c0, r3");
  EXPECT_EQ(format_instruction(one("TXD.CUBE r0, c1, c2, c3, t7")), "TXD.CUBE r0, c1, c2, c3, t7");
  EXPECT_EQ(one("NOISE.3D r0, c0").control, 3);
}

TEST(Text, FloatsRoundTripExactly) {
  const float values[] = {0.1f, -0.0f, 1e-45f, 3.4028235e38f, INFINITY, -INFINITY, 1.17549435e-38f, 123456.789f};
  Module m;
  for (float f : values) m.constants.push_back({f, -f, f * 0.5f, 1.0f});
  uint32_t nan_bits = 0x7fa00001;
  float nan;
  std::memcpy(&nan, &nan_bits, 4);
  m.constants.push_back({nan, 0, 0, 0});
  Module back = assemble(disassemble(m));
  ASSERT_EQ(back.constants.size(), m.constants.size());
  for (size_t i = 0; i < m.constants.size(); ++i)
    EXPECT_EQ(std::memcmp(&back.constants[i], &m.constants[i], sizeof(Vec4)), 0) << i;
  EXPECT_EQ(disassemble(back), disassemble(m));
}

TEST(Text, StringsEscape) {
  Module m;
  m.producer.name = "quote\" back\\ tab\t nl\n";
  EXPECT_EQ(assemble(disassemble(m)).producer.name, m.producer.name);
}

TEST(Text, ErrorsNameLineColumnAndRule) {
  auto e = bad(".smash 1.0\n.host temps 0\n  FOO r0, r1\n");
  EXPECT_EQ(e.rule(), "asm-unknown-mnemonic");
  EXPECT_EQ(e.where(), "bad.sasm:3:3");  // column of the word after it is read
  e = bad(".smash 1.0\n.host temps 0\nADD r0, r1\n");
  EXPECT_EQ(e.rule(), "asm-syntax");
  EXPECT_NE(std::string(e.what()).find("bad.sasm:3:"), std::string::npos);
  EXPECT_EQ(bad("MOV r0, r1\n").rule(), "asm-directive");
  EXPECT_EQ(bad("").rule(), "asm-directive");
  EXPECT_EQ(bad(".smash 2.0\n").rule(), "asm-directive");
  EXPECT_EQ(bad(".smash 1.0\n.const c1 0 0 0 0\n").rule(), "asm-order");
  EXPECT_EQ(bad(".smash 1.0\n.const c0 0 0 zero 0\n").rule(), "asm-number");
  EXPECT_EQ(bad(".smash 1.0\n.host temps 0\nMOV r0, r1.xyzwx\n").rule(), "asm-operand");
  EXPECT_EQ(bad(".smash 1.0\n.host temps 0\nMOV r0.yx, r1\n").rule(), "asm-operand");
  EXPECT_EQ(bad(".smash 1.0\n.host temps 0\nMOV r0, r99999\n").rule(), "asm-operand");
  EXPECT_EQ(bad(".smash 1.0\n.host temps 0\nTEX r0, r1, t0\n").rule(), "asm-syntax");
  EXPECT_EQ(bad(".smash 1.0\n.host temps 0\nNOISE.CUBE r0, r1\n").rule(), "asm-syntax");
  EXPECT_EQ(bad(".smash 1.0\n.host temps 0\nMOV.2D r0, r1\n").rule(), "asm-syntax");
  EXPECT_EQ(bad(".smash 1.0\nMOV r0, r1\n").rule(), "asm-order");
  EXPECT_EQ(bad(".smash 1.0\n.input \"a\" param f32x1\n").rule(), "asm-order");
  EXPECT_EQ(bad(".smash 1.0\n.level 0 temps 0\n.input \"a\" param f33x1\n").rule(), "asm-syntax");
  EXPECT_EQ(bad(".smash 1.0\n.producer \"unterminated\n").rule(), "asm-syntax");
  EXPECT_EQ(bad(".smash 1.0\n.frobnicate\n").rule(), "asm-directive");
  EXPECT_EQ(bad(".smash 1.0\n.debug.file \"x\"\n").rule(), "asm-order");
  EXPECT_EQ(bad(".smash 1.0\n.level 1 temps 0\n").rule(), "asm-order");
}

TEST(Text, CanonicalTextOfTheSamplesRoundTrips) {
  for (const std::string dir : {"tests/golden", "examples/asm"})
    for (const std::string& path : test_util::files_in(test_util::source_path(dir), ".sasm")) {
      std::string text = test_util::read_text(path);
      EXPECT_EQ(disassemble(assemble(text, path)), text) << path;
    }
}

TEST(Text, IndentationFollowsControlFlow) {
  Module m = assemble(".smash 1.0\n.level 0 temps 1\nIF r0.x\nLOOP\nBRK r0\nENDLOOP\nELSE\nMOV r0, r0\nENDIF\n");
  std::string text = disassemble(m);
  EXPECT_NE(text.find("\n  IF r0.x\n    LOOP\n      BRK r0\n    ENDLOOP\n  ELSE\n    MOV r0, r0\n  ENDIF\n"),
            std::string::npos)
      << text;
}
