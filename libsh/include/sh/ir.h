// The compiler's intermediate representation: virtual registers over
// structured control flow.
//
// A shader definition ends as one ir::Program per level. Instructions use
// the SMASH opcodes (formats/isa.def) on virtual registers (Values), so
// lowering to the machine is register allocation plus encoding; the passes
// in passes.h each take a Program and rewrite it in place.
//
// Conventions every pass relies on:
//  - A Value of kind Temp may be assigned any number of times (named
//    registers such as `ShRegParam1f i` are), but temporaries the language
//    creates for expression results are assigned exactly once.
//  - Inputs are defined on entry; they may also be assigned (the Julia
//    listing updates its input u), which the backend legalizes.
//  - Outputs behave like variables in the IR: they may be read after being
//    written. Their values at the end of the program are what the level
//    emits, so every output is live on exit.
//  - Constants (literals) and Uniforms (attribute registers) are read-only.
//  - DDX/DDY (and texture lookups with implicit derivatives) read the
//    registers of the neighbouring lanes of a 2x2 quad, inactive ones too,
//    so reasoning about one lane at a time is not enough for their
//    operands (passes leave them alone).
//  - Matrix opcodes of the host program (MMUL TRN INV ADJ DET) name a whole
//    matrix by its row-0 Uniform and read or write all four rows.
//  - Operand swizzles have four entries, one per destination component;
//    only entries for components in the destination's write mask matter
//    (scalar opcodes and the dot products read their own fixed components,
//    see isa.def).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/isa.h"
#include "formats/module.h"
#include "formats/packet.h"

namespace sh::ir {

// Where a node was created in the user's C++ source. `file` points at
// storage with static lifetime (std::source_location::file_name()).
struct SourceLoc {
  const char* file = "";
  uint32_t line = 0;
  uint32_t column = 0;  // 1-based where the compiler gives one, else 0; messages show file:line
  bool known() const { return line != 0; }
};

enum class ValueKind : uint8_t {
  Temp,      // a virtual register
  Input,     // packet input number `index`
  Output,    // packet output number `index`
  Constant,  // a literal: Program::literals[index]
  Uniform,   // one register of an attribute: Program::uniforms[index]
};

using ValueId = uint32_t;

struct Value {
  ValueKind kind = ValueKind::Temp;
  uint8_t size = 4;   // components, 1..4
  uint32_t index = 0; // meaning depends on kind (see ValueKind)
  std::string name;   // the user's name where there is one ("lvv"), else empty
  SourceLoc loc;
};

struct Operand {
  ValueId value = 0;
  std::array<uint8_t, 4> swizzle{0, 1, 2, 3};
  bool negate = false;
  bool abs = false;
  bool operator==(const Operand&) const = default;
};

struct Instr {
  formats::Opcode op = formats::Opcode::Mov;
  uint8_t control = 0;  // texture target (TEX*) or noise dimension (NOISE)
  ValueId dst = 0;      // unused for KIL and BRK
  uint8_t mask = 0xF;   // bit k: destination component k is written
  std::array<Operand, 3> src{};
  uint8_t src_count = 0;
  uint32_t texture = 0;  // TEX*: index into Program::textures
  SourceLoc loc;

