// The state of one shader definition (internal to the front end).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sh/detail/record.h"
#include "sh/ir.h"

namespace sh::detail {

inline constexpr int kTokInstr = 0;
inline constexpr int kTokMark = 100;     // a condition's instructions follow
inline constexpr int kTokForBody = 101;  // the increment of SH_FOR ends

// One recorded call: an instruction or a control keyword.
struct Token {
  int kind = kTokInstr;
  formats::Opcode op = formats::Opcode::Mov;
  uint8_t control = 0;
  bool has_dst = true;
  Ref dst;  // the written view: dst.swz[0..count) are the written components
  std::array<Ref, 3> src;
  uint8_t src_count = 0;
  TexPtr tex;
  Ref cond;  // control keywords with a condition
  bool has_cond = false;
  ir::SourceLoc loc;
};

struct ShaderDef {
  uint64_t id = 0;
  int level = 0;
  std::string name;
  ir::SourceLoc loc;
  bool ended = false;
  std::vector<Token> tokens;
  size_t statement_start = 0;    // first token of the statement being recorded
  ir::SourceLoc pending_loc;     // a location noted within that statement
  ir::SourceLoc last_loc;        // the last statement's
  std::string deferred_error;    // found by an operator, raised at the statement's end
  std::vector<VarPtr> inputs, outputs;
  // After the definition ends:
  ir::Program program;
  std::vector<VarPtr> uniform_vars;  // program.uniforms[i].id indexes these
  std::vector<TexPtr> texture_vars;  // program.textures[i].id indexes these
};

// Parses the tokens of an ended definition into def.program.
void parse_definition(ShaderDef& def);

// Names the inputs and outputs that were given none (io_names.cpp); throws
// DefinitionError for two given the same name.
void name_interface(ShaderDef& def);
// Throws DefinitionError unless `name` may name a packet parameter.
void check_io_name(const char* name, ir::SourceLoc loc);

}  // namespace sh::detail
