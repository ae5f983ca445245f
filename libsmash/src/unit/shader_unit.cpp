// The SMASH shader unit (see smash/shader_unit.h): the interpreter engine
// (unit/interpreter.h) with one worker.
#include "smash/shader_unit.h"

#include <utility>

#include "unit/engine.h"
#include "unit/interpreter.h"

namespace smash {

class ShaderUnit::Impl {
 public:
  std::unique_ptr<LevelEngine> engine;
  std::unique_ptr<LevelWorker> worker;
};

ShaderUnit::ShaderUnit(const formats::Module& m, uint32_t level, std::string name, Precision precision,
                       UnitOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->engine = interpreter::make_interpreter(m, level, std::move(name), precision, options);
  impl_->worker = impl_->engine->make_worker();
}

ShaderUnit::~ShaderUnit() = default;
ShaderUnit::ShaderUnit(ShaderUnit&&) noexcept = default;
ShaderUnit& ShaderUnit::operator=(ShaderUnit&&) noexcept = default;

void ShaderUnit::run(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures,
                     Stats* stats) {
  impl_->worker->run(batch, constants, textures, stats);
}

const std::string& ShaderUnit::name() const { return impl_->engine->shape().name; }
uint32_t ShaderUnit::level() const { return impl_->engine->shape().level; }
Precision ShaderUnit::precision() const { return impl_->engine->shape().precision; }
uint32_t ShaderUnit::input_count() const { return impl_->engine->shape().inputs; }
uint32_t ShaderUnit::output_count() const { return impl_->engine->shape().outputs; }
bool ShaderUnit::uses_textures() const { return impl_->engine->shape().uses_textures; }

}  // namespace smash
