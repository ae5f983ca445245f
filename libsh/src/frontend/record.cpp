// Recording of shader definitions: variables, instructions, folding of
// literals, hoisting of attribute expressions, evaluation outside
// definitions. See sh/detail/record.h.
#include "sh/detail/record.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "frontend/shader_def.h"
#include "sh/error.h"
#include "sh/eval.h"

namespace sh::detail {

namespace {

using formats::Opcode;

struct State {
  ShaderDef* current = nullptr;
  std::shared_ptr<ShaderDef> current_owner;
  uint64_t next_serial = 1;
  uint64_t next_def = 1;
};
thread_local State g;

bool is_const_kind(VarKind k) { return k == VarKind::Literal; }
bool is_uniform_kind(VarKind k) { return k == VarKind::Attribute || k == VarKind::Hidden || k == VarKind::Literal; }

std::string base_name(const char* file) {
  std::string f = file ? file : "";
  size_t slash = f.find_last_of('/');
  return slash == std::string::npos ? f : f.substr(slash + 1);
}

std::string auto_name(const char* what, ir::SourceLoc loc) {
  return std::string(what) + "@" + base_name(loc.file) + ":" + std::to_string(loc.line);
}

// The four component values of a reference known now.
Vec4 read(const Ref& r) {
  Vec4 out{};
  const Var& v = *r.var;
  for (int k = 0; k < 4; ++k) {
    float x = v.value[size_t(r.row) * 4 + r.swz[size_t(k)]];
    if (r.abs) x = std::fabs(x);
    if (r.neg) x = -x;
    out[size_t(k)] = x;
  }
  return out;
}

void record(ShaderDef& d, Token t) { d.tokens.push_back(std::move(t)); }

// `loc` is where the statement is; unknown inside an operator (which cannot
// know its own line), where the error waits for the statement's end.
void check_owned(const Ref& r, const char* role, ir::SourceLoc loc) {
  const Var& v = *r.var;
  if (v.kind == VarKind::Temp || v.kind == VarKind::Input || v.kind == VarKind::Output) {
    if (!g.current)
      throw DefinitionError(v.loc, std::string("a shader variable declared here is ") + role +
                                       " outside any shader definition; shader variables exist only "
                                       "between SH_BEGIN_SHADER and SH_END_SHADER");
    if (v.owner != g.current->id) {
      std::string what = std::string("a variable declared at ") + format_loc(v.loc) +
                         " in another shader definition is " + role +
                         " here; pass values between levels through outputs and inputs";
      if (loc.known()) throw DefinitionError(loc, what);
      if (g.current->deferred_error.empty()) g.current->deferred_error = what;
    }
  }
}

std::string ref_text(const Ref& r) {
  std::string s = r.var->name.empty() ? std::string("value") : r.var->name;
  if (r.var->kind == VarKind::Literal) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", double(r.var->value[size_t(r.row) * 4 + r.swz[0]]));
    s = buf;
  } else if (r.count < r.var->size || r.swz != std::array<uint8_t, 4>{0, 1, 2, 3}) {
    s += ".";
    for (int k = 0; k < r.count; ++k) s += "xyzw"[r.swz[size_t(k)]];
  }
  if (r.abs) s = "|" + s + "|";
  if (r.neg) s = "-" + s;
  return s;
}

}  // namespace

// ---- state ----------------------------------------------------------------

bool defining() { return g.current != nullptr; }

ShaderDef& require_definition(const char* what, ir::SourceLoc loc) {
  if (!g.current)
    throw DefinitionError(loc, std::string(what) +
                                   " outside a shader definition; declare it between "
                                   "SH_BEGIN_SHADER(level) and SH_END_SHADER");
  return *g.current;
}

ir::SourceLoc current_loc() {
  if (!g.current) return {};
  if (g.current->pending_loc.known()) return g.current->pending_loc;
  if (g.current->last_loc.known()) return g.current->last_loc;
  return g.current->loc;
}

void note_loc(ir::SourceLoc loc) {
  if (g.current && loc.known()) g.current->pending_loc = loc;
}

