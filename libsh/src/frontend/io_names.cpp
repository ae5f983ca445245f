// Names of a definition's inputs and outputs (docs/language.md, "Names of
// inputs and outputs"). C++ has no reflection of variable names, so a
// declaration's name is read from its source text: std::source_location
// gives the line and column of the declarator (`ShInputNormal3f nm;` points
// at `nm`; `ShOutputTexCoord2f uo(ui);` at the `)` that closes uo's
// arguments), and the file is where the generator runs. In order:
//   1. a name given to the constructor (ShInputNormal3f nm("nm")), as is;
//   2. the declared identifier, when the file can be read and the text at
//      that spot is a declarator of exactly this one variable;
//   3. the semantic and packet position: normal1, texcoord0, input4
//      (param inputs), output2 (param outputs).
// Derived names are made unique within the inputs (and within the outputs)
// by a suffix _K; given names must be unique already.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>

#include "formats/limits.h"
#include "formats/packet.h"
#include "formats/printable.h"
#include "frontend/shader_def.h"
#include "sh/error.h"

namespace sh::detail {

namespace {

// Source files larger than this are not read for names.
constexpr std::streamsize kMaxSourceBytes = std::streamsize(8) << 20;

// Where a file the compiler named may be: as named (absolute, or relative
// to the working directory), else, for a relative name, relative to each
// directory above this program (a compiler cache such as ccache with
// base_dir names sources relative to the build directory).
std::vector<std::filesystem::path> candidates(const std::string& file) {
  std::vector<std::filesystem::path> out{file};
  std::filesystem::path name(file);
  if (name.is_absolute()) return out;
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  for (int up = 0; !ec && !dir.empty() && up < 8; ++up) {
    out.push_back(dir / name);
    if (dir == dir.root_path()) break;
    dir = dir.parent_path();
  }
  return out;
}

// The text of a source file, read once per process (nullopt: unreadable).
const std::optional<std::string>& source_text(const char* file) {
  static std::mutex mutex;
  static std::map<std::string, std::optional<std::string>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto [it, fresh] = cache.try_emplace(file ? file : "");
  if (!fresh || it->first.empty()) return it->second;
  for (const std::filesystem::path& path : candidates(it->first)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::ostringstream text;
      text << in.rdbuf();
      if (in.good() || in.eof()) {
        std::string s = std::move(text).str();
        if (std::streamsize(s.size()) <= kMaxSourceBytes) it->second = std::move(s);
      }
    }
    break;
  }
  return it->second;
}

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool space_char(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The identifier declared at 1-based (line, column) of `text`, or empty when
// the text there is not `TYPE NAME`, `TYPE NAME(...)`, `TYPE NAME{...}`.
std::string declarator_at(std::string_view text, uint32_t line, uint32_t column) {
  if (line == 0 || column == 0) return {};
  size_t at = 0;
  for (uint32_t l = 1; l < line; ++l) {
    at = text.find('\n', at);
    if (at == std::string_view::npos) return {};
    ++at;
  }
  size_t pos = at + column - 1;
  if (pos >= text.size()) return {};
  size_t end;  // one past the identifier
  bool listed = false;  // the name may follow a comma (`ShInputVector3f a, b;`)
  if (ident_char(text[pos])) {
    listed = true;
    end = pos;
    while (end < text.size() && ident_char(text[end])) ++end;
    while (pos > 0 && ident_char(text[pos - 1])) --pos;
    size_t next = end;
    while (next < text.size() && space_char(text[next])) ++next;
    if (next >= text.size() || std::string_view(";,=({[").find(text[next]) == std::string_view::npos) return {};
  } else if (text[pos] == ')' || text[pos] == '}') {
    // The arguments' closing bracket: back to the opening one.
    const char close = text[pos], open = close == ')' ? '(' : '{';
    int depth = 0;
    size_t k = pos + 1;
    do {
      if (k == 0) return {};
      --k;
      if (text[k] == close) ++depth;
      else if (text[k] == open) --depth;
    } while (depth > 0);
    end = k;
    while (end > 0 && space_char(text[end - 1])) --end;
    pos = end;
    while (pos > 0 && ident_char(text[pos - 1])) --pos;
  } else {
    return {};
  }
  if (pos == end || std::isdigit(static_cast<unsigned char>(text[pos]))) return {};
  // A type must come before the name (`ShInputColor3f c`, `ShInput<3, S> c`).
  size_t before = pos;
  while (before > 0 && space_char(text[before - 1])) --before;
  if (before == 0) return {};
  if (listed && text[before - 1] == ',') return std::string(text.substr(pos, end - pos));
  if (!(ident_char(text[before - 1]) || text[before - 1] == '>')) return {};
  size_t word = before;
  while (word > 0 && ident_char(text[word - 1])) --word;
  static const std::set<std::string_view> not_types = {"return", "new", "throw", "else", "do", "case", "co_return"};
  if (not_types.count(text.substr(word, before - word))) return {};
  return std::string(text.substr(pos, end - pos));
}

std::string fallback_name(const Var& v) {
  if (v.semantic == formats::Semantic::Param)
    return (v.kind == VarKind::Input ? "input" : "output") + std::to_string(v.position);
  return std::string(formats::semantic_name(v.semantic)) + std::to_string(v.position);
}

const char* role(const Var& v) { return v.kind == VarKind::Input ? "input" : "output"; }

void name_list(const std::vector<VarPtr>& vars, const std::map<std::tuple<std::string, uint32_t, uint32_t>, int>& at) {
  std::map<std::string, const Var*> taken;
  for (const VarPtr& v : vars) {
    if (v->name.empty()) continue;
    auto [it, fresh] = taken.emplace(v->name, v.get());
    if (!fresh)
      throw DefinitionError(v->loc, std::string("two ") + role(*v) + "s of this shader are named '" + v->name +
                                        "' (the other is declared at " + format_loc(it->second->loc) +
                                        "); give each a distinct name, or none to use the variable's");
  }
  for (const VarPtr& v : vars) {
    if (!v->name.empty()) continue;
    std::string name;
    const auto& text = source_text(v->loc.file);
    if (text && at.at({v->loc.file, v->loc.line, v->loc.column}) == 1)
      name = declarator_at(*text, v->loc.line, v->loc.column);
    if (name.empty()) name = fallback_name(*v);
    std::string unique = name;
    for (int k = 1; taken.count(unique); ++k) unique = name + "_" + std::to_string(k);
    v->name = unique;
    taken.emplace(v->name, v.get());
  }
}

}  // namespace

void check_io_name(const char* name, ir::SourceLoc loc) {
  std::string_view n(name);
  if (n.size() > formats::Limits{}.max_string_bytes)
    throw DefinitionError(loc, "the name given to this input or output has " + std::to_string(n.size()) +
                                   " bytes; names have at most " +
                                   std::to_string(formats::Limits{}.max_string_bytes));
  if (auto why = formats::text_problem(n))
    throw DefinitionError(loc, "the name given to this input or output is not printable text (" + *why +
                                   "); names are UTF-8 without control characters");
}

void name_interface(ShaderDef& d) {
  // Declarations that made several variables at one spot (an array, a
  // macro, a helper called twice) cannot be told apart by their text.
  std::map<std::tuple<std::string, uint32_t, uint32_t>, int> at;
  for (const auto* list : {&d.inputs, &d.outputs})
    for (const VarPtr& v : *list) ++at[{v->loc.file, v->loc.line, v->loc.column}];
  name_list(d.inputs, at);
  name_list(d.outputs, at);
}

}  // namespace sh::detail
