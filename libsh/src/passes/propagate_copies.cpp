// propagate_copies: forward copy propagation, per component.
//
// After `MOV t.m, s.sw` (t a Temp, s another value, any negate/abs) each
// component k in m of t is known to equal (modifiers of) component sw[k] of
// s, until t's component k or s's component sw[k] is written again. A later
// operand reading t is rewritten to read s directly when every component it
// reads is such a copy of the same s with the same modifiers; the swizzle is
// composed and the modifiers combined exactly (abs/negate are sign-bit
// operations: -(-x) = x, |-x| = |x|, bit for bit).
//
// Control flow: an If's branches start from the state before it and the
// state after it is what both branches agree on; a Loop starts (and ends)
// from the state before it minus every fact about a value written anywhere
// in its body (the body is re-entered along the back edge), so facts made
// inside a loop body are used only later in the same iteration.
//
// Deliberately not done:
//  - operands of DDX, DDY, TEX, TXP, TXB are never rewritten (they read the
//    other lanes of the quad, whose registers per-lane facts do not cover),
//    nor operands of matrix ops (which read four consecutive registers); a
//    matrix op forgets every fact.
//  - only MOVs into Temps are copies (writes to outputs/inputs are left
//    alone); the dead MOV is left for eliminate_dead_code.
#include <map>

#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using formats::Opcode;
using ir::Block;
using ir::Instr;
using ir::Operand;
using ir::ValueId;

struct Fact {
  bool valid = false;
  ValueId src = 0;
  uint8_t comp = 0;
  bool negate = false, abs = false;
  bool operator==(const Fact&) const = default;
};
using Facts = std::array<Fact, 4>;
using State = std::map<ValueId, Facts>;

class CopyProp {
 public:
  explicit CopyProp(ir::Program& p) : p_(p) {}

  bool run() {
    State s;
    block(p_.body, s);
    return changed_;
  }

 private:
  ir::Program& p_;
  bool changed_ = false;

  // Rewrites operand `o` (entries `used` matter) through the facts in `s`.
  bool rewrite(Operand& o, uint8_t used, const State& s) {
    if (!used) return false;
    auto it = s.find(o.value);
    if (it == s.end()) return false;
    const Facts& f = it->second;
    const Fact* first = nullptr;
    for (size_t e = 0; e < 4; ++e) {
      if (!(used & (1u << e))) continue;
      const Fact& x = f[o.swizzle[e] & 3];
      if (!x.valid) return false;
      if (!first) first = &x;
      else if (x.src != first->src || x.negate != first->negate || x.abs != first->abs) return false;
    }
    Operand n = o;
    n.value = first->src;
    for (size_t e = 0; e < 4; ++e) {
      const Fact& x = f[o.swizzle[e] & 3];
      const bool ok = (used & (1u << e)) ||
                      (x.valid && x.src == first->src && x.negate == first->negate && x.abs == first->abs);
      n.swizzle[e] = ok ? x.comp : first->comp;  // unused entries: anything in range
    }
    // Compose: outer(o) applied to inner(first).
    if (o.abs) {
      n.abs = true;
      n.negate = o.negate;
    } else {
      n.abs = first->abs;
      n.negate = first->negate != o.negate;
    }
    o = n;
    return true;
  }

  static void kill_value(State& s, ValueId v, uint8_t mask) {
    auto self = s.find(v);
    if (self != s.end())
      for (size_t k = 0; k < 4; ++k)
        if (mask & (1u << k)) self->second[k].valid = false;
    for (auto& [t, facts] : s)
      for (Fact& f : facts)
        if (f.valid && f.src == v && (mask & (1u << f.comp))) f.valid = false;
  }

  void instr(Instr& in, State& s) {
    if (util::is_matrix_op(in.op)) {
      s.clear();
      return;
    }
    if (!util::reads_other_lanes(in.op))
      for (int i = 0; i < in.src_count; ++i)
        changed_ |= rewrite(in.src[size_t(i)], util::used_entries(in, i), s);
    if (!in.has_dst()) return;
    kill_value(s, in.dst, in.mask);
    const Operand& a = in.src[0];
    if (in.op == Opcode::Mov && util::is_kind(p_, in.dst, ir::ValueKind::Temp) && a.value != in.dst) {
      Facts& f = s[in.dst];
      for (size_t k = 0; k < 4; ++k)
        if (in.mask & (1u << k)) f[k] = Fact{true, a.value, uint8_t(a.swizzle[k] & 3), a.negate, a.abs};
    }
  }

  static State meet(const State& a, const State& b) {
    State r;
    for (const auto& [v, fa] : a) {
      auto it = b.find(v);
      if (it == b.end()) continue;
      Facts f{};
      bool any = false;
      for (size_t k = 0; k < 4; ++k)
        if (fa[k].valid && fa[k] == it->second[k]) {
          f[k] = fa[k];
          any = true;
        }
      if (any) r[v] = f;
    }
    return r;
  }

  void block(Block& b, State& s) {
    for (ir::Stmt& st : b) {
      switch (st.kind) {
        case ir::StmtKind::Instr: instr(st.instr, s); break;
        case ir::StmtKind::If: {
          changed_ |= rewrite(st.cond, 0x1, s);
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
            if (written[v]) kill_value(s, v, written[v]);
          State inner = s;
          block(st.body, inner);
          break;  // after the loop: s, the facts no iteration touches
        }
      }
    }
  }
};

}  // namespace

bool propagate_copies(ir::Program& p) { return CopyProp(p).run(); }

}  // namespace sh::passes
