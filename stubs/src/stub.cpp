// The registries of the stub mainline: modules (SH_MODULE) and parameters
// (sh::param), and the -p values of the command line.
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "sh/stub.h"

namespace sh::stub {
namespace {

std::vector<ModuleInfo>& module_list() {
  static std::vector<ModuleInfo> m;
  return m;
}

struct State {
  bool values_set = false;
  std::map<std::string, std::string> values;  // -p NAME -> VALUE
  std::map<std::string, bool> used;
  std::vector<ParamInfo> params;
  std::string module;
};

State& state() {
  static State s;
  return s;
}

std::string where_text(const std::string& file, unsigned line) { return file + ":" + std::to_string(line); }

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

int register_module(const char* name, ModuleFn fn, std::source_location where) {
  for (const ModuleInfo& m : module_list())
    if (m.name == name) {
      std::fprintf(stderr, "%s:%u: error: a second SH_MODULE(%s); the first is at %s:%u\n", where.file_name(),
                   unsigned(where.line()), name, m.file.c_str(), m.line);
      std::exit(1);
    }
  module_list().push_back(ModuleInfo{name, fn, where.file_name(), unsigned(where.line())});
  return int(module_list().size());
}

const std::vector<ModuleInfo>& modules() { return module_list(); }

const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::Double: return "double";
    case ParamType::Float: return "float";
    case ParamType::Int: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::String: return "string";
  }
  return "?";
}

const std::vector<ParamInfo>& declared_params() { return state().params; }

void set_param_values(const std::vector<std::string>& name_eq_value) {
  State& s = state();
  s.values_set = true;
  for (const std::string& nv : name_eq_value) {
    size_t eq = nv.find('=');
    if (eq == std::string::npos)
      throw ParamError("-p " + nv + ": a parameter is given as NAME=VALUE (for example -p exp=64)");
    if (eq == 0) throw ParamError("-p " + nv + ": the parameter name before '=' is empty");
    std::string name = nv.substr(0, eq);
    if (s.values.count(name)) throw ParamError("-p " + name + " is given twice; give each parameter once");
    s.values[name] = nv.substr(eq + 1);
    s.used[name] = false;
  }
}

std::vector<std::string> unused_param_values() {
  std::vector<std::string> out;
  for (const auto& [name, used] : state().used)
    if (!used) out.push_back(name);
  return out;
}

void set_current_module(const std::string& name) { state().module = name; }

namespace detail {

const std::string* declare(const std::string& name, ParamType type, std::string default_text,
                           const std::string& description, std::source_location where) {
  State& s = state();
  std::string here = where_text(where.file_name(), unsigned(where.line()));
  if (!s.values_set)
    throw ParamError(here + ": sh::param(\"" + name +
                     "\") is called before the generator has read its -p values (at namespace scope?); "
                     "call it inside an SH_MODULE body");
  if (name.empty() || name.find_first_of("= \t") != std::string::npos)
    throw ParamError(here + ": the parameter name " + quoted(name) +
                     " cannot be given with -p; use letters, digits, '_', '-' or '.'");
  bool known = false;
  for (const ParamInfo& p : s.params) {
    if (p.name != name) continue;
    if (p.type != type)
      throw ParamError(here + ": parameter " + quoted(name) + " is declared as " + param_type_name(type) +
                       " here but as " + param_type_name(p.type) + " at " + where_text(p.file, p.line) +
                       "; a parameter has one type");
    known = true;
    break;
  }
  if (!known)
    s.params.push_back(ParamInfo{name, type, std::move(default_text), description, where.file_name(),
                                 unsigned(where.line()), s.module});
  auto it = s.values.find(name);
  if (it == s.values.end()) return nullptr;
  s.used[name] = true;
  return &it->second;
}

namespace {
[[noreturn]] void bad_value(const std::string& name, const std::string& text, const std::string& want) {
  std::string at;
  for (const ParamInfo& p : state().params)
    if (p.name == name) at = " (declared at " + where_text(p.file, p.line) + ")";
  throw ParamError("-p " + name + "=" + text + ": parameter " + quoted(name) + at + " wants " + want + "; got " +
                   quoted(text));
}
}  // namespace

double parse_double(const std::string& name, const std::string& text, const char* type) {
  double v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (text.empty() || ec != std::errc() || p != e || !std::isfinite(v))
    bad_value(name, text, std::string("a finite number (") + type + ", for example 32 or 0.5)");
  return v;
}

long long parse_int(const std::string& name, const std::string& text) {
  long long v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (text.empty() || ec != std::errc() || p != e || v < INT_MIN || v > INT_MAX)
    bad_value(name, text, "an integer (int)");
  return v;
}

bool parse_bool(const std::string& name, const std::string& text) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  bad_value(name, text, "true or false (bool; also 1/0, yes/no, on/off)");
}

std::string format_double(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return std::to_string(v);
  return std::string(buf, p);
}

}  // namespace detail
}  // namespace sh::stub
