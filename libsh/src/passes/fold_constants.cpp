// fold_constants: evaluates ALU instructions (MOV..NRM3) whose sources are
// all Constants with sh::fold_alu and, where every precision mode computes
// the same value in every written component (SPEC 7.9: the mode is chosen
// when rendering, so a literal must be right in all of them), replaces each
// with `MOV dst.mask, literal` (the same write mask, so a partial write
// stays partial); replaces an If whose condition is a Constant by the
// branch it takes.
//
// Deliberately not done:
//  - NOISE, TEX*, DDX, DDY, KIL, BRK and matrix ops are never folded (effects,
//    lane dependence, or a target that may lower NOISE differently); a BRK
//    or KIL with a constant condition stays.
//  - Loops are not unrolled or removed.
//  - Nothing is propagated: an instruction reading a temp that happens to
//    hold a constant is folded only after propagate_copies has replaced the
//    read by the literal.
// Literals are created bit-exact (so -0 stays -0 and NaN results fold to a
// NaN literal), not through Program::add_literal, which compares with ==.
#include "passes/pass_util.h"
#include "sh/eval.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using ir::Block;
using ir::Instr;
using ir::Program;
using ir::Stmt;
using ir::StmtKind;
using ir::ValueKind;

bool all_constant(const Program& p, const Instr& in) {
  for (int i = 0; i < in.src_count; ++i)
    if (!util::is_kind(p, in.src[size_t(i)].value, ValueKind::Constant)) return false;
  return in.src_count > 0;
}

// Already `MOV dst, literal` with the literal's components read in place.
bool already_folded(const Instr& in) {
  if (in.op != formats::Opcode::Mov) return false;
  const ir::Operand& s = in.src[0];
  if (s.negate || s.abs) return false;
  for (int k = 0; k < 4; ++k)
    if ((in.mask & (1 << k)) && s.swizzle[size_t(k)] != k) return false;
  return true;
}

bool fold_block(Program& p, Block& b) {
  bool changed = false;
  for (size_t i = 0; i < b.size(); ++i) {
    Stmt& s = b[i];
    if (s.kind == StmtKind::Instr) {
      Instr& in = s.instr;
      if (!util::is_pure_alu(in.op) || !in.has_dst() || !all_constant(p, in) || already_folded(in))
        continue;
      std::array<formats::Vec4, 3> src{};
      for (int k = 0; k < in.src_count; ++k) src[size_t(k)] = util::literal_operand(p, in.src[size_t(k)]);
      const FoldResult folded = fold_alu(in.op, in.control, src);
      if ((folded.agree & in.mask) != (in.mask & 0xF)) continue;  // some mode computes another value
      formats::Vec4 r = folded.value;
      for (size_t k = 0; k < 4; ++k)
        if (!(in.mask & (1 << k))) r[k] = 0.0f;  // not written: keep the literal table small
      const ir::ValueId lit = util::literal_exact(p, r);
      in.op = formats::Opcode::Mov;
      in.control = 0;
      in.src = {};
      in.src[0].value = lit;
      in.src_count = 1;
      changed = true;
      continue;
    }
    if (s.kind == StmtKind::Loop) {
      changed |= fold_block(p, s.body);
      continue;
    }
    // If
    if (util::is_kind(p, s.cond.value, ValueKind::Constant)) {
      const bool taken = util::literal_operand(p, s.cond)[0] != 0.0f;  // NaN counts as true
      Block chosen = std::move(taken ? s.body : s.else_body);
      b.erase(b.begin() + std::ptrdiff_t(i));
      b.insert(b.begin() + std::ptrdiff_t(i), std::make_move_iterator(chosen.begin()),
               std::make_move_iterator(chosen.end()));
      changed = true;
      --i;  // revisit the spliced statements (if any) from position i
      continue;
    }
    changed |= fold_block(p, s.body);
    changed |= fold_block(p, s.else_body);
  }
  return changed;
}

}  // namespace

bool fold_constants(ir::Program& p) { return fold_block(p, p.body); }

}  // namespace sh::passes
