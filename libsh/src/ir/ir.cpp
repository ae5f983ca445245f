#include "sh/ir.h"

#include <cstring>
#include <sstream>

namespace sh::ir {

ValueId Program::add_value(ValueKind kind, uint8_t size, uint32_t index, std::string value_name,
                           SourceLoc where) {
  values.push_back(Value{kind, size, index, std::move(value_name), where});
  return ValueId(values.size() - 1);
}

ValueId Program::add_literal(const formats::Vec4& v, uint8_t size) {
  for (ValueId id = 0; id < values.size(); ++id) {
    const Value& x = values[id];
    // Bitwise: -0 and +0 are different literals, and a NaN is equal to itself.
    if (x.kind == ValueKind::Constant && x.size == size &&
        std::memcmp(literals[x.index].data(), v.data(), sizeof(formats::Vec4)) == 0)
      return id;
  }
  literals.push_back(v);
  return add_value(ValueKind::Constant, size, uint32_t(literals.size() - 1));
}

ValueId Program::add_uniform(Uniform u, uint8_t size) {
  for (ValueId id = 0; id < values.size(); ++id) {
    const Value& x = values[id];
    if (x.kind == ValueKind::Uniform && x.size == size && uniforms[x.index] == u) return id;
  }
  uniforms.push_back(u);
  return add_value(ValueKind::Uniform, size, uint32_t(uniforms.size() - 1));
}

uint32_t Program::add_texture(TextureUse t) {
  for (uint32_t i = 0; i < textures.size(); ++i)
    if (textures[i] == t) return i;
  textures.push_back(t);
  return uint32_t(textures.size() - 1);
}

namespace {

const char kComp[] = "xyzw";

std::string value_name(const Program& p, ValueId id) {
  if (id >= p.values.size()) return "%?" + std::to_string(id);
  const Value& v = p.values[id];
  std::string base = "%" + std::to_string(id);
  switch (v.kind) {
    case ValueKind::Temp: break;
    case ValueKind::Input: base = "in" + std::to_string(v.index); break;
    case ValueKind::Output: base = "out" + std::to_string(v.index); break;
    case ValueKind::Constant: {
      std::ostringstream s;
      s << "{";
      const auto& l = p.literals[v.index];
      for (int i = 0; i < v.size; ++i) s << (i ? " " : "") << l[size_t(i)];
      s << "}";
      return s.str();
    }
    case ValueKind::Uniform: {
      const Uniform& u = p.uniforms[v.index];
      base = "u" + std::to_string(u.id) + (u.row ? "[" + std::to_string(u.row) + "]" : "");
      break;
    }
  }
  if (!v.name.empty()) base += ":" + v.name;
  return base;
}

void print_operand(std::ostream& o, const Program& p, const Operand& s) {
  if (s.negate) o << "-";
  if (s.abs) o << "|";
  o << value_name(p, s.value);
  if (s.swizzle != std::array<uint8_t, 4>{0, 1, 2, 3}) {
    o << ".";
    for (uint8_t c : s.swizzle) o << kComp[c & 3];
  }
  if (s.abs) o << "|";
}

void print_block(std::ostream& o, const Program& p, const Block& b, int depth) {
  std::string pad(size_t(2 * depth), ' ');
  for (const Stmt& s : b) {
    if (s.kind == StmtKind::If) {
      o << pad << "IF ";
      print_operand(o, p, s.cond);
      o << "\n";
      print_block(o, p, s.body, depth + 1);
      if (!s.else_body.empty()) {
        o << pad << "ELSE\n";
        print_block(o, p, s.else_body, depth + 1);
      }
      o << pad << "ENDIF\n";
      continue;
    }
    if (s.kind == StmtKind::Loop) {
      o << pad << "LOOP\n";
      print_block(o, p, s.body, depth + 1);
      o << pad << "ENDLOOP\n";
      continue;
    }
    const Instr& in = s.instr;
    const formats::OpInfo& info = formats::op_info(in.op);
    o << pad << info.mnemonic;
    if (info.has(formats::kTexture))
      o << "." << formats::texture_target_name(formats::TextureTarget(in.control));
    if (info.has(formats::kNoiseDim)) o << "." << int(in.control) << "D";
    bool first = true;
    if (in.has_dst()) {
      o << " " << value_name(p, in.dst);
      if (in.mask != 0xF) {
        o << ".";
        for (int c = 0; c < 4; ++c)
          if (in.mask & (1 << c)) o << kComp[c];
      }
      first = false;
    }
    for (int i = 0; i < in.src_count; ++i) {
      o << (first ? " " : ", ");
      first = false;
      print_operand(o, p, in.src[size_t(i)]);
    }
    if (info.has(formats::kTexture)) o << ", tex" << in.texture;
    o << "\n";
  }
}

}  // namespace

std::string print(const Program& p) {
  std::ostringstream o;
  o << "program " << (p.name.empty() ? "<unnamed>" : p.name) << " level "
    << (p.level == kHostLevel ? std::string("host") : std::to_string(p.level)) << "\n";
  print_block(o, p, p.body, 1);
  return o.str();
}

size_t instruction_count(const Block& b) {
  size_t n = 0;
  for (const Stmt& s : b) {
    n += 1;
    if (s.kind != StmtKind::Instr) n += instruction_count(s.body) + instruction_count(s.else_body);
  }
  return n;
}

}  // namespace sh::ir
