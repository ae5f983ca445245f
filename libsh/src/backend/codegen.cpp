// Code generation: from allocated IR programs to a formats::Module.
//
// Constant registers: first every attribute that some level reads (or that
// the host program needs to compute a hidden attribute a level reads), in
// ModuleIR order, compacted (matrices take 4 registers holding the rows; an
// affine 3x4 also stores its row 0 0 0 1); then the literals of all
// programs, packed. Literal packing: each operand that reads a literal
// needs a set of at most 4 distinct scalars (the components the opcode
// actually reads, after the swizzle). Sets are placed largest first into a
// register that already holds them all, else into the register that shares
// most of them and has room, else into a new register; the operand's
// swizzle is rewritten to the components holding its values. So every
// distinct scalar is stored once where possible, scalar literals share
// registers, and an operand like {0.5 0.5 0.5 0.5} becomes c7.zzzz.
//
// Texture units are numbered in order of first use (level 0, then level 1).
#include <algorithm>
#include <bit>
#include <map>
#include <set>

#include "backend_detail.h"
#include "sh/error.h"

namespace sh::backend {
namespace {

using namespace ir;
using formats::Opcode;
using formats::RegFile;

using Key = std::vector<uint32_t>;  // sorted distinct float bit patterns

struct LiteralPool {
  std::vector<formats::Vec4> regs;
  std::vector<std::vector<uint32_t>> held;  // bit patterns stored per register (in component order)
  std::map<Key, uint32_t> placed;

  void place(const Key& k) {
    if (placed.count(k)) return;
    int best = -1;
    size_t best_overlap = 0;
    for (size_t r = 0; r < held.size(); ++r) {
      size_t overlap = 0;
      for (uint32_t b : k) overlap += std::count(held[r].begin(), held[r].end(), b) ? 1 : 0;
      if (overlap == k.size()) {
        placed[k] = uint32_t(r);
        return;
      }
      if (held[r].size() + (k.size() - overlap) <= 4 && (best < 0 || overlap > best_overlap)) {
        best = int(r);
        best_overlap = overlap;
      }
    }
    if (best < 0) {
      regs.push_back({0, 0, 0, 0});
      held.emplace_back();
      best = int(regs.size() - 1);
    }
    for (uint32_t b : k)
      if (!std::count(held[size_t(best)].begin(), held[size_t(best)].end(), b)) {
        regs[size_t(best)][held[size_t(best)].size()] = std::bit_cast<float>(b);
        held[size_t(best)].push_back(b);
      }
    placed[k] = uint32_t(best);
  }
  uint32_t component(uint32_t reg, uint32_t bits) const {
    const auto& h = held[reg];
    return uint32_t(std::find(h.begin(), h.end(), bits) - h.begin());
  }
};

// The scalars operand `s` of `in` reads from literal `lit`, and for each
// destination component that matters, the bits it reads.
Key literal_key(const Instr& in, int s, const formats::Vec4& lit, std::array<int64_t, 4>* per_comp) {
  uint8_t comps = components_read(in, s);
  const Operand& o = in.src[size_t(s)];
  std::set<uint32_t> bits;
  for (int k = 0; k < 4; ++k) {
    int64_t b = -1;
    if (comps & (1u << k)) {
      b = std::bit_cast<uint32_t>(lit[o.swizzle[size_t(k)] & 3]);
      bits.insert(uint32_t(b));
    }
    if (per_comp) (*per_comp)[size_t(k)] = b;
  }
  if (bits.empty()) bits.insert(std::bit_cast<uint32_t>(lit[o.swizzle[0] & 3]));  // a read nothing uses
  return Key(bits.begin(), bits.end());
}

template <class F>
void for_each_stmt_instr(const Block& b, F&& f) {
  // Includes IF conditions as pseudo-instructions (op If, src[0] = cond).
  for (const Stmt& s : b) {
    if (s.kind == StmtKind::Instr) {
      f(s.instr);
    } else {
      if (s.kind == StmtKind::If) {
        Instr c;
        c.op = Opcode::If;
        c.src[0] = s.cond;
        c.src_count = 1;
        c.loc = s.loc;
        f(c);
      }
      for_each_stmt_instr(s.body, f);
      for_each_stmt_instr(s.else_body, f);
    }
  }
}

struct Generator {
  const ModuleIR& m;
  const Target& t;
  bool debug_info;
  formats::Module out;
  std::vector<int64_t> slot;  // per attribute, -1 unused
  std::vector<int64_t> unit;  // per texture, -1 unused
  std::vector<uint32_t> unit_order;
  std::vector<bool> host_keep;
  LiteralPool pool;
  uint32_t literal_base = 0;
  formats::DebugInfo debug;
  std::map<std::string, uint32_t> files;

