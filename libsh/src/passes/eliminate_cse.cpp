// eliminate_common_subexpressions: forward available-expression CSE.
//
// After `t.m1 = OP(srcs)` (t a Temp not among srcs), a later instruction
// `d.m2 = OP(srcs)` with the identical opcode, control, texture and
// operands (value, swizzle, modifiers; Constants compare by their bits)
// becomes `MOV d.m2, t` when neither t nor any source value has been
// written in between and every component it writes was computed by the
// first (m2 within m1); for the replicating ops
// (scalar functions, dot products: every component is the same value) it
// becomes `MOV d.m2, t.cccc` with c any component of m1.
//
// Control flow is handled as in propagate_copies: branches start from the
// expressions available before an If and only those still available at the
// end of both survive it; a Loop forgets every expression whose result or
// sources its body writes (anywhere), before and after the loop.
//
// Deliberately not done: DDX, DDY and texture lookups are never reused (lane
// dependent, and lookups are not moved across anything), nor KIL, BRK or
// matrix ops (a matrix op forgets everything). No commutativity (ADD a,b vs
// ADD b,a are different; MIN/MAX of two NaNs is not symmetric), no reuse of
// expressions computed inside an If after it, no partial-mask merging.
#include <cstring>
#include <vector>

#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using formats::Opcode;
using ir::Block;
using ir::Instr;
using ir::ValueId;

struct Avail {
  uint64_t id = 0;
  Instr expr;
};
using State = std::vector<Avail>;

bool eligible(Opcode op) {
  return (util::is_pure_alu(op) || op == Opcode::Noise) && !util::reads_other_lanes(op);
}

// Same operand; two distinct Constants with bit-identical literals count as
// the same value (literals are not always deduplicated).
bool same_operand(const ir::Program& p, const ir::Operand& a, const ir::Operand& b) {
  if (a == b) return true;
  if (a.swizzle != b.swizzle || a.negate != b.negate || a.abs != b.abs) return false;
  if (!util::is_kind(p, a.value, ir::ValueKind::Constant) || !util::is_kind(p, b.value, ir::ValueKind::Constant))
    return false;
  const auto& x = p.literals[p.values[a.value].index];
  const auto& y = p.literals[p.values[b.value].index];
  return std::memcmp(x.data(), y.data(), sizeof x) == 0;
}

bool same_expr(const ir::Program& p, const Instr& a, const Instr& b) {
  if (a.op != b.op || a.control != b.control || a.src_count != b.src_count || a.texture != b.texture)
    return false;
  for (int i = 0; i < a.src_count; ++i)
    if (!same_operand(p, a.src[size_t(i)], b.src[size_t(i)])) return false;
  return true;
}

class Cse {
 public:
  explicit Cse(ir::Program& p) : p_(p) {}
  bool run() {
    State s;
    block(p_.body, s);
    return changed_;
  }

 private:
  ir::Program& p_;
  bool changed_ = false;
  uint64_t next_id_ = 0;

  static void kill(State& s, ValueId v) {
    std::erase_if(s, [&](const Avail& a) {
      if (a.expr.dst == v) return true;
      for (int i = 0; i < a.expr.src_count; ++i)
        if (a.expr.src[size_t(i)].value == v) return true;
      return false;
    });
  }

  void instr(Instr& in, State& s) {
    if (util::is_matrix_op(in.op)) {
      s.clear();
      return;
    }
    if (!in.has_dst()) return;
    bool replaced = false;
    if (eligible(in.op) && in.mask) {
      for (const Avail& a : s) {
        if (!same_expr(p_, a.expr, in)) continue;
        ir::Operand src{};
        src.value = a.expr.dst;
        if (util::is_replicating(in.op)) {
          uint8_t c = 0;
          while (!(a.expr.mask & (1u << c))) ++c;
          src.swizzle = {c, c, c, c};
        } else if (in.mask & ~a.expr.mask) {
          continue;  // some component was not computed
        }
        in.op = Opcode::Mov;
        in.control = 0;
        in.src = {};
        in.src[0] = src;
        in.src_count = 1;
        replaced = true;
        changed_ = true;
        break;
      }
    }
    kill(s, in.dst);
    if (replaced || !eligible(in.op) || !in.mask || !util::is_kind(p_, in.dst, ir::ValueKind::Temp)) return;
    for (int i = 0; i < in.src_count; ++i)
      if (in.src[size_t(i)].value == in.dst) return;
    if (in.op == Opcode::Mov) return;  // copies are propagate_copies' business
    s.push_back(Avail{next_id_++, in});
  }

  static State meet(const State& a, const State& b) {
    State r;
    for (const Avail& x : a)
      for (const Avail& y : b)
        if (x.id == y.id) {
          r.push_back(x);
          break;
        }
    return r;
  }

  void block(Block& b, State& s) {
    for (ir::Stmt& st : b) {
      switch (st.kind) {
        case ir::StmtKind::Instr: instr(st.instr, s); break;
        case ir::StmtKind::If: {
          State t = s, e = s;
          block(st.body, t);
          block(st.else_body, e);
          s = meet(t, e);
          break;
        }
        case ir::StmtKind::Loop: {
          if (util::block_has_matrix_op(st.body)) s.clear();
          std::vector<uint8_t> written(p_.values.size(), 0);
          util::collect_writes(st.body, written);
          for (ValueId v = 0; v < written.size(); ++v)
            if (written[v]) kill(s, v);
          State inner = s;
          block(st.body, inner);
          break;
        }
      }
    }
  }
};

}  // namespace

bool eliminate_common_subexpressions(ir::Program& p) { return Cse(p).run(); }

}  // namespace sh::passes
