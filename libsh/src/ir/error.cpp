#include "sh/error.h"

namespace sh {

std::string format_loc(ir::SourceLoc loc) {
  if (!loc.known()) return "<unknown location>";
  return std::string(loc.file) + ":" + std::to_string(loc.line);
}

DefinitionError::DefinitionError(ir::SourceLoc loc, const std::string& what)
    : std::runtime_error(format_loc(loc) + ": " + what), loc_(loc), detail_(what) {}

}  // namespace sh
