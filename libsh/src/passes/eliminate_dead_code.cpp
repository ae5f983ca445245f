// eliminate_dead_code: backward liveness per value component.
//
// Every component of every Output is live at the end of the program. Walking
// backwards, an instruction keeps the components of its write mask that are
// live after it: none live -> the instruction is removed; some -> its mask
// shrinks to them (a masked write leaves the other components alone, so this
// never changes a component that is read). Then the components it writes
// become dead before it and the components it reads (per opcode: swizzle
// entries of the mask, x for scalar ops, xy/xyz/xyzw for dot products, ...)
// become live. If: live before = union of both branches' live-in plus the
// condition; an If whose branches are both empty is removed. Loop: the body
// is iterated to a fixed point with the back edge (end of body -> loop head)
// and every BRK flowing to what is live after the loop; only then is the
// body rewritten with the converged sets.
//
// Deliberately not done / always kept:
//  - KIL, BRK, and every Loop (removing a loop could turn a machine error
//    for a loop that never ends into a normal run; loops are never deleted).
//  - writes to values read by DDX/DDY/TEX/TXP/TXB ("pinned": a derivative
//    reads the neighbour lanes' registers, including writes per-lane
//    liveness calls dead), never removed or narrowed.
//  - matrix ops and writes to Uniforms (the host program's results) are kept
//    and count as reading all their sources in full.
#include <vector>

#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using formats::Opcode;
using ir::Block;
using ir::Instr;
using Live = std::vector<uint8_t>;

class Dce {
 public:
  explicit Dce(ir::Program& p) : p_(p), pinned_(util::pinned_values(p)) {}

  bool run() {
    Live live(p_.values.size(), 0);
    for (ir::ValueId v = 0; v < p_.values.size(); ++v)
      if (p_.values[v].kind == ir::ValueKind::Output) live[v] = 0xF;
    for (ir::ValueId v : p_.outputs)
      if (v < live.size()) live[v] = 0xF;
    block(p_.body, live, nullptr, true);
    return changed_;
  }

 private:
  ir::Program& p_;
  std::vector<bool> pinned_;
  bool changed_ = false;

  static void gen(Live& live, const Instr& in) {
    for (int i = 0; i < in.src_count; ++i) {
      const ir::ValueId v = in.src[size_t(i)].value;
      if (v < live.size()) live[v] = uint8_t(live[v] | util::read_components(in, i));
    }
  }

  bool must_keep(const Instr& in) const {
    if (!in.has_dst() || util::is_matrix_op(in.op)) return true;
    if (in.dst >= p_.values.size()) return true;
    if (p_.values[in.dst].kind == ir::ValueKind::Uniform) return true;
    return pinned_[in.dst];
  }

  // Returns false when the instruction is to be removed.
  bool instr(Instr& in, Live& live, const Live* brk, bool modify) {
    if (in.op == Opcode::Brk && brk)
      for (size_t v = 0; v < live.size(); ++v) live[v] = uint8_t(live[v] | (*brk)[v]);
    if (must_keep(in)) {
      if (util::is_matrix_op(in.op)) {
        for (int i = 0; i < in.src_count; ++i)
          if (in.src[size_t(i)].value < live.size()) live[in.src[size_t(i)].value] = 0xF;
        return true;
      }
      if (in.has_dst() && in.dst < live.size() && !pinned_[in.dst] &&
          p_.values[in.dst].kind != ir::ValueKind::Uniform)
        live[in.dst] = uint8_t(live[in.dst] & ~in.mask);
      gen(live, in);
      return true;
    }
    const uint8_t need = uint8_t(live[in.dst] & in.mask);
    if (!need) return false;
    Instr eff = in;
    eff.mask = need;
    if (modify && need != in.mask) {
      in.mask = need;
      changed_ = true;
    }
    live[in.dst] = uint8_t(live[in.dst] & ~need);
    gen(live, eff);
    return true;
  }

  // `live` is what is live after `b`; on return, what is live before it.
  void block(Block& b, Live& live, const Live* brk, bool modify) {
    for (size_t i = b.size(); i-- > 0;) {
      ir::Stmt& s = b[i];
      switch (s.kind) {
        case ir::StmtKind::Instr:
          if (!instr(s.instr, live, brk, modify) && modify) {
            b.erase(b.begin() + std::ptrdiff_t(i));
            changed_ = true;
          }
          break;
        case ir::StmtKind::If: {
          Live t = live, e = live;
          block(s.body, t, brk, modify);
          block(s.else_body, e, brk, modify);
          if (modify && s.body.empty() && s.else_body.empty()) {
            b.erase(b.begin() + std::ptrdiff_t(i));
            changed_ = true;
            break;
          }
          for (size_t v = 0; v < live.size(); ++v) live[v] = uint8_t(t[v] | e[v]);
          const ir::ValueId c = s.cond.value;
          if (c < live.size()) live[c] = uint8_t(live[c] | util::cond_components(s.cond));
          break;
        }
        case ir::StmtKind::Loop: {
          const Live after = live;
          Live head(live.size(), 0);  // live at the loop head (= end of body)
          for (;;) {
            Live in = head;
            block(s.body, in, &after, false);
            bool grew = false;
            for (size_t v = 0; v < head.size(); ++v) {
              const uint8_t u = uint8_t(head[v] | in[v]);
              grew |= u != head[v];
              head[v] = u;
            }
            if (!grew) break;
          }
          Live in = head;
          block(s.body, in, &after, modify);
          live = head;
          break;
        }
      }
    }
  }
};

}  // namespace

bool eliminate_dead_code(ir::Program& p) { return Dce(p).run(); }

}  // namespace sh::passes