  bool has_dst() const { return formats::op_info(op).has_dst(); }
};

enum class StmtKind : uint8_t {
  Instr,  // `instr`
  If,     // if cond.x != 0 then `body` else `else_body`
  Loop,   // repeat `body` until a BRK (an Instr) inside it fires
};

struct Stmt {
  StmtKind kind = StmtKind::Instr;
  Instr instr;                  // Instr
  Operand cond;                 // If
  std::vector<Stmt> body;       // If (then), Loop
  std::vector<Stmt> else_body;  // If
  SourceLoc loc;
};
using Block = std::vector<Stmt>;

// One register of an attribute: `id` indexes ModuleIR::attributes, `row`
// the register within a matrix (0 for tuples).
struct Uniform {
  uint32_t id = 0;
  uint8_t row = 0;
  bool operator==(const Uniform&) const = default;
};

// `id` indexes ModuleIR::textures.
struct TextureUse {
  uint32_t id = 0;
  bool operator==(const TextureUse&) const = default;
};

inline constexpr int kHostLevel = -1;

struct Program {
  int level = 0;         // 0 vertex, 1 fragment, kHostLevel for the host program
  std::string name;      // the shader's name, for messages ("phong1")
  SourceLoc loc;         // where the definition began
  std::vector<Value> values;
  std::vector<formats::Vec4> literals;
  std::vector<Uniform> uniforms;
  std::vector<TextureUse> textures;
  // Packet order; each a Value of kind Input / Output. `*_decls` give the
  // packing of each, in the same order.
  std::vector<ValueId> inputs;
  std::vector<ValueId> outputs;
  std::vector<formats::ParamDecl> input_decls;
  std::vector<formats::ParamDecl> output_decls;
  Block body;

  ValueId add_value(ValueKind kind, uint8_t size, uint32_t index = 0, std::string value_name = {},
                    SourceLoc where = {});
  ValueId add_temp(uint8_t size, std::string value_name = {}, SourceLoc where = {}) {
    return add_value(ValueKind::Temp, size, 0, std::move(value_name), where);
  }
  // A Constant value for `v` (literals are deduplicated).
  ValueId add_literal(const formats::Vec4& v, uint8_t size);
  // A Uniform value for one attribute register (deduplicated).
  ValueId add_uniform(Uniform u, uint8_t size);
  uint32_t add_texture(TextureUse t);  // index into textures (deduplicated)
};

// Attributes and textures of a module, shared by its levels and its host
// program. A hidden attribute is computed by the host program.
struct AttributeInfo {
  std::string name;
  formats::AttributeKind kind = formats::AttributeKind::Tuple;
  formats::Semantic semantic = formats::Semantic::Param;
  uint8_t components = 4;              // tuples 1..4; matrices 4
  std::array<float, 16> value{};       // default value, row-major (tuples use 0..3)
  bool hidden = false;
  SourceLoc loc;
};

struct TextureInfo {
  std::string name;
  formats::TextureTarget target = formats::TextureTarget::Tex2D;
  uint8_t channels = 4;
  // Texels the compiler itself generated (the noise hash table when a
  // target lacks NOISE): width x height x depth x channels floats; empty for
  // user textures, which the runtime binds by name.
  std::vector<float> generated;
  uint32_t width = 0, height = 1, depth = 1;
  SourceLoc loc;
};

struct ModuleIR {
  std::string name;
  std::vector<AttributeInfo> attributes;
  std::vector<TextureInfo> textures;
  // Recomputes hidden attributes. Its instructions read and write Uniform
  // values only (row 0 of a matrix names the whole matrix for MMUL, TRN,
  // INV, ADJ and DET), in dependency order.
  Program host;
  std::vector<Program> levels;  // 0 then 1
};

// Walks every instruction of a block, recursing into If and Loop bodies.
template <class F>
void for_each_instr(Block& b, F&& f) {
  for (Stmt& s : b) {
    if (s.kind == StmtKind::Instr) f(s.instr);
    else { for_each_instr(s.body, f); for_each_instr(s.else_body, f); }
  }
}
template <class F>
void for_each_instr(const Block& b, F&& f) {
  for (const Stmt& s : b) {
    if (s.kind == StmtKind::Instr) f(s.instr);
    else { for_each_instr(s.body, f); for_each_instr(s.else_body, f); }
  }
}

// Text form for tests and `shc` dumps: one instruction per line, values by
// name or %N, e.g. "  ADD %3.xyz, lvv, -%2.xxxx".
std::string print(const Program& p);
// Counts instructions, recursing into bodies (If and Loop count as one each).
size_t instruction_count(const Block& b);

}  // namespace sh::ir
