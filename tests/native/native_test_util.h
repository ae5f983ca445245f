// Shared by the native engine's tests: compile modules to a native object
// with the real compiler and the pinned flags, run a level through both
// engines, compare the bits.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "formats/smb.h"
#include "formats/text.h"
#include "native/emit.h"
#include "native/native_engine.h"
#include "smash/native.h"
#include "unit/engine.h"

namespace native_test {

namespace fs = std::filesystem;

inline formats::Module load(const std::string& text) {
  formats::Module m = formats::assemble(text, "test.sasm");
  return formats::read_smb(formats::write_smb(m));
}

// A fresh folder (mode 0700), removed with the object.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string p = (fs::temp_directory_path() / "smash-native-test.XXXXXX").string();
    if (!::mkdtemp(p.data())) throw std::runtime_error("mkdtemp failed");
    path = p;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

inline std::string best_isa() {
  std::string best = "x86-64";
  for (const std::string& i : smash::native::isas())
    if (smash::native::cpu_supports(i)) best = i;
  return best;
}

// The precompiled header of the generated code's includes for `isa`
// (smash/native.h), built once per test process in a folder of its own;
// "" where it could not be built (then objects compile without it).
inline std::string precompiled_header(const std::string& isa) {
  static std::mutex lock;
  static TempDir dir;
  static std::map<std::string, std::string> built;
  std::lock_guard<std::mutex> hold(lock);
  if (auto it = built.find(isa); it != built.end()) return it->second;
  const fs::path header = smash::native::precompiled_header_path(dir.path, isa);
  std::ofstream(header) << smash::native::precompiled_header_source();
  std::string cmd = smash::native::toolchain().compiler;
  for (const std::string& a : smash::native::toolchain().precompile_arguments(
           isa, {SH_SOURCE_DIR "/formats/include"}, header.string(), header.string() + ".gch"))
    cmd += " " + a;
  const bool ok = std::system(cmd.c_str()) == 0 && smash::native::untrusted_precompiled_header(header).empty();
  return built[isa] = ok ? header.string() : std::string();
}

// Compiles `source` into `object` with the toolchain's flags for `isa`
// (reading the precompiled header where `precompiled`); throws with the
// compiler's exit status on failure.
inline void compile(const std::string& source, const fs::path& object, const std::string& isa = best_isa(),
                    bool precompiled = false) {
  const fs::path cpp = object.string() + ".cpp";
  {
    std::ofstream out(cpp);
    out << source;
  }
  std::string cmd = smash::native::toolchain().compiler;
  for (const std::string& a : smash::native::toolchain().compile_arguments(
           isa, {SH_SOURCE_DIR "/formats/include"}, cpp.string(), object.string(),
           precompiled ? precompiled_header(isa) : std::string()))
    cmd += " " + a;
  const int rc = std::system(cmd.c_str());
  if (rc != 0) throw std::runtime_error("compiling " + cpp.string() + " failed (" + std::to_string(rc) + "): " + cmd);
}

// Compiles the parts of one object (generate_sources) into relocatable
// objects, in parallel, and links them into `object`, as shc native does.
inline void compile_parts(const std::vector<std::string>& sources, const fs::path& object,
                          const std::string& isa = best_isa()) {
  const smash::native::Toolchain& tc = smash::native::toolchain();
  const std::string header = precompiled_header(isa);
  std::vector<std::string> parts, commands;
  for (size_t k = 0; k < sources.size(); ++k) {
    const fs::path cpp = object.string() + "-" + std::to_string(k) + ".cpp";
    std::ofstream(cpp) << sources[k];
    parts.push_back(object.string() + "-" + std::to_string(k) + ".o");
    std::string cmd = tc.compiler;
    for (const std::string& a : tc.compile_part_arguments(isa, {SH_SOURCE_DIR "/formats/include"}, cpp.string(),
                                                          parts.back(), header))
      cmd += " " + a;
    commands.push_back(cmd);
  }
  std::vector<int> rc(commands.size());
  std::vector<std::thread> compilers;
  for (size_t k = 0; k < commands.size(); ++k)
    compilers.emplace_back([&, k] { rc[k] = std::system(commands[k].c_str()); });
  for (std::thread& t : compilers) t.join();
  for (size_t k = 0; k < commands.size(); ++k)
    if (rc[k] != 0) throw std::runtime_error("compiling part " + std::to_string(k) + " failed: " + commands[k]);
  std::string link = tc.compiler;
  for (const std::string& a : tc.link_arguments(isa, parts, object.string())) link += " " + a;
  if (std::system(link.c_str()) != 0) throw std::runtime_error("linking failed: " + link);
}

// The source of several modules in one object (entry suffix "_k" for
// module k), each with the run functions of the modes in modes[k] for the
// levels in the mask `levels`.
inline std::string many_source(const std::vector<formats::Module>& modules, const std::vector<uint32_t>& modes,
                               uint32_t levels = ~0u) {
  std::string src = smash::native::emit_prologue();
  for (size_t k = 0; k < modules.size(); ++k) {
    smash::native::EmitOptions o;
    o.modes = modes[k];
    o.levels = levels;
    o.entry_suffix = "_" + std::to_string(k);
    src += smash::native::emit_program(modules[k], smash::native::program_sha256(modules[k]), best_isa(),
                                       "program " + std::to_string(k), o);
  }
  return src;
}
inline void compile_many(const std::vector<formats::Module>& modules, const std::vector<uint32_t>& modes,
                         const fs::path& object) {
  compile(many_source(modules, modes), object, best_isa(), true);
}

// Compiles each (source, object) of `jobs` (best_isa, the precompiled
// header), as many compilers at once as the machine has cores; throws the
// first failure.
inline void compile_all(const std::vector<std::pair<std::string, fs::path>>& jobs) {
  precompiled_header(best_isa());  // once, before the compilers that read it
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(jobs.size());
  auto work = [&] {
    for (size_t k; (k = next++) < jobs.size();) {
      try {
        compile(jobs[k].first, jobs[k].second, best_isa(), true);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> compilers;
  for (unsigned t = 1; t < std::max(1u, std::thread::hardware_concurrency()); ++t) compilers.emplace_back(work);
  work();
  for (std::thread& t : compilers) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

inline std::unique_ptr<smash::LevelEngine> native_engine(const formats::Module& m, uint32_t level,
                                                         smash::Precision p, const fs::path& object,
                                                         const std::string& suffix = {},
                                                         smash::UnitOptions options = {}) {
  std::string why;
  auto e = smash::native::make_native_engine(m, level, "test", p, options, object.string(), &why, suffix);
  if (!e) throw std::runtime_error("no native engine: " + why);
  return e;
}

}  // namespace native_test