// An error an operator found waits for the location of its statement.
static void raise_deferred(ShaderDef& d, ir::SourceLoc loc) {
  if (d.deferred_error.empty()) return;
  std::string what = std::move(d.deferred_error);
  d.deferred_error.clear();
  throw DefinitionError(loc.known() ? loc : current_loc(), what);
}

void end_statement(ir::SourceLoc loc) {
  ShaderDef* d = g.current;
  if (!d) return;
  if (!loc.known()) loc = d->pending_loc;
  raise_deferred(*d, loc);
  for (size_t i = d->statement_start; i < d->tokens.size(); ++i)
    if (!d->tokens[i].loc.known()) d->tokens[i].loc = loc;
  d->statement_start = d->tokens.size();
  d->pending_loc = {};
  if (loc.known()) d->last_loc = loc;
}

// ---- variables ------------------------------------------------------------

VarPtr new_var(VarKind kind, int size, formats::Semantic sem, ir::SourceLoc loc) {
  auto v = std::make_shared<Var>();
  v->kind = kind;
  v->size = uint8_t(size);
  v->semantic = sem;
  v->loc = loc;
  v->serial = g.next_serial++;
  if (g.current && (kind == VarKind::Temp || kind == VarKind::Input || kind == VarKind::Output))
    v->owner = g.current->id;
  return v;
}

VarPtr new_value(int size, formats::Semantic sem, ir::SourceLoc loc) {
  return new_var(g.current ? VarKind::Temp : VarKind::Literal, size, sem, loc);
}

VarPtr new_literal(const float* v, int size, formats::Semantic sem) {
  VarPtr p = new_var(VarKind::Literal, size, sem, current_loc());
  for (int i = 0; i < size; ++i) p->value[size_t(i)] = v[i];
  return p;
}

float literal_value(const Ref& r) {
  float x = r.var->value[size_t(r.row) * 4 + r.swz[0]];
  if (r.abs) x = std::fabs(x);
  return r.neg ? -x : x;
}

Ref literal_ref(double v, int n) {
  float vals[4] = {float(v), float(v), float(v), float(v)};
  return whole(new_literal(vals, n, formats::Semantic::Param));
}

static VarPtr declare_io(VarKind kind, int size, formats::Semantic sem, formats::Storage st, const char* name,
                         ir::SourceLoc loc) {
  const char* what = kind == VarKind::Input ? "a ShInput variable is declared" : "a ShOutput variable is declared";
  ShaderDef& d = require_definition(what, loc);
  VarPtr v = new_var(kind, size, sem, loc);
  v->storage = st;
  if (name) {
    check_io_name(name, loc);
    v->name = name;  // empty: named when the definition ends
  }
  auto& list = kind == VarKind::Input ? d.inputs : d.outputs;
  v->position = uint32_t(list.size());
  list.push_back(v);
  return v;
}

VarPtr declare_input(int size, formats::Semantic sem, formats::Storage st, const char* name, ir::SourceLoc loc) {
  return declare_io(VarKind::Input, size, sem, st, name, loc);
}
VarPtr declare_output(int size, formats::Semantic sem, formats::Storage st, const char* name, ir::SourceLoc loc) {
  return declare_io(VarKind::Output, size, sem, st, name, loc);
}

VarPtr declare_attribute(int size, formats::Semantic sem, formats::AttributeKind kind, const char* name,
                         const float* init, ir::SourceLoc loc) {
  VarPtr v = new_var(VarKind::Attribute, size, sem, loc);
  v->owner = 0;
  v->matrix_kind = kind;
  if (kind != formats::AttributeKind::Tuple) {
    v->rows = 4;
    v->size = 4;
    for (int i = 0; i < 4; ++i) v->value[size_t(i * 5)] = 1.0f;
  }
  v->name = name ? name : auto_name("attribute", loc);
  if (init)
    for (int i = 0; i < size; ++i) v->value[size_t(i)] = init[i];
  return v;
}

TexPtr declare_texture(formats::TextureTarget target, uint8_t channels, const char* name, ir::SourceLoc loc) {
  auto t = std::make_shared<TexVar>();
  t->target = target;
  t->channels = channels;
  t->loc = loc;
  t->name = name ? name : auto_name("texture", loc);
  return t;
}

