// optimize (and every pass alone): semantic preservation. Hand-built programs
// with branches and a loop, and a few hundred random structured programs
// (multiply-assigned temps, masked writes, If/Loop nesting, BRK in branches,
// KIL, modifiers, special values), are run before and after through the
// single-lane interpreter of ir_test_util.h on random inputs: kill decisions
// and outputs must match bit for bit (any NaN matches any NaN), in every
// precision mode, but for fuse_multiply_add and the pipeline that runs it
// only outside fast (fast's MAD is fused: a change of bits, SPEC 7.9).
#include "ir_test_util.h"

using namespace ir_test;

namespace {

// Hand-built: a shading-like computation with redundant work.
Program hand_built() {
  Builder b;
  ValueId n = b.input(), l = b.input(), k = b.input(), out = b.output(), pos = b.output();
  ValueId t = b.temp(), u = b.temp(), w = b.temp(), i = b.temp(), acc = b.temp();
  b.emit(Opcode::Mov, t, {op(n)});
  b.emit(Opcode::Mul, u, {op(t), op(b.lit(1.0f))});
  b.emit(Opcode::Dp3, w, mask("x"), {op(u), op(l)});
  b.emit(Opcode::Dp3, w, mask("y"), {op(n), op(l)});                // same as w.x
  b.emit(Opcode::Add, t, {op(b.lit(2.0f)), op(b.lit(3.0f))});        // folds
  b.emit(Opcode::Mov, acc, {op(b.lit(0.0f))});
  b.emit(Opcode::Mov, i, {op(b.lit(0.0f))});
  b.if_(op(w, "x"), [&] {
        b.emit(Opcode::Max, acc, {op(w, "xxxx"), op(b.lit(0.0f))});
        b.emit(Opcode::Mul, acc, mask("w"), {op(acc), op(t)});
      },
      [&] { b.emit(Opcode::Mov, acc, mask("xy"), {op(k, "yx", true)}); });
  b.loop([&] {
    b.emit(Opcode::Mad, acc, {op(acc), op(b.lit(0.5f)), op(k)});
    b.emit(Opcode::Mul, u, {op(u), op(b.lit(-1.0f))});              // dead
    b.emit(Opcode::Add, i, {op(i), op(b.lit(1.0f))});
    b.emit(Opcode::Sge, i, mask("y"), {op(i, "x"), op(b.lit(3.0f))});
    b.if_(op(acc, "z"), [&] { b.brk(op(i, "y")); }, [&] { b.brk(op(i, "y")); });
  });
  b.emit(Opcode::Mov, out, mask("x"), {op(acc, "x")});
  b.emit(Opcode::Mov, out, mask("y"), {op(acc, "y")});
  b.emit(Opcode::Mov, out, mask("zw"), {op(acc, "zw")});
  b.emit(Opcode::Mov, pos, {op(n)});
  return b.p;
}

// ---- random programs -----------------------------------------------------------
class Gen {
 public:
  explicit Gen(unsigned seed) : rng_(seed) {}

