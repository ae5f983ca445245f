// The recording machinery behind the language (internal to libsh; user
// code reaches it only through the types in sh.h).
//
// Every shader variable is a handle to a Var. Operators on handles call
// emit(), which either records an instruction into the shader being
// defined (a new single-assignment temporary: a node of the expression
// DAG), folds literals at once, hoists expressions of attributes into a
// hidden attribute computed by the host program, or, outside a definition,
// evaluates immediately, as section 3 of the paper prescribes.
#pragma once

#include <array>
#include <memory>
#include <source_location>
#include <string>
#include <vector>

#include "formats/isa.h"
#include "formats/module.h"
#include "formats/packet.h"
#include "sh/ir.h"

namespace sh {
class ShShader;
}

namespace sh::detail {

inline ir::SourceLoc to_loc(const std::source_location& l) {
  return ir::SourceLoc{l.file_name(), l.line(), l.column()};
}

enum class VarKind : uint8_t {
  Temp,       // a register of the shader being defined
  Input,      // packet input of its shader
  Output,     // packet output of its shader
  Attribute,  // a named attribute (global; read-only in definitions)
  Hidden,     // an expression of attributes and literals (host program)
  Literal,    // a value known now (outside definitions, and constants)
};

struct ShaderDef;
struct Var;
using VarPtr = std::shared_ptr<Var>;

// A reference to `count` components of a Var (or of one row of a matrix
// Var): component k of the reference is component swz[k] of the register.
struct Ref {
  VarPtr var;
  uint8_t row = 0;
  uint8_t count = 4;
  std::array<uint8_t, 4> swz{0, 1, 2, 3};
  bool neg = false;
  bool abs = false;
};

// How the host program computes a hidden attribute.
struct HostExpr {
  formats::Opcode op = formats::Opcode::Mov;
  std::vector<Ref> srcs;  // tuple sources; for matrix ops row 0 of each
};

struct Var {
  VarKind kind = VarKind::Temp;
  uint8_t size = 4;  // components (4 for matrices)
  uint8_t rows = 1;  // 4 for matrices
  formats::AttributeKind matrix_kind = formats::AttributeKind::Tuple;
  formats::Semantic semantic = formats::Semantic::Param;
  formats::Storage storage = formats::Storage::F32;
  std::string name;
  ir::SourceLoc loc;
  std::array<float, 16> value{};  // Attribute, Literal, Hidden (row-major)
  std::vector<std::array<float, 16>> stack;  // attribute save/restore
  uint64_t owner = 0;          // Temp, Input, Output: the id of their definition
  uint32_t position = 0;       // Input, Output: packet order
  uint64_t serial = 0;         // creation order (hidden attributes depend on older vars)
  HostExpr host;               // Hidden
};

struct TexVar {
  std::string name;
  formats::TextureTarget target = formats::TextureTarget::Tex2D;
  uint8_t channels = 4;
  ir::SourceLoc loc;
};
using TexPtr = std::shared_ptr<TexVar>;

// ---- state -------------------------------------------------------------

bool defining();
// Throws DefinitionError unless a definition is open; `what` names the
// construct ("ShInputNormal3f").
ShaderDef& require_definition(const char* what, ir::SourceLoc loc);
// The location of the statement being recorded, for errors raised inside
// an expression (operators cannot capture their own location).
ir::SourceLoc current_loc();

// ---- variables ---------------------------------------------------------

VarPtr new_var(VarKind kind, int size, formats::Semantic sem, ir::SourceLoc loc);
// A temp inside a definition, a zero Literal outside.
VarPtr new_value(int size, formats::Semantic sem, ir::SourceLoc loc);
VarPtr new_literal(const float* v, int size, formats::Semantic sem);
VarPtr declare_input(int size, formats::Semantic sem, formats::Storage st, const char* name, ir::SourceLoc loc);
VarPtr declare_output(int size, formats::Semantic sem, formats::Storage st, const char* name, ir::SourceLoc loc);
VarPtr declare_attribute(int size, formats::Semantic sem, formats::AttributeKind kind, const char* name,
                         const float* init, ir::SourceLoc loc);

Ref whole(const VarPtr& v);  // all components, identity swizzle
// Component k of `r` broadcast to `n` components.
Ref broadcast(const Ref& r, int n);
Ref swizzled(const Ref& r, std::initializer_list<int> comps, ir::SourceLoc loc);

// ---- operations --------------------------------------------------------

// dst = op(srcs) over `size` components; see the file comment. Returns a
// reference to the result.
Ref emit(formats::Opcode op, int size, formats::Semantic sem, std::initializer_list<Ref> srcs,
         uint8_t control = 0);
// Writes src into the components of `dst` (a view of a variable).
void assign(const Ref& dst, const Ref& src, ir::SourceLoc loc);
// Attribute assignment outside definitions (inside is an error).
void set_attribute(const VarPtr& attr, const Ref& src, ir::SourceLoc loc);
void set_attribute_values(const VarPtr& attr, const float* v, int n);
void push_attribute(const VarPtr& attr);
void pop_attribute(const VarPtr& attr, ir::SourceLoc loc);
// The value of a reference that is known now (outside definitions).
std::array<float, 4> value_of(const Ref& r, ir::SourceLoc loc);

// Matrices: `m` are matrix Vars (rows = 4).
VarPtr matrix_op(formats::Opcode op, formats::AttributeKind result_kind, const VarPtr& a, const VarPtr& b,
                 ir::SourceLoc loc);
VarPtr new_matrix_literal(const float* v, formats::AttributeKind kind);  // identity when v is null
void set_matrix_attribute(const VarPtr& attr, const VarPtr& src, ir::SourceLoc loc);
void set_matrix_values(const VarPtr& attr, const float* v, int n);  // n = 12 (affine) or 16
Ref matrix_times_column(const VarPtr& m, int rows, const Ref& v, int n, formats::Semantic sem);
Ref row_times_matrix(const Ref& v, int n, formats::Semantic sem, const VarPtr& m);
// Row `i` of a matrix var as a 4-component reference.
Ref matrix_row(const VarPtr& m, int i);

// Helpers the operators expand to.
Ref literal_ref(double v, int n);
inline bool is_literal(const Ref& r) { return r.var->kind == VarKind::Literal; }
// Component 0 of a literal reference, with its modifiers.
float literal_value(const Ref& r);
Ref divide(const Ref& a, const Ref& b, int n);   // a * RCP(b), per component
Ref pow_ref(const Ref& a, const Ref& b, int n);  // POW per component
Ref dot(const Ref& a, const Ref& b, int n);      // DP2 / DP3 / DP4 (MUL for n = 1)
// One scalar opcode (RCP RSQ SQRT EX2 LG2 SIN COS) applied per component.
Ref per_component(formats::Opcode op, const Ref& a, int n, formats::Semantic sem);
// The first n components of a, then constant `fill` up to 4 components.
Ref extend(const Ref& a, int n, float fill, formats::Semantic sem);
// NOISE of an n-component coordinate: 4 octaves.
Ref noise(const Ref& x, int n);
// A location seen in the statement being recorded (a library call, a
// swizzle, a copy): the latest is what current_loc() gives until the
// statement ends, and what its instructions get if it ends without one.
void note_loc(ir::SourceLoc loc);

TexPtr declare_texture(formats::TextureTarget target, uint8_t channels, const char* name, ir::SourceLoc loc);
Ref texture_lookup(const TexPtr& t, const Ref& coord, int coord_size, ir::SourceLoc loc);
void kill(const Ref& cond, ir::SourceLoc loc);

// ---- statements and control tokens --------------------------------------

// Ends a statement: instructions recorded since the previous one get `loc`.
void end_statement(ir::SourceLoc loc);
void mark_condition(std::source_location loc = std::source_location::current());
void control_token(int token_kind, const Ref* cond, ir::SourceLoc loc);
void for_body(std::source_location loc = std::source_location::current());

std::shared_ptr<ShaderDef> begin_shader(int level, ir::SourceLoc loc);
void end_shader(ir::SourceLoc loc);
// Drops an open definition (after a DefinitionError was caught).
void abandon_definition();

}  // namespace sh::detail
