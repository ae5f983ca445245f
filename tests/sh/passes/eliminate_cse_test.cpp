// eliminate_common_subexpressions: reuse and its limits.
#include "ir_test_util.h"

using namespace ir_test;

namespace {
bool run(Program& p) { return sh::passes::eliminate_common_subexpressions(p); }
}  // namespace

TEST(Cse, ReusesIdenticalExpression) {
  Builder b;
  ValueId x = b.input(), y = b.input(), o0 = b.output(), o1 = b.output(), t = b.temp(), u = b.temp();
  b.emit(Opcode::Mul, t, {op(x), op(y, "yxzw")});
  b.emit(Opcode::Mul, u, mask("xz"), {op(x), op(y, "yxzw")});
  b.emit(Opcode::Dp3, t, mask("y"), {op(x), op(y)});  // t changes: the first MUL is gone
  b.emit(Opcode::Dp3, o1, {op(x), op(y)});            // replicating: MOV o1, t.yyyy
  b.emit(Opcode::Add, o0, {op(t), op(u)});
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(b.p.body[1].instr.op, Opcode::Mov);
  EXPECT_EQ(b.p.body[1].instr.src[0].value, t);
  EXPECT_EQ(b.p.body[3].instr.op, Opcode::Mov);
  EXPECT_EQ(b.p.body[3].instr.src[0].swizzle, (std::array<uint8_t, 4>{1, 1, 1, 1}));
  expect_same_behaviour(before, b.p, 1000);
}

TEST(Cse, RespectsRedefinitionAndMasks) {
  Builder b;
  ValueId x = b.input(), y = b.input(), o0 = b.output(), o1 = b.output(), o2 = b.output();
  ValueId t = b.temp(), u = b.temp();
  b.emit(Opcode::Add, t, mask("xy"), {op(x), op(y)});
  b.emit(Opcode::Add, o0, {op(x), op(y)});          // needs zw, not computed: kept
  b.emit(Opcode::Add, x, mask("w"), {op(x), op(y)}); // source redefined
  b.emit(Opcode::Add, o1, mask("xy"), {op(x), op(y)});  // kept
  b.emit(Opcode::Add, u, {op(u), op(y)});           // dst among sources: not available
  b.emit(Opcode::Add, o2, {op(u), op(y)});          // kept (u changed)
  b.emit(Opcode::Add, o2, mask("x"), {op(o2), op(t)});
  Program before = b.p;
  EXPECT_FALSE(run(b.p));
  expect_same_behaviour(before, b.p);
}

TEST(Cse, LoopsAndBranches) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp(), u = b.temp(), c = b.temp();
  b.emit(Opcode::Mul, t, {op(x), op(y)});
  b.emit(Opcode::Mul, u, {op(x), op(x)});
  b.emit(Opcode::Mov, c, {op(b.lit(0.0f))});
  b.loop([&] {
    b.emit(Opcode::Mul, out, {op(x), op(y)});   // x changes later in the body: kept
    b.emit(Opcode::Mul, out, mask("w"), {op(y), op(y)});
    b.emit(Opcode::Add, out, {op(out), op(u)});
    b.emit(Opcode::Mul, u, {op(y), op(y)});     // first MUL y,y is not reusable before it either
    b.emit(Opcode::Add, x, {op(x), op(b.lit(1.0f))});
    b.emit(Opcode::Add, c, {op(c), op(b.lit(1.0f))});
    b.emit(Opcode::Sge, c, mask("y"), {op(c, "x"), op(b.lit(2.0f))});
    b.brk(op(c, "y"));
  });
  const ValueId two = b.lit(2.0f);
  b.if_(op(y, "z"), [&] { b.emit(Opcode::Mul, t, {op(y), op(two)}); });
  b.emit(Opcode::Mul, out, mask("x"), {op(y), op(two)});  // computed in a branch only: kept
  b.emit(Opcode::Add, out, {op(out), op(t)});
  Program before = b.p;
  EXPECT_FALSE(run(b.p));
  expect_same_behaviour(before, b.p);

  // Unchanged across a loop that does not touch them: reusable after it.
  Builder d;
  ValueId dx = d.input(), dout = d.output(), dt = d.temp(), dc = d.temp();
  d.emit(Opcode::Rsq, dt, mask("x"), {op(dx, "z")});
  d.loop([&] {
    d.emit(Opcode::Rsq, dc, mask("y"), {op(dx, "z")});  // reused inside
    d.brk(op(d.lit(1.0f)));
  });
  d.emit(Opcode::Rsq, dout, {op(dx, "z")});
  d.emit(Opcode::Add, dout, mask("w"), {op(dout), op(dc, "y")});
  Program dbefore = d.p;
  EXPECT_TRUE(run(d.p));
  EXPECT_EQ(d.p.body[1].body[0].instr.op, Opcode::Mov);
  EXPECT_EQ(d.p.body[2].instr.op, Opcode::Mov);
  expect_same_behaviour(dbefore, d.p);
}

TEST(Cse, LeavesEffectsAndDerivatives) {
  Builder b;
  b.p.level = 1;
  ValueId x = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Ddx, t, {op(x)});
  b.emit(Opcode::Ddx, out, {op(x)});
  b.kil(op(x));
  b.kil(op(x));
  EXPECT_FALSE(run(b.p));
}
