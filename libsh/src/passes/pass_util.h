// Helpers shared by the optimizer passes (internal to libsh/src/passes).
//
// The facts every pass needs about an instruction: which components of each
// source value it reads, whether its destination components are computed
// independently ("component-wise"), whether it must never be touched
// (KIL, BRK, matrix ops), and which values are read by instructions whose
// result depends on other lanes (DDX, DDY, implicit-derivative lookups):
// such "pinned" values keep every write, and the operands of such readers
// are never rewritten (a derivative reads the neighbours' registers, which
// per-lane reasoning does not see).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "formats/isa.h"
#include "formats/semantics/ops.h"
#include "sh/ir.h"

namespace sh::passes::util {

using formats::Opcode;

// Every fact below is derived from isa.def (formats::OpInfo): its class,
// reads and fold columns and its flags; nothing here lists opcodes.
inline bool is_matrix_op(Opcode op) { return formats::op_info(op).cls == formats::OpClass::Matrix; }
inline bool is_texture(Opcode op) { return formats::op_info(op).cls == formats::OpClass::Texture; }
// Results depend on other lanes' registers (quad derivatives, implicit-LOD
// lookups).
inline bool reads_other_lanes(Opcode op) { return formats::op_info(op).has(formats::kQuadRead); }
// Pure functions of their source values that eval_alu evaluates one lane at
// a time (the foldable opcodes, less the host's matrix operations, which
// read and write four registers).
inline bool is_pure_alu(Opcode op) {
  const formats::OpInfo& info = formats::op_info(op);
  return info.foldable && info.cls != formats::OpClass::Matrix;
}

// d.k depends only on the sources' entries swizzle[k] (and the op is pure).
inline bool is_componentwise(Opcode op) { return formats::op_info(op).cls == formats::OpClass::PerComponent; }
// Every destination component receives the same value (scalar functions
// and dot products).
inline bool is_replicating(Opcode op) { return formats::op_info(op).replicates(); }

// Bit e set: swizzle entry e of source `i` matters (its component is read).
// Matrix sources are four registers and count as read in full.
inline uint8_t used_entries(const ir::Instr& in, int i) {
  const formats::OpInfo& info = formats::op_info(in.op);
  if (info.cls == formats::OpClass::Matrix) return 0xF;
  return info.source_reads(i, in.mask, in.control);
}
// Bit c set: component c of the source value of operand `i` is read.
inline uint8_t read_components(const ir::Instr& in, int i) {
  const uint8_t used = used_entries(in, i);
  uint8_t m = 0;
  for (int e = 0; e < 4; ++e)
    if (used & (1 << e)) m = uint8_t(m | (1 << (in.src[size_t(i)].swizzle[size_t(e)] & 3)));
  return m;
}
inline uint8_t cond_components(const ir::Operand& c) { return uint8_t(1u << (c.swizzle[0] & 3)); }

// Values some instruction reads through another lane (see the top).
inline std::vector<bool> pinned_values(const ir::Program& p) {
  std::vector<bool> pinned(p.values.size(), false);
  ir::for_each_instr(p.body, [&](const ir::Instr& in) {
    if (!reads_other_lanes(in.op)) return;
    for (int i = 0; i < in.src_count; ++i)
      if (in.src[size_t(i)].value < pinned.size()) pinned[in.src[size_t(i)].value] = true;
  });
  return pinned;
}

// Values written anywhere in `b` (recursively), with the union of masks.
inline void collect_writes(const ir::Block& b, std::vector<uint8_t>& written) {
  ir::for_each_instr(b, [&](const ir::Instr& in) {
    if (in.has_dst() && in.dst < written.size()) {
      uint8_t m = in.mask;
      if (is_matrix_op(in.op)) m = 0xF;
      written[in.dst] = uint8_t(written[in.dst] | m);
    }
  });
}
inline bool block_has_matrix_op(const ir::Block& b) {
  bool any = false;
  ir::for_each_instr(b, [&](const ir::Instr& in) { any = any || is_matrix_op(in.op); });
  return any;
}

// The value of operand `o` read from a literal (swizzle, abs, negate applied).
inline formats::Vec4 literal_operand(const ir::Program& p, const ir::Operand& o) {
  const formats::Vec4& l = p.literals[p.values[o.value].index];
  formats::Vec4 v{};
  for (size_t k = 0; k < 4; ++k) v[k] = formats::ops::modified(l[o.swizzle[k] & 3], o.abs, o.negate);
  return v;
}

// A Constant for `v`, deduplicated bit for bit (Program::add_literal
// compares with ==, which conflates -0 with +0 and never matches NaN).
inline ir::ValueId literal_exact(ir::Program& p, const formats::Vec4& v) {
  for (ir::ValueId id = 0; id < p.values.size(); ++id) {
    const ir::Value& x = p.values[id];
    if (x.kind == ir::ValueKind::Constant && x.size == 4 &&
        std::memcmp(p.literals[x.index].data(), v.data(), sizeof v) == 0)
      return id;
  }
  p.literals.push_back(v);
  return p.add_value(ir::ValueKind::Constant, 4, uint32_t(p.literals.size() - 1));
}

inline bool is_kind(const ir::Program& p, ir::ValueId v, ir::ValueKind k) {
  return v < p.values.size() && p.values[v].kind == k;
}

// How many instructions write each value, and how many operands (of
// instructions and If conditions) read it.
struct UseCounts {
  std::vector<uint32_t> writes, reads;
};
inline void count_reads_of_conditions(const ir::Block& b, std::vector<uint32_t>& reads) {
  for (const ir::Stmt& s : b) {
    if (s.kind == ir::StmtKind::If && s.cond.value < reads.size()) ++reads[s.cond.value];
    if (s.kind != ir::StmtKind::Instr) {
      count_reads_of_conditions(s.body, reads);
      count_reads_of_conditions(s.else_body, reads);
    }
  }
}
inline UseCounts count_uses(const ir::Program& p) {
  UseCounts u{std::vector<uint32_t>(p.values.size(), 0), std::vector<uint32_t>(p.values.size(), 0)};
  ir::for_each_instr(p.body, [&](const ir::Instr& in) {
    if (in.has_dst() && in.dst < u.writes.size()) ++u.writes[in.dst];
    for (int i = 0; i < in.src_count; ++i)
      if (in.src[size_t(i)].value < u.reads.size()) ++u.reads[in.src[size_t(i)].value];
  });
  count_reads_of_conditions(p.body, u.reads);
  return u;
}

// The instruction of `b` before b[j] that writes `t` last, or b.size() where
// none in this block does.
inline size_t last_write_before(const ir::Block& b, size_t j, ir::ValueId t) {
  for (size_t i = j; i-- > 0;)
    if (b[i].kind == ir::StmtKind::Instr && b[i].instr.has_dst() && b[i].instr.dst == t) return i;
  return b.size();
}

// No statement strictly between b[i] and b[j] (If and Loop bodies included)
// writes a source value of `def`: def's sources read at b[j] are what they
// were at b[i].
inline bool sources_unwritten_between(const ir::Program& p, const ir::Block& b, size_t i, size_t j,
                                      const ir::Instr& def) {
  std::vector<uint8_t> written(p.values.size(), 0);
  for (size_t s = i + 1; s < j; ++s) {
    if (b[s].kind == ir::StmtKind::Instr) {
      if (b[s].instr.has_dst() && b[s].instr.dst < written.size()) written[b[s].instr.dst] = 0xF;
    } else {
      collect_writes(b[s].body, written);
      collect_writes(b[s].else_body, written);
    }
  }
  for (int k = 0; k < def.src_count; ++k)
    if (written[def.src[size_t(k)].value]) return false;
  return true;
}

// The swizzle that reads, through `outer`, a value that a component-wise
// instruction computed from a source read through `inner`: entry k is
// inner[outer[k]].
inline std::array<uint8_t, 4> compose_swizzles(const std::array<uint8_t, 4>& inner,
                                               const std::array<uint8_t, 4>& outer) {
  std::array<uint8_t, 4> r{};
  for (size_t k = 0; k < 4; ++k) r[k] = inner[outer[k] & 3];
  return r;
}

}  // namespace sh::passes::util