  Program make(bool with_kil) {
    Builder b;
    b_ = &b;
    kil_ = with_kil;
    for (int i = 0; i < 3; ++i) ins_.push_back(b.input());
    for (int i = 0; i < 2; ++i) outs_.push_back(b.output());
    for (int i = 0; i < 4; ++i) temps_.push_back(b.temp());
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, 0.5f}) lits_.push_back(b.lit(x));
    lits_.push_back(b.lit({1, 0, -0.0f, -1}));
    lits_.push_back(b.lit({3, -2, 0.25f, std::numeric_limits<float>::infinity()}));
    block(0);
    return b.p;
  }

 private:
  std::mt19937 rng_;
  Builder* b_ = nullptr;
  bool kil_ = false;
  std::vector<ValueId> ins_, outs_, temps_, lits_;
  int loops_ = 0;
  std::vector<Instr> recent_;
  std::vector<ValueId> pending_;

  int rnd(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  ValueId any_src() {
    switch (rnd(4)) {
      case 0: return ins_[size_t(rnd(3))];
      case 1: return outs_[size_t(rnd(2))];
      case 2: return lits_[size_t(rnd(int(lits_.size())))];
      default: return temps_[size_t(rnd(4))];
    }
  }
  ValueId any_dst() {
    int k = rnd(10);
    if (k < 6) return temps_[size_t(rnd(4))];
    if (k < 9) return outs_[size_t(rnd(2))];
    return ins_[size_t(rnd(3))];
  }
  Operand src() {
    Operand o;
    o.value = any_src();
    int k = rnd(4);
    if (k == 1) {
      uint8_t c = uint8_t(rnd(4));
      o.swizzle = {c, c, c, c};
    } else if (k == 2) {
      for (auto& s : o.swizzle) s = uint8_t(rnd(4));
    }
    o.negate = rnd(5) == 0;
    o.abs = rnd(6) == 0;
    return o;
  }
  void instr() {
    static const Opcode ops[] = {Opcode::Mov, Opcode::Mov, Opcode::Mov, Opcode::Add, Opcode::Mul,
                                 Opcode::Mad, Opcode::Dp3, Opcode::Dp4, Opcode::Dp2, Opcode::Dph,
                                 Opcode::Min, Opcode::Max, Opcode::Abs, Opcode::Flr, Opcode::Frc,
                                 Opcode::Slt, Opcode::Sge, Opcode::Seq, Opcode::Sne, Opcode::Cmp,
                                 Opcode::Lrp, Opcode::Rcp, Opcode::Rsq, Opcode::Ex2, Opcode::Lg2,
                                 Opcode::Sqrt, Opcode::Pow, Opcode::Sin, Opcode::Nrm3, Opcode::Xpd,
                                 Opcode::Mul, Opcode::Add};
    const Opcode o = ops[rnd(int(std::size(ops)))];
    const int n = formats::op_info(o).operand_count - 1;
    uint8_t m = uint8_t(rnd(4) == 0 ? 0xF : 1 + rnd(15));
    Operand s[3] = {src(), src(), src()};
    // Favour exact identities so simplify/CSE/copy-prop have work.
    if (rnd(4) == 0 && n >= 2) s[1] = src(), s[1].value = lits_[size_t(rnd(4))], s[1].swizzle = {0, 1, 2, 3};
    if (rnd(5) == 0 && n >= 2) s[1] = s[0];
    ValueId dst = any_dst();
    if (rnd(5) == 0) {  // a fresh temp, read once later through a swizzle (merge_swizzles)
      dst = b_->temp();
      pending_.push_back(dst);
    }
    Instr& in = n == 1   ? b_->emit(o, dst, m, {s[0]})
                : n == 2 ? b_->emit(o, dst, m, {s[0], s[1]})
                         : b_->emit(o, dst, m, {s[0], s[1], s[2]});
    recent_.push_back(in);
  }
  // Re-emits an earlier instruction (same opcode and operands) into another
  // destination: CSE opportunities, also across branches and loops.
  void repeat() {
    if (recent_.empty()) return instr();
    Instr in = recent_[size_t(rnd(int(recent_.size())))];
    in.dst = temps_[size_t(rnd(4))];
    if (rnd(2)) in.mask = uint8_t(1 + rnd(15));
    b_->emit(in.op, in.dst, in.mask, {}) = in;
  }
  void read_pending() {
    if (pending_.empty()) return instr();
    const size_t i = size_t(rnd(int(pending_.size())));
    const ValueId t = pending_[i];
    pending_.erase(pending_.begin() + std::ptrdiff_t(i));
    Operand o;
    o.value = t;
    for (auto& c : o.swizzle) c = uint8_t(rnd(4));
    b_->emit(Opcode::Mov, any_dst(), uint8_t(1 + rnd(15)), {o});
  }
  void block(int depth) {
    const int n = 2 + rnd(6);
    for (int i = 0; i < n; ++i) {
      const int k = rnd(20);
      if (k < 2 && depth < 3) {
        b_->if_(src(), [&] { block(depth + 1); }, rnd(2) ? std::function<void()>([&] { block(depth + 1); })
                                                        : std::function<void()>());
      } else if (k == 2 && depth < 2 && loops_ < 3) {
        ++loops_;
        // A dedicated counter bounds the loop (at most 4 iterations).
        ValueId c = b_->temp();
        const ValueId limit = b_->lit(float(1 + rnd(4)));
        b_->emit(Opcode::Mov, c, {op(b_->lit(0.0f))});
        b_->loop([&] {
          block(depth + 1);
          b_->emit(Opcode::Add, c, mask("x"), {op(c), op(b_->lit(1.0f))});
          b_->emit(Opcode::Sge, c, mask("y"), {op(c, "x"), op(limit, "x")});
          if (rnd(2)) b_->if_(src(), [&] { b_->brk(op(c, "y")); }, [&] { b_->brk(op(c, "y")); });
          else b_->brk(op(c, "y"));
          if (rnd(2)) block(depth + 1);
        });
      } else if (k == 3 && kil_) {
        b_->kil(src());
      } else if (k < 7) {
        repeat();
      } else if (k < 9) {
        read_pending();
      } else {
        instr();
      }
    }
  }
};

