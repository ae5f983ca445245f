// simplify_algebra: local rewrites of one instruction into a cheaper one that
// gives the same bits in every case, NaN, infinities and signed zeros
// included (the IR's operand negate/abs are sign-bit operations):
//   MUL x, 1 -> MOV x          MUL x, -1 -> MOV -x        (either operand)
//   ADD x, -0 -> MOV x                                     (either operand)
//   MAD x, 1, c -> ADD x, c    MAD x, -1, c -> ADD -x, c   MAD a, b, -0 -> MUL a, b
//   MIN x, x -> MOV x          MAX x, x -> MOV x
//   ABS x -> MOV |x|
//   CMP k, b, c -> MOV b or MOV c when the constant k selects the same side
//     in every written component
//   MOV x, x (same value, identity swizzle on the mask, no modifiers) -> removed
// A constant operand qualifies only where every component the instruction
// reads through it is exactly that value.
//
// Deliberately not done, because they are wrong for some inputs:
//   x*0 -> 0 (NaN, inf, and -0 for negative x), x-x / ADD x,-x -> 0 (NaN, inf),
//   ADD x, +0 -> x (gives +0 for x = -0: rejected, we keep the pass bit-exact),
//   LRP with a = 0 or 1 (0*inf = NaN), x*2 -> x+x (fine, but no gain),
//   POW x, 0.5 -> SQRT (pow(-0, .5) = +0, sqrt(-0) = -0), RCP(RCP x) -> x,
//   POW x, 1 -> x (fast mode's pow is exp2(log2 x), not exactly x).
// "Every case" means in every precision mode (the mode is chosen when
// rendering): each rewrite holds for the registers of every mode because a
// register already holds a loaded or stored value of that mode.
// No reassociation, no commutation (MIN/MAX of two NaNs keeps the second).
#include <cstring>

#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using formats::Opcode;
using ir::Instr;
using ir::Operand;
using ir::Program;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Operand `i` is a Constant equal to `k` in every entry the op reads.
bool is_const(const Program& p, const Instr& in, int i, float k) {
  const Operand& o = in.src[size_t(i)];
  if (!util::is_kind(p, o.value, ir::ValueKind::Constant)) return false;
  const uint8_t used = util::used_entries(in, i);
  if (!used) return false;
  const formats::Vec4 v = util::literal_operand(p, o);
  for (size_t e = 0; e < 4; ++e)
    if ((used & (1u << e)) && !same_bits(v[e], k)) return false;
  return true;
}

bool same_operand(const Operand& a, const Operand& b, uint8_t used) {
  if (a.value != b.value || a.negate != b.negate || a.abs != b.abs) return false;
  for (size_t e = 0; e < 4; ++e)
    if ((used & (1u << e)) && a.swizzle[e] != b.swizzle[e]) return false;
  return true;
}

Operand negated(Operand o) {
  o.negate = !o.negate;
  return o;
}

void make(Instr& in, Opcode op, std::initializer_list<Operand> srcs) {
  std::array<Operand, 3> s{};
  size_t n = 0;
  for (const Operand& o : srcs) s[n++] = o;
  in.op = op;
  in.control = 0;
  in.src = s;
  in.src_count = uint8_t(n);
}

// Rewrites `in`; returns whether it changed.
bool simplify(const Program& p, Instr& in) {
  const Operand a = in.src[0], b = in.src[1], c = in.src[2];
  switch (in.op) {
    case Opcode::Mul:
      if (is_const(p, in, 1, 1.0f)) return make(in, Opcode::Mov, {a}), true;
      if (is_const(p, in, 0, 1.0f)) return make(in, Opcode::Mov, {b}), true;
      if (is_const(p, in, 1, -1.0f)) return make(in, Opcode::Mov, {negated(a)}), true;
      if (is_const(p, in, 0, -1.0f)) return make(in, Opcode::Mov, {negated(b)}), true;
      return false;
    case Opcode::Add:
      if (is_const(p, in, 1, -0.0f)) return make(in, Opcode::Mov, {a}), true;
      if (is_const(p, in, 0, -0.0f)) return make(in, Opcode::Mov, {b}), true;
      return false;
    case Opcode::Mad:
      // round(x * 1) = x exactly, so MAD x, 1, c = ADD x, c bit for bit.
      if (is_const(p, in, 1, 1.0f)) return make(in, Opcode::Add, {a, c}), true;
      if (is_const(p, in, 0, 1.0f)) return make(in, Opcode::Add, {b, c}), true;
      if (is_const(p, in, 1, -1.0f)) return make(in, Opcode::Add, {negated(a), c}), true;
      if (is_const(p, in, 0, -1.0f)) return make(in, Opcode::Add, {negated(b), c}), true;
      if (is_const(p, in, 2, -0.0f)) return make(in, Opcode::Mul, {a, b}), true;
      return false;
    case Opcode::Min:
    case Opcode::Max:
      if (same_operand(a, b, in.mask)) return make(in, Opcode::Mov, {a}), true;
      return false;
    case Opcode::Abs: {
      Operand x = a;
      x.abs = true;
      x.negate = false;
      return make(in, Opcode::Mov, {x}), true;
    }
    case Opcode::Cmp: {
      if (!util::is_kind(p, a.value, ir::ValueKind::Constant) || !in.mask) return false;
      const formats::Vec4 v = util::literal_operand(p, a);
      bool all_neg = true, none_neg = true;
      for (size_t k = 0; k < 4; ++k) {
        if (!(in.mask & (1u << k))) continue;
        if (v[k] < 0.0f) none_neg = false;
        else all_neg = false;
      }
      if (all_neg) return make(in, Opcode::Mov, {b}), true;
      if (none_neg) return make(in, Opcode::Mov, {c}), true;
      return false;
    }
    default:
      return false;
  }
}

bool is_self_move(const Instr& in) {
  if (in.op != Opcode::Mov || in.src[0].value != in.dst || in.src[0].negate || in.src[0].abs) return false;
  for (size_t k = 0; k < 4; ++k)
    if ((in.mask & (1u << k)) && in.src[0].swizzle[k] != k) return false;
  return true;
}

bool simplify_block(const Program& p, ir::Block& b) {
  bool changed = false;
  for (size_t i = 0; i < b.size();) {
    ir::Stmt& s = b[i];
    if (s.kind != ir::StmtKind::Instr) {
      changed |= simplify_block(p, s.body);
      changed |= simplify_block(p, s.else_body);
      ++i;
      continue;
    }
    changed |= simplify(p, s.instr);
    if (is_self_move(s.instr)) {
      b.erase(b.begin() + std::ptrdiff_t(i));
      changed = true;
      continue;
    }
    ++i;
  }
  return changed;
}

}  // namespace

bool simplify_algebra(ir::Program& p) { return simplify_block(p, p.body); }

}  // namespace sh::passes
