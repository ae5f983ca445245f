// The ISA table: every row is consistent, and every opcode encodes and
// decodes through the binary form and the text form.
#include <gtest/gtest.h>

#include <set>

#include "formats/isa.h"
#include "formats/smb.h"
#include "formats/text.h"

using namespace formats;

TEST(Isa, CodesAndMnemonicsAreUniqueAndFindable) {
  std::set<int> codes;
  std::set<std::string_view> names;
  int count = 0;
  for (const OpInfo* op = op_table_begin(); op != op_table_end(); ++op, ++count) {
    EXPECT_TRUE(codes.insert(int(op->opcode)).second) << op->mnemonic;
    EXPECT_TRUE(names.insert(op->mnemonic).second) << op->mnemonic;
    EXPECT_EQ(find_op(uint8_t(op->opcode)), op);
    EXPECT_EQ(find_op_by_mnemonic(op->mnemonic), op);
    EXPECT_EQ(&op_info(op->opcode), op);
    EXPECT_TRUE(op->has(kLevel) || op->has(kHost)) << op->mnemonic << " is allowed nowhere";
  }
  EXPECT_EQ(count, 48);
  EXPECT_EQ(find_op(0x00), nullptr);
  EXPECT_EQ(find_op(0xFF), nullptr);
  EXPECT_EQ(find_op_by_mnemonic("NOP"), nullptr);
}

TEST(Isa, RequiredOpcodesOfTheIssueExist) {
  for (const char* m : {"MOV", "ADD", "MUL", "MAD", "DP2", "DP3", "DP4", "DPH", "XPD", "MIN", "MAX", "ABS", "FLR",
                        "FRC", "SLT", "SGE", "SEQ", "SNE", "CMP", "LRP", "RCP", "RSQ", "SQRT", "EX2", "LG2", "POW",
                        "SIN", "COS", "NRM3", "DDX", "DDY", "TEX", "TXP", "TXB", "TXD", "NOISE", "KIL", "IF", "ELSE",
                        "ENDIF", "LOOP", "BRK", "ENDLOOP"})
    EXPECT_NE(find_op_by_mnemonic(m), nullptr) << m;
}

TEST(Isa, OperandShapes) {
  EXPECT_EQ(op_info(Opcode::Mad).operand_count, 4);
  EXPECT_TRUE(op_info(Opcode::Mad).has_dst());
  EXPECT_EQ(op_info(Opcode::Txd).operands[4], OperandKind::TexUnit);
  EXPECT_FALSE(op_info(Opcode::Kil).has_dst());
  EXPECT_EQ(op_info(Opcode::Else).word_count(), 1u);
  EXPECT_EQ(op_info(Opcode::Mmul).operands[0], OperandKind::MatDst);
  EXPECT_TRUE(op_info(Opcode::Rsq).has(kScalar));
  EXPECT_FALSE(op_info(Opcode::Dp3).has(kScalar));
  EXPECT_TRUE(op_info(Opcode::Ddx).has(kFragmentOnly));
  EXPECT_EQ(op_info(Opcode::Noise).feature, Feature::Noise);
}

TEST(Isa, WordLayoutMatchesTheDiagram) {
  // MAD r3.xz, -|c2.wzyx|, ...: check fields by hand against isa.h.
  EXPECT_EQ(encoding::word0(Opcode::Mad, 0), 0x04u | (5u << 8));
  EXPECT_EQ(encoding::word0(Opcode::Tex, uint8_t(TextureTarget::Cube)), 0x20u | (4u << 8) | (3u << 16));
  DstOperand d{RegFile::Temp, 3, 0x5};
  EXPECT_EQ(encoding::dst_word(d), 3u | (3u << 16) | (0x5u << 20));
  SrcOperand s{RegFile::Constant, 2, 0x1B, true, true};  // wzyx = 3,2,1,0
  EXPECT_EQ(encoding::src_word(s), 2u | (2u << 16) | (0x1Bu << 20) | (1u << 28) | (1u << 29));
  EXPECT_EQ(swizzle_component(0x1B, 0), 3);
  EXPECT_EQ(swizzle_component(kIdentitySwizzle, 2), 2);
}

TEST(Isa, FeatureAndTargetNamesRoundTrip) {
  for (int i = 1; i < kFeatureCount; ++i) EXPECT_EQ(feature_from_name(feature_name(Feature(i))), Feature(i));
  EXPECT_FALSE(feature_from_name("none"));
  EXPECT_FALSE(feature_from_name("teleport"));
  for (int i = 0; i < kTextureTargetCount; ++i)
    EXPECT_EQ(texture_target_from_name(texture_target_name(TextureTarget(i))), TextureTarget(i));
  EXPECT_EQ(texture_target_dims(TextureTarget::Cube), 3);
  EXPECT_EQ(texture_target_dims(TextureTarget::Tex1D), 1);
}

// Every opcode with every operand slot filled survives text -> Instruction
// -> text, so the assembler and disassembler derive from the same table.
TEST(Isa, EveryOpcodeRoundTripsThroughText) {
  for (const OpInfo* op = op_table_begin(); op != op_table_end(); ++op) {
    Instruction ins;
    ins.op = op->opcode;
    if (op->has(kTexture)) ins.control = uint8_t(TextureTarget::Tex3D);
    if (op->has(kNoiseDim)) ins.control = 2;
    int s = 0;
    for (int i = 0; i < op->operand_count; ++i) {
      switch (op->operands[i]) {
        case OperandKind::Dst: ins.dst = {RegFile::Output, 7, 0xB}; break;
        case OperandKind::MatDst: ins.dst = {RegFile::Constant, 12, kFullMask}; break;
        case OperandKind::Src: ins.src[s++] = {RegFile::Input, uint16_t(1 + i), 0x4E, i % 2 == 0, i == 2}; break;
        case OperandKind::MatSrc: ins.src[s++] = {RegFile::Constant, uint16_t(4 * i), kIdentitySwizzle}; break;
        case OperandKind::TexUnit: ins.src[s++] = {RegFile::TexUnit, 5, kIdentitySwizzle}; break;
      }
    }
    std::string text = format_instruction(ins);
    Module m = assemble(".smash 1.0\n.host temps 0\n" + text + "\n");
    ASSERT_EQ(m.host.code.size(), 1u) << text;
    EXPECT_EQ(m.host.code[0], ins) << text;
    EXPECT_EQ(format_instruction(m.host.code[0]), text);
  }
}