Ref whole(const VarPtr& v) {
  Ref r;
  r.var = v;
  r.count = v->size;
  for (int k = 0; k < 4; ++k) r.swz[size_t(k)] = uint8_t(std::min(k, int(v->size) - 1));
  return r;
}

Ref broadcast(const Ref& r, int n) {
  Ref b = r;
  b.count = uint8_t(n);
  for (int k = 0; k < 4; ++k) b.swz[size_t(k)] = r.swz[0];
  return b;
}

Ref swizzled(const Ref& r, std::initializer_list<int> comps, ir::SourceLoc loc) {
  Ref s = r;
  s.count = uint8_t(comps.size());
  int k = 0;
  for (int c : comps) {
    if (c < 0 || c >= r.count)
      throw DefinitionError(loc, "swizzle component " + std::to_string(c) + " of a " + std::to_string(r.count) +
                                     "-component value; components are numbered 0 to " +
                                     std::to_string(r.count - 1));
    s.swz[size_t(k++)] = r.swz[size_t(c)];
  }
  for (; k < 4; ++k) s.swz[size_t(k)] = s.swz[size_t(k - 1)];
  return s;
}

// ---- operations -----------------------------------------------------------

Ref emit(Opcode op, int size, formats::Semantic sem, std::initializer_list<Ref> srcs, uint8_t control) {
  bool all_literal = true, all_uniform = true;
  for (const Ref& r : srcs) {
    check_owned(r, "read", {});
    all_literal = all_literal && is_const_kind(r.var->kind);
    all_uniform = all_uniform && is_uniform_kind(r.var->kind);
  }
  const formats::OpInfo& info = formats::op_info(op);
  const bool evaluable = info.has(formats::kHost) || op == Opcode::Noise;
  // The sources' values now (literals and attributes only).
  auto source_values = [&] {
    std::array<Vec4, 3> in{};
    int i = 0;
    for (const Ref& r : srcs) in[size_t(i++)] = read(r);
    return in;
  };
  if (!g.current) {
    // Outside definitions (section 3): evaluated now, in accurate mode
    // (SPEC 7.10), like any host C++ expression.
    if (!all_uniform || !evaluable)
      throw DefinitionError(current_loc(), std::string(info.mnemonic) +
                                               " cannot be evaluated outside a shader definition");
    Vec4 out = eval_alu(op, control, source_values());
    return whole(new_literal(out.data(), size, sem));
  }
  if (all_literal && info.foldable && info.has(formats::kLevel)) {
    // Literals inside a definition: folded when every precision mode
    // computes the same value (SPEC 7.9), else computed where it runs.
    const FoldResult out = fold_alu(op, control, source_values());
    const uint8_t wanted = uint8_t((1u << size) - 1u);
    if ((out.agree & wanted) == wanted) return whole(new_literal(out.value.data(), size, sem));
  }
  if (all_uniform && info.has(formats::kHost)) {
    // An expression of attributes and literals: a hidden attribute.
    VarPtr h = new_var(VarKind::Hidden, size, sem, current_loc());
    h->host.op = op;
    std::string text;
    for (const Ref& r : srcs) {
      h->host.srcs.push_back(r);
      text += (text.empty() ? "" : ", ") + ref_text(r);
    }
    std::string mnem(info.mnemonic);
    std::transform(mnem.begin(), mnem.end(), mnem.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    h->name = mnem + "(" + text + ")";
    Vec4 out = eval_alu(op, control, source_values());
    std::copy(out.begin(), out.end(), h->value.begin());
    return whole(h);
  }
  Token t;
  t.op = op;
  t.control = control;
  t.dst = whole(new_var(VarKind::Temp, size, sem, current_loc()));
  int i = 0;
  for (const Ref& r : srcs) t.src[size_t(i++)] = r;
  t.src_count = uint8_t(i);
  Ref result = t.dst;
  record(*g.current, std::move(t));
  return result;
}

// Writes components of an existing variable (inside a definition).
static void record_write(const Ref& dst, Opcode op, std::initializer_list<Ref> srcs, ir::SourceLoc loc) {
  Token t;
  t.op = op;
  t.dst = dst;
  int i = 0;
  for (const Ref& r : srcs) t.src[size_t(i++)] = r;
  t.src_count = uint8_t(i);
  t.loc = loc;
  record(*g.current, std::move(t));
}

void assign(const Ref& dst, const Ref& src, ir::SourceLoc loc) {
  Var& v = *dst.var;
  if (dst.neg || dst.abs)
    throw DefinitionError(loc.known() ? loc : current_loc(),
                          "assignment to a negated or absolute-valued expression; assign to the variable itself");
  if (dst.count != src.count)
    throw DefinitionError(loc.known() ? loc : current_loc(),
                          "assigning a " + std::to_string(src.count) + "-component value to " +
                              std::to_string(dst.count) + " components");
  for (int a = 0; a < dst.count; ++a)
    for (int b = a + 1; b < dst.count; ++b)
      if (dst.swz[size_t(a)] == dst.swz[size_t(b)])
        throw DefinitionError(loc.known() ? loc : current_loc(),
                              "a write mask names component " + std::to_string(dst.swz[size_t(a)]) + " twice");
  switch (v.kind) {
    case VarKind::Attribute:
      if (g.current)
        throw DefinitionError(loc.known() ? loc : current_loc(),
                              "attribute '" + v.name + "' (declared at " + format_loc(v.loc) +
                                  ") is assigned inside a shader definition; attributes are read-only in "
                                  "shaders: set its value outside the definition");
      set_attribute(dst.var, src, loc);
      return;
    case VarKind::Hidden:
      throw DefinitionError(loc.known() ? loc : current_loc(),
                            "assignment to an expression of attributes; assign to a variable instead");
    case VarKind::Literal: {
      if (g.current)
        throw DefinitionError(loc.known() ? loc : current_loc(),
                              "a value that was defined outside this shader definition (at " + format_loc(v.loc) +
                                  ") is assigned inside it; shader code cannot change host values: copy it "
                                  "into a ShReg variable first");
      check_owned(src, "read", loc);
      if (!is_uniform_kind(src.var->kind))
        throw DefinitionError(loc, "a host value is assigned a shader value outside a definition");
      Vec4 x = read(src);
      for (int k = 0; k < dst.count; ++k) v.value[size_t(dst.row) * 4 + dst.swz[size_t(k)]] = x[size_t(k)];
      return;
    }
    default: break;
  }
  check_owned(dst, "assigned", loc.known() ? loc : current_loc());
  check_owned(src, "read", loc.known() ? loc : current_loc());
  record_write(dst, Opcode::Mov, {src}, loc);
  end_statement(loc);
}

void set_attribute(const VarPtr& attr, const Ref& src, ir::SourceLoc loc) {
  if (g.current)
    throw DefinitionError(loc, "attribute '" + attr->name + "' is assigned inside a shader definition; "
                               "attributes are read-only in shaders: set its value outside the definition");
  if (!is_uniform_kind(src.var->kind))
    throw DefinitionError(loc, "attribute '" + attr->name + "' is assigned a shader variable");
  Vec4 x = read(src);
  for (int k = 0; k < attr->size; ++k) attr->value[size_t(k)] = x[size_t(k)];
}

void set_attribute_values(const VarPtr& attr, const float* v, int n) {
  for (int k = 0; k < n && k < 16; ++k) attr->value[size_t(k)] = v[k];
}

void push_attribute(const VarPtr& attr) { attr->stack.push_back(attr->value); }

void pop_attribute(const VarPtr& attr, ir::SourceLoc loc) {
  if (attr->stack.empty())
    throw DefinitionError(loc, "pop() of attribute '" + attr->name + "' without a matching push()");
  attr->value = attr->stack.back();
  attr->stack.pop_back();
}

std::array<float, 4> value_of(const Ref& r, ir::SourceLoc loc) {
  if (!is_uniform_kind(r.var->kind))
    throw DefinitionError(loc, "the value of a shader variable is not known outside the shader");
  return read(r);
}

// Builds a tuple from scalars (each a 1-component reference).
static Ref combine(const std::vector<Ref>& comps, formats::Semantic sem) {
  int n = int(comps.size());
  bool all_literal = true;
  for (const Ref& c : comps) all_literal = all_literal && c.var->kind == VarKind::Literal;
  if (!g.current || all_literal) {
    float v[4] = {};
    for (int k = 0; k < n; ++k) {
      if (!is_uniform_kind(comps[size_t(k)].var->kind))
        throw DefinitionError(current_loc(), "a shader value used outside a shader definition");
      v[k] = read(comps[size_t(k)])[0];
    }
    return whole(new_literal(v, n, sem));
  }
  Ref dst = whole(new_var(VarKind::Temp, n, sem, current_loc()));
  for (int k = 0; k < n; ++k) {
    check_owned(comps[size_t(k)], "read", {});
    Ref view = swizzled(dst, {k}, current_loc());
    record_write(view, Opcode::Mov, {comps[size_t(k)]}, {});
  }
  return dst;
}

static Ref component(const Ref& r, int k) { return swizzled(r, {k}, current_loc()); }

Ref per_component(Opcode op, const Ref& a, int n, formats::Semantic sem) {
  if (n == 1) return emit(op, 1, sem, {a});
  std::vector<Ref> comps;
  for (int k = 0; k < n; ++k) comps.push_back(emit(op, 1, sem, {component(a, k)}));
  return combine(comps, sem);
}

Ref pow_ref(const Ref& a, const Ref& b, int n) {
  if (n == 1) return emit(Opcode::Pow, 1, a.var->semantic, {a, b});
  std::vector<Ref> comps;
  for (int k = 0; k < n; ++k) comps.push_back(emit(Opcode::Pow, 1, a.var->semantic, {component(a, k), component(b, k)}));
  return combine(comps, a.var->semantic);
}

Ref divide(const Ref& a, const Ref& b, int n) {
  Ref inv = per_component(Opcode::Rcp, b, n, b.var->semantic);
  bool one = a.var->kind == VarKind::Literal && !a.neg;
  if (one)
    for (int k = 0; k < n; ++k) one = one && a.var->value[size_t(a.row) * 4 + a.swz[size_t(k)]] == 1.0f;
  if (one) return inv;
  return emit(Opcode::Mul, n, a.var->semantic, {a, inv});
}

Ref dot(const Ref& a, const Ref& b, int n) {
  static const Opcode ops[] = {Opcode::Mul, Opcode::Mul, Opcode::Dp2, Opcode::Dp3, Opcode::Dp4};
  return emit(ops[n], 1, formats::Semantic::Param, {a, b});
}

Ref extend(const Ref& a, int n, float fill, formats::Semantic sem) {
  std::vector<Ref> comps;
  for (int k = 0; k < n; ++k) comps.push_back(component(a, k));
  float f[1] = {fill};
  for (int k = n; k < 4; ++k) comps.push_back(whole(new_literal(f, 1, formats::Semantic::Param)));
  return combine(comps, sem);
}

Ref noise(const Ref& x, int n) {
  int dims = std::min(n, 3);
  Ref coord = x;
  return emit(Opcode::Noise, 4, formats::Semantic::Param, {coord}, uint8_t(dims));
}

// ---- matrices ---------------------------------------------------------------

VarPtr new_matrix_literal(const float* v, formats::AttributeKind kind) {
  VarPtr m = new_var(VarKind::Literal, 4, formats::Semantic::Param, current_loc());
  m->rows = 4;
  m->matrix_kind = kind;
  for (int i = 0; i < 4; ++i) m->value[size_t(i * 5)] = 1.0f;
  if (v) set_matrix_values(m, v, kind == formats::AttributeKind::AffineXform ? 12 : 16);
  return m;
}

void set_matrix_values(const VarPtr& attr, const float* v, int n) {
  for (int i = 0; i < n && i < 16; ++i) attr->value[size_t(i)] = v[i];
  if (n == 12) {
    attr->value[12] = attr->value[13] = attr->value[14] = 0.0f;
    attr->value[15] = 1.0f;
  }
}

void set_matrix_attribute(const VarPtr& attr, const VarPtr& src, ir::SourceLoc loc) {
  if (g.current)
    throw DefinitionError(loc, "attribute '" + attr->name + "' is assigned inside a shader definition; "
                               "attributes are read-only in shaders: set its value outside the definition");
  if (!is_uniform_kind(src->kind)) throw DefinitionError(loc, "a matrix attribute is assigned a shader value");
  attr->value = src->value;
}

static Mat4 eval_matrix(Opcode op, const Mat4& a, const Mat4& b) {
  switch (op) {
    case Opcode::Mmul: return mat_mul(a, b);
    case Opcode::Inv: return mat_inverse(a);
    case Opcode::Adj: return mat_adjoint(a);
    case Opcode::Trn: return mat_transpose(a);
    default: throw InternalError("not a matrix opcode");
  }
}

VarPtr matrix_op(Opcode op, formats::AttributeKind result_kind, const VarPtr& a, const VarPtr& b,
                 ir::SourceLoc loc) {
  bool literal = a->kind == VarKind::Literal && (!b || b->kind == VarKind::Literal);
  Mat4 value = eval_matrix(op, a->value, b ? b->value : a->value);
  VarPtr m;
  if (!g.current || literal) {
    m = new_matrix_literal(nullptr, result_kind);
    m->value = value;
    return m;
  }
  if (a->kind == VarKind::Literal || (b && b->kind == VarKind::Literal))
    throw DefinitionError(loc, "a host matrix is combined with a matrix attribute inside a shader definition; "
                               "declare the host matrix as a ShAttributeMatrix so the host program can use it");
  m = new_var(VarKind::Hidden, 4, formats::Semantic::Param, loc);
  m->rows = 4;
  m->matrix_kind = result_kind;
  m->value = value;
  m->host.op = op;
  m->host.srcs.push_back(whole(a));
  if (b) m->host.srcs.push_back(whole(b));
  switch (op) {
    case Opcode::Mmul: m->name = a->name + "*" + b->name; break;
    case Opcode::Inv: m->name = "inverse(" + a->name + ")"; break;
    case Opcode::Adj: m->name = "adjoint(" + a->name + ")"; break;
    case Opcode::Trn: m->name = "transpose(" + a->name + ")"; break;
    default: break;
  }
  return m;
}

Ref matrix_row(const VarPtr& m, int i) {
  if (m->kind == VarKind::Literal) {
    return whole(new_literal(&m->value[size_t(i) * 4], 4, formats::Semantic::Param));
  }
  Ref r;
  r.var = m;
  r.row = uint8_t(i);
  r.count = 4;
  return r;
}

static Ref first(const Ref& r, int n) {
  Ref s = r;
  s.count = uint8_t(n);
  return s;
}

Ref matrix_times_column(const VarPtr& m, int rows, const Ref& v, int n, formats::Semantic sem) {
  std::vector<Ref> comps;
  for (int r = 0; r < rows; ++r) {
    Ref row = matrix_row(m, r);
    Opcode op = n == 4 ? Opcode::Dp4 : (sem == formats::Semantic::Point ? Opcode::Dph : Opcode::Dp3);
    comps.push_back(emit(op, 1, sem, {v, row}));
  }
  return combine(comps, sem);
}

Ref row_times_matrix(const Ref& v, int n, formats::Semantic sem, const VarPtr& m) {
  Ref acc = emit(Opcode::Mul, n, sem, {first(matrix_row(m, 0), n), broadcast(component(v, 0), n)});
  int terms = std::min(n, 4);
  for (int i = 1; i < terms; ++i)
    acc = emit(Opcode::Mad, n, sem, {first(matrix_row(m, i), n), broadcast(component(v, i), n), acc});
  if (n == 3 && sem == formats::Semantic::Point && m->matrix_kind != formats::AttributeKind::AffineXform)
    acc = emit(Opcode::Add, n, sem, {first(matrix_row(m, 3), n), acc});
  return acc;
}

// ---- textures and kill --------------------------------------------------------

Ref texture_lookup(const TexPtr& t, const Ref& coord, int coord_size, ir::SourceLoc loc) {
  ShaderDef& d = require_definition("a texture lookup", loc);
  check_owned(coord, "read", loc);
  int dims = formats::texture_target_dims(t->target);
  Opcode op;
  if (coord_size == dims) op = Opcode::Tex;
  else if (coord_size == dims + 1 && t->target != formats::TextureTarget::Cube) op = Opcode::Txp;
  else
    throw DefinitionError(loc, "texture '" + t->name + "' (" + std::string(formats::texture_target_name(t->target)) +
                                   ") is looked up with a " + std::to_string(coord_size) +
                                   "-component coordinate; it takes " + std::to_string(dims) +
                                   (t->target != formats::TextureTarget::Cube
                                        ? " (or " + std::to_string(dims + 1) + ", projective)"
                                        : std::string()));
  Token tok;
  tok.op = op;
  tok.control = uint8_t(t->target);
  tok.dst = whole(new_var(VarKind::Temp, t->channels, formats::Semantic::Color, loc));
  tok.src[0] = coord;
  tok.src_count = 1;
  tok.tex = t;
  tok.loc = loc;
  Ref result = tok.dst;
  record(d, std::move(tok));
  note_loc(loc);
  return result;
}

void kill(const Ref& cond, ir::SourceLoc loc) {
  ShaderDef& d = require_definition("discard()", loc);
  if (d.level < 1) throw DefinitionError(loc, "discard() in a vertex shader; only fragment shaders can discard");
  check_owned(cond, "read", loc);
  Token t;
  t.op = Opcode::Kil;
  t.has_dst = false;
  t.src[0] = cond;
  t.src_count = 1;
  t.loc = loc;
  record(d, std::move(t));
  end_statement(loc);
}

// ---- control tokens and definitions ----------------------------------------------

void mark_condition(std::source_location loc) {
  ShaderDef& d = require_definition("a control keyword", to_loc(loc));
  end_statement({});
  Token t;
  t.kind = kTokMark;
  t.has_dst = false;
  t.loc = to_loc(loc);
  record(d, std::move(t));
  d.statement_start = d.tokens.size();
}

void for_body(std::source_location loc) {
  ShaderDef& d = require_definition("SH_FOR", to_loc(loc));
  end_statement({});
  Token t;
  t.kind = kTokForBody;
  t.has_dst = false;
  t.loc = to_loc(loc);
  record(d, std::move(t));
  d.statement_start = d.tokens.size();
}

void control_token(int kind, const Ref* cond, ir::SourceLoc loc) {
  ShaderDef& d = require_definition("a control keyword", loc);
  raise_deferred(d, loc);
  // The condition's instructions belong to this keyword's line.
  for (size_t i = d.statement_start; i < d.tokens.size(); ++i)
    if (!d.tokens[i].loc.known()) d.tokens[i].loc = loc;
  d.statement_start = d.tokens.size();
  d.pending_loc = {};
  Token t;
  t.kind = kind;
  t.has_dst = false;
  if (cond) {
    check_owned(*cond, "read", loc);
    t.cond = *cond;
    t.has_cond = true;
  }
  t.loc = loc;
  record(d, std::move(t));
  d.statement_start = d.tokens.size();
  d.last_loc = loc;
}

std::shared_ptr<ShaderDef> begin_shader(int level, ir::SourceLoc loc) {
  if (g.current) {
    // The open definition is abandoned, so a caller that catches this
    // error can define shaders again.
    ir::SourceLoc open = g.current->loc;
    g.current = nullptr;
    g.current_owner.reset();
    throw DefinitionError(loc, "SH_BEGIN_SHADER inside the definition of the shader begun at " + format_loc(open) +
                                   ", which was never ended (SH_END_SHADER is missing); that definition is "
                                   "abandoned");
  }
  if (level < 0 || level > 1)
    throw DefinitionError(loc, "shader level " + std::to_string(level) +
                                   "; SMASH has level 0 (vertex) and level 1 (fragment)");
  auto d = std::make_shared<ShaderDef>();
  d->id = g.next_def++;
  d->level = level;
  d->loc = loc;
  d->name = std::string(level == 0 ? "vertex" : "fragment") + " shader at " + base_name(loc.file) + ":" +
            std::to_string(loc.line);
  g.current = d.get();
  g.current_owner = d;
  return d;
}

void abandon_definition() {
  g.current = nullptr;
  g.current_owner.reset();
}

void end_shader(ir::SourceLoc loc) {
  if (!g.current) throw DefinitionError(loc, "SH_END_SHADER without a matching SH_BEGIN_SHADER");
  end_statement({});
  std::shared_ptr<ShaderDef> d = g.current_owner;
  g.current = nullptr;
  g.current_owner.reset();
  d->ended = true;
  name_interface(*d);
  parse_definition(*d);
}

}  // namespace sh::detail
