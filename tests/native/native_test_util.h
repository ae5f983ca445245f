// Shared by the native engine's tests: compile modules to a native object
// with the real compiler and the pinned flags, run a level through both
// engines, compare the bits.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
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

// Compiles `source` into `object` with the toolchain's flags for `isa`;
// throws with the compiler's exit status on failure.
inline void compile(const std::string& source, const fs::path& object, const std::string& isa = best_isa()) {
  const fs::path cpp = object.string() + ".cpp";
  {
    std::ofstream out(cpp);
    out << source;
  }
  std::string cmd = smash::native::toolchain().compiler;
  for (const std::string& f : smash::native::toolchain().flags(isa)) cmd += " " + f;
  cmd += " -I" SH_SOURCE_DIR "/formats/include " + cpp.string() + " -o " + object.string();
  const int rc = std::system(cmd.c_str());
  if (rc != 0) throw std::runtime_error("compiling " + cpp.string() + " failed (" + std::to_string(rc) + "): " + cmd);
}

// Several modules in one object (entry suffix "_k" for module k), each
// with the run functions of the modes in modes[k].
inline void compile_many(const std::vector<formats::Module>& modules, const std::vector<uint32_t>& modes,
                         const fs::path& object) {
  std::string src = smash::native::emit_prologue();
  for (size_t k = 0; k < modules.size(); ++k) {
    smash::native::EmitOptions o;
    o.modes = modes[k];
    o.entry_suffix = "_" + std::to_string(k);
    src += smash::native::emit_program(modules[k], smash::native::program_sha256(modules[k]), best_isa(),
                                       "program " + std::to_string(k), o);
  }
  compile(src, object);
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
