// The generator main() of the stub mainline (docs/shc-build.md). Linked
// with a user's SH_MODULE definitions (by shc build or sh_add_shaders), it
// runs each module, compiles it and writes NAME.smb and NAME.json (and the
// textures the compiler generated) into the output directory.
//
//   GENERATOR -o DIR [-p NAME=VALUE]... [--target FILE] [--only NAME]... [-O0|-O1]
//             [--provenance JSON]
//   GENERATOR --list | --help
//
// Each manifest records how its artifact was built ("provenance",
// formats/manifest.h): the sources with their SHA-256, the -p values, the
// target, -O, the toolchain. shc build passes what only it knows (the files
// it compiled, the compiler and its options) as --provenance; run without
// it, the generator records the file of each SH_MODULE.
//
// Exit status: 0 when every module was written; 1 when a module failed (a
// definition error: that module writes nothing, the others are written);
// 2 for a command-line error (unknown option or parameter, bad value,
// unwritable output directory, unreadable target): nothing is written.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/error.h"
#include "formats/file_io.h"
#include "formats/manifest.h"
#include "formats/smb.h"
#include "sh/compile.h"
#include "sh/error.h"
#include "sh/stub.h"
#include "sh/target.h"

namespace {

namespace fs = std::filesystem;
using sh::stub::ModuleInfo;

std::string prog = "generator";

struct Options {
  std::string out_dir;
  std::vector<std::string> params;
  std::string target;
  std::vector<std::string> only;
  bool optimize = true;  // -O1; -O0 turns the optimizer off (sh::CompileOptions::optimize)
  bool list = false, help = false;
  nlohmann::json provenance = nlohmann::json::object();  // --provenance (from shc build)
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << prog << ": error: " << what << " (see " << prog << " --help)\n";
  std::exit(2);
}

// The level of "-O0" or "-O 0": 0 or 1.
bool parse_opt_level(const std::string& level) {
  if (level == "0") return false;
  if (level == "1") return true;
  usage_error("-O" + level + ": unknown optimization level '" + level +
              "'; the levels are 0 (optimizer off) and 1 (optimizer on, the default): give -O0 or -O1");
}

Options parse_args(int argc, char** argv) {
  Options o;
  auto value = [&](int& i, const std::string& opt) -> std::string {
    if (i + 1 >= argc) usage_error(opt + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-o" || a == "--output") o.out_dir = value(i, a);
    else if (a.rfind("--output=", 0) == 0) o.out_dir = a.substr(9);
    else if (a == "-p" || a == "--param") o.params.push_back(value(i, a));
    else if (a.rfind("--param=", 0) == 0) o.params.push_back(a.substr(8));
    else if (a.size() > 2 && a.rfind("-p", 0) == 0 && a[2] != '-') o.params.push_back(a.substr(2));
    else if (a == "--target") o.target = value(i, a);
    else if (a.rfind("--target=", 0) == 0) o.target = a.substr(9);
    else if (a == "--only") o.only.push_back(value(i, a));
    else if (a.rfind("--only=", 0) == 0) o.only.push_back(a.substr(7));
    else if (a == "-O") o.optimize = parse_opt_level(value(i, a));
    else if (a.size() > 2 && a.rfind("-O", 0) == 0) o.optimize = parse_opt_level(a.substr(2));
    else if (a == "--provenance" || a.rfind("--provenance=", 0) == 0) {
      std::string text = a == "--provenance" ? value(i, a) : a.substr(13);
      o.provenance = nlohmann::json::parse(text, nullptr, false);
      if (!o.provenance.is_object()) usage_error("--provenance needs a JSON object (shc build writes it)");
    } else if (a == "--list") o.list = true;
    else if (a == "-h" || a == "--help") o.help = true;
    else usage_error("unknown argument '" + a + "'");
  }
  return o;
}

// Runs a module's body; a definition cut short by an exception is dropped
// so the next module starts clean.
std::vector<sh::ShShader> run_module(const ModuleInfo& m) {
  sh::stub::set_current_module(m.name);
  try {
    std::vector<sh::ShShader> s = m.fn();
    sh::stub::set_current_module("");
    return s;
  } catch (...) {
    sh::shAbandonShader();
    sh::stub::set_current_module("");
    throw;
  }
}

void print_help() {
  const auto& mods = sh::stub::modules();
  // Run each module once (defaults or the -p values given) to learn the
  // parameters its body declares; errors are reported by a real build.
  for (const ModuleInfo& m : mods) {
    try {
      (void)run_module(m);
    } catch (...) {
    }
  }
  std::cout << "usage: " << prog << " -o DIR [-p NAME=VALUE]... [--target FILE] [--only NAME]... [-O0|-O1]\n"
            << "       " << prog << " --list | --help\n\n"
            << "Runs the SH_MODULE definitions linked into it and writes, for each module NAME,\n"
            << "DIR/NAME.smb and DIR/NAME.json (and DIR/NAME.TEXTURE.pfm for textures the compiler\n"
            << "generated). Every file goes to a temporary name first: no partial artifact is left.\n\n"
            << "options:\n"
            << "  -o, --output DIR     the output directory (created if missing)\n"
            << "  -p, --param N=V      set parameter N (see below)\n"
            << "  --target FILE        compile for this target description (JSON)\n"
            << "  --only NAME          build only module NAME (repeatable)\n"
            << "  -O0, -O1             optimizer off / on (the default); it never changes an image\n"
            << "                       in any precision mode, so -O0 is for checking it\n"
            << "  --provenance JSON    what shc build records in each manifest's \"provenance\"\n"
            << "  --list               list the modules\n"
            << "  -h, --help           this text\n\n";
  std::cout << "modules:\n";
  if (mods.empty()) std::cout << "  (none: the sources define no SH_MODULE)\n";
  for (const ModuleInfo& m : mods) std::cout << "  " << m.name << "  (" << m.file << ":" << m.line << ")\n";
  std::cout << "\nparameters:\n";
  const auto& params = sh::stub::declared_params();
  if (params.empty()) std::cout << "  (none)\n";
  for (const auto& p : params) {
    std::cout << "  -p " << p.name << "=" << p.default_text << "  (" << sh::stub::param_type_name(p.type);
    if (!p.module.empty()) std::cout << ", module " << p.module;
    std::cout << ")";
    if (!p.description.empty()) std::cout << "  " << p.description;
    std::cout << "\n";
  }
}

// {"file": absolute path, "sha256": ...} of a file as it is now; null if it
// cannot be read.
nlohmann::json hashed_file(const std::string& path) {
  try {
    std::vector<uint8_t> bytes = formats::read_file_bytes(path, uint64_t(1) << 30);
    return {{"file", fs::absolute(path).lexically_normal().string()}, {"sha256", formats::sha256_hex(bytes)}};
  } catch (const std::exception&) {
    return nullptr;
  }
}

// The manifest's "provenance" of module m: shc build's part (sources,
// compiler), completed with what this run was given.
nlohmann::json provenance_of(const Options& o, const ModuleInfo& m) {
  nlohmann::json p = o.provenance;
  if (!p.contains("sources")) {
    p["sources"] = nlohmann::json::array();
    if (nlohmann::json f = hashed_file(m.file); !f.is_null()) p["sources"].push_back(f);
  }
  p["params"] = o.params;
  p["target"] = o.target.empty() ? nlohmann::json(nullptr) : hashed_file(o.target);
  p["options"] = {o.optimize ? "-O1" : "-O0"};
  if (!p["toolchain"].is_object()) p["toolchain"] = nlohmann::json::object();
  p["toolchain"]["libsh"] = SH_SMASH_VERSION;
  return p;
}

std::string sanitize(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return out;
}

// A generated texture as a Portable Float Map (1 or 3 channels: "Pf" or
// "PF"; width x height*depth; little-endian float32, rows bottom to top as
// PFM has them), readable by OpenImageIO. A texture of 2 or 4 channels is
// written as a 1-channel map of width*channels texels per row ("Pf"); the
// manifest gives its channel count.
std::vector<uint8_t> pfm_bytes(const sh::GeneratedTexture& t) {
  bool color = t.channels == 3;
  uint32_t w = color || t.channels == 1 ? t.width : t.width * t.channels;
  uint32_t h = t.height * t.depth;
  std::string header = std::string(color ? "PF" : "Pf") + "\n" + std::to_string(w) + " " + std::to_string(h) +
                       "\n-1.0\n";
  std::vector<uint8_t> out(header.begin(), header.end());
  size_t row = size_t(w) * (color ? 3 : 1);
  for (uint32_t y = h; y-- > 0;) {
    const float* src = t.texels.data() + size_t(y) * row;
    size_t n = std::min(row, t.texels.size() > size_t(y) * row ? t.texels.size() - size_t(y) * row : 0);
    const uint8_t* b = reinterpret_cast<const uint8_t*>(src);
    out.insert(out.end(), b, b + n * sizeof(float));
    out.resize(out.size() + (row - n) * sizeof(float), 0);
  }
  return out;
}

// Writes every file of one artifact as one step (formats::write_files_atomic:
// all staged and flushed before the first rename; on a failure before the
// renames nothing of the module is left). The textures and the .smb come
// before the .json that describes them, so an interrupted rename leaves a
// stale manifest that the pair check refuses, never one that is trusted.
std::vector<std::string> write_artifact(const std::string& dir, const sh::Artifact& a) {
  std::vector<std::pair<std::string, std::vector<uint8_t>>> files;
  for (const sh::GeneratedTexture& t : a.generated_textures)
    files.emplace_back(a.name + "." + sanitize(t.name) + ".pfm", pfm_bytes(t));
  files.emplace_back(a.name + ".smb", a.smb);
  std::string json = a.manifest.dump(2) + "\n";
  files.emplace_back(a.name + ".json", std::vector<uint8_t>(json.begin(), json.end()));

  std::vector<formats::FileToWrite> to_write;
  std::vector<std::string> written;
  for (const auto& [name, bytes] : files) {
    to_write.push_back({(fs::path(dir) / name).string(), bytes});
    written.push_back(to_write.back().path);
  }
  formats::write_files_atomic(to_write);
  return written;
}

void prepare_out_dir(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) usage_error("cannot create the output directory '" + dir + "': " + ec.message());
  }
  if (!fs::is_directory(dir, ec)) usage_error("the output path '" + dir + "' is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    usage_error("the output directory '" + dir + "' is not writable: " + std::strerror(errno));
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc > 0 && argv[0]) prog = fs::path(argv[0]).filename().string();
  Options o = parse_args(argc, argv);
  try {
    sh::stub::set_param_values(o.params);
  } catch (const sh::stub::ParamError& e) {
    usage_error(e.what());
  }
  if (!o.target.empty()) {
    try {
      sh::set_current_target(sh::load_target(o.target));
    } catch (const std::exception& e) {
      std::cerr << prog << ": error: --target " << o.target << ": " << e.what() << "\n";
      return 2;
    }
  }
  const auto& mods = sh::stub::modules();
  if (o.help) {
    print_help();
    return 0;
  }
  if (o.list) {
    for (const ModuleInfo& m : mods) std::cout << m.name << "\n";
    return 0;
  }
  if (o.out_dir.empty()) usage_error("no output directory: give -o DIR");
  if (mods.empty()) {
    std::cerr << prog << ": error: the sources define no module; define one with SH_MODULE(name) { ... } "
              << "(#include <sh/stub.h>)\n";
    return 2;
  }
  std::vector<const ModuleInfo*> selected;
  for (const std::string& name : o.only) {
    const ModuleInfo* found = nullptr;
    for (const ModuleInfo& m : mods)
      if (m.name == name) found = &m;
    if (!found) {
      std::string names;
      for (const ModuleInfo& m : mods) names += (names.empty() ? "" : ", ") + m.name;
      usage_error("--only " + name + ": no such module (the modules are: " + names + ")");
    }
    selected.push_back(found);
  }
  if (o.only.empty())
    for (const ModuleInfo& m : mods) selected.push_back(&m);
  prepare_out_dir(o.out_dir);