  void mark_uses(const Program& p, std::vector<bool>& used) {
    for_each_stmt_instr(p.body, [&](const Instr& in) {
      for (int i = 0; i < in.src_count; ++i) {
        const Value& v = p.values[in.src[size_t(i)].value];
        if (v.kind == ValueKind::Uniform) used[p.uniforms[v.index].id] = true;
      }
    });
  }

  void choose_bindings() {
    std::vector<bool> used(m.attributes.size(), false);
    for (const Program& p : m.levels) mark_uses(p, used);
    // Host program in dependency order: walk backwards from the used hidden attributes.
    std::vector<const Instr*> host;
    for_each_instr(m.host.body, [&](const Instr& in) { host.push_back(&in); });
    host_keep.assign(host.size(), false);
    for (size_t i = host.size(); i-- > 0;) {
      const Instr& in = *host[i];
      const Value& d = m.host.values[in.dst];
      bool needed = d.kind == ValueKind::Uniform ? bool(used[m.host.uniforms[d.index].id]) : true;
      if (!needed) continue;
      host_keep[i] = true;
      for (int s = 0; s < in.src_count; ++s) {
        const Value& v = m.host.values[in.src[size_t(s)].value];
        if (v.kind == ValueKind::Uniform) used[m.host.uniforms[v.index].id] = true;
      }
    }
    slot.assign(m.attributes.size(), -1);
    uint32_t next = 0;
    for (size_t a = 0; a < m.attributes.size(); ++a) {
      if (!used[a]) continue;
      const AttributeInfo& info = m.attributes[a];
      slot[a] = next;
      formats::AttributeBinding b;
      b.name = info.name;
      b.kind = info.kind;
      b.semantic = info.semantic;
      b.components = info.kind == formats::AttributeKind::Tuple ? info.components : uint8_t(4);
      b.slot = next;
      b.hidden = info.hidden;
      out.attributes.push_back(b);
      uint32_t n = formats::attribute_slot_count(info.kind);
      for (uint32_t r = 0; r < n; ++r) {
        formats::Vec4 row{info.value[4 * r], info.value[4 * r + 1], info.value[4 * r + 2], info.value[4 * r + 3]};
        if (info.kind == formats::AttributeKind::AffineXform && r == 3) row = {0, 0, 0, 1};
        out.constants.push_back(row);
      }
      next += n;
    }
    literal_base = next;
    unit.assign(m.textures.size(), -1);
    for (const Program& p : m.levels)
      for_each_instr(p.body, [&](const Instr& in) {
        if (!formats::op_info(in.op).has(formats::kTexture)) return;
        uint32_t id = p.textures.at(in.texture).id;
        if (unit[id] >= 0) return;
        unit[id] = int64_t(unit_order.size());
        const TextureInfo& ti = m.textures.at(id);
        out.textures.push_back({ti.name, uint32_t(unit_order.size()), ti.target, ti.channels});
        unit_order.push_back(id);
      });
  }

  void collect_literals(const Program& p, const std::vector<bool>* keep) {
    std::vector<Key> keys;
    size_t idx = 0;
    for_each_stmt_instr(p.body, [&](const Instr& in) {
      if (keep && !(*keep)[idx++]) return;  // the host program (no IF) drops unneeded instructions
      for (int s = 0; s < in.src_count; ++s) {
        const Value& v = p.values[in.src[size_t(s)].value];
        if (v.kind == ValueKind::Constant) keys.push_back(literal_key(in, s, p.literals[v.index], nullptr));
      }
    });
    all_keys.insert(all_keys.end(), keys.begin(), keys.end());
  }
  std::vector<Key> all_keys;

  void pack_literals() {
    std::stable_sort(all_keys.begin(), all_keys.end(),
                     [](const Key& a, const Key& b) { return a.size() > b.size(); });
    for (const Key& k : all_keys) pool.place(k);
    for (const formats::Vec4& r : pool.regs) out.constants.push_back(r);
  }

