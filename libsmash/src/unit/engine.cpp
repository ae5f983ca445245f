// What every engine shares (engine.h): the level's shape, the checks of a
// run, and the choice of engine.
#include "unit/engine.h"

#include <stdexcept>
#include <utility>

#include "formats/semantics/fp_env.h"
#include "smash/machine_error.h"
#include "formats/text.h"
#include "native/native_engine.h"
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
  s.source = source_lines(m, level);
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

void throw_budget_exceeded(const LevelShape& shape, const formats::Instruction& in, size_t pc) {
  throw MachineError("program '" + shape.name + "' level " + std::to_string(shape.level) +
                     ": instruction budget exceeded at instruction #" + std::to_string(pc) + " (" +
                     std::string(in.info().mnemonic) + ": " + formats::format_instruction(in) + ")" +
                     from_source(pc < shape.source.size() ? shape.source[pc] : std::nullopt) +
                     ": a lane ran more than " + std::to_string(shape.options.instruction_budget) +
                     " instructions; a LOOP probably never ends (raise "
                     "UnitOptions::instruction_budget if it is meant to run longer)");
}

std::unique_ptr<LevelEngine> make_level_engine(EngineKind kind, const formats::Module& m, uint32_t level,
                                               std::string name, Precision precision, UnitOptions options,
                                               const std::string& native_object) {
  if (kind != EngineKind::Interpreter) {
    std::string why_not;
    if (std::unique_ptr<LevelEngine> e =
            native::make_native_engine(m, level, name, precision, options, native_object, &why_not))
      return e;
    // A host that asked for Native wants to know it did not get it; Auto
    // takes the interpreter, which runs every program.
    if (kind == EngineKind::Native)
      throw EngineUnavailable("no trusted native code for program '" + name + "' level " + std::to_string(level) +
                              ": " + why_not + "; build it with `shc native ARTIFACT.smb` (or shc build), or "
                              "choose the engine '" + std::string(engine_kind_name(EngineKind::Auto)) + "' or '" +
                              std::string(engine_kind_name(EngineKind::Interpreter)) + "'");
  }
  return interpreter::make_interpreter(m, level, std::move(name), precision, options);
}

}  // namespace smash
