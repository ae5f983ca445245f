// Shader objects, binding, and the assembly of shaders into a module: the
// attributes and textures they use, and the host program that computes
// hidden attributes.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <unordered_map>

#include "frontend/shader_def.h"
#include "sh/compile.h"
#include "sh/error.h"
#include "sh/eval.h"

namespace sh {

using detail::ShaderDef;
using detail::VarKind;
using detail::VarPtr;

int ShShader::level() const { return def_ ? def_->level : -1; }

const ir::Program& ShShader::program() const {
  if (!def_) throw DefinitionError({}, "an empty ShShader (never defined) is used");
  if (!def_->ended)
    throw DefinitionError(def_->loc, "the shader begun here was never ended: SH_END_SHADER is missing");
  return def_->program;
}

const std::string& ShShader::name() const {
  static const std::string empty;
  return def_ ? def_->name : empty;
}

ShShader& ShShader::set_name(std::string n) {
  if (def_) {
    def_->name = n;
    def_->program.name = std::move(n);
  }
  return *this;
}

ShShader shBeginShader(int level, std::source_location l) {
  return ShShader(detail::begin_shader(level, detail::to_loc(l)));
}

void shEndShader(std::source_location l) { detail::end_shader(detail::to_loc(l)); }

namespace {
thread_local std::map<int, ShShader> g_bound;
}

void shBindShader(const ShShader& s, std::source_location l) {
  if (!s.defined()) throw DefinitionError(detail::to_loc(l), "shBindShader of a shader that was never defined");
  s.program();  // ended?
  g_bound[s.level()] = s;
}

std::vector<ShShader> bound_shaders() {
  std::vector<ShShader> out;
  for (auto& [level, s] : g_bound) out.push_back(s);
  return out;
}

namespace {

Vec4 read_ref(const detail::Ref& r) {
  Vec4 out{};
  for (int k = 0; k < 4; ++k) {
    float x = r.var->value[size_t(r.row) * 4 + r.swz[size_t(k)]];
    if (r.abs) x = std::fabs(x);
    if (r.neg) x = -x;
    out[size_t(k)] = x;
  }
  return out;
}

// Recomputes a hidden attribute's value from its sources' current values.
void evaluate_hidden(detail::Var& h) {
  const auto& src = h.host.srcs;
  if (h.rows == 4) {
    const Mat4& a = src[0].var->value;
    switch (h.host.op) {
      case formats::Opcode::Mmul: h.value = mat_mul(a, src[1].var->value); break;
      case formats::Opcode::Inv: h.value = mat_inverse(a); break;
      case formats::Opcode::Adj: h.value = mat_adjoint(a); break;
      case formats::Opcode::Trn: h.value = mat_transpose(a); break;
      default: throw InternalError("hidden matrix with a tuple opcode");
    }
    return;
  }
  std::array<Vec4, 3> in{};
  for (size_t i = 0; i < src.size() && i < 3; ++i) in[i] = read_ref(src[i]);
  Vec4 out = eval_alu(h.host.op, 0, in);
  std::copy(out.begin(), out.end(), h.value.begin());
}

}  // namespace

ir::ModuleIR assemble_module(const std::string& name, const std::vector<ShShader>& shaders) {
  ir::ModuleIR m;
  m.name = name;
  m.host.level = ir::kHostLevel;
  m.host.name = name + " host program";
  std::unordered_map<const detail::Var*, uint32_t> attr_index;
  std::vector<VarPtr> attrs;
  std::unordered_map<const detail::TexVar*, uint32_t> tex_index;

  // Attributes in dependency order: the sources of a hidden attribute first.
  std::function<uint32_t(const VarPtr&)> add_attr = [&](const VarPtr& v) -> uint32_t {
    auto it = attr_index.find(v.get());
    if (it != attr_index.end()) return it->second;
    if (v->kind == VarKind::Hidden)
      for (const detail::Ref& s : v->host.srcs)
        if (s.var->kind != VarKind::Literal) add_attr(s.var);
    uint32_t idx = uint32_t(attrs.size());
    attrs.push_back(v);
    attr_index[v.get()] = idx;
    return idx;
  };

  int expected_level = 0;
  for (const ShShader& s : shaders) {
    const ir::Program& p = s.program();
    if (s.level() != expected_level)
      throw DefinitionError(p.loc, "module '" + name + "' is given a level " + std::to_string(s.level()) +
                                       " shader where level " + std::to_string(expected_level) +
                                       " was expected; give one shader per level, in level order");
    ++expected_level;
    ir::Program copy = p;
    const ShaderDef& d = *s.def();
    for (ir::Uniform& u : copy.uniforms) u.id = add_attr(d.uniform_vars[u.id]);
    for (ir::TextureUse& t : copy.textures) {
      const auto& tv = d.texture_vars[t.id];
      auto it = tex_index.find(tv.get());
      if (it == tex_index.end()) {
        ir::TextureInfo info;
        info.name = tv->name;
        info.target = tv->target;
        info.channels = tv->channels;
        info.loc = tv->loc;
        it = tex_index.emplace(tv.get(), uint32_t(m.textures.size())).first;
        m.textures.push_back(std::move(info));
      }
      t.id = it->second;
    }
    m.levels.push_back(std::move(copy));
  }
  if (shaders.empty()) throw DefinitionError({}, "module '" + name + "' has no shaders");

  // Names must be unique within a module: the runtime sets attributes and
  // binds textures by name.
  std::map<std::string, const detail::Var*> names;
  for (const VarPtr& v : attrs) {
    auto [it, fresh] = names.emplace(v->name, v.get());
    if (!fresh) {
      if (v->kind == VarKind::Hidden) {
        int k = 2;
        while (names.count(v->name + "#" + std::to_string(k))) ++k;
        v->name += "#" + std::to_string(k);
        names.emplace(v->name, v.get());
        continue;
      }
      throw DefinitionError(v->loc, "two attributes of module '" + name + "' are named '" + v->name +
                                        "' (the other is declared at " + format_loc(it->second->loc) +
                                        "); give each a distinct name");
    }
  }
  std::map<std::string, ir::SourceLoc> tex_names;
  for (const ir::TextureInfo& t : m.textures) {
    auto [it, fresh] = tex_names.emplace(t.name, t.loc);
    if (!fresh)
      throw DefinitionError(t.loc, "two textures of module '" + name + "' are named '" + t.name +
                                       "' (the other is declared at " + format_loc(it->second) + ")");
  }

  for (const VarPtr& v : attrs) {
    if (v->kind == VarKind::Hidden) evaluate_hidden(*v);
    ir::AttributeInfo a;
    a.name = v->name;
    a.kind = v->rows == 4 ? v->matrix_kind : formats::AttributeKind::Tuple;
    a.semantic = v->semantic;
    a.components = v->size;
    a.value = v->value;
    a.hidden = v->kind == VarKind::Hidden;
    a.loc = v->loc;
    m.attributes.push_back(a);
  }

  // The host program: each hidden attribute computed from its sources.
  for (const VarPtr& v : attrs) {
    if (v->kind != VarKind::Hidden) continue;
    uint32_t idx = attr_index.at(v.get());
    ir::Stmt s;
    s.loc = v->loc;
    ir::Instr& in = s.instr;
    in.op = v->host.op;
    in.loc = v->loc;
    in.dst = m.host.add_uniform(ir::Uniform{idx, 0}, v->size);
    in.mask = uint8_t(v->rows == 4 ? 0xFu : (1u << v->size) - 1u);
    in.src_count = uint8_t(v->host.srcs.size());
    for (size_t i = 0; i < v->host.srcs.size(); ++i) {
      const detail::Ref& r = v->host.srcs[i];
      ir::Operand o;
      if (r.var->kind == VarKind::Literal) {
        formats::Vec4 x{};
        for (int k = 0; k < 4; ++k) x[size_t(k)] = r.var->value[size_t(r.row) * 4 + size_t(k)];
        o.value = m.host.add_literal(x, r.var->size);
      } else {
        o.value = m.host.add_uniform(ir::Uniform{attr_index.at(r.var.get()), r.row}, r.var->size);
      }
      o.swizzle = r.swz;
      o.negate = r.neg;
      o.abs = r.abs;
      in.src[i] = o;
    }
    m.host.body.push_back(std::move(s));
  }
  return m;
}

Artifact compile(const std::string& name, const std::vector<ShShader>& shaders, const Target& target,
                 const CompileOptions& options) {
  return compile_module(assemble_module(name, shaders), target, options);
}

Artifact compile_bound(const std::string& name, const Target& target, const CompileOptions& options) {
  return compile(name, bound_shaders(), target, options);
}

}  // namespace sh
