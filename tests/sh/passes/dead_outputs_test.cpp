// eliminate_dead_outputs: unread level-1 inputs drop the matching level-0
// outputs (never the position, never the rasterizer inputs).
#include "ir_test_util.h"

using namespace ir_test;

namespace {

struct Pair {
  Builder v, f;
  ValueId vin, vo[4], fi[5], fo;  // vo[3] = position; fi[3] depth, fi[4] xy
};

// Level 0 writes three varyings and the position; level 1 reads varying 1
// and the depth only.
void build(Pair& s) {
  s.vin = s.v.input();
  for (ValueId& o : s.vo) o = s.v.output();
  s.v.p.level = 0;
  s.f.p.level = 1;
  for (ValueId& i : s.fi) i = s.f.input();
  s.fo = s.f.output();
  ValueId t = s.v.temp();
  s.v.emit(Opcode::Mul, t, {op(s.vin), op(s.vin)});
  s.v.emit(Opcode::Mov, s.vo[0], {op(t)});                        // unread in level 1
  s.v.emit(Opcode::Add, s.vo[1], {op(s.vin), op(s.v.lit(1.0f))});
  s.v.if_(op(s.vin, "x"), [&] { s.v.emit(Opcode::Mov, s.vo[2], {op(s.vin)}); });  // unread, in a branch
  s.v.emit(Opcode::Add, s.vo[1], mask("w"), {op(s.vo[0]), op(s.vo[1])});  // level 0 reads out0 itself
  s.v.emit(Opcode::Mov, s.vo[3], {op(s.vin)});
  s.f.emit(Opcode::Mov, s.fi[0], {op(s.fi[1])});  // written but never read: still dead
  s.f.emit(Opcode::Add, s.fo, {op(s.fi[1]), op(s.fi[3], "x")});
}

}  // namespace

TEST(DeadOutputs, RemovesUnreadVaryingsFromBothLevels) {
  Pair s;
  build(s);
  Program vbefore = s.v.p;
  EXPECT_TRUE(sh::passes::eliminate_dead_outputs(s.v.p, s.f.p));
  // Level 0 keeps varying 1 and the position, renumbered 0 and 1.
  ASSERT_EQ(s.v.p.outputs.size(), 2u);
  EXPECT_EQ(s.v.p.output_decls.size(), 2u);
  EXPECT_EQ(s.v.p.outputs[0], s.vo[1]);
  EXPECT_EQ(s.v.p.outputs[1], s.vo[3]);
  EXPECT_EQ(s.v.p.values[s.vo[1]].index, 0u);
  EXPECT_EQ(s.v.p.values[s.vo[3]].index, 1u);
  EXPECT_EQ(s.v.p.values[s.vo[0]].kind, ValueKind::Temp);
  EXPECT_EQ(s.v.p.values[s.vo[2]].kind, ValueKind::Temp);
  EXPECT_EQ(count_op(s.v.p, Opcode::Mul), 1u);  // out0 still feeds out1.w
  EXPECT_EQ(s.v.p.body.size(), 5u);             // the If writing out2 is gone
  // Level 1: inputs varying 1, depth, xy.
  ASSERT_EQ(s.f.p.inputs.size(), 3u);
  EXPECT_EQ(s.f.p.input_decls.size(), 3u);
  EXPECT_EQ(s.f.p.inputs[0], s.fi[1]);
  EXPECT_EQ(s.f.p.values[s.fi[1]].index, 0u);
  EXPECT_EQ(s.f.p.values[s.fi[3]].index, 1u);
  EXPECT_EQ(s.f.p.values[s.fi[4]].index, 2u);
  EXPECT_EQ(s.f.p.values[s.fi[0]].kind, ValueKind::Temp);
  EXPECT_EQ(s.f.p.body.size(), 1u);  // the write to the dead input is gone
  // Level 0 still computes the same kept outputs.
  std::mt19937 rng(5);
  for (int t = 0; t < 200; ++t) {
    auto in = random_inputs(rng, 1);
    Result a = interpret(vbefore, in), b = interpret(s.v.p, in);
    EXPECT_TRUE(same_bits(a.outputs[1], b.outputs[0]) ||
                (std::isnan(a.outputs[1][3]) && std::isnan(b.outputs[0][3])));
    EXPECT_TRUE(same_bits(a.outputs[3], b.outputs[1]));
  }
  EXPECT_FALSE(sh::passes::eliminate_dead_outputs(s.v.p, s.f.p));
}

TEST(DeadOutputs, KeepsEverythingReadAndRefusesMismatch) {
  Pair s;
  build(s);
  s.f.emit(Opcode::Add, s.fo, {op(s.fo), op(s.fi[0])});
  s.f.if_(op(s.fi[2], "x"), [&] {});  // read as a condition
  EXPECT_FALSE(sh::passes::eliminate_dead_outputs(s.v.p, s.f.p));
  EXPECT_EQ(s.v.p.outputs.size(), 4u);

  Pair m;
  build(m);
  m.f.p.inputs.pop_back();
  m.f.p.input_decls.pop_back();
  EXPECT_FALSE(sh::passes::eliminate_dead_outputs(m.v.p, m.f.p));
  EXPECT_EQ(m.v.p.outputs.size(), 4u);
}