  formats::SrcOperand src(const Program& p, const Allocation& a, const Instr& in, int s) {
    const Operand& o = in.src[size_t(s)];
    const Value& v = p.values.at(o.value);
    formats::SrcOperand r;
    r.negate = o.negate;
    r.abs = o.abs;
    std::array<uint8_t, 4> swz = o.swizzle;
    switch (v.kind) {
      case ValueKind::Temp:
        r.file = RegFile::Temp;
        if (a.reg.at(o.value) == kNoRegister) throw InternalError("temp without a register in " + p.name);
        r.index = uint16_t(a.reg[o.value]);
        break;
      case ValueKind::Input: r.file = RegFile::Input; r.index = uint16_t(v.index); break;
      case ValueKind::Output: r.file = RegFile::Output; r.index = uint16_t(v.index); break;
      case ValueKind::Uniform: {
        const Uniform& u = p.uniforms.at(v.index);
        if (slot.at(u.id) < 0) throw InternalError("unbound attribute read");
        r.file = RegFile::Constant;
        r.index = uint16_t(slot[u.id] + u.row);
        break;
      }
      case ValueKind::Constant: {
        std::array<int64_t, 4> per{};
        Key k = literal_key(in, s, p.literals.at(v.index), &per);
        uint32_t reg = pool.placed.at(k);
        r.file = RegFile::Constant;
        r.index = uint16_t(literal_base + reg);
        uint32_t any = pool.component(reg, k.front());
        for (int c = 0; c < 4; ++c) swz[size_t(c)] = uint8_t(per[size_t(c)] < 0 ? any : pool.component(reg, uint32_t(per[size_t(c)])));
        break;
      }
    }
    r.swizzle = 0;
    for (int c = 0; c < 4; ++c) r.swizzle |= uint8_t((swz[size_t(c)] & 3) << (2 * c));
    return r;
  }

  formats::DstOperand dst(const Program& p, const Allocation& a, const Instr& in) {
    const Value& v = p.values.at(in.dst);
    formats::DstOperand d;
    d.mask = in.mask;
    switch (v.kind) {
      case ValueKind::Temp:
        d.file = RegFile::Temp;
        if (a.reg.at(in.dst) == kNoRegister) throw InternalError("temp without a register in " + p.name);
        d.index = uint16_t(a.reg[in.dst]);
        break;
      case ValueKind::Output: d.file = RegFile::Output; d.index = uint16_t(v.index); break;
      case ValueKind::Input: d.file = RegFile::Input; d.index = uint16_t(v.index); break;
      case ValueKind::Uniform: {
        const Uniform& u = p.uniforms.at(v.index);
        d.file = RegFile::Constant;
        d.index = uint16_t(slot.at(u.id) + u.row);
        break;
      }
      case ValueKind::Constant: throw InternalError("an instruction writes a literal");
    }
    return d;
  }

  void note_loc(uint32_t level, size_t index, SourceLoc loc) {
    if (!debug_info || !loc.known()) return;
    auto [it, fresh] = files.emplace(loc.file, uint32_t(debug.files.size()));
    if (fresh) debug.files.push_back(loc.file);
    debug.locations.push_back({level, uint32_t(index), it->second, loc.line});
  }

  void emit(formats::Program& code, uint32_t level, Opcode op, SourceLoc loc,
            std::initializer_list<formats::SrcOperand> srcs = {}) {
    formats::Instruction ins;
    ins.op = op;
    size_t i = 0;
    for (const auto& s : srcs) ins.src[i++] = s;
    note_loc(level, code.code.size(), loc);
    code.code.push_back(ins);
  }

  static bool is_self_move(const formats::Instruction& ins) {
    const formats::SrcOperand& a = ins.src[0];
    if (ins.op != Opcode::Mov || a.negate || a.abs || a.file != ins.dst.file || a.index != ins.dst.index) return false;
    for (int c = 0; c < 4; ++c)
      if ((ins.dst.mask & (1 << c)) && formats::swizzle_component(a.swizzle, c) != c) return false;
    return true;
  }

