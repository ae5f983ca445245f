// Run-time errors of the SMASH machine.
#pragma once

#include <stdexcept>
#include <string>

namespace smash {

// A program misbehaved while running (a runaway loop exceeding its
// instruction budget, a lookup without texture units): a user error about
// the artifact, never a toolchain bug. The message names the program, the
// level, the instruction index and its mnemonic.
class MachineError : public std::runtime_error {
 public:
  explicit MachineError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace smash
