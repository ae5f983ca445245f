// merge_swizzles: two local merges.
//
// (A) Forwarding into a swizzled MOV. For
//       t.m1 = OP(srcs)        ; t a Temp written only here, read only below
//       ...                    ; nothing here writes a source of OP
//       MOV d.m2, t.sw         ; no modifiers, same block, every sw[k] in m1
//     the MOV becomes d.m2 = OP(srcs') and the first instruction goes away.
//     For component-wise OPs srcs' composes the swizzles (srcs'[k] =
//     srcs[sw[k]]); for the replicating ones (scalar functions, dot products)
//     the sources stay as they are.
// (B) Joining adjacent writes of disjoint components of one value by the same
//     component-wise opcode whose operands agree (same values and modifiers,
//     none of them the destination): `MOV d.x, a.y` + `MOV d.zw, a.xx` ->
//     `MOV d.xzw, a.yxx`. Two adjacent MOVs of Constants into disjoint
//     components of d become one MOV of a combined literal.
//
// Deliberately not done: anything across statement boundaries (the two
// instructions of (A) must be in the same block; an intervening If/Loop is
// fine only if it writes none of the sources), values read by DDX/DDY/TEX
// (pinned), readers other than a plain MOV, XPD/NRM3/NOISE/texture ops in
// (A), and non-adjacent instructions in (B). Programs containing matrix ops
// are left alone.
#include <vector>

#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using formats::Opcode;
using ir::Block;
using ir::Instr;
using ir::Operand;
using ir::ValueId;

class Merge {
 public:
  explicit Merge(ir::Program& p) : p_(p), pinned_(util::pinned_values(p)) {
    util::UseCounts uses = util::count_uses(p_);
    writes_ = std::move(uses.writes);
    reads_ = std::move(uses.reads);
  }

  bool run() {
    if (util::block_has_matrix_op(p_.body)) return false;
    block(p_.body);
    return changed_;
  }

 private:
  ir::Program& p_;
  std::vector<bool> pinned_;
  std::vector<uint32_t> writes_, reads_;
  bool changed_ = false;

  bool forwardable(const Instr& reader) const {
    if (reader.op != Opcode::Mov || !reader.mask) return false;
    const Operand& o = reader.src[0];
    const ValueId t = o.value;
    return !o.negate && !o.abs && t != reader.dst && util::is_kind(p_, t, ir::ValueKind::Temp) &&
           !pinned_[t] && writes_[t] == 1 && reads_[t] == 1;
  }

  // (A) for the MOV at b[j]; returns whether it merged.
  bool forward(Block& b, size_t j) {
    Instr& reader = b[j].instr;
    const ValueId t = reader.src[0].value;
    const size_t i = util::last_write_before(b, j, t);
    if (i == b.size()) return false;  // the write is not in this block
    const Instr& def = b[i].instr;
    const bool cw = util::is_componentwise(def.op), rep = util::is_replicating(def.op);
    if (!cw && !rep) return false;
    for (size_t k = 0; k < 4; ++k)
      if ((reader.mask & (1u << k)) && !(def.mask & (1u << (reader.src[0].swizzle[k] & 3)))) return false;
    if (!util::sources_unwritten_between(p_, b, i, j, def)) return false;
    Instr merged = def;
    merged.dst = reader.dst;
    merged.mask = reader.mask;
    merged.loc = reader.loc;
    if (cw)
      for (int k = 0; k < def.src_count; ++k)
        merged.src[size_t(k)].swizzle = util::compose_swizzles(def.src[size_t(k)].swizzle, reader.src[0].swizzle);
    reader = merged;
    b.erase(b.begin() + std::ptrdiff_t(i));
    writes_[t] = 0;
    reads_[t] = 0;
    changed_ = true;
    return true;
  }

  // (B) for adjacent b[i], b[i+1]; returns whether it merged (b[i+1] erased).
  bool join(Block& b, size_t i) {
    if (i + 1 >= b.size() || b[i].kind != ir::StmtKind::Instr || b[i + 1].kind != ir::StmtKind::Instr)
      return false;
    Instr& x = b[i].instr;
    const Instr& y = b[i + 1].instr;
    if (x.op != y.op || !util::is_componentwise(x.op) || x.dst != y.dst || x.control != y.control ||
        x.src_count != y.src_count || (x.mask & y.mask) || !x.mask || !y.mask)
      return false;
    if (x.op == Opcode::Mov && util::is_kind(p_, x.src[0].value, ir::ValueKind::Constant) &&
        util::is_kind(p_, y.src[0].value, ir::ValueKind::Constant) && x.src[0].value != y.src[0].value) {
      const formats::Vec4 a = util::literal_operand(p_, x.src[0]), c = util::literal_operand(p_, y.src[0]);
      formats::Vec4 v{};
      for (size_t k = 0; k < 4; ++k) v[k] = (x.mask & (1u << k)) ? a[k] : (y.mask & (1u << k)) ? c[k] : 0.0f;
      Operand o{};
      o.value = util::literal_exact(p_, v);
      x.src[0] = o;
      x.mask = uint8_t(x.mask | y.mask);
      b.erase(b.begin() + std::ptrdiff_t(i + 1));
      changed_ = true;
      return true;
    }
    for (int k = 0; k < x.src_count; ++k) {
      const Operand &a = x.src[size_t(k)], &c = y.src[size_t(k)];
      if (a.value != c.value || a.negate != c.negate || a.abs != c.abs || a.value == x.dst) return false;
    }
    for (int k = 0; k < x.src_count; ++k)
      for (size_t c = 0; c < 4; ++c)
        if (y.mask & (1u << c)) x.src[size_t(k)].swizzle[c] = y.src[size_t(k)].swizzle[c];
    x.mask = uint8_t(x.mask | y.mask);
    b.erase(b.begin() + std::ptrdiff_t(i + 1));
    changed_ = true;
    return true;
  }

  void block(Block& b) {
    for (size_t j = 0; j < b.size(); ++j) {
      ir::Stmt& s = b[j];
      if (s.kind != ir::StmtKind::Instr) {
        block(s.body);
        block(s.else_body);
        continue;
      }
      if (forwardable(s.instr) && forward(b, j)) --j;  // the reader moved to j - 1
    }
    for (size_t i = 0; i + 1 < b.size();)
      if (!join(b, i)) ++i;
  }
};

}  // namespace

bool merge_swizzles(ir::Program& p) { return Merge(p).run(); }

}  // namespace sh::passes
