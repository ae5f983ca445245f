// IF without branching: straight-line code with selects.
//
// Both sides run in every lane. Inside a branch, M is a 0/1 "this lane
// takes every enclosing branch" value (the product of the conditions of the
// enclosing IFs: SNE cond.x, 0 for the IF side, SEQ for the ELSE side, so
// NaN counts as true exactly like the machine's IF). An instruction in a
// branch that writes a value V visible outside the branch writes a fresh
// temp T instead, followed by
//     CMP V.mask, -M.xxxx, T, V
// (-1 < 0 selects the new value, -0 keeps the old one; CMP is exact where
// LRP would turn 0*inf into NaN). Later instructions of the branch read
// V, which holds the new value in the lanes that take the branch. A temp
// referenced only inside the innermost branch that writes it is written
// directly: lanes outside the branch compute garbage into it, which nothing
// reads. KIL in a branch kills only where M is set: KIL (CMP -M, a, 0).
// A Loop cannot be lowered (its trip count is unknown): DefinitionError.
#include <map>
#include <optional>

#include "backend_detail.h"
#include "sh/error.h"

namespace sh::backend {
namespace {

using namespace ir;
using formats::Opcode;

void count_refs(const Block& b, std::map<ValueId, size_t>& n) {
  for (const Stmt& s : b) {
    if (s.kind == StmtKind::Instr) {
      if (s.instr.has_dst()) ++n[s.instr.dst];
      for (int i = 0; i < s.instr.src_count; ++i) ++n[s.instr.src[size_t(i)].value];
    } else {
      if (s.kind == StmtKind::If) ++n[s.cond.value];
      count_refs(s.body, n);
      count_refs(s.else_body, n);
    }
  }
}

Operand splat(ValueId v, uint8_t c = 0, bool negate = false) {
  Operand o;
  o.value = v;
  o.swizzle = {c, c, c, c};
  o.negate = negate;
  return o;
}
Operand whole(ValueId v) {
  Operand o;
  o.value = v;
  return o;
}

struct Lowerer {
  Program& p;
  std::map<ValueId, size_t> total;

  Stmt instr(Opcode op, ValueId dst, uint8_t mask, std::initializer_list<Operand> srcs, SourceLoc loc) {
    Stmt s;
    s.instr.op = op;
    s.instr.dst = dst;
    s.instr.mask = mask;
    for (const Operand& o : srcs) s.instr.src[s.instr.src_count++] = o;
    s.instr.loc = loc;
    s.loc = loc;
    return s;
  }

  // The 0/1 mask of a branch: cond (x) != 0 (then) or == 0 (else), times M.
  ValueId branch_mask(Block& out, const Operand& cond, bool then_side, std::optional<ValueId> outer, SourceLoc loc) {
    Operand c = cond;
    c.swizzle = {cond.swizzle[0], cond.swizzle[0], cond.swizzle[0], cond.swizzle[0]};
    ValueId zero = p.add_literal({0, 0, 0, 0}, 1);
    ValueId m = p.add_temp(1, then_side ? "if_mask" : "else_mask", loc);
    out.push_back(instr(then_side ? Opcode::Sne : Opcode::Seq, m, 0x1, {c, whole(zero)}, loc));
    if (outer) out.push_back(instr(Opcode::Mul, m, 0x1, {whole(m), splat(*outer)}, loc));
    return m;
  }

  void lower(const Block& in, Block& out, std::optional<ValueId> mask, const std::map<ValueId, size_t>* local_refs) {
    for (const Stmt& s : in) {
      if (s.kind == StmtKind::Loop) continue;  // rejected before
      if (s.kind == StmtKind::If) {
        SourceLoc loc = s.loc.known() ? s.loc : p.loc;
        for (int side = 0; side < 2; ++side) {
          const Block& body = side == 0 ? s.body : s.else_body;
          if (body.empty()) continue;
          ValueId m = branch_mask(out, s.cond, side == 0, mask, loc);
          std::map<ValueId, size_t> refs;
          count_refs(body, refs);
          lower(body, out, m, &refs);
        }
        continue;
      }
      const Instr& ins = s.instr;
      if (!mask) {
        out.push_back(s);
        continue;
      }
      if (ins.op == Opcode::Kil) {
        ValueId zero = p.add_literal({0, 0, 0, 0}, 4);
        ValueId t = p.add_temp(4, "kill_arg", ins.loc);
        out.push_back(instr(Opcode::Cmp, t, 0xF, {splat(*mask, 0, true), ins.src[0], whole(zero)}, ins.loc));
        Stmt k = s;
        k.instr.src[0] = whole(t);
        out.push_back(k);
        continue;
      }
      if (!ins.has_dst()) {
        out.push_back(s);
        continue;
      }
      const Value& dv = p.values[ins.dst];
      bool local = dv.kind == ValueKind::Temp && local_refs && local_refs->count(ins.dst) &&
                   local_refs->at(ins.dst) == total[ins.dst];
      if (local) {
        out.push_back(s);
        continue;
      }
      Value copy = p.values[ins.dst];
      ValueId t = p.add_temp(copy.size, copy.name, copy.loc);
      Stmt w = s;
      w.instr.dst = t;
      out.push_back(w);
      out.push_back(instr(Opcode::Cmp, ins.dst, ins.mask, {splat(*mask, 0, true), whole(t), whole(ins.dst)}, ins.loc));
    }
  }
};

const Stmt* find_loop(const Block& b) {
  for (const Stmt& s : b) {
    if (s.kind == StmtKind::Loop) return &s;
    if (s.kind == StmtKind::If) {
      if (const Stmt* l = find_loop(s.body)) return l;
      if (const Stmt* l = find_loop(s.else_body)) return l;
    }
  }
  return nullptr;
}

bool has_if(const Block& b) {
  for (const Stmt& s : b)
    if (s.kind != StmtKind::Instr) return true;
  return false;
}

}  // namespace

void lower_branches(Program& p, const std::string& target_name) {
  if (const Stmt* loop = find_loop(p.body)) {
    SourceLoc loc = loop->loc.known() ? loop->loc : p.loc;
    throw DefinitionError(
        loc, describe(p) + ": this loop cannot run on level " + std::to_string(p.level) + " of target '" +
                 target_name +
                 "', which has no branching: the loop's trip count is not known when the shader is defined, so "
                 "it cannot be turned into straight-line code. Unroll it with a host (C++) loop around the "
                 "shader code, or use a target whose level " + std::to_string(p.level) + " has \"branching\": true");
  }
  if (!has_if(p.body)) return;
  Lowerer l{p, {}};
  count_refs(p.body, l.total);
  // Outputs are live on exit: never local to a branch.
  for (ValueId o : p.outputs) ++l.total[o];
  Block out;
  l.lower(p.body, out, std::nullopt, nullptr);
  p.body = std::move(out);
}

}  // namespace sh::backend
