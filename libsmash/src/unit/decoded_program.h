// The interpreter's decoded form of one level program: what decode() works
// out from the formats::Instructions once, so that running a batch does no
// table lookups and no index checks (the module was validated by
// formats::read_smb). It is independent of the precision mode and of any
// register file: operands are register rows, which each worker
// (executor.h) turns into pointers into its own rows.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/module.h"

namespace smash::interpreter {

inline constexpr uint32_t kNoInstruction = UINT32_MAX;
inline constexpr uint32_t kNoRow = UINT32_MAX;

// A worker's register file: one row of kBatchWidth lanes per component of
// every input, output and temporary register, then of every constant the
// program reads (broadcast once per run), then scratch rows where source
// modifiers are applied for whole-chunk reads (four per source operand).
struct RegisterLayout {
  uint32_t inputs = 0, outputs = 0, temps = 0;
  uint32_t constants = 0;  // broadcast slots, not the module's constant count

  uint32_t input_row() const { return 0; }
  uint32_t output_row() const { return 4 * inputs; }
  uint32_t temp_row() const { return output_row() + 4 * outputs; }
  // Rows below this one hold per-lane state (moved when lanes are regrouped).
  uint32_t constant_row() const { return temp_row() + 4 * temps; }
  uint32_t scratch_row() const { return constant_row() + 4 * constants; }
  uint32_t rows() const { return scratch_row() + 4 * 3; }
};

struct DecodedSource {
  std::array<uint32_t, 4> row{};  // the register row of each component, after swizzle
  bool negate = false, abs = false;
  uint8_t reads = 0xF;  // bit c: component c is read (program_analysis.h)
};

struct DecodedInstruction {
  formats::Opcode op = formats::Opcode::Mov;
  uint8_t control = 0;
  uint8_t mask = 0xF;
  int8_t single = -1;  // the one component the write mask names, or -1
  bool plain = true;   // no source has a modifier
  // The lanes the execution mask excludes never read this write's
  // destination again, so it needs no blend (unmasked_writes).
  bool unmasked = false;
  // LOOP/ENDLOOP of a loop whose lanes may be regrouped (compacting_loops).
  bool compact = false;
  // Reads the neighbouring lanes of its quad (reads_quad): for a lookup,
  // its level of detail comes from the quad derivatives of the coordinate.
  bool reads_quad = false;
  // A lookup made for the live lanes not killed only (lookups_for_live_lanes).
  bool live_lanes_only = false;
  uint32_t dst_row = kNoRow;  // row of the destination's x; y, z, w follow
  std::array<DecodedSource, 3> src{};  // register sources, in order
  uint8_t source_count = 0;
  uint32_t tex_unit = 0;
  uint32_t jump = 0;        // IF: its ELSE/ENDIF; ELSE: ENDIF; ENDLOOP: LOOP + 1
  int32_t frame = -1;       // IF/ELSE/ENDIF/LOOP/ENDLOOP: own frame; BRK: its loop's frame
  int32_t loop_frame = -1;  // ELSE/ENDIF: innermost enclosing loop's frame, or -1; BRK: its loop's
  // BRK/ENDIF inside a loop that leave no lane active: where the mask can
  // next change (the enclosing IF's ELSE/ENDIF, when lanes remain in the
  // loop) or the loop's ENDLOOP (when none remain).
  uint32_t if_exit = kNoInstruction;
  uint32_t loop_end = kNoInstruction;
};

struct DecodedProgram {
  std::string name;  // for error messages
  uint32_t level = 0;
  bool fragment = false;  // runs in 2x2 quads
  RegisterLayout layout;
  std::vector<uint32_t> broadcast_constants;  // the constant register of each broadcast slot
  std::vector<uint32_t> rows_to_clear;        // set to 0 at the start of every chunk
  std::vector<DecodedInstruction> code;
  std::vector<formats::Instruction> source;  // for error messages
  uint32_t frame_depth = 0;                  // IF and LOOP frames open at once, at most
  bool uses_textures = false;
  bool compacts = false;  // some loop regroups its lanes
};

// Decodes level `level` of a validated module.
DecodedProgram decode(const formats::Module& m, const formats::Level& level, std::string name);

}  // namespace smash::interpreter
