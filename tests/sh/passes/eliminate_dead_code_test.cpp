// eliminate_dead_code: removes and narrows dead writes; keeps everything that
// reaches an output, KIL/BRK, loop-carried values, pinned values.
#include "ir_test_util.h"

using namespace ir_test;

namespace {
bool run(Program& p) { return sh::passes::eliminate_dead_code(p); }
}  // namespace

TEST(Dce, RemovesDeadAndNarrowsMasks) {
  Builder b;
  ValueId x = b.input(), out = b.output(), t = b.temp(), u = b.temp(), w = b.temp();
  b.emit(Opcode::Mul, w, {op(x), op(x)});             // dead
  b.emit(Opcode::Add, t, {op(x), op(x)});             // only t.y is read
  b.emit(Opcode::Mov, u, {op(x)});                    // overwritten in full before any read
  b.emit(Opcode::Mov, u, {op(x, "wzyx")});
  b.emit(Opcode::Mul, out, {op(t, "yyyy"), op(u)});
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  ASSERT_EQ(b.p.body.size(), 3u);
  EXPECT_EQ(b.p.body[0].instr.op, Opcode::Add);
  EXPECT_EQ(b.p.body[0].instr.mask, mask("y"));
  EXPECT_EQ(b.p.body[1].instr.src[0].swizzle, (std::array<uint8_t, 4>{3, 2, 1, 0}));
  EXPECT_FALSE(run(b.p));
  expect_same_behaviour(before, b.p);
}

TEST(Dce, PartialWriteKeepsEarlierDefinition) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Mov, t, {op(x)});
  b.emit(Opcode::Mov, t, mask("xz"), {op(y)});  // t.yw still from x
  b.emit(Opcode::Mov, out, {op(t)});
  b.emit(Opcode::Mov, out, mask("y"), {op(x, "x")});  // out.y overwritten: t.y dead
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  ASSERT_EQ(b.p.body.size(), 4u);
  EXPECT_EQ(b.p.body[0].instr.mask, mask("w"));
  EXPECT_EQ(b.p.body[2].instr.mask, mask("xzw"));
  expect_same_behaviour(before, b.p);
}

TEST(Dce, OutputsWrittenInBranchAndInputsReassigned) {
  Builder b;
  ValueId x = b.input(), y = b.input(), out = b.output(), t = b.temp();
  b.emit(Opcode::Add, t, {op(x), op(y)});  // used in one branch only: kept
  b.if_(op(x, "x"), [&] { b.emit(Opcode::Mov, out, {op(t)}); },
        [&] { b.emit(Opcode::Mov, x, {op(y)}); });  // dead: x not read after
  b.if_(op(y, "y"), [&] { b.emit(Opcode::Mul, t, {op(t), op(t)}); });  // dead: empty If removed
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  ASSERT_EQ(b.p.body.size(), 2u);
  EXPECT_EQ(b.p.body[1].kind, StmtKind::If);
  EXPECT_EQ(b.p.body[1].body.size(), 1u);
  EXPECT_TRUE(b.p.body[1].else_body.empty());
  expect_same_behaviour(before, b.p);
}

TEST(Dce, LoopCarriedValuesAndBreaks) {
  Builder b;
  ValueId x = b.input(), out = b.output(), acc = b.temp(), c = b.temp(), prev = b.temp(), dead = b.temp();
  b.emit(Opcode::Mov, acc, {op(b.lit(0.0f))});
  b.emit(Opcode::Mov, c, {op(b.lit(0.0f))});
  b.emit(Opcode::Mov, prev, {op(b.lit(0.0f))});
  b.loop([&] {
    b.emit(Opcode::Add, acc, {op(acc), op(prev)});  // reads prev, written later in the body
    b.emit(Opcode::Mov, prev, {op(x)});
    b.emit(Opcode::Mul, dead, {op(acc), op(acc)});  // never read
    b.emit(Opcode::Add, c, {op(c), op(b.lit(1.0f))});
    b.emit(Opcode::Sge, c, mask("y"), {op(c, "x"), op(b.lit(3.0f))});
    b.brk(op(c, "y"));
    b.emit(Opcode::Add, acc, mask("w"), {op(acc), op(b.lit(1.0f))});  // after the BRK: loop-carried
  });
  b.emit(Opcode::Mov, out, {op(acc)});
  Program before = b.p;
  EXPECT_TRUE(run(b.p));
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 0u);
  EXPECT_EQ(b.p.body.size(), 5u);
  EXPECT_EQ(b.p.body[3].body.size(), 6u);
  EXPECT_EQ(b.p.body[3].body[2].instr.mask, mask("x"));  // c.y is rewritten by SGE, c.zw never read
  expect_same_behaviour(before, b.p);
}

TEST(Dce, KeepsKilBrkLoopsAndPinned) {
  Builder b;
  b.p.level = 1;
  ValueId x = b.input(), out = b.output(), t = b.temp(), d = b.temp();
  b.kil(op(x));
  b.loop([&] { b.brk(op(x, "y")); });                // no effect on outputs, but kept
  b.emit(Opcode::Mov, t, {op(x)});                    // read by DDX: pinned, never narrowed
  b.emit(Opcode::Ddx, d, mask("x"), {op(t)});         // dead itself
  b.emit(Opcode::Mov, out, {op(x)});
  EXPECT_TRUE(run(b.p));
  ASSERT_EQ(b.p.body.size(), 4u);
  EXPECT_EQ(b.p.body[0].instr.op, Opcode::Kil);
  EXPECT_EQ(b.p.body[1].kind, StmtKind::Loop);
  EXPECT_EQ(b.p.body[2].instr.mask, 0xF);
}
