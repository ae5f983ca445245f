// The native engine's code generator: C++ for every level program of a
// module, in gangs of kGang lanes, built from formats/native/gang.h and
// formats/semantics (docs/native.md).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "formats/module.h"

namespace smash::native {

// Written into every object and into its cache key: a change to what the
// emitter writes (or to gang.h) must change it, so that no object made by
// an older emitter is ever taken for a new one's.
inline constexpr std::string_view kEmitterVersion = "smash-native-emitter 8";
// Lanes per gang: 16 quads, 8 AVX registers of floats per register
// component. Chosen by measurement (bench_peers, 512x512, one thread, in
// one run each): against the interpreter, gangs of 8 made the Phong sphere
// 1.8x slower (a texture lookup per 8 lanes costs the sampler's setup each
// time) and Julia 1.2x faster; 32 and 64 made all three scenes faster, 64
// the most on marble (docs/native.md, "Speed").
inline constexpr uint32_t kGang = 64;
// A loop whose lanes are independent (emit.cpp, emit_lane_loop) runs by
// sub-gangs of kLoopLanes lanes, each to its own end, one pass over the
// sub-gang's lanes per iteration in groups of kLoopGroup lanes (one AVX
// register of floats), skipping the groups with no lane left in the loop.
// Chosen by measurement on Julia's level function (docs/native.md,
// "Loops"): sub-gangs of 8, 16 and 32 lanes without groups took 24.2,
// 17.3 and 14.3 to 17.1 ms, the whole gang in groups of 8 12.1 to 12.3 ms
// and sub-gangs of 32 in groups of 8 13.0 ms. kLoopGroup divides
// kLoopLanes, which divides kGang.
inline constexpr uint32_t kLoopLanes = 64;
inline constexpr uint32_t kLoopGroup = 8;

// What emit_program writes besides the code.
struct EmitOptions {
  // Bit k: the run functions of formats::modes::Mode k (the others are
  // null in the object). Objects for the runtime have all four.
  uint32_t modes = 0xF;
  // Bit l: level l's run functions (the others are left out of the
  // object). Objects for the runtime have every level; a test compiles
  // only the level it runs.
  uint32_t levels = ~0u;
  // Appended to the entry point's name: a test's object holds many
  // programs, one entry each (the runtime's objects have one, unsuffixed).
  std::string entry_suffix;
  // Bit k: mode k's run functions are defined in another translation unit
  // of the same object (emit_instantiations) and only declared in this one,
  // so that an object's modes compile in parallel (shc native, where cores
  // would otherwise idle). Only modes also in `modes` are meant.
  uint32_t modes_elsewhere = 0;
};

// The C++ translation unit of the native object for `m` (a validated
// module): one run function per level and precision mode and the entry
// point SMASH_NATIVE_ENTRY. `program_sha256` (program_sha256(m)) and `isa`
// are recorded in the object; `name` appears in comments only.
std::string emit_source(const formats::Module& m, std::string_view program_sha256, std::string_view isa,
                        std::string_view name);
// The parts of one: the includes (once per translation unit), then each
// program (in a namespace of its own, with the entry named
// SMASH_NATIVE_ENTRY + options.entry_suffix).
std::string emit_prologue();
std::string emit_program(const formats::Module& m, std::string_view program_sha256, std::string_view isa,
                         std::string_view name, const EmitOptions& options = {});
// Another translation unit of an object whose emit_program unit has
// `modes_elsewhere`: the run functions of the modes in `modes` (the levels
// in options.levels, in options.entry_suffix's namespace), without the
// table or the entry point.
std::string emit_instantiations(const formats::Module& m, std::string_view name, uint32_t modes,
                                const EmitOptions& options = {});
// An object's source in `parts` translation units (1 to 4), each with the
// run functions of some of the modes; the first holds the table and the
// entry point. Compiled and linked together they are the object of
// emit_source, in as many compilers as parts.
std::vector<std::string> emit_sources(const formats::Module& m, std::string_view program_sha256, std::string_view isa,
                                      std::string_view name, uint32_t parts);

}  // namespace smash::native
