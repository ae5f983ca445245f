// Errors of the language and its compiler.
//
// DefinitionError is the user's mistake (a bad shader definition, an
// attribute assigned inside a definition, a register overflow); its message
// names the user's file and line. InternalError is a bug of libsh.
#pragma once

#include <stdexcept>
#include <string>

#include "sh/ir.h"

namespace sh {

class DefinitionError : public std::runtime_error {
 public:
  DefinitionError(ir::SourceLoc loc, const std::string& what);
  const ir::SourceLoc& where() const { return loc_; }
  const std::string& detail() const { return detail_; }

 private:
  ir::SourceLoc loc_;
  std::string detail_;
};

class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error("libsh internal error: " + what) {}
};

// "file.cpp:12" or "<unknown location>".
std::string format_loc(ir::SourceLoc loc);

}  // namespace sh
