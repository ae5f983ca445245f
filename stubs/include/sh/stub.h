// The stub mainline: a user's file registers the modules it defines and the
// parameters it takes; the generator main() (libsh_stub, stubs/src/
// stub_main.cpp) runs them and writes the artifacts. docs/shc-build.md.
//
//   #include <sh/sh.h>
//   #include <sh/stub.h>
//
//   SH_MODULE(phong) {
//     double exponent = sh::param<double>("exp", 32.0, "Phong exponent");
//     ShShader v = SH_BEGIN_SHADER(0) { ... } SH_END_SHADER;
//     ShShader f = SH_BEGIN_SHADER(1) { ... } SH_END_SHADER;
//     return {v, f};
//   }
//
// `shc build phong.cpp -o out -p exp=64` (or sh_add_shaders in CMake)
// compiles the file with this header's library into a generator and runs it:
// out/phong.smb and out/phong.json. `-O0` compiles the modules without the
// optimizer, to check that it changes no image (sh::CompileOptions::optimize).
//
// Parameters are declared where they are used, inside a module body, with
// a type (double, float, int, bool or std::string), a default and a
// description; `-p NAME=VALUE` overrides the default. `--help` of the
// generator lists every module and every parameter.
#pragma once

#include <concepts>
#include <source_location>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "sh/shader.h"

namespace sh {

namespace stub {

// What a module body returns: its shaders in level order (0, then 1).
using ModuleFn = std::vector<ShShader> (*)();

struct ModuleInfo {
  std::string name;
  ModuleFn fn = nullptr;
  std::string file;  // where SH_MODULE stands
  unsigned line = 0;
};

// Registers a module (SH_MODULE does it at static initialization). Returns
// a dummy value for the registering variable.
int register_module(const char* name, ModuleFn fn, std::source_location where);
// The registered modules, in registration order.
const std::vector<ModuleInfo>& modules();

enum class ParamType { Double, Float, Int, Bool, String };
const char* param_type_name(ParamType t);  // "double", "int", ...

// A parameter as the generator saw it declared (the first declaration).
struct ParamInfo {
  std::string name;
  ParamType type = ParamType::Double;
  std::string default_text;  // the default, printed as -p would take it
  std::string description;
  std::string file;
  unsigned line = 0;
  std::string module;  // the module whose body declared it
};
const std::vector<ParamInfo>& declared_params();

// A bad -p value (malformed, of the wrong type) or a parameter declared
// twice with different types: the user's command line or file is at fault.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The -p values of the command line (NAME -> VALUE text); the generator
// sets them before it runs a module. Throws ParamError for text without '='
// or with an empty name.
void set_param_values(const std::vector<std::string>& name_eq_value);
// The -p names no declaration has read.
std::vector<std::string> unused_param_values();
// The module running now (declarations name it); "" outside modules.
void set_current_module(const std::string& name);

namespace detail {
// Declares the parameter and returns the -p text for it, or nullptr when
// the command line does not set it. Throws ParamError on a redeclaration
// with another type, or when called before the generator read its
// arguments (a parameter at namespace scope).
const std::string* declare(const std::string& name, ParamType type, std::string default_text,
                           const std::string& description, std::source_location where);
double parse_double(const std::string& name, const std::string& text, const char* type);
long long parse_int(const std::string& name, const std::string& text);
bool parse_bool(const std::string& name, const std::string& text);
std::string format_double(double v);

template <class T>
constexpr ParamType param_type_of() {
  if constexpr (std::is_same_v<T, double>) return ParamType::Double;
  else if constexpr (std::is_same_v<T, float>) return ParamType::Float;
  else if constexpr (std::is_same_v<T, int>) return ParamType::Int;
  else if constexpr (std::is_same_v<T, bool>) return ParamType::Bool;
  else return ParamType::String;
}
}  // namespace detail

template <class T>
concept ParamValue = std::same_as<T, double> || std::same_as<T, float> || std::same_as<T, int> ||
                     std::same_as<T, bool> || std::same_as<T, std::string>;

}  // namespace stub

// A typed parameter of the generator: returns the value given by
// `-p NAME=VALUE`, or `default_value`. Call it inside an SH_MODULE body;
// the value is a host value, so it specializes the shader being defined
// (section 5.2.2 of the paper: host C++ values become constants).
template <stub::ParamValue T>
T param(const std::string& name, const std::type_identity_t<T>& default_value, const std::string& description = "",
        std::source_location where = std::source_location::current()) {
  std::string default_text;
  if constexpr (std::is_same_v<T, std::string>) default_text = default_value;
  else if constexpr (std::is_same_v<T, bool>) default_text = default_value ? "true" : "false";
  else if constexpr (std::is_same_v<T, int>) default_text = std::to_string(default_value);
  else default_text = stub::detail::format_double(double(default_value));
  const std::string* given =
      stub::detail::declare(name, stub::detail::param_type_of<T>(), default_text, description, where);
  if (!given) return default_value;
  if constexpr (std::is_same_v<T, std::string>) return *given;
  else if constexpr (std::is_same_v<T, bool>) return stub::detail::parse_bool(name, *given);
  else if constexpr (std::is_same_v<T, int>) return int(stub::detail::parse_int(name, *given));
  else if constexpr (std::is_same_v<T, float>) return float(stub::detail::parse_double(name, *given, "float"));
  else return stub::detail::parse_double(name, *given, "double");
}

}  // namespace sh

// SH_MODULE(name) { ...; return {vertex, fragment}; }
// defines a module: the body runs when the generator builds `name`.
#define SH_MODULE(name)                                                                                  \
  static std::vector<::sh::ShShader> sh_stub_module_##name();                                          \
  [[maybe_unused]] static const int sh_stub_registered_##name =                                         \
      ::sh::stub::register_module(#name, &sh_stub_module_##name, std::source_location::current());      \
  static std::vector<::sh::ShShader> sh_stub_module_##name()