  void emit_instr(const Program& p, const Allocation& a, const Instr& in, formats::Program& code, uint32_t level) {
    formats::Instruction ins;
    ins.op = in.op;
    ins.control = in.control;
    const formats::OpInfo& info = formats::op_info(in.op);
    if (info.has_dst()) ins.dst = dst(p, a, in);
    int s = 0;
    for (; s < in.src_count; ++s) ins.src[size_t(s)] = src(p, a, in, s);
    if (info.has(formats::kTexture)) {
      uint32_t id = p.textures.at(in.texture).id;
      formats::SrcOperand u;
      u.file = RegFile::TexUnit;
      u.index = uint16_t(unit.at(id));
      ins.src[size_t(s)] = u;
    }
    if (info.operands[0] == formats::OperandKind::MatDst) ins.dst.mask = formats::kFullMask;
    if (is_self_move(ins)) return;  // allocation put source and destination in one register
    note_loc(level, code.code.size(), in.loc);
    code.code.push_back(ins);
  }

  void emit_block(const Program& p, const Allocation& a, const Block& b, formats::Program& code, uint32_t level) {
    for (const Stmt& s : b) {
      SourceLoc loc = s.loc;
      if (s.kind == StmtKind::Instr) {
        emit_instr(p, a, s.instr, code, level);
      } else if (s.kind == StmtKind::If) {
        Instr c;
        c.op = Opcode::If;
        c.src[0] = s.cond;
        c.src_count = 1;
        c.loc = loc;
        emit_instr(p, a, c, code, level);
        emit_block(p, a, s.body, code, level);
        if (!s.else_body.empty()) {
          emit(code, level, Opcode::Else, loc);
          emit_block(p, a, s.else_body, code, level);
        }
        emit(code, level, Opcode::Endif, loc);
      } else {
        emit(code, level, Opcode::Loop, loc);
        emit_block(p, a, s.body, code, level);
        emit(code, level, Opcode::Endloop, loc);
      }
    }
  }
};

}  // namespace

formats::Module generate_module(const ModuleIR& m, const std::vector<Allocation>& levels, const Allocation& host,
                                const Target& t, bool debug_info, std::vector<uint32_t>* used_textures) {
  Generator g{m, t, debug_info, {}, {}, {}, {}, {}, {}, 0, {}, {}, {}};
  g.out.producer = {"libsh", SH_SMASH_VERSION};  // the VERSION file (libsh/CMakeLists.txt)
  g.choose_bindings();
  for (const Program& p : m.levels) g.collect_literals(p, nullptr);
  g.collect_literals(m.host, &g.host_keep);
  g.pack_literals();

  // The host program: the kept instructions only.
  {
    std::vector<const Instr*> host_instrs;
    for_each_instr(m.host.body, [&](const Instr& in) { host_instrs.push_back(&in); });
    for (size_t i = 0; i < host_instrs.size(); ++i)
      if (g.host_keep[i]) g.emit_instr(m.host, host, *host_instrs[i], g.out.host, formats::kHostLevel);
    g.out.host.temp_count = g.out.host.code.empty() ? 0 : host.temp_count;
  }
  for (size_t l = 0; l < m.levels.size(); ++l) {
    const Program& p = m.levels[l];
    formats::Level lv;
    lv.level = uint32_t(l);
    lv.inputs.params = p.input_decls;
    lv.outputs.params = p.output_decls;
    // "normalized" means nothing for f32 (the format refuses the integer flag there).
    for (auto* ps : {&lv.inputs.params, &lv.outputs.params})
      for (formats::ParamDecl& d : *ps)
        if (d.storage == formats::Storage::F32) d.normalized = true;
    lv.program.temp_count = levels.at(l).temp_count;
    g.emit_block(p, levels[l], p.body, lv.program, uint32_t(l));
    const LevelTarget& lt = t.level(p.level);
    if (lv.program.code.size() > lt.instructions)
      throw DefinitionError(p.loc, describe(p) + " compiles to " + std::to_string(lv.program.code.size()) +
                                       " instructions, but level " + std::to_string(p.level) + " of target '" +
                                       t.name + "' runs at most " + std::to_string(lt.instructions) +
                                       "; simplify the shader or use a target with more instructions");
    if (g.out.constants.size() > lt.constants)
      throw DefinitionError(p.loc, describe(p) + " needs " + std::to_string(g.out.constants.size()) +
                                       " constant registers (" + std::to_string(g.literal_base) +
                                       " for attributes, the rest for literals), but level " +
                                       std::to_string(p.level) + " of target '" + t.name + "' has " +
                                       std::to_string(lt.constants));
    g.out.levels.push_back(std::move(lv));
  }
  if (debug_info) g.out.debug = std::move(g.debug);
  if (used_textures) *used_textures = g.unit_order;
  return std::move(g.out);
}

}  // namespace sh::backend
