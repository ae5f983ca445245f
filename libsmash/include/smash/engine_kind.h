// The choice of execution engine a context runs its programs with
// (docs/engine.md, "Choosing the engine"). The engines themselves are
// internal (libsmash/src/unit/engine.h); hosts only choose.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "smash/machine_error.h"

namespace smash {

// Auto: the fastest engine available for the program (today always the
// interpreter). Interpreter: always the interpreter. Native: code generated
// per program; a draw fails with EngineUnavailable where the program has
// none (in this build: always).
enum class EngineKind : uint8_t { Auto, Interpreter, Native };

std::string_view engine_kind_name(EngineKind kind);  // "auto" "interpreter" "native"
std::optional<EngineKind> engine_kind_from_name(std::string_view name);

// The chosen engine cannot run a program: the choice is valid, the program
// lacks what that engine needs. A MachineError so that code which treats
// every failure to run a program alike keeps doing so.
class EngineUnavailable : public MachineError {
 public:
  explicit EngineUnavailable(const std::string& what) : MachineError(what) {}
};

}  // namespace smash
