// Small queries over ir::Program for the language tests.
#pragma once

#include <sh/ir.h>

#include <functional>
#include <string>

namespace shtest {

inline int count_op(const sh::ir::Block& b, formats::Opcode op) {
  int n = 0;
  sh::ir::for_each_instr(b, [&](const sh::ir::Instr& in) { n += in.op == op; });
  return n;
}
inline int count_op(const sh::ir::Program& p, formats::Opcode op) { return count_op(p.body, op); }

inline int count_stmt(const sh::ir::Block& b, sh::ir::StmtKind k) {
  int n = 0;
  for (const auto& s : b) {
    n += s.kind == k;
    n += count_stmt(s.body, k) + count_stmt(s.else_body, k);
  }
  return n;
}

// The message of the DefinitionError `f` throws, or "" if it throws none.
inline std::string definition_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const sh::DefinitionError& e) {
    sh::shAbandonShader();
    return e.what();
  }
  return "";
}

}  // namespace shtest
