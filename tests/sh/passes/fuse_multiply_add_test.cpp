// fuse_multiply_add: which MUL/ADD pairs become a MAD (modifiers and
// swizzles carried over), which must not, and the bits: unchanged in
// reference, accurate and half (checked on random inputs with specials),
// fused in fast (checked against values worked out by hand).
#include <cmath>

#include "ir_test_util.h"

using namespace ir_test;

namespace {

void expect_operand(const Operand& o, ValueId v, const char* swizzle, bool negate, bool abs) {
  const Operand want = op(v, swizzle, negate, abs);
  EXPECT_EQ(o.value, want.value);
  EXPECT_EQ(o.swizzle, want.swizzle) << "swizzle of %" << v;
  EXPECT_EQ(o.negate, want.negate) << "negate of %" << v;
  EXPECT_EQ(o.abs, want.abs) << "abs of %" << v;
}

}  // namespace

TEST(FuseMultiplyAdd, ProductAsEitherOperandWithModifiersAndSwizzles) {
  Builder b;
  ValueId x = b.input(), y = b.input(), z = b.input();
  ValueId o[4];
  for (ValueId& v : o) v = b.output();
  ValueId t[4];
  for (ValueId& v : t) v = b.temp();
  // o0 = x*y + z
  b.emit(Opcode::Mul, t[0], {op(x), op(y)});
  b.emit(Opcode::Add, o[0], {op(t[0]), op(z)});
  // o1.yw = z - t.zx with t.xz = x.wzyx * |y|: the product second, negated,
  // through a swizzle, on a partial mask (an unrelated MOV between).
  b.emit(Opcode::Mul, t[1], mask("xz"), {op(x, "wzyx"), op(y, "xyzw", false, true)});
  b.emit(Opcode::Mov, o[3], {op(z, "yxwz")});
  b.emit(Opcode::Add, o[1], mask("yw"), {op(z), op(t[1], "xzzx", true)});
  // o2 = |(-x)*y| + z: the read's abs replaces the product's modifiers.
  b.emit(Opcode::Mul, t[2], {op(x, "xyzw", true), op(y)});
  b.emit(Opcode::Add, o[2], {op(t[2], "xyzw", false, true), op(z)});
  // o3.x += -|x*y|.x (abs then negate on the read)
  b.emit(Opcode::Mul, t[3], mask("x"), {op(x), op(y)});
  b.emit(Opcode::Add, o[3], mask("x"), {op(o[3]), op(t[3], "x", true, true)});
  Program before = b.p;
  EXPECT_TRUE(sh::passes::fuse_multiply_add(b.p));
  ASSERT_EQ(b.p.body.size(), 5u) << sh::ir::print(b.p);
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 0u);
  EXPECT_EQ(count_op(b.p, Opcode::Add), 0u);
  EXPECT_EQ(count_op(b.p, Opcode::Mad), 4u);

  const Instr& m0 = b.p.body[0].instr;
  EXPECT_EQ(m0.dst, o[0]);
  expect_operand(m0.src[0], x, "xyzw", false, false);
  expect_operand(m0.src[1], y, "xyzw", false, false);
  expect_operand(m0.src[2], z, "xyzw", false, false);

  const Instr& m1 = b.p.body[2].instr;
  EXPECT_EQ(m1.dst, o[1]);
  EXPECT_EQ(m1.mask, mask("yw"));
  // entry k reads t[sw[k]], sw = xzzx: x's entries wzyx at x, z, z, x
  expect_operand(m1.src[0], x, "wyyw", true, false);
  expect_operand(m1.src[1], y, "xzzx", false, true);
  expect_operand(m1.src[2], z, "xyzw", false, false);

  const Instr& m2 = b.p.body[3].instr;
  expect_operand(m2.src[0], x, "xyzw", false, true);
  expect_operand(m2.src[1], y, "xyzw", false, true);

  const Instr& m3 = b.p.body[4].instr;
  expect_operand(m3.src[0], x, "xxxx", true, true);
  expect_operand(m3.src[1], y, "xxxx", false, true);
  expect_operand(m3.src[2], o[3], "xyzw", false, false);

  expect_same_behaviour(before, b.p, 2000, 1, kModesFusingKeeps);
}

