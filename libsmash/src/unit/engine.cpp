// What every engine shares (engine.h): the level's shape, the checks of a
// run, and the choice of engine.
#include "unit/engine.h"

#include <stdexcept>
#include <utility>

#include "formats/semantics/fp_env.h"
#include "smash/machine_error.h"
#include "unit/interpreter.h"

namespace smash {

std::string_view engine_kind_name(EngineKind kind) {
  switch (kind) {
    case EngineKind::Auto: return "auto";
    case EngineKind::Interpreter: return "interpreter";
    case EngineKind::Native: return "native";
  }
  return "?";
}

std::optional<EngineKind> engine_kind_from_name(std::string_view name) {
  for (EngineKind k : {EngineKind::Auto, EngineKind::Interpreter, EngineKind::Native})
    if (engine_kind_name(k) == name) return k;
  return std::nullopt;
}

const formats::Level& find_level(const formats::Module& m, uint32_t level, const std::string& name) {
  for (const formats::Level& l : m.levels)
    if (l.level == level) return l;
  throw std::invalid_argument("program '" + name + "' has no level " + std::to_string(level));
}

LevelShape LevelShape::of(const formats::Module& m, uint32_t level, std::string name, Precision precision,
                          UnitOptions options) {
  const formats::Level& l = find_level(m, level, name);
  LevelShape s;
  s.name = std::move(name);
  s.level = level;
  s.precision = precision;
  s.options = options;
  s.inputs = uint32_t(l.inputs.params.size());
  s.outputs = uint32_t(l.outputs.params.size());
  s.constants = m.constants.size();
  for (const formats::Instruction& in : l.program.code) {
    s.uses_textures = s.uses_textures || in.info().has(formats::kTexture);
    s.reads_quads = s.reads_quads || (level >= 1 && in.info().has(formats::kQuadRead));
  }
  return s;
}

LevelWorker::LevelWorker(std::shared_ptr<const LevelShape> shape) : shape_(std::move(shape)) {}
LevelWorker::~LevelWorker() = default;

void LevelWorker::run(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures,
                      Stats* stats) {
  const LevelShape& s = *shape_;
  const std::string program = "program '" + s.name + "' level " + std::to_string(s.level);
  if (batch.input_regs != s.inputs || batch.output_regs != s.outputs ||
      batch.inputs.size() != size_t(s.inputs) * 4 * batch.count ||
      batch.outputs.size() != size_t(s.outputs) * 4 * batch.count ||
      (!batch.live.empty() && batch.live.size() != batch.count))
    throw std::invalid_argument(program + " takes " + std::to_string(s.inputs) + " input and " +
                                std::to_string(s.outputs) +
                                " output registers; the batch is shaped for another program "
                                "(use Batch::resize)");
  if (constants.size() < s.constants)
    throw std::invalid_argument("program '" + s.name + "' reads " + std::to_string(s.constants) +
                                " constant registers, but " + std::to_string(constants.size()) + " were given");
  if (s.uses_textures && !textures)
    throw MachineError(program + " does texture lookups, but no texture units were given to run it");
  // Checked per run, not per lane: the host application may change the
  // thread's environment between draws, and reading it is cheap.
  if (const std::string problem = formats::math::fp_environment_problem(); !problem.empty())
    throw MachineError(program + " cannot run: " + problem);
  execute(batch, constants, textures, stats);
}

LevelEngine::LevelEngine(std::shared_ptr<const LevelShape> shape) : shape_(std::move(shape)) {}
LevelEngine::~LevelEngine() = default;

std::unique_ptr<LevelEngine> make_level_engine(EngineKind kind, const formats::Module& m, uint32_t level,
                                               std::string name, Precision precision, UnitOptions options) {
  // Native code is loaded only from the trusted per-user cache or a path the
  // host names (docs/engine.md); this build has no native engine, so no such
  // code can exist and the failure names the way out rather than falling
  // back: a host that asked for Native wants to know it did not get it.
  if (kind == EngineKind::Native)
    throw EngineUnavailable("no trusted native code for program '" + name + "' level " + std::to_string(level) +
                            ": this build of libsmash has no native engine, so no native code can be loaded "
                            "(issue 17); choose the engine '" + std::string(engine_kind_name(EngineKind::Auto)) +
                            "' or '" + std::string(engine_kind_name(EngineKind::Interpreter)) +
                            "', or build the program's native code with shc build once it can make it");
  return interpreter::make_interpreter(m, level, std::move(name), precision, options);
}

}  // namespace smash
