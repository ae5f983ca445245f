// Target descriptions: parsing (strict: unknown fields and wrong types are
// errors naming the JSON path), the compiled-in default, the current target.
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "formats/error.h"
#include "formats/file_io.h"
#include "sh/error.h"
#include "sh/target.h"

namespace sh::detail {
extern const char kDefaultTargetJson[];
}

namespace sh {
namespace {

using nlohmann::json;

[[noreturn]] void fail(std::string_view source, const std::string& path, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + (path.empty() ? "" : path + ": ") + what +
                           " (see libsh/targets/README.md for the fields of a target description)");
}

std::string type_word(const json& v) {
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
  if (v.is_number()) return "a number with a fraction";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

unsigned get_unsigned(const json& v, std::string_view source, const std::string& path, unsigned lo, unsigned hi) {
  if (!(v.is_number_unsigned() || v.is_number_integer()))
    fail(source, path,
         "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + type_word(v) +
             " (" + v.dump() + "); write it as a plain JSON number");
  long long x = v.get<long long>();
  if (x < static_cast<long long>(lo) || x > static_cast<long long>(hi))
    fail(source, path,
         std::to_string(x) + " is out of range; it must be from " + std::to_string(lo) + " to " + std::to_string(hi));
  return static_cast<unsigned>(x);
}

bool get_bool(const json& v, std::string_view source, const std::string& path) {
  if (!v.is_boolean())
    fail(source, path, "expected true or false, got " + type_word(v) + " (" + v.dump() + ")");
  return v.get<bool>();
}

LevelTarget parse_level(const json& j, std::string_view source, const std::string& path, size_t index) {
  if (!j.is_object()) fail(source, path, "expected an object with the level's limits, got " + type_word(j));
  LevelTarget t;
  if (index == 0) t.derivatives = t.kill = false;  // the vertex level has neither
  struct UField {
    const char* name;
    unsigned LevelTarget::*field;
    unsigned lo, hi;
  };
  // Upper bounds: the format's own limits (formats/limits.h, packets of 255 words).
  static const UField kUnsigned[] = {
      {"temps", &LevelTarget::temps, 0, 4096},
      {"constants", &LevelTarget::constants, 0, 16384},
      {"instructions", &LevelTarget::instructions, 1, 65536},
      {"texture_units", &LevelTarget::texture_units, 0, 32},
      {"inputs", &LevelTarget::inputs, 1, 255},
      {"outputs", &LevelTarget::outputs, 1, 255},
  };
  struct BField {
    const char* name;
    bool LevelTarget::*field;
  };
  static const BField kBool[] = {
      {"noise", &LevelTarget::noise},
      {"branching", &LevelTarget::branching},
      {"derivatives", &LevelTarget::derivatives},
      {"kill", &LevelTarget::kill},
  };
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = path + "." + it.key();
    bool known = false;
    for (const UField& f : kUnsigned)
      if (it.key() == f.name) {
        t.*f.field = get_unsigned(it.value(), source, p, f.lo, f.hi);
        known = true;
      }
    for (const BField& f : kBool)
      if (it.key() == f.name) {
        t.*f.field = get_bool(it.value(), source, p);
        known = true;
      }
    if (!known)
      fail(source, p,
           "unknown field '" + it.key() +
               "'; a level takes temps, constants, instructions, texture_units, inputs, outputs, noise, branching, "
               "derivatives and kill (check the spelling)");
  }
  return t;
}

std::mutex g_mutex;
std::optional<Target> g_current;

}  // namespace

const LevelTarget& Target::level(int l) const {
  if (l < 0 || static_cast<size_t>(l) >= levels.size())
    throw DefinitionError({}, "target '" + name + "' has " + std::to_string(levels.size()) +
                                  (levels.size() == 1 ? " level" : " levels") + ", so it cannot run a level-" +
                                  std::to_string(l) + " shader; use a target that describes level " +
                                  std::to_string(l));
  return levels[static_cast<size_t>(l)];
}

Target parse_target(std::string_view json_text, std::string_view source_name) {
  json j;
  try {
    j = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    fail(source_name, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(source_name, "$", "expected an object {\"name\": ..., \"levels\": [...]}, got " + type_word(j));
  Target t;
  bool have_levels = false;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = "$." + it.key();
    if (it.key() == "name") {
      if (!it.value().is_string() || it.value().get<std::string>().empty())
        fail(source_name, p, "expected a non-empty string naming the target, got " + type_word(it.value()));
      t.name = it.value().get<std::string>();
    } else if (it.key() == "description") {
      if (!it.value().is_string()) fail(source_name, p, "expected a string, got " + type_word(it.value()));
    } else if (it.key() == "levels") {
      const json& l = it.value();
      if (!l.is_array() || l.empty() || l.size() > 2)
        fail(source_name, p,
             "expected an array of 1 or 2 level objects (vertex, then fragment), got " +
                 (l.is_array() ? std::to_string(l.size()) + " entries" : type_word(l)));
      t.levels.clear();
      for (size_t i = 0; i < l.size(); ++i) t.levels.push_back(parse_level(l[i], source_name, p + "[" + std::to_string(i) + "]", i));
      have_levels = true;
    } else {
      fail(source_name, p, "unknown field '" + it.key() + "'; a target takes name, description and levels");
    }
  }
  if (!have_levels) fail(source_name, "$.levels", "missing; list the vertex level and (optionally) the fragment level");
  if (t.levels[0].derivatives)
    fail(source_name, "$.levels[0].derivatives",
         "level 0 (vertex) has no 2x2 quads, so it cannot have derivatives; set it to false");
  if (t.levels[0].kill)
    fail(source_name, "$.levels[0].kill", "level 0 (vertex) cannot discard; set it to false");
  return t;
}

Target load_target(const std::string& path) {
  std::vector<uint8_t> bytes;
  try {
    bytes = formats::open_input_file(path, formats::kMaxTargetFileBytes).read_all();
  } catch (const formats::FormatError& e) {
    throw std::runtime_error(path + ": cannot read the target description: " + e.detail() + " [" + e.rule() +
                             "] (check the path)");
  }
  return parse_target(std::string(bytes.begin(), bytes.end()), path);
}

const Target& default_target() {
  static const Target t = parse_target(detail::kDefaultTargetJson, "libsh/targets/default.json (built in)");
  return t;
}

const Target& current_target() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_current) return *g_current;
  return default_target();
}

void set_current_target(const Target& t) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_current = t;
}

}  // namespace sh
