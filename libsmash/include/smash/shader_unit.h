// The SMASH shader unit: runs one level's program over a batch of lanes.
//
// A ShaderUnit is the interpreter engine with one worker (the pipeline runs
// engines through libsmash/src/unit/engine.h; docs/engine.md). Registers are
// stored structure-of-arrays: for every register and component a contiguous
// array of kBatchWidth lanes, so one decoded instruction does the work of
// all lanes in a tight loop. The program is decoded once, when the unit is
// bound (register pointers, swizzles, modifiers, masks, control-flow
// targets and each instruction's handler resolved); running a batch does
// no table lookups and no index checks (the module was validated by
// formats::read_smb).
//
// Control flow runs in lock-step under an execution mask stack: IF/ELSE/
// ENDIF, LOOP/BRK/ENDLOOP. A lane takes an IF (leaves a LOOP at BRK) when
// the x component of the operand is not 0 (NaN counts as true). A body no
// lane enters is skipped; a LOOP ends when no lane is left in it.
//
// Fragment levels (level >= 1) run lanes in 2x2 quads: lanes 4q..4q+3 are
// quad q (0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right). DDX is
// right - left within each row of the quad, DDY bottom - top within each
// column. Helper lanes (live[l] == 0) execute like the others but never
// write outputs and are never reported killed. KIL demotes a lane: it goes
// on computing (so the derivatives of its quad stay defined) but its outputs
// are never written and killed[l] is set. A lookup outside loops whose
// result no neighbour's derivative and no control flow needs is made for
// the live lanes not killed only; the others get 0 (SPEC 7.4).
//
// Precision (smash/precision.h): Reference computes in double, Accurate and
// Fast in float with the machine's own transcendentals, Half in float with
// every register a binary16 value (inputs and constants rounded as they are
// loaded, results as they are stored).
//
// A ShaderUnit holds its register file: use one per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "formats/module.h"
#include "smash/machine_error.h"
#include "smash/precision.h"
#include "smash/texture_units.h"

namespace smash {

// Lanes per internal batch: 32 quads of 2x2 fragments. A Batch of any size
// runs as consecutive chunks of this many lanes (the last one partial).
inline constexpr uint32_t kBatchWidth = 128;

// The lanes of one run, structure-of-arrays. Register r component c of lane
// l is inputs[(r * 4 + c) * count + l] (likewise outputs). Inputs hold all
// four components of every input parameter (unpacked to f32; missing
// components as unpack_packet gives them, (0, 0, 0, 1)).
struct Batch {
  uint32_t count = 0;
  uint32_t input_regs = 0;
  uint32_t output_regs = 0;
  std::vector<float> inputs;
  // Every component of every output register of a live, surviving lane is
  // written (components the program leaves unwritten are 0); helper and
  // killed lanes keep the values the caller left there.
  std::vector<float> outputs;
  // Fragment levels: 1 for a covered fragment, 0 for a helper lane. Empty
  // means every lane is live. In fragment levels whose program uses quads
  // (DDX/DDY, lookups with implicit derivatives) count should be a multiple
  // of 4 so quads stay whole (a partial last quad sees zeros).
  std::vector<uint8_t> live;
  // Out: 1 where a live lane executed KIL with a negative component.
  std::vector<uint8_t> killed;

  Batch() = default;
  Batch(uint32_t lanes, uint32_t inputs_, uint32_t outputs_) { resize(lanes, inputs_, outputs_); }
  void resize(uint32_t lanes, uint32_t inputs_, uint32_t outputs_) {
    count = lanes;
    input_regs = inputs_;
    output_regs = outputs_;
    inputs.assign(size_t(inputs_) * 4 * lanes, 0.0f);
    outputs.assign(size_t(outputs_) * 4 * lanes, 0.0f);
    killed.assign(lanes, 0);
  }
  // As resize, but the values already there stay (only new space is
  // zeroed): for a caller that writes every input itself and reads only the
  // outputs of live, surviving lanes, which run() writes.
  void reshape(uint32_t lanes, uint32_t inputs_, uint32_t outputs_) {
    count = lanes;
    input_regs = inputs_;
    output_regs = outputs_;
    inputs.resize(size_t(inputs_) * 4 * lanes);
    outputs.resize(size_t(outputs_) * 4 * lanes);
    killed.resize(lanes);
  }
  float& in(uint32_t reg, uint32_t comp, uint32_t lane) {
    return inputs[(size_t(reg) * 4 + comp) * count + lane];
  }
  float& out(uint32_t reg, uint32_t comp, uint32_t lane) {
    return outputs[(size_t(reg) * 4 + comp) * count + lane];
  }
  float out(uint32_t reg, uint32_t comp, uint32_t lane) const {
    return outputs[(size_t(reg) * 4 + comp) * count + lane];
  }
};

// Counters, gathered only when run() is given a Stats (zero cost otherwise).
struct Stats {
  uint64_t batches = 0;           // internal chunks of kBatchWidth lanes
  uint64_t lanes = 0;             // lanes run
  uint64_t instructions = 0;      // instructions dispatched (lock-step, per chunk)
  uint64_t lane_instructions = 0; // sum over instructions of the lanes active
  uint64_t lanes_killed = 0;
  uint64_t texture_lookups = 0;   // lanes active at a lookup, summed
};

struct UnitOptions {
  // Instructions one lane may execute in one invocation; a batch exceeding it
  // stops with MachineError (a LOOP that never ends).
  uint64_t instruction_budget = uint64_t(1) << 20;
};

class ShaderUnit {
 public:
  // Binds level `level` of a validated module (formats::read_smb's result);
  // `name` names the program in error messages. Throws std::invalid_argument
  // if the module has no such level.
  ShaderUnit(const formats::Module& m, uint32_t level, std::string name, Precision precision,
             UnitOptions options = {});
  ~ShaderUnit();
  ShaderUnit(ShaderUnit&&) noexcept;
  ShaderUnit& operator=(ShaderUnit&&) noexcept;

  // Runs every lane of `batch`. `constants` is the constant table (the
  // module's, with attributes updated): at least as many registers as the
  // module's table. `textures` may be null when the program does no lookup.
  // Throws MachineError (budget exceeded, lookup without texture units, a
  // thread whose floating-point environment is not SPEC 7.1's:
  // formats::math::fp_environment_problem) and std::invalid_argument (batch
  // shaped for another program).
  void run(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures = nullptr,
           Stats* stats = nullptr);

  const std::string& name() const;
  uint32_t level() const;
  Precision precision() const;
  uint32_t input_count() const;   // input registers (parameters of the input layout)
  uint32_t output_count() const;  // output registers
  bool uses_textures() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace smash
