// Target descriptions: what each level of a SMASH machine can do.
//
// A target is JSON (libsh/targets/default.json ships; shc build --target
// takes another). The compiler adapts to it: NOISE is built from a hash
// texture where a level lacks it, IF becomes a select where a level lacks
// branching, and code that does not fit is an error naming the shader.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sh {

struct LevelTarget {
  unsigned temps = 64;           // temporary registers
  unsigned constants = 256;      // constant registers (attributes + literals)
  unsigned instructions = 4096;  // program length
  unsigned texture_units = 16;
  unsigned inputs = 32;          // packet parameters in and out
  unsigned outputs = 32;
  bool noise = true;
  bool branching = true;
  bool derivatives = true;  // DDX/DDY (fragment levels only in any case)
  bool kill = true;
};

struct Target {
  std::string name = "smash-default";
  // Vertex levels have no 2x2 quads: no derivatives and no KIL.
  std::vector<LevelTarget> levels{LevelTarget{.derivatives = false, .kill = false}, LevelTarget{}};

  const LevelTarget& level(int l) const;  // throws DefinitionError for a level it lacks
  bool has_noise(int l) const { return level(l).noise; }
  bool has_branching(int l) const { return level(l).branching; }
};

// Parses a target description; errors name the JSON path at fault and
// `source_name`. See libsh/targets/README.md for the fields.
Target parse_target(std::string_view json_text, std::string_view source_name = "<target>");
Target load_target(const std::string& path);
// The shipped default (libsh/targets/default.json, compiled in).
const Target& default_target();

// The target shaders are being defined for (introspection at definition
// time, as the paper's turbulence does). Defaults to default_target().
const Target& current_target();
void set_current_target(const Target& t);

}  // namespace sh
