// The native engine (docs/native.md, docs/engine.md): a LevelEngine whose
// workers call the run function of a trusted native object.
#pragma once

#include <memory>
#include <string>

#include "unit/engine.h"

namespace smash::native {

// The native engine for level `level` of `m`, from the object at
// `object_path` when one is given (the host vouches for it), else from the
// per-user cache. nullptr when there is none that may be used, with the
// reason in *why_not. `entry_suffix`: the entry point of an object holding
// several programs (EmitOptions::entry_suffix; tests).
std::unique_ptr<LevelEngine> make_native_engine(const formats::Module& m, uint32_t level, std::string name,
                                                Precision precision, UnitOptions options,
                                                const std::string& object_path, std::string* why_not,
                                                const std::string& entry_suffix = {});

}  // namespace smash::native
