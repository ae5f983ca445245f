// propagate_copies: what it rewrites and what it must leave alone.
#include "ir_test_util.h"

using namespace ir_test;

namespace {
bool run(Program& p) { return sh::passes::propagate_copies(p); }
}  // namespace

TEST(PropagateCopies, ComposesSwizzlesAndModifiers) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), o2 = b.output(), t = b.temp(), u = b.temp();
  b.emit(Opcode::Mov, t, {op(x, "wzyx")});
  b.emit(Opcode::Add, out, {op(t, "xxyy"), op(y)});
  b.emit(Opcode::Mov, u, {op(x, "xyzw", true, true)});  // u = -|x|
  b.emit(Opcode::Mul, o2, {op(u, "xyzw", true), op(u, "xyzw", false, true)});  // -u, |u|
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  const Instr& add = b.p.body[1].instr;
  EXPECT_EQ(add.src[0].value, x);
  EXPECT_EQ(add.src[0].swizzle, (std::array<uint8_t, 4>{3, 3, 2, 2}));
  const Instr& mul = b.p.body[3].instr;
  EXPECT_EQ(mul.src[0].value, x);
  EXPECT_TRUE(mul.src[0].abs);
  EXPECT_FALSE(mul.src[0].negate);  // -(-|x|) = |x|
  EXPECT_TRUE(mul.src[1].abs);
  EXPECT_FALSE(mul.src[1].negate);  // |-|x|| = |x|
  expect_same_behaviour(before, b.p, 1000);
}

TEST(PropagateCopies, RespectsRedefinitionAndPartialWrites) {
  Builder b;
  ValueId x = b.input(), y = b.input(), o0 = b.output(), o1 = b.output(), o2 = b.output();
  ValueId t = b.temp(), u = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.emit(Opcode::Add, x, mask("y"), {op(x), op(y)});  // the source changes in y only
  b.emit(Opcode::Mov, o0, {op(t, "xxzw")});           // reads t.x, t.z: still x
  b.emit(Opcode::Mov, o1, {op(t, "yyyy")});           // t.y is no longer x.y
  b.emit(Opcode::Mov, u, mask("xy"), {op(y)});        // partial copy
  b.emit(Opcode::Mov, o2, {op(u)});                   // reads u.zw (initial zeros): kept
  b.emit(Opcode::Mov, o2, mask("x"), {op(u, "y")});   // u.y = y.y
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(b.p.body[2].instr.src[0].value, x);
  EXPECT_EQ(b.p.body[3].instr.src[0].value, t);
  EXPECT_EQ(b.p.body[5].instr.src[0].value, u);
  EXPECT_EQ(b.p.body[6].instr.src[0].value, y);
  expect_same_behaviour(before, b.p);
}

TEST(PropagateCopies, SelfOverlappingCopyIsNotAFact) {
  Builder b;
  ValueId x = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.emit(Opcode::Mov, t, mask("xy"), {op(t, "yxzw")});  // swap in place
  b.emit(Opcode::Mov, out, {op(t)});
  Program before = b.p;
  run(b.p);
  expect_same_behaviour(before, b.p);
}

TEST(PropagateCopies, LoopReadBeforeLaterWriteInBody) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp(), u = b.temp(), c = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.emit(Opcode::Mov, u, {op(x)});
  b.emit(Opcode::Mov, c, {op(b.lit(0.0f))});
  b.loop([&] {
    b.emit(Opcode::Add, out, {op(out), op(t)});  // t is y from the second iteration on
    b.emit(Opcode::Add, out, {op(out), op(u)});  // u stays x, but x changes below
    b.emit(Opcode::Mov, t, {op(y)});
    b.emit(Opcode::Add, x, {op(x), op(b.lit(1.0f))});
    b.emit(Opcode::Add, c, {op(c), op(b.lit(1.0f))});
    b.emit(Opcode::Sge, c, mask("y"), {op(c, "x"), op(b.lit(3.0f))});
    b.brk(op(c, "y"));
  });
  b.emit(Opcode::Mov, out, mask("w"), {op(t, "x")});  // after the loop t is y: not x
  Program before = b.p;
  run(b.p);
  const Block& body = b.p.body[3].body;
  EXPECT_EQ(body[0].instr.src[1].value, t);
  EXPECT_EQ(body[1].instr.src[1].value, u);
  EXPECT_EQ(b.p.body[4].instr.src[0].value, t);
  expect_same_behaviour(before, b.p);
}

TEST(PropagateCopies, CopyInsideLoopUsedLaterInSameIteration) {
  Builder b;
  ValueId x = b.input(), out = b.output(), t = b.temp();
  b.loop([&] {
    b.emit(Opcode::Mov, t, {op(x, "yxzw")});
    b.emit(Opcode::Add, out, {op(out), op(t)});
    b.emit(Opcode::Add, x, {op(x), op(b.lit(1.0f))});
    b.brk(op(b.lit(1.0f)));
  });
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(b.p.body[0].body[1].instr.src[1].value, x);
  expect_same_behaviour(before, b.p);
}

TEST(PropagateCopies, BranchesMeet) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp(), u = b.temp(), c = b.temp();
  b.emit(Opcode::Mov, c, {op(y)});
  b.if_(op(c, "x"), [&] {  // condition rewritten to y.x
        b.emit(Opcode::Mov, t, {op(x)});
        b.emit(Opcode::Mov, u, {op(x)});
      },
      [&] {
        b.emit(Opcode::Mov, t, {op(x)});
        b.emit(Opcode::Mov, u, {op(y)});
      });
  b.emit(Opcode::Add, out, {op(t), op(u)});  // t: x on both paths; u differs
  b.if_(op(x, "y"), [&] { b.emit(Opcode::Mov, t, {op(y)}); });  // output written in a branch
  b.emit(Opcode::Mov, out, mask("w"), {op(t, "x")});
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(b.p.body[1].cond.value, y);
  EXPECT_EQ(b.p.body[2].instr.src[0].value, x);
  EXPECT_EQ(b.p.body[2].instr.src[1].value, u);
  EXPECT_EQ(b.p.body[4].instr.src[0].value, t);
  expect_same_behaviour(before, b.p, 1000);
}

TEST(PropagateCopies, NeverRewritesDerivativeOperands) {
  Builder b;
  b.p.level = 1;
  ValueId x = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.emit(Opcode::Ddx, out, {op(t)});
  b.emit(Opcode::Kil, 0, 0, {op(t)});  // KIL operand may be rewritten
  run(b.p);
  EXPECT_EQ(b.p.body[1].instr.src[0].value, t);
  EXPECT_EQ(b.p.body[2].instr.src[0].value, x);
}
