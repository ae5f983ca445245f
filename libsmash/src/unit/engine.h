// The interface between the pipeline and an execution engine: what runs a
// level program over the lanes of a batch (docs/engine.md).
//
// An engine is created per (module, level, precision, options) and owns
// its form of the program (the interpreter: a decoded program; a native
// engine: generated code). The pipeline asks it for one LevelWorker per
// thread and runs batches through the workers.
//
// Contract, for every engine:
//  - Input. A worker gets a Batch shaped for the level (LevelShape's
//    inputs/outputs; Batch::resize), the constant table (at least
//    LevelShape::constants registers: the module's, attributes updated),
//    the texture units (may be null only when !uses_textures) and,
//    optionally, a Stats to add counters to.
//  - Output. For every live lane that was not killed, every component of
//    every output register (0 where the program leaves one unwritten);
//    helper and killed lanes' outputs keep what the caller left there.
//    Batch::killed: 1 where a live lane executed KIL with a negative
//    component, else 0.
//  - Semantics: formats/SPEC.md 7 through formats/semantics (ops.h, modes.h:
//    no arithmetic of the engine's own), with this machine's rules as
//    shader_unit.h states them (lanes 4q..4q+3 a quad at fragment levels,
//    helper lanes, KIL demoting a lane, the initial zeros).
//  - Bit-exactness. Every engine produces the same bits as the
//    interpreter, in every precision mode, for every batch: outputs,
//    killed flags, and the arguments of every lane's texture lookups (which
//    lanes share one TextureUnits::sample call is the engine's choice, so
//    a TextureUnits must compute each lane from that lane's arguments).
//    Stats::lanes, lane_instructions, lanes_killed and texture_lookups are
//    per-lane sums and agree too; batches and instructions count the
//    engine's own dispatch units. Whether a run close to
//    UnitOptions::instruction_budget throws may differ (the budget counts
//    dispatched instructions); a loop that never ends throws in every
//    engine.
//  - Errors. LevelWorker::run throws std::invalid_argument for a batch or
//    constant table shaped for another program, and MachineError for a
//    lookup without texture units, a thread whose floating-point
//    environment is not SPEC 7.1's (flush-to-zero, denormals-are-zero, a
//    rounding mode other than nearest: formats::math::fp_environment_problem)
//    and an exceeded instruction budget. After an exception the batch's
//    outputs are unspecified; the worker stays usable.
//  - Threads. A LevelEngine is immutable once created: make_worker() and
//    shape() may be called from any thread at once. A LevelWorker holds
//    the working state of one run (a register file) and is used by one
//    thread at a time; workers of one engine run concurrently. The texture
//    units given to concurrent workers must allow concurrent sample calls.
//  - Ownership. The engine copies what it needs from the module, which may
//    go away once the engine exists; workers share what they need with
//    their engine and may outlive it. A run keeps no pointer to the batch,
//    the constants, the texture units or the stats once it returns.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "formats/module.h"
#include "smash/engine_kind.h"
#include "smash/precision.h"
#include "smash/shader_trace.h"
#include "smash/shader_unit.h"
#include "smash/texture_units.h"

namespace smash {

// What every engine knows of the level program it runs, the same for all.
struct LevelShape {
  std::string name;  // the program's name in error messages
  uint32_t level = 0;
  Precision precision = Precision::Accurate;
  UnitOptions options;
  uint32_t inputs = 0;    // input registers (parameters of the input layout)
  uint32_t outputs = 0;   // output registers
  size_t constants = 0;   // constant registers of the module
  bool uses_textures = false;
  bool reads_quads = false;  // some instruction reads its 2x2 quad (kQuadRead at a fragment level)
  // Each instruction's C++ line from the artifact's debug section (or
  // nullopt), so that a fault names the user's line (machine errors).
  std::vector<std::optional<SourceLine>> source;

  // The shape of level `level` of a validated module; throws
  // std::invalid_argument if the module has no such level.
  static LevelShape of(const formats::Module& m, uint32_t level, std::string name, Precision precision,
                       UnitOptions options);
};

// Level `level` of `m`; throws std::invalid_argument naming the program.
const formats::Level& find_level(const formats::Module& m, uint32_t level, const std::string& name);

class LevelWorker {
 public:
  virtual ~LevelWorker();
  LevelWorker(const LevelWorker&) = delete;
  LevelWorker& operator=(const LevelWorker&) = delete;

  // Runs every lane of `batch` (the contract above): checks what every
  // engine checks, then the engine's execute().
  void run(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures = nullptr,
           Stats* stats = nullptr);

  const LevelShape& shape() const { return *shape_; }

 protected:
  explicit LevelWorker(std::shared_ptr<const LevelShape> shape);
  // Called by run() with a batch and constants of the right shape, texture
  // units where the program needs them, in a conforming floating-point
  // environment.
  virtual void execute(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures,
                       Stats* stats) = 0;

 private:
  std::shared_ptr<const LevelShape> shape_;
};

class LevelEngine {
 public:
  virtual ~LevelEngine();
  LevelEngine(const LevelEngine&) = delete;
  LevelEngine& operator=(const LevelEngine&) = delete;

  const LevelShape& shape() const { return *shape_; }
  // Interpreter or Native: the engine this is (never Auto).
  virtual EngineKind kind() const = 0;
  // A worker for one thread.
  virtual std::unique_ptr<LevelWorker> make_worker() const = 0;

 protected:
  explicit LevelEngine(std::shared_ptr<const LevelShape> shape);
  const std::shared_ptr<const LevelShape>& shared_shape() const { return shape_; }

 private:
  std::shared_ptr<const LevelShape> shape_;
};

// The MachineError of a run that exceeded UnitOptions::instruction_budget
// at instruction `pc` (the same words from every engine), naming the
// instruction and, where the debug section has it, its C++ file and line.
[[noreturn]] void throw_budget_exceeded(const LevelShape& shape, const formats::Instruction& in, size_t pc);

// The engine of kind `kind` for level `level` of a validated module: Auto
// takes the native engine where the program has trusted native code (from
// `native_object` when not empty, else the per-user cache: smash/native.h)
// and the interpreter otherwise. Throws std::invalid_argument if the module
// has no such level, and EngineUnavailable for Native where the program has
// no trusted native code (saying why).
std::unique_ptr<LevelEngine> make_level_engine(EngineKind kind, const formats::Module& m, uint32_t level,
                                               std::string name, Precision precision, UnitOptions options = {},
                                               const std::string& native_object = {});

}  // namespace smash
