// The validation rules of .smb artifacts (internal). Each rule lives in one
// function here; smb_read.cpp calls them while it decodes, with a cursor
// placed at the bytes being checked, so each rejection names its offset.
#pragma once

#include <vector>

#include "byte_io.h"
#include "formats/module.h"

namespace formats::detail {

// What a program may reference, known before its code is read.
struct ProgramContext {
  bool host = false;       // the host program (else a shader level)
  uint32_t level = 0;
  uint32_t inputs = 0, outputs = 0, constants = 0, temps = 0;
  const std::vector<TextureBinding>* textures = nullptr;
  const std::vector<AttributeBinding>* attributes = nullptr;
};

// Checks one decoded instruction's fields; `at` is the offset of word 0.
void validate_instruction(const Instruction& ins, const ProgramContext& ctx, const ByteCursor& c,
                          size_t at);

// Structured control flow: IF/ELSE/ENDIF and LOOP/BRK/ENDLOOP nest properly.
class ControlFlowChecker {
 public:
  void step(const Instruction& ins, const ByteCursor& c, size_t at);
  void finish(const ByteCursor& c) const;

 private:
  struct Open {
    Opcode op;
    bool seen_else;
    size_t at;
  };
  std::vector<Open> stack_;
};

void validate_param(const ParamDecl& p, const ByteCursor& c, size_t at);
void validate_layout(const PacketLayout& layout, const ByteCursor& c, size_t at);
// Level 0 outputs end in the f32x4 position; level 1 inputs are the other
// level-0 outputs (same components) plus depth (1 component) and x,y (2);
// level 1 outputs start with the color and end in depth and x,y.
void validate_level_interface(const Level& vertex, const Level& fragment, const ByteCursor& c,
                              size_t at);
void validate_attribute(const AttributeBinding& a, uint32_t constants,
                        const std::vector<AttributeBinding>& earlier, const ByteCursor& c, size_t at);
void validate_texture(const TextureBinding& t, const Limits& limits,
                      const std::vector<TextureBinding>& earlier, const ByteCursor& c, size_t at);
void validate_debug(const DebugInfo& d, const Module& m, const ByteCursor& c, size_t at);

}  // namespace formats::detail