using PassFn = bool (*)(Program&);
struct NamedPass {
  const char* name;
  PassFn fn;
};
const NamedPass kPasses[] = {
    {"fold_constants", sh::passes::fold_constants},
    {"simplify_algebra", sh::passes::simplify_algebra},
    {"propagate_copies", sh::passes::propagate_copies},
    {"eliminate_common_subexpressions", sh::passes::eliminate_common_subexpressions},
    {"merge_swizzles", sh::passes::merge_swizzles},
    {"eliminate_dead_code", sh::passes::eliminate_dead_code},
};

}  // namespace

TEST(Optimize, HandBuiltProgramKeepsOutputsAndShrinks) {
  Program before = hand_built();
  Program after = before;
  std::vector<std::string> seen;
  sh::passes::optimize(after, [&](const sh::passes::PassEvent& e) {
    seen.push_back(e.pass);
    EXPECT_EQ(e.program, &after);
    EXPECT_GE(e.seconds, 0.0);
  });
  ASSERT_GE(seen.size(), 7u);
  EXPECT_LE(seen.size(), 6u * 8 + 1);
  EXPECT_EQ(seen[0], "fold_constants");
  EXPECT_EQ(seen[5], "eliminate_dead_code");
  EXPECT_EQ(seen.back(), "fuse_multiply_add");  // once, after the rounds
  EXPECT_LT(count_instrs(after), count_instrs(before));
  EXPECT_EQ(count_op(after, Opcode::Dp3), 1u);
  EXPECT_EQ(count_op(after, Opcode::Brk), 2u);
  expect_same_behaviour(before, after, 2000, 1, kModesFusingKeeps);
  // A second run finds nothing more to do in its first round.
  Program again = after;
  int events = 0;
  sh::passes::optimize(again, [&](const sh::passes::PassEvent& e) {
    ++events;
    EXPECT_FALSE(e.changed) << e.pass;
  });
  EXPECT_EQ(events, 7);
  EXPECT_EQ(sh::ir::print(again), sh::ir::print(after));
}

TEST(Optimize, WithoutObserver) {
  Program p = hand_built();
  Program before = p;
  sh::passes::optimize(p);
  expect_same_behaviour(before, p, 200, 1, kModesFusingKeeps);
}

TEST(Optimize, RandomProgramsEachPassAndPipeline) {
  size_t shrunk = 0;
  for (unsigned seed = 0; seed < 500; ++seed) {
    Gen g(seed);
    const Program before = g.make(seed % 3 == 0);
    for (const NamedPass& pass : kPasses) {
      SCOPED_TRACE(std::string(pass.name) + " seed " + std::to_string(seed));
      Program p = before;
      pass.fn(p);
      expect_same_behaviour(before, p, 40, seed);
      if (HasFatalFailure()) return;
    }
    {
      SCOPED_TRACE("fuse_multiply_add seed " + std::to_string(seed));
      Program p = before;
      sh::passes::fuse_multiply_add(p);
      expect_same_behaviour(before, p, 40, seed, kModesFusingKeeps);
      if (HasFatalFailure()) return;
    }
    SCOPED_TRACE("optimize seed " + std::to_string(seed));
    Program p = before;
    sh::passes::optimize(p);
    expect_same_behaviour(before, p, 60, seed + 1000, kModesFusingKeeps);
    if (HasFatalFailure()) return;
    shrunk += count_instrs(p) < count_instrs(before);
  }
  EXPECT_GT(shrunk, 250u);  // the pipeline does something on most programs
}

// Host program: matrix ops write four registers through their row-0 value,
// so no fact survives them and they (and every Uniform write) stay.
TEST(Optimize, HostProgramMatrixOpsAreBarriers) {
  Builder b;
  b.p.level = sh::ir::kHostLevel;
  const ValueId m0 = b.p.add_uniform({0, 0}, 4), m0r1 = b.p.add_uniform({0, 1}, 4);
  const ValueId a = b.p.add_uniform({1, 0}, 4), c = b.p.add_uniform({2, 0}, 4);
  const ValueId r = b.p.add_uniform({3, 0}, 4), s = b.p.add_uniform({4, 0}, 4);
  const ValueId t = b.temp();
  b.emit(Opcode::Mov, t, {op(m0r1)});
  b.emit(Opcode::Mul, r, {op(m0r1), op(c)});
  b.emit(Opcode::Mmul, m0, {op(a), op(c)});     // rewrites m0r1 too
  b.emit(Opcode::Mov, s, {op(t)});               // must still read the old row through t
  b.emit(Opcode::Mul, r, mask("x"), {op(m0r1), op(c)});  // not the earlier MUL
  sh::passes::optimize(b.p);
  ASSERT_EQ(b.p.body.size(), 5u);
  EXPECT_EQ(b.p.body[2].instr.op, Opcode::Mmul);
  EXPECT_EQ(b.p.body[3].instr.src[0].value, t);
  EXPECT_EQ(b.p.body[4].instr.op, Opcode::Mul);
}