TEST(FuseMultiplyAdd, RefusesWhatItMustNotFuse) {
  Builder b;
  ValueId x = b.input(), y = b.input(), z = b.input();
  ValueId o[8];
  for (ValueId& v : o) v = b.output();
  ValueId t[8];
  for (ValueId& v : t) v = b.temp();
  // read by two ADDs
  b.emit(Opcode::Mul, t[0], {op(x), op(y)});
  b.emit(Opcode::Add, o[0], {op(t[0]), op(z)});
  b.emit(Opcode::Add, o[1], {op(t[0]), op(x)});
  // read by the ADD and by something else
  b.emit(Opcode::Mul, t[1], {op(x), op(z)});
  b.emit(Opcode::Add, o[2], {op(t[1]), op(y)});
  b.emit(Opcode::Max, o[3], {op(t[1]), op(y)});
  // read twice by one ADD
  b.emit(Opcode::Mul, t[2], {op(y), op(z)});
  b.emit(Opcode::Add, o[4], {op(t[2]), op(t[2], "yxzw")});
  // the ADD reads a component the MUL did not write (the initial 0)
  b.emit(Opcode::Mul, t[3], mask("xy"), {op(x), op(z)});
  b.emit(Opcode::Add, o[5], mask("xz"), {op(t[3]), op(y)});
  // a source of the MUL changes before the ADD (inside an If, too)
  b.emit(Opcode::Mul, t[4], {op(t[6]), op(y)});
  b.if_(op(x, "x"), [&] { b.emit(Opcode::Mov, t[6], mask("z"), {op(z)}); });
  b.emit(Opcode::Add, o[6], {op(t[4]), op(z)});
  // a temp written twice
  b.emit(Opcode::Mul, t[5], {op(x), op(y)});
  b.emit(Opcode::Mov, t[5], mask("w"), {op(z)});
  b.emit(Opcode::Add, o[7], {op(t[5]), op(z)});
  // the product is an output
  b.emit(Opcode::Mul, o[7], mask("x"), {op(x), op(y)});
  b.emit(Opcode::Add, o[6], mask("x"), {op(o[7]), op(z)});
  Program before = b.p;
  EXPECT_FALSE(sh::passes::fuse_multiply_add(b.p));
  EXPECT_EQ(sh::ir::print(b.p), sh::ir::print(before));
  EXPECT_EQ(count_op(b.p, Opcode::Mad), 0u);
}

TEST(FuseMultiplyAdd, ControlFlowBoundaries) {
  Builder b;
  ValueId x = b.input(), y = b.input(), o = b.output(), out2 = b.output();
  ValueId across = b.temp(), into = b.temp(), i = b.temp(), inner = b.temp(), prev = b.temp(), acc = b.temp();
  // MUL before an If, ADD in its branch: not fused (the MAD would compute
  // the product where the MUL did not run: harmless here, but a loop body
  // would repeat it and its sources may change there).
  b.emit(Opcode::Mul, across, {op(x), op(y)});
  b.if_(op(x, "y"), [&] { b.emit(Opcode::Add, o, {op(across), op(y)}); });
  // MUL in a branch, ADD after: not fused.
  b.if_(op(y, "x"), [&] { b.emit(Opcode::Mul, into, {op(y), op(y)}); });
  b.emit(Opcode::Add, out2, {op(into), op(x)});
  // Both in one loop body: fused. An ADD that reads the previous
  // iteration's product (above its MUL): not.
  b.emit(Opcode::Mov, i, {op(b.lit(0.0f))});
  b.emit(Opcode::Mov, acc, {op(b.lit(0.0f))});
  b.loop([&] {
    b.emit(Opcode::Add, acc, {op(acc), op(prev)});
    b.emit(Opcode::Mul, prev, {op(i), op(x)});
    b.emit(Opcode::Mul, inner, {op(i), op(y)});
    b.emit(Opcode::Add, out2, {op(inner), op(out2)});
    b.emit(Opcode::Add, i, {op(i), op(b.lit(1.0f))});
    b.emit(Opcode::Sge, i, mask("y"), {op(i, "x"), op(b.lit(3.0f))});
    b.brk(op(i, "y"));
  });
  b.emit(Opcode::Add, o, {op(o), op(acc)});
  Program before = b.p;
  EXPECT_TRUE(sh::passes::fuse_multiply_add(b.p));
  EXPECT_EQ(count_op(b.p, Opcode::Mad), 1u) << sh::ir::print(b.p);
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 3u);
  const Stmt& loop_stmt = b.p.body[b.p.body.size() - 2];
  ASSERT_EQ(loop_stmt.kind, StmtKind::Loop);
  const Block& loop = loop_stmt.body;
  ASSERT_GE(loop.size(), 3u);
  EXPECT_EQ(loop[2].instr.op, Opcode::Mad);
  EXPECT_EQ(loop[2].instr.dst, out2);
  expect_same_behaviour(before, b.p, 500, 2, kModesFusingKeeps);
}

