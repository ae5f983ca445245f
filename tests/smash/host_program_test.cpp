// The host program: matrix operations and ALU ops over the constant table.
#include <gtest/gtest.h>

#include "smash/host_program.h"
#include "unit_test_util.h"

using namespace smash_test;

namespace {

const std::string kMatrix =
    ".const c0 2 0 0 1\n.const c1 0 4 0 2\n.const c2 0 0 8 3\n.const c3 0 0 0 1\n";
const std::string kZero4 = ".const c4 0 0 0 0\n.const c5 0 0 0 0\n.const c6 0 0 0 0\n.const c7 0 0 0 0\n";
const std::string kZero8 = ".const c8 0 0 0 0\n.const c9 0 0 0 0\n.const c10 0 0 0 0\n.const c11 0 0 0 0\n";
const std::string kMore =
    ".const c12 0 0 0 0\n.const c13 0 0 0 0\n.const c14 0.5 2 -3 4\n.const c15 0 0 0 0\n";

formats::Module host_module(const std::string& consts, const std::string& code) {
  return load(".smash 1.0\n" + consts + "\n.host temps 4\n" + code +
              "\n.level 0 temps 0\n.input \"p\" point f32x4\n.output \"pd\" point f32x4\n  MOV o0, i0\n");
}

TEST(HostProgram, InverseMultiplyTransposeAdjointDeterminant) {
  formats::Module m = host_module(kMatrix + kZero4 + kZero8 + kMore,
                                  "  INV c4, c0\n  MMUL r0, c0, c4\n  MOV c12, r0\n  MOV c13, r1.wzyx\n"
                                  "  ADJ c8, c0\n  DET c15.yw, c0\n  TRN r0, c0\n  MOV c15.x, r3.z\n"
                                  "  MAD c14, c14, c14.y, -c14.x\n  RCP c15.z, c14.w");
  std::vector<Vec4> k = m.constants;
  auto res = smash::run_host_program(m, k);
  EXPECT_TRUE(res.warnings.empty());
  EXPECT_EQ(k[4], (Vec4{0.5f, 0, 0, -0.5f}));
  EXPECT_EQ(k[5], (Vec4{0, 0.25f, 0, -0.5f}));
  EXPECT_EQ(k[6], (Vec4{0, 0, 0.125f, -0.375f}));
  EXPECT_EQ(k[7], (Vec4{0, 0, 0, 1}));
  EXPECT_EQ(k[12], (Vec4{1, 0, 0, 0}));  // row 0 of M * M^-1
  EXPECT_EQ(k[13], (Vec4{0, 0, 1, 0}));  // row 1 reversed
  EXPECT_EQ(k[8], (Vec4{32, 0, 0, -32}));  // adj = det * inverse
  EXPECT_EQ(k[10], (Vec4{0, 0, 8, -24}));
  EXPECT_EQ(k[15][1], 64.0f);
  EXPECT_EQ(k[15][3], 64.0f);
  EXPECT_EQ(k[15][0], 3.0f);  // transpose: row 3 col 2 = M[2][3]
  EXPECT_EQ(k[14], (Vec4{0.5f, 3.5f, -6.5f, 7.5f}));  // c14 * 2 - 0.5
  EXPECT_FLOAT_EQ(k[15][2], 1.0f / 7.5f);  // reads c14 as already updated
}

TEST(HostProgram, SingularInverseWarnsAndGivesZeros) {
  formats::Module m = host_module(".const c0 1 2 3 4\n.const c1 2 4 6 8\n.const c2 0 0 1 0\n.const c3 0 0 0 1\n" +
                                      kZero4 + ".const c8 0 0 0 0\n",
                                  "  INV c4, c0\n  DET c8.x, c0");
  std::vector<Vec4> k = m.constants;
  auto res = smash::run_host_program(m, k);
  ASSERT_EQ(res.warnings.size(), 1u);
  EXPECT_NE(res.warnings[0].find("singular"), std::string::npos) << res.warnings[0];
  EXPECT_NE(res.warnings[0].find("#0"), std::string::npos) << res.warnings[0];
  for (int r = 4; r < 8; ++r) EXPECT_EQ(k[size_t(r)], (Vec4{0, 0, 0, 0}));
  EXPECT_EQ(k[8][0], 0.0f);
}

TEST(HostProgram, TooSmallTableIsRefused) {
  formats::Module m = host_module(kMatrix + kZero4, "  INV c4, c0");
  std::vector<Vec4> k(2);
  EXPECT_THROW(smash::run_host_program(m, k), std::invalid_argument);
}

}  // namespace
