// The interpreter engine (interpreter.h): one decoded program shared by
// workers of the precision mode's Executor.
#include "unit/interpreter.h"

#include <memory>
#include <utility>

#include "formats/semantics/modes.h"
#include "unit/decoded_program.h"
#include "unit/executor.h"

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

}  // namespace

std::unique_ptr<LevelEngine> make_interpreter(const formats::Module& m, uint32_t level, std::string name,
                                              Precision precision, UnitOptions options) {
  auto shape = std::make_shared<const LevelShape>(LevelShape::of(m, level, name, precision, options));
  auto program = std::make_shared<const DecodedProgram>(decode(m, find_level(m, level, name), std::move(name)));
  return std::make_unique<InterpreterEngine>(std::move(shape), std::move(program));
}

}  // namespace smash::interpreter
