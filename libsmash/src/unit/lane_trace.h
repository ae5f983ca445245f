// The interpreter's observer of one lane (smash/shader_trace.h): the
// tracing instantiation of the executor (executor.h, run_program<.., true>)
// calls step() after every instruction it dispatches; the untraced ones
// never see it. (Internal to libsmash.)
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "formats/module.h"
#include "smash/shader_trace.h"
#include "smash/shader_unit.h"
#include "smash/texture_units.h"

namespace smash::interpreter {

struct LaneObserver {
  uint32_t lane = 0;
  std::vector<TraceStep> steps;
  std::vector<TracedLoop> loops;
  std::vector<uint32_t> iterations;  // of the loops open now, in lock-step
  std::vector<size_t> open_loops;    // their entries in `loops`
  std::vector<std::array<double, 4>> outputs;  // set by trace_lane after the run
  bool killed = false;

  void step(const formats::Instruction& in, size_t pc, size_t next, bool active, bool active_after, bool killed_after,
            const std::array<double, 4>& values) {
    const formats::OpInfo& info = in.info();
    if (info.has(formats::kLoopOpen)) {
      iterations.push_back(0);
      open_loops.push_back(loops.size());
      loops.push_back({uint32_t(pc), 0, 0});
    }
    TraceStep& s = steps.emplace_back();
    s.pc = uint32_t(pc);
    s.active = active;
    s.active_after = active_after;
    s.killed_after = killed_after;
    s.iterations = iterations;
    s.values = values;
    if (info.has(formats::kLoopClose) && !open_loops.empty()) {
      TracedLoop& l = loops[open_loops.back()];
      l.endloop_pc = uint32_t(pc);
      if (active) ++l.iterations;
      if (next <= pc) {
        ++iterations.back();  // back to the top
      } else {
        iterations.pop_back();
        open_loops.pop_back();
      }
    }
  }
};

// Runs a batch of at most kBatchWidth lanes through the interpreter's
// tracing instantiation and returns what lane `lane` did.
class LaneTracer {
 public:
  virtual ~LaneTracer() = default;
  // Throws what LevelWorker::run throws, and std::invalid_argument for a
  // batch of more than kBatchWidth lanes or a lane outside it.
  virtual ProgramTrace trace(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures,
                             uint32_t lane) = 0;
};

// The tracer of level `level` of a validated module (the interpreter in
// `precision`, with `options`' budget). Throws std::invalid_argument if the
// module has no such level.
std::unique_ptr<LaneTracer> make_lane_tracer(const formats::Module& m, uint32_t level, std::string name,
                                             Precision precision, UnitOptions options);

}  // namespace smash::interpreter