  // Run and compile every module in memory first: a bad -p value or an
  // unknown parameter stops everything before any file is written.
  std::vector<sh::Artifact> built;
  int failures = 0;
  bool param_failed = false;
  for (const ModuleInfo* m : selected) {
    try {
      std::vector<sh::ShShader> shaders = run_module(*m);
      sh::CompileOptions copts;
      copts.optimize = o.optimize;
      built.push_back(sh::compile(m->name, shaders, sh::current_target(), copts));
      built.back().manifest[formats::kProvenanceKey] = provenance_of(o, *m);
    } catch (const sh::stub::ParamError& e) {
      std::cerr << prog << ": error: " << e.what() << "\n";
      param_failed = true;
    } catch (const sh::DefinitionError& e) {
      sh::ir::SourceLoc loc = e.where();
      std::string at = loc.known() ? sh::format_loc(loc) : m->file + ":" + std::to_string(m->line);
      std::cerr << at << ": error: " << e.detail() << " (module '" << m->name << "'; nothing written for it)\n";
      ++failures;
    } catch (const std::exception& e) {
      std::cerr << m->file << ":" << m->line << ": error: module '" << m->name << "': " << e.what()
                << " (nothing written for it)\n";
      ++failures;
    }
  }
  if (param_failed) {
    std::cerr << prog << ": nothing written\n";
    return 2;
  }
  if (failures == 0) {
    std::vector<std::string> unknown = sh::stub::unused_param_values();
    if (!unknown.empty()) {
      std::string known;
      for (const auto& p : sh::stub::declared_params())
        known += (known.empty() ? "" : ", ") + p.name + " (" + sh::stub::param_type_name(p.type) + ")";
      for (const std::string& n : unknown)
        std::cerr << prog << ": error: -p " << n << ": no module declares a parameter '" << n
                  << "'; the parameters are: " << (known.empty() ? "none" : known) << " (see --help)\n";
      std::cerr << prog << ": nothing written\n";
      return 2;
    }
  }
  for (const sh::Artifact& a : built) {
    try {
      std::vector<std::string> written = write_artifact(o.out_dir, a);
      std::string line;
      for (const std::string& w : written) line += (line.empty() ? "" : " ") + w;
      std::cout << "wrote " << a.name << ": " << line << "\n";
    } catch (const std::exception& e) {
      std::cerr << prog << ": error: " << e.what() << " (nothing written for module '" << a.name << "')\n";
      ++failures;
    }
  }
  std::cout << std::flush;
  return failures ? 1 : 0;
}
