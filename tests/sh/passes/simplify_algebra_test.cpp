// simplify_algebra: the exact identities are applied, the inexact ones
// (x*0, x+(+0), x-x, ADD x,-x) are not, and results stay bit-identical.
#include "ir_test_util.h"

using namespace ir_test;


TEST(SimplifyAlgebra, ExactIdentities) {
  Builder b;
  ValueId x = b.input(), y = b.input();
  ValueId o[10];
  for (ValueId& v : o) v = b.output();
  ValueId one = b.lit(1.0f), mone = b.lit(-1.0f), mzero = b.lit(-0.0f);
  b.emit(Opcode::Mul, o[0], {op(x), op(one)});
  b.emit(Opcode::Mul, o[1], {op(one), op(x, "yxwz")});
  b.emit(Opcode::Mul, o[2], {op(x), op(mone)});
  b.emit(Opcode::Add, o[3], {op(x), op(mzero)});
  b.emit(Opcode::Mad, o[4], {op(x), op(one), op(y)});
  b.emit(Opcode::Mad, o[5], {op(mone), op(x, "xyzw", false, true), op(y)});
  b.emit(Opcode::Mad, o[6], {op(x), op(y), op(mzero)});
  b.emit(Opcode::Max, o[7], {op(x, "zzzz"), op(x, "zzzz")});
  b.emit(Opcode::Abs, o[8], {op(x, "xyzw", true)});
  b.emit(Opcode::Pow, o[9], {op(x, "y"), op(one)});  // kept: fast's pow(x, 1) is not x
  Program before = b.p;
  EXPECT_TRUE(sh::passes::simplify_algebra(b.p));
  const Opcode expect[10] = {Opcode::Mov, Opcode::Mov, Opcode::Mov, Opcode::Mov, Opcode::Add,
                             Opcode::Add, Opcode::Mul, Opcode::Mov, Opcode::Mov, Opcode::Pow};
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(b.p.body[i].instr.op, expect[i]) << i;
  EXPECT_TRUE(b.p.body[2].instr.src[0].negate);
  expect_same_behaviour(before, b.p, 2000);
}

TEST(SimplifyAlgebra, RefusesInexactIdentities) {
  Builder b;
  ValueId x = b.input();
  ValueId o[6];
  for (ValueId& v : o) v = b.output();
  b.emit(Opcode::Mul, o[0], {op(x), op(b.lit(0.0f))});            // NaN, inf, -0
  b.emit(Opcode::Add, o[1], {op(x), op(b.lit(0.0f))});            // -0 + 0 = +0
  b.emit(Opcode::Add, o[2], {op(x), neg(op(x))});                 // inf - inf
  b.emit(Opcode::Mul, o[3], {op(x), op(b.lit({1, 1, 2, 1}))});   // not 1 everywhere
  b.emit(Opcode::Mul, o[4], mask("xy"), {op(x), op(b.lit({1, 1, 2, 1}), "yyzw")});  // 1 on the mask only
  b.emit(Opcode::Max, o[5], {op(x), op(x, "yxzw")});
  Program before = b.p;
  EXPECT_TRUE(sh::passes::simplify_algebra(b.p));  // only o[4]
  EXPECT_EQ(b.p.body[0].instr.op, Opcode::Mul);
  EXPECT_EQ(b.p.body[1].instr.op, Opcode::Add);
  EXPECT_EQ(b.p.body[2].instr.op, Opcode::Add);
  EXPECT_EQ(b.p.body[3].instr.op, Opcode::Mul);
  EXPECT_EQ(b.p.body[4].instr.op, Opcode::Mov);
  EXPECT_EQ(b.p.body[5].instr.op, Opcode::Max);
  expect_same_behaviour(before, b.p, 2000);
}

TEST(SimplifyAlgebra, CmpOnConstantAndSelfMove) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.emit(Opcode::Mov, t, {op(t)});                  // removed
  b.emit(Opcode::Mov, t, mask("xy"), {op(t, "yxzw")});  // a swap: kept
  b.emit(Opcode::Cmp, out, mask("xy"), {op(b.lit({-1, -2, 3, 4})), op(t), op(y)});
  b.emit(Opcode::Cmp, out, mask("zw"), {op(b.lit({-1, -2, 3, -0.0f})), op(t), op(y)});
  b.emit(Opcode::Cmp, t, {op(b.lit({-1, -2, 3, 4})), op(t), op(y)});  // mixed: kept
  b.emit(Opcode::Add, out, {op(out), op(t)});
  Program before = b.p;
  EXPECT_TRUE(sh::passes::simplify_algebra(b.p));
  ASSERT_EQ(b.p.body.size(), 6u);
  EXPECT_EQ(b.p.body[1].instr.op, Opcode::Mov);
  EXPECT_EQ(b.p.body[2].instr.op, Opcode::Mov);
  EXPECT_EQ(b.p.body[2].instr.src[0].value, t);
  EXPECT_EQ(b.p.body[3].instr.src[0].value, y);   // 3 and -0 are not < 0
  EXPECT_EQ(b.p.body[4].instr.op, Opcode::Cmp);
  expect_same_behaviour(before, b.p, 500);
}

TEST(SimplifyAlgebra, InsideBranchesAndLoops) {
  Builder b;
  ValueId x = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.if_(op(x, "x"), [&] { b.emit(Opcode::Mul, out, {op(t), op(b.lit(1.0f))}); },
        [&] { b.loop([&] {
                b.emit(Opcode::Mad, t, {op(t), op(b.lit(1.0f)), op(b.lit(1.0f))});
                b.emit(Opcode::Mul, out, {op(t), op(b.lit(-1.0f))});
                b.emit(Opcode::Sge, t, mask("y"), {op(t, "x"), op(b.lit(3.0f))});
                b.brk(op(t, "y"));
              }); });
  Program before = b.p;
  EXPECT_TRUE(sh::passes::simplify_algebra(b.p));
  EXPECT_EQ(count_op(b.p, Opcode::Mad), 0u);
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 0u);
  expect_same_behaviour(before, b.p, 500);
}
