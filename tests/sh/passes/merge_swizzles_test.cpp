// merge_swizzles: forwarding into a swizzled MOV and joining adjacent writes.
#include "ir_test_util.h"

using namespace ir_test;

namespace {
bool run(Program& p) { return sh::passes::merge_swizzles(p); }
}  // namespace

TEST(MergeSwizzles, ForwardsIntoSwizzledMov) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), o2 = b.output(), t = b.temp(), u = b.temp();
  b.emit(Opcode::Add, t, mask("xy"), {op(x, "zwxy"), op(y)});
  b.emit(Opcode::Mov, out, mask("xzw"), {op(t, "yxxy")});
  b.emit(Opcode::Dp3, u, mask("x"), {op(x), op(y)});
  b.emit(Opcode::Mov, o2, {op(u, "xxxx")});
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  ASSERT_EQ(b.p.body.size(), 2u);
  const Instr& add = b.p.body[0].instr;
  EXPECT_EQ(add.op, Opcode::Add);
  EXPECT_EQ(add.dst, out);
  EXPECT_EQ(add.mask, mask("xzw"));
  EXPECT_EQ(add.src[0].swizzle[0], 3);  // t.y = x.w + y.y
  EXPECT_EQ(add.src[1].swizzle[0], 1);
  EXPECT_EQ(b.p.body[1].instr.op, Opcode::Dp3);
  EXPECT_EQ(b.p.body[1].instr.dst, o2);
  expect_same_behaviour(before, b.p, 1000);
}

TEST(MergeSwizzles, RefusesWhenUnsafe) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output();
  ValueId t1 = b.temp(), t2 = b.temp(), t3 = b.temp(), t4 = b.temp(), t5 = b.temp();
  // source redefined in between
  b.emit(Opcode::Add, t1, {op(x), op(y)});
  b.emit(Opcode::Mov, x, mask("x"), {op(y)});
  b.emit(Opcode::Mov, out, mask("x"), {op(t1, "x")});
  // reads a component the first did not write (the initial zero)
  b.emit(Opcode::Mul, t2, mask("x"), {op(x), op(y)});
  b.emit(Opcode::Mov, out, mask("y"), {op(t2, "y")});
  // read twice
  b.emit(Opcode::Mul, t3, {op(x), op(y)});
  b.emit(Opcode::Mov, out, mask("z"), {op(t3, "x")});
  b.emit(Opcode::Add, out, mask("w"), {op(t3), op(out)});
  // the reader has a modifier
  b.emit(Opcode::Mul, t4, {op(x), op(y)});
  b.emit(Opcode::Mov, y, {op(t4, "yxzw", true)});
  // written in a branch in between
  b.emit(Opcode::Mul, t5, {op(x), op(y)});
  b.if_(op(x, "w"), [&] { b.emit(Opcode::Mov, y, mask("z"), {op(x)}); });
  b.emit(Opcode::Mov, out, {op(t5, "wzyx")});
  Program before = b.p;
  EXPECT_FALSE(run(b.p));
  EXPECT_EQ(sh::ir::print(before), sh::ir::print(b.p));
}

TEST(MergeSwizzles, ForwardsAcrossUnrelatedBranchAndKil) {
  Builder b;
  b.p.level = 1;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp(), u = b.temp();
  b.emit(Opcode::Mad, t, {op(x), op(y), op(x, "wwww")});
  b.kil(op(y));
  b.if_(op(x, "w"), [&] { b.emit(Opcode::Mov, u, {op(y)}); });
  b.emit(Opcode::Mov, out, {op(t, "wzyx")});
  b.emit(Opcode::Add, out, mask("x"), {op(out), op(u)});
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(count_op(b.p, Opcode::Mad), 1u);
  EXPECT_EQ(b.p.body[0].kind, StmtKind::Instr);
  EXPECT_EQ(b.p.body[0].instr.op, Opcode::Kil);
  expect_same_behaviour(before, b.p, 1000);
}

TEST(MergeSwizzles, JoinsAdjacentDisjointWrites) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), o2 = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, mask("x"), {op(x, "y")});
  b.emit(Opcode::Mov, t, mask("zw"), {op(x, "xxxx")});
  b.emit(Opcode::Add, t, mask("y"), {op(x), op(y, "xxxx", true)});
  b.emit(Opcode::Add, t, mask("w"), {op(x), op(y, "xxxx", true)});  // overlaps w: not joined with MOVs
  b.emit(Opcode::Mov, out, {op(t)});
  b.emit(Opcode::Mov, o2, mask("xy"), {op(b.lit({1, 2, 3, 4}))});
  b.emit(Opcode::Mov, o2, mask("z"), {op(b.lit({5, 6, 7, 8}), "w")});
  b.emit(Opcode::Mul, o2, mask("w"), {op(o2), op(x)});
  b.emit(Opcode::Mul, o2, mask("x"), {op(o2), op(x)});  // reads its own destination: not joined
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(b.p.body[0].instr.mask, mask("xzw"));
  EXPECT_EQ(b.p.body[0].instr.src[0].swizzle, (std::array<uint8_t, 4>{1, 1, 0, 0}));
  EXPECT_EQ(b.p.body[1].instr.mask, mask("yw"));
  EXPECT_EQ(b.p.body[3].instr.mask, mask("xyz"));
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 2u);
  expect_same_behaviour(before, b.p, 1000);
}