// The bits in fast and half, worked out by hand. x = 1 + 2^-23, so
// x*x = 1 + 2^-22 + 2^-46: rounded to binary32 it is 1 + 2^-22, and the sum
// with -(1 + 2^-22) is 0; fused (fast's MAD) it is 2^-46. In half,
// h = 1 + 2^-10 (a binary16 value): h*h = 1 + 2^-9 + 2^-20 is exact in
// binary32, but a MUL stores it as binary16, 1 + 2^-9, so MUL then ADD of
// -(1 + 2^-9) gives 0, and so does half's MAD, which stores its product as
// MUL does (SPEC 7.2); it would give 2^-20 (a binary16 subnormal) if the
// product stayed binary32.
TEST(FuseMultiplyAdd, FastFusesAndHalfRoundsTheProductAsMulStoresIt) {
  using formats::modes::Mode;
  Builder b;
  ValueId in = b.input(), minus = b.input(), o = b.output(), t = b.temp();
  b.emit(Opcode::Mul, t, mask("x"), {op(in), op(in)});
  b.emit(Opcode::Add, o, mask("x"), {op(t), op(minus)});
  Program before = b.p;
  ASSERT_TRUE(sh::passes::fuse_multiply_add(b.p));
  ASSERT_EQ(count_op(b.p, Opcode::Mad), 1u);

  const float x = 1.0f + 0x1p-23f, mx = -(1.0f + 0x1p-22f);
  const std::vector<Vec4> fp32_inputs = {{x, 0, 0, 0}, {mx, 0, 0, 0}};
  EXPECT_EQ(interpret(before, fp32_inputs, Mode::Accurate).outputs[0][0], 0.0f);
  EXPECT_EQ(interpret(b.p, fp32_inputs, Mode::Accurate).outputs[0][0], 0.0f);
  EXPECT_EQ(interpret(before, fp32_inputs, Mode::Fast).outputs[0][0], 0.0f);
  EXPECT_EQ(interpret(b.p, fp32_inputs, Mode::Fast).outputs[0][0], 0x1p-46f);  // fused

  const float h = 1.0f + 0x1p-10f, mh = -(1.0f + 0x1p-9f);
  const std::vector<Vec4> half_inputs = {{h, 0, 0, 0}, {mh, 0, 0, 0}};
  EXPECT_EQ(interpret(before, half_inputs, Mode::Half).outputs[0][0], 0.0f);
  EXPECT_EQ(interpret(b.p, half_inputs, Mode::Half).outputs[0][0], 0.0f);
  EXPECT_EQ(std::signbit(interpret(b.p, half_inputs, Mode::Half).outputs[0][0]), false);
  // The inputs tell the two rules apart: with a binary32 product, 2^-20.
  EXPECT_EQ(formats::ops::Mad{}(h, h, mh), 0x1p-20f);
}

// The pipeline fuses last, once the rounds have made single readers: here
// CSE turns the second x*y into a copy of the first, so that product has
// two readers and stays a MUL; the ADD of a copy of a product reads it
// directly after copy propagation and is fused.
TEST(FuseMultiplyAdd, InThePipelineAfterCseAndCopies) {
  Builder b;
  ValueId x = b.input(), y = b.input(), o1 = b.output(), o2 = b.output();
  ValueId p1 = b.temp(), p2 = b.temp(), q = b.temp(), copy = b.temp();
  b.emit(Opcode::Mul, p1, {op(x), op(y)});
  b.emit(Opcode::Add, o1, {op(p1), op(x)});
  b.emit(Opcode::Mul, p2, {op(x), op(y)});  // the same product: CSE
  b.emit(Opcode::Add, o2, {op(p2), op(y)});
  b.emit(Opcode::Mul, q, {op(y), op(y)});
  b.emit(Opcode::Mov, copy, {op(q)});
  b.emit(Opcode::Add, o2, mask("w"), {op(o2), op(copy)});
  Program before = b.p;
  sh::passes::optimize(b.p);
  EXPECT_EQ(count_op(b.p, Opcode::Mul), 1u) << sh::ir::print(b.p);
  EXPECT_EQ(count_op(b.p, Opcode::Mad), 1u) << sh::ir::print(b.p);
  expect_same_behaviour(before, b.p, 500, 3, kModesFusingKeeps);
}
