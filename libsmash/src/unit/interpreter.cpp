// The interpreter engine (interpreter.h): one decoded program shared by
// workers of the precision mode's Executor.
#include "unit/interpreter.h"

#include <memory>
#include <utility>

#include "formats/semantics/modes.h"
#include "unit/decoded_program.h"
#include "unit/executor.h"
#include "unit/lane_trace.h"

namespace smash::interpreter {

namespace {

static_assert(uint8_t(Precision::Reference) == uint8_t(formats::modes::Mode::Reference) &&
              uint8_t(Precision::Accurate) == uint8_t(formats::modes::Mode::Accurate) &&
              uint8_t(Precision::Fast) == uint8_t(formats::modes::Mode::Fast) &&
              uint8_t(Precision::Half) == uint8_t(formats::modes::Mode::Half));

class InterpreterEngine final : public LevelEngine {
 public:
  InterpreterEngine(std::shared_ptr<const LevelShape> shape, std::shared_ptr<const DecodedProgram> program)
      : LevelEngine(std::move(shape)), program_(std::move(program)) {}

  EngineKind kind() const override { return EngineKind::Interpreter; }

  std::unique_ptr<LevelWorker> make_worker() const override {
    const auto mode = formats::modes::Mode(static_cast<uint8_t>(shape().precision));
    return formats::modes::with_mode(mode, [&](auto policy) -> std::unique_ptr<LevelWorker> {
      return std::make_unique<Executor<decltype(policy)>>(shared_shape(), program_);
    });
  }

 private:
  std::shared_ptr<const DecodedProgram> program_;
};

// The tracer: a worker of the mode's Executor, run through its tracing
// instantiation.
template <class P> class ExecutorTracer final : public LaneTracer {
 public:
  ExecutorTracer(std::shared_ptr<const LevelShape> shape, std::shared_ptr<const DecodedProgram> program,
                 const formats::Level& level)
      : executor_(std::move(shape), std::move(program)), inputs_(level.inputs), outputs_(level.outputs) {}

  ProgramTrace trace(Batch& b, std::span<const formats::Vec4> constants, TextureUnits* textures,
                     uint32_t lane) override {
    if (b.count > kBatchWidth || lane >= b.count)
      throw std::invalid_argument("trace: lane " + std::to_string(lane) + " of a batch of " + std::to_string(b.count) +
                                  " lanes (at most " + std::to_string(kBatchWidth) + ")");
    ProgramTrace t;
    t.level = executor_.shape().level;
    t.precision = executor_.shape().precision;
    // The inputs as the program reads them (the precision mode's load).
    for (uint32_t r = 0; r < b.input_regs; ++r) {
      TracedValue& v = t.inputs.emplace_back();
      v.name = inputs_.params[r].name;
      v.semantic = inputs_.params[r].semantic;
      v.components = inputs_.params[r].components;
      for (uint32_t c = 0; c < 4; ++c) v.value[c] = double(P::load(static_cast<typename P::T>(b.in(r, c, lane))));
    }
    LaneObserver observer;
    observer.lane = lane;
    executor_.trace_lane(b, constants, textures, observer);
    for (uint32_t r = 0; r < b.output_regs; ++r) {
      TracedValue& v = t.outputs.emplace_back();
      v.name = outputs_.params[r].name;
      v.semantic = outputs_.params[r].semantic;
      v.components = outputs_.params[r].components;
      v.value = observer.outputs[r];
    }
    t.steps = std::move(observer.steps);
    t.loops = std::move(observer.loops);
    t.killed = observer.killed;
    return t;
  }

 private:
  Executor<P> executor_;
  formats::PacketLayout inputs_, outputs_;
};

}  // namespace

std::unique_ptr<LaneTracer> make_lane_tracer(const formats::Module& m, uint32_t level, std::string name,
                                             Precision precision, UnitOptions options) {
  auto shape = std::make_shared<const LevelShape>(LevelShape::of(m, level, name, precision, options));
  const formats::Level& l = find_level(m, level, name);
  auto program = std::make_shared<const DecodedProgram>(decode(m, l, std::move(name)));
  const auto mode = formats::modes::Mode(static_cast<uint8_t>(precision));
  return formats::modes::with_mode(mode, [&](auto policy) -> std::unique_ptr<LaneTracer> {
    return std::make_unique<ExecutorTracer<decltype(policy)>>(shape, program, l);
  });
}

std::unique_ptr<LevelEngine> make_interpreter(const formats::Module& m, uint32_t level, std::string name,
                                              Precision precision, UnitOptions options) {
  auto shape = std::make_shared<const LevelShape>(LevelShape::of(m, level, name, precision, options));
  auto program = std::make_shared<const DecodedProgram>(decode(m, find_level(m, level, name), std::move(name)));
  return std::make_unique<InterpreterEngine>(std::move(shape), std::move(program));
}

}  // namespace smash::interpreter
