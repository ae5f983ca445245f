// lower_for_target: adapts one level to what the target's level can do,
// and checks what cannot be adapted (derivatives, KIL, texture units).
#include <set>

#include "backend_detail.h"
#include "sh/backend.h"
#include "sh/error.h"

namespace sh::backend {

using namespace ir;
using formats::Opcode;

std::string describe(const Program& p) {
  std::string where = p.loc.known() ? " (defined at " + format_loc(p.loc) + ")" : "";
  std::string what = p.level == kHostLevel ? "host program of shader '" : "shader '";
  return what + (p.name.empty() ? std::string("<unnamed>") : p.name) + "'" + where;
}

std::string describe_value(const Program& p, ValueId v) {
  const Value& x = p.values[v];
  std::string n = x.name.empty() ? "%" + std::to_string(v) : x.name;
  std::string size = x.size == 1 ? "1 component" : std::to_string(x.size) + " components";
  if (x.kind == ValueKind::Input) n += " (input " + std::to_string(x.index) + ")";
  if (x.kind == ValueKind::Output) n += " (output " + std::to_string(x.index) + ")";
  return n + ", " + size + (x.loc.known() ? ", from " + format_loc(x.loc) : "");
}

uint8_t components_read(const Instr& in, int s) {
  return formats::op_info(in.op).source_reads(s, in.mask, in.control);
}

void check_target_features(const ModuleIR& m, const Program& p, const LevelTarget& t, const std::string& target_name) {
  std::string on = " on level " + std::to_string(p.level) + " of target '" + target_name + "'";
  for_each_instr(p.body, [&](const Instr& in) {
    SourceLoc loc = in.loc.known() ? in.loc : p.loc;
    const formats::OpInfo& info = formats::op_info(in.op);
    if (!info.has(formats::kLevel))
      throw DefinitionError(loc, describe(p) + ": " + std::string(info.mnemonic) +
                                     " is a host-program operation and cannot appear in a shader level");
    if (in.op == Opcode::Ddx || in.op == Opcode::Ddy) {
      if (p.level == 0)
        throw DefinitionError(loc, describe(p) + ": derivatives (" + std::string(info.mnemonic) +
                                       ") need the 2x2 fragment quads and are not available in the vertex level");
      if (!t.derivatives)
        throw DefinitionError(loc, describe(p) + ": derivatives (" + std::string(info.mnemonic) + ") are not available" +
                                       on + "; compute the derivative another way or use a target with \"derivatives\": true");
    }
    if (in.op == Opcode::Kil) {
      if (p.level == 0)
        throw DefinitionError(loc, describe(p) + ": discard (KIL) is only available in the fragment level");
      if (!t.kill)
        throw DefinitionError(loc, describe(p) + ": discard (KIL) is not available" + on +
                                       "; use a target with \"kill\": true");
    }
    if (in.op == Opcode::Noise && !t.noise)
      throw InternalError("NOISE left after noise lowering");
  });
  std::set<uint32_t> used;
  for_each_instr(p.body, [&](const Instr& in) {
    if (formats::op_info(in.op).has(formats::kTexture)) used.insert(p.textures.at(in.texture).id);
  });
  if (used.size() > t.texture_units) {
    std::string names;
    for (uint32_t id : used) names += (names.empty() ? "'" : ", '") + m.textures.at(id).name + "'";
    throw DefinitionError(p.loc, describe(p) + " uses " + std::to_string(used.size()) + " textures (" + names +
                                     "), but level " + std::to_string(p.level) + " of target '" + target_name +
                                     "' has " + std::to_string(t.texture_units) + " texture units" +
                                     (t.noise ? "" : " (noise without the NOISE opcode uses one for its hash table)"));
  }
}

}  // namespace sh::backend

namespace sh {

void lower_for_target(ir::ModuleIR& m, int level_index, const Target& t) {
  if (level_index < 0 || size_t(level_index) >= m.levels.size())
    throw InternalError("lower_for_target: no level " + std::to_string(level_index));
  ir::Program& p = m.levels[size_t(level_index)];
  const LevelTarget& lt = t.level(p.level);
  if (!lt.noise) backend::lower_noise(m, p);
  if (!lt.branching) backend::lower_branches(p, t.name);
  backend::check_target_features(m, p, lt, t.name);
}

}  // namespace sh
