// fuse_multiply_add: a MUL whose only reader is an ADD becomes part of it.
//
//     t.m1 = MUL a, b         ; t a Temp written only here, read only below
//     ...                     ; nothing here writes a or b
//     ADD d.m2, ±t.sw, c      ; or ADD d.m2, c, ±t.sw; same block, every
//                             ; component it reads of t in m1
//   ->
//     MAD d.m2, ±a.sw', b.sw', c      (sw'[k] = a's swizzle[sw[k]], as b's)
//
// The read of t may carry modifiers: -(a*b) is (-a)*b exactly (rounding is
// symmetric in the sign, and a's own negate applies after its abs, so
// flipping it negates whatever a was), and |a*b| is |a|*|b| (a's and b's
// modifiers become abs alone). The sum's operands may trade places: c + p
// is p + c bit for bit, signed zeros included, and a NaN sum is stored as
// the canonical NaN either way (SPEC 7.1).
//
// Bits: outside fast, MAD is the product stored as MUL's result is, then the
// add (SPEC 7.2; in half the product is rounded to binary16 as a store
// rounds it), exactly what the two instructions compute, so no image
// changes in reference, accurate or half. In fast MAD is fused (one
// rounding): fusing is the one rewrite of the optimizer that changes
// fast's images, the trade fast mode is for (SPEC 7.9, docs/precision.md).
//
// Deliberately not done: a MUL in another block than its ADD (an If's
// branch or a loop body: the product would be computed where it was not),
// a MUL read twice (also twice by one ADD: ADD t, t) or by anything else, a
// component of t the MUL did not write, values read by DDX/DDY (such a read
// is a second reader), SUB (the IR writes it as ADD with a negated operand,
// handled above), and products in dot products (DP3's sums are defined
// unfused in every mode). Programs with matrix ops are left alone.
#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using formats::Opcode;
using ir::Block;
using ir::Instr;
using ir::Operand;
using ir::ValueId;

class Fuse {
 public:
  explicit Fuse(ir::Program& p) : p_(p), uses_(util::count_uses(p)) {}

  bool run() {
    if (util::block_has_matrix_op(p_.body)) return false;
    block(p_.body);
    return changed_;
  }

 private:
  ir::Program& p_;
  util::UseCounts uses_;
  bool changed_ = false;

  // The value of operand `i` of the ADD at b[j] is a MUL that may be fused
  // into it: returns the MUL's index in b, else b.size().
  size_t fusable_product(const Block& b, size_t j, int i) const {
    const Instr& add = b[j].instr;
    const ValueId t = add.src[size_t(i)].value;
    if (!util::is_kind(p_, t, ir::ValueKind::Temp) || uses_.writes[t] != 1 || uses_.reads[t] != 1) return b.size();
    const size_t at = util::last_write_before(b, j, t);
    if (at == b.size()) return at;  // the MUL is not in this block
    const Instr& mul = b[at].instr;
    if (mul.op != Opcode::Mul || (util::read_components(add, i) & ~mul.mask)) return b.size();
    if (!util::sources_unwritten_between(p_, b, at, j, mul)) return b.size();
    return at;
  }

  // The MUL at b[at] into the ADD at b[j], whose operand `i` reads it.
  void fuse(Block& b, size_t at, size_t j, int i) {
    Instr& add = b[j].instr;
    const Instr& mul = b[at].instr;
    const Operand product = add.src[size_t(i)];
    Operand x = mul.src[0], y = mul.src[1];
    x.swizzle = util::compose_swizzles(x.swizzle, product.swizzle);
    y.swizzle = util::compose_swizzles(y.swizzle, product.swizzle);
    if (product.abs) {
      x.abs = y.abs = true;
      x.negate = y.negate = false;
    }
    if (product.negate) x.negate = !x.negate;
    const Operand addend = add.src[size_t(1 - i)];
    add.op = Opcode::Mad;
    add.src = {x, y, addend};
    add.src_count = 3;
    uses_.writes[mul.dst] = 0;
    uses_.reads[mul.dst] = 0;
    b.erase(b.begin() + std::ptrdiff_t(at));
    changed_ = true;
  }

  void block(Block& b) {
    for (size_t j = 0; j < b.size(); ++j) {
      ir::Stmt& s = b[j];
      if (s.kind != ir::StmtKind::Instr) {
        block(s.body);
        block(s.else_body);
        continue;
      }
      if (s.instr.op != Opcode::Add || !s.instr.mask) continue;
      for (int i = 0; i < 2; ++i) {
        const size_t at = fusable_product(b, j, i);
        if (at == b.size()) continue;
        fuse(b, at, j, i);
        --j;  // the ADD, now a MAD, moved to j - 1
        break;
      }
    }
  }
};

}  // namespace

bool fuse_multiply_add(ir::Program& p) { return Fuse(p).run(); }

}  // namespace sh::passes
