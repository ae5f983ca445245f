// What the interpreter works out about a level program before it runs it:
// the components each source really reads, the loops whose lanes may be
// regrouped, the writes that may ignore the execution mask, and the
// registers a run must clear. Each is a pure function of the instructions
// (and of whether the level runs in 2x2 quads), derived from the ISA table
// (formats::OpInfo) rather than from lists of opcodes, so another engine can
// reuse them and a test can check each on its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "formats/isa.h"

namespace smash::interpreter {

// A LOOP and its ENDLOOP (instruction indices).
struct LoopSpan {
  size_t begin = 0;
  size_t end = 0;
};

// The loops outside any IF or LOOP of a validated program, in order.
std::vector<LoopSpan> outermost_loops(std::span<const formats::Instruction> code);

// Bit c: the interpreter reads component c (after swizzle) of in.src[src],
// a register source.
uint8_t source_components_read(const formats::Instruction& in, int src);

// Whether `in` reads the neighbouring lanes of its 2x2 quad (kQuadRead at a
// fragment level; level 0 has no quads).
bool reads_quad(const formats::Instruction& in, bool fragment);

// Per instruction: its write may store every lane of a lane group, active
// or not (see the definition for when no lane can tell the difference).
std::vector<bool> unmasked_writes(std::span<const formats::Instruction> code, bool fragment);

// Per instruction: true at the LOOP and the ENDLOOP of a loop whose lanes
// may be moved between lane groups at its back edge.
std::vector<bool> compacting_loops(std::span<const formats::Instruction> code, bool fragment);

// Per instruction: true at a fragment-level lookup whose result no helper
// lane needs, so the lookup is made for the live lanes that were not
// killed only, and gives (0, 0, 0, 0) in the others (SPEC 7.4, "Helper
// lanes"). A helper or killed lane's outputs are never reported, so what
// it computes matters only where a quad-reading instruction (DDX, DDY, a
// lookup with implicit derivatives) reads it from a neighbour, or where it
// steers the lane's control flow or KIL, which decide what the lane
// computes next: the lookups whose written components none of those read,
// directly or through the instructions between, are the ones marked. Only
// lookups outside every loop are marked (a loop's lanes may be regrouped
// or run in groups; outside, a lane's mask is the whole story).
std::vector<bool> lookups_for_live_lanes(std::span<const formats::Instruction> code, bool fragment);

// One component of a temporary or output register.
struct RegisterComponent {
  formats::RegFile file = formats::RegFile::Temp;
  uint32_t index = 0;
  uint32_t component = 0;
};

// The temporary and output components a run must set to 0 before the
// program starts (SPEC 7.1's initial state, for the components where it can
// be seen): those read before the program writes them unconditionally, and
// the output components it may leave unwritten (every output component of
// a lane is reported).
std::vector<RegisterComponent> components_to_clear(std::span<const formats::Instruction> code, uint32_t outputs,
                                                   uint32_t temps);

}  // namespace smash::interpreter
