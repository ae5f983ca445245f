// The text form of a Module (SPEC.md, "Text form").
//
// disassemble() prints the canonical text; assemble() parses it (and a few
// looser spellings) back. assemble(disassemble(m)) == m for every valid
// module, and disassemble(assemble(t)) == t for canonical text t.
#pragma once

#include <string>
#include <string_view>

#include "formats/error.h"
#include "formats/module.h"

namespace formats {

std::string disassemble(const Module& m);
// Throws FormatError naming source_name:line:column and the rule.
Module assemble(std::string_view text, std::string_view source_name = "<text>");

// One instruction in canonical text, without a newline ("MAD r0.xyz, i1, c2.x, -r3").
std::string format_instruction(const Instruction& ins);

}  // namespace formats
