// The interpreter: the execution engine (engine.h) that runs a level's
// decoded program (decoded_program.h) in lock-step over chunks of
// kBatchWidth lanes, one handler per instruction (handler_table.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "unit/engine.h"

namespace smash::interpreter {

// Decodes level `level` of a validated module once; its workers share the
// decoded program. Throws std::invalid_argument if there is no such level.
std::unique_ptr<LevelEngine> make_interpreter(const formats::Module& m, uint32_t level, std::string name,
                                              Precision precision, UnitOptions options);

}  // namespace smash::interpreter
