// fold_constants: folds all-constant ALU instructions (keeping write masks),
// folds If on a constant, leaves NOISE/KIL/BRK and non-constant code alone.
#include <cmath>

#include "ir_test_util.h"

using namespace ir_test;

TEST(FoldConstants, FoldsAllConstantInstructionKeepingMask) {
  Builder b;
  ValueId in = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, {op(in)});
  b.emit(Opcode::Add, t, mask("xz"), {op(b.lit({1, 2, 3, 4})), op(b.lit({10, 20, 30, 40}), "wzyx")});
  b.emit(Opcode::Mov, out, {op(t)});
  Program before = b.p;
  EXPECT_TRUE(sh::passes::fold_constants(b.p));
  const Instr& f = b.p.body[1].instr;
  EXPECT_EQ(f.op, Opcode::Mov);
  EXPECT_EQ(f.mask, mask("xz"));  // still a partial write: t.yw keep the input
  EXPECT_EQ(b.p.values[f.src[0].value].kind, ValueKind::Constant);
  EXPECT_FALSE(sh::passes::fold_constants(b.p));  // idempotent
  expect_same_behaviour(before, b.p);
  Result r = interpret(b.p, {{7, 8, 9, 10}});
  EXPECT_EQ(r.outputs[0], (Vec4{41, 8, 23, 10}));
}

TEST(FoldConstants, SpecialValuesAndModifiers) {
  Builder b;
  ValueId out = b.output(), o2 = b.output();
  b.emit(Opcode::Rcp, out, {op(b.lit({-0.0f, 1, 1, 1}), "x")});                // -inf
  b.emit(Opcode::Mul, o2, {op(b.lit(2.0f), "xyzw", true, true), op(b.lit({0.0f, 1, -1, 0.5f}))});
  Program before = b.p;
  EXPECT_TRUE(sh::passes::fold_constants(b.p));
  Result r = interpret(b.p, {});
  EXPECT_EQ(r.outputs[0][0], -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::signbit(r.outputs[1][0]));  // -2 * 0 = -0, kept bit-exact
  expect_same_behaviour(before, b.p, 1);
}

TEST(FoldConstants, LeavesNonConstantNoiseKilAndBrk) {
  Builder b;
  ValueId in = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Add, t, {op(in), op(b.lit(1.0f))});
  b.emit(Opcode::Noise, out, 0xF, {op(b.lit(0.3f))}, 2);
  b.kil(op(b.lit(-1.0f)));
  b.loop([&] { b.brk(op(b.lit(1.0f))); });
  Program before = b.p;
  EXPECT_FALSE(sh::passes::fold_constants(b.p));
  EXPECT_EQ(sh::ir::print(before), sh::ir::print(b.p));
}

TEST(FoldConstants, FoldsIfOnConstantCondition) {
  Builder b;
  ValueId in = b.input(), out = b.output();
  b.if_(op(b.lit({0, 1, 1, 1}), "x"), [&] { b.emit(Opcode::Mov, out, {op(in)}); },
        [&] { b.emit(Opcode::Add, out, {op(in), op(in)}); });
  b.if_(op(b.lit({0, 1, 1, 1}), "y"), [&] { b.emit(Opcode::Mul, out, mask("x"), {op(out), op(in)}); });
  // NaN condition is true.
  b.if_(op(b.lit(std::numeric_limits<float>::quiet_NaN())),
        [&] { b.emit(Opcode::Add, out, mask("w"), {op(out), op(b.lit(1.0f))}); });
  Program before = b.p;
  EXPECT_TRUE(sh::passes::fold_constants(b.p));
  for (const Stmt& s : b.p.body) EXPECT_EQ(s.kind, StmtKind::Instr);
  ASSERT_EQ(b.p.body.size(), 3u);
  EXPECT_EQ(b.p.body[0].instr.op, Opcode::Add);  // else branch of the x == 0 test
  expect_same_behaviour(before, b.p);
}

TEST(FoldConstants, FoldsInsideLoopsAndBranches) {
  Builder b;
  ValueId in = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, out, {op(in)});
  b.loop([&] {
    b.emit(Opcode::Mul, t, {op(b.lit(2.0f)), op(b.lit(3.0f))});
    b.emit(Opcode::Add, out, {op(out), op(t)});
    b.emit(Opcode::Slt, t, {op(b.lit(30.0f)), op(out)});
    b.brk(op(t, "x"));
  });
  Program before = b.p;
  EXPECT_TRUE(sh::passes::fold_constants(b.p));
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 0u);
  EXPECT_EQ(count_op(b.p, Opcode::Slt), 1u);  // reads out: not constant
  expect_same_behaviour(before, b.p);
}
