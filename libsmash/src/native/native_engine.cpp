// The native engine: where objects come from and why they may be trusted
// (smash/native.h), loading them, and the LevelEngine that runs their code
// (native_engine.h). docs/native.md.
#include "native/native_engine.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "formats/manifest.h"
#include "formats/native/abi.h"
#include "formats/semantics/batch_isa.h"
#include "formats/semantics/math.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "native/emit.h"
#include "smash/machine_error.h"
#include "smash/native.h"
#include "smash_native_config.h"

namespace smash::native {

namespace fs = std::filesystem;

// ---- identity, toolchain, cache ----------------------------------------------

std::string program_sha256(const formats::Module& m) {
  const std::vector<uint8_t> bytes = formats::write_smb(m);
  return formats::sha256_hex(bytes);
}

std::vector<std::string> isas() { return {"x86-64", "x86-64-avx2"}; }

bool cpu_supports(std::string_view isa) {
  if (isa == "x86-64") return true;
  // The AVX2 variant is built with -mfma too (fast mode's fused MAD).
  if (isa == "x86-64-avx2") return formats::math::detail::cpu_has_avx2(true);
  return false;
}

std::vector<std::string> Toolchain::flags(std::string_view isa) const {
  // -O2 with the vectorizer: the gang loops are fixed-length and want it.
  // The semantics' own pins (formats/semantics/fp_env.h) plus no errno
  // (the interpreter's flags, so sqrt is the instruction in both).
  std::vector<std::string> f{"-std=c++20", "-O2", "-ftree-vectorize", "-fPIC", "-shared",
                             "-ffp-contract=off", "-fno-fast-math", "-fno-math-errno", "-fno-exceptions",
                             "-fno-rtti", "-fvisibility=hidden", "-w"};
  if (isa == "x86-64-avx2") {
    f.push_back("-mavx2");
    f.push_back("-mfma");  // fast's MAD (std::fma) as the instruction; -ffp-contract=off fuses nothing else
  } else {
    f.push_back("-march=x86-64");
    f.push_back("-mtune=generic");
  }
  return f;
}

std::vector<std::string> Toolchain::compile_arguments(std::string_view isa, const std::vector<std::string>& includes,
                                                      const std::string& source, const std::string& object,
                                                      const std::string& precompiled_header) const {
  std::vector<std::string> a = flags(isa);
  // -include: the compiler takes precompiled_header + ".gch" where it is
  // valid for these flags (and parses the header, which includes gang.h,
  // where not); the source's own #include of gang.h is then skipped
  // (#pragma once).
  if (!precompiled_header.empty()) a.insert(a.end(), {"-include", precompiled_header});
  for (const std::string& d : includes) a.push_back("-I" + d);
  a.insert(a.end(), {source, "-o", object});
  return a;
}

std::vector<std::string> Toolchain::compile_part_arguments(std::string_view isa,
                                                          const std::vector<std::string>& includes,
                                                          const std::string& source, const std::string& part,
                                                          const std::string& precompiled_header) const {
  std::vector<std::string> a = compile_arguments(isa, includes, source, part, precompiled_header);
  a.push_back("-c");  // with -shared too: compiles, does not link
  return a;
}

std::vector<std::string> Toolchain::link_arguments(std::string_view isa, const std::vector<std::string>& parts,
                                                   const std::string& object) const {
  std::vector<std::string> a = flags(isa);
  a.insert(a.end(), parts.begin(), parts.end());
  a.insert(a.end(), {"-o", object});
  return a;
}

std::vector<std::string> Toolchain::precompile_arguments(std::string_view isa, const std::vector<std::string>& includes,
                                                         const std::string& header, const std::string& compiled) const {
  // The object's own flags: the compiler uses a precompiled header only
  // where the flags that change code are the same.
  std::vector<std::string> a = flags(isa);
  for (const std::string& d : includes) a.push_back("-I" + d);
  a.insert(a.end(), {"-x", "c++-header", header, "-o", compiled});
  return a;
}

const Toolchain& toolchain() {
  static const Toolchain t{SMASH_NATIVE_CXX_COMPILER, SMASH_NATIVE_CXX_COMPILER_ID};
  return t;
}

std::string generate_source(const formats::Module& m, std::string_view isa, std::string_view name) {
  return emit_source(m, program_sha256(m), isa, name);
}

std::vector<std::string> generate_sources(const formats::Module& m, std::string_view isa, std::string_view name,
                                          uint32_t parts) {
  return emit_sources(m, program_sha256(m), isa, name, parts);
}

fs::path cache_dir() {
  if (const char* d = std::getenv("SMASH_NATIVE_CACHE"); d && *d) return fs::path(d);
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return fs::path(d) / "smash" / "native";
  if (const char* d = std::getenv("HOME"); d && *d) return fs::path(d) / ".cache" / "smash" / "native";
  return {};
}

namespace {

// What goes into an object or a precompiled header: `what` names which
// (an object's key names its program); then the ABI, the emitter, the
// gang, the headers the generated code includes, the instruction set, the
// compiler and its flags.
std::string key_for(const std::string& what, std::string_view isa) {
  std::string text = "smash-native key\nabi " + std::to_string(SMASH_NATIVE_ABI_VERSION) + "\nemitter " +
                     std::string(kEmitterVersion) + "\ngang " + std::to_string(kGang) + "\nsemantics " +
                     SMASH_NATIVE_SEMANTICS_SHA256 + "\n" + what + "\nisa " + std::string(isa) +
                     "\ncompiler " + toolchain().compiler_id + " " + toolchain().compiler + "\n";
  for (const std::string& f : toolchain().flags(isa)) text += "flag " + f + "\n";
  return formats::sha256_hex(std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}
std::string object_key(const std::string& program_sha, std::string_view isa) {
  return key_for("program " + program_sha, isa);
}

// Why the file or folder described by `st` may not be trusted, or "".
std::string ownership_problem(const struct stat& st) {
  if (st.st_uid != ::geteuid())
    return "it belongs to user " + std::to_string(st.st_uid) + ", not to this user (" +
           std::to_string(::geteuid()) + ")";
  if (st.st_mode & (S_IWGRP | S_IWOTH)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", unsigned(st.st_mode & 07777));
    return std::string("others may write it (mode ") + mode + "; the runtime wants 0700 folders and no group or "
           "world write permission)";
  }
  return {};
}

}  // namespace

std::string cache_key(const formats::Module& m, std::string_view isa) { return object_key(program_sha256(m), isa); }

fs::path cache_path(const formats::Module& m, std::string_view isa) {
  return cache_dir() / (cache_key(m, isa) + ".so");
}

std::string untrusted_cache_dir(const fs::path& dir) {
  if (dir.empty()) return "no cache folder is known (set SMASH_NATIVE_CACHE or HOME)";
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return "the cache folder " + dir.string() + " does not exist";
  if (S_ISLNK(st.st_mode)) return "the cache folder " + dir.string() + " is a symbolic link";
  if (!S_ISDIR(st.st_mode)) return dir.string() + " is not a folder";
  if (std::string p = ownership_problem(st); !p.empty()) return "the cache folder " + dir.string() + " is not trusted: " + p;
  return {};
}

void prepare_cache_dir(const fs::path& dir) {
  if (dir.empty()) throw std::runtime_error("no cache folder for native code is known: set SMASH_NATIVE_CACHE or HOME");
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) {
    std::error_code ec;
    fs::create_directories(dir.parent_path(), ec);
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
      throw std::runtime_error("cannot create the native code cache " + dir.string() + ": " + std::strerror(errno) +
                               " (set SMASH_NATIVE_CACHE to a folder you own)");
  }
  if (std::string why = untrusted_cache_dir(dir); !why.empty())
    throw std::runtime_error(why + "; the runtime would not load native code from it: make it a folder you own with "
                                   "mode 0700, or set SMASH_NATIVE_CACHE to one");
}

fs::path precompiled_header_path(const fs::path& dir, std::string_view isa) {
  return dir / (key_for("precompiled header " + precompiled_header_source(), isa) + ".pch.h");
}

std::string precompiled_header_source() { return "#include \"formats/native/gang.h\"\n"; }

std::string untrusted_precompiled_header(const fs::path& header) {
  if (std::string why = untrusted_cache_dir(header.parent_path()); !why.empty()) return why;
  for (const fs::path& p : {header, fs::path(header.string() + ".gch")}) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) return "there is no " + p.string();
    if (!S_ISREG(st.st_mode)) return p.string() + " is not a regular file";
    if (std::string why = ownership_problem(st); !why.empty()) return p.string() + " is not trusted: " + why;
  }
  return {};
}

// ---- loading -------------------------------------------------------------------

namespace {

// The runtime's side of the ABI: formats::math's own functions.
int sample_trampoline(void* textures, uint32_t unit, uint32_t target, const smash_native_lookup* l);

const smash_native_runtime kRuntime = {
    SMASH_NATIVE_ABI_VERSION,
    sizeof(smash_native_runtime),
    &formats::math::rcp_accurate,
    &formats::math::rsqrt_accurate,
    &formats::math::sqrt_accurate,
    static_cast<float (*)(float)>(&formats::math::exp2_accurate),
    static_cast<float (*)(float)>(&formats::math::log2_accurate),
    static_cast<float (*)(float, float)>(&formats::math::pow_accurate),
    static_cast<float (*)(float)>(&formats::math::sin_accurate),
    static_cast<float (*)(float)>(&formats::math::cos_accurate),
    static_cast<void (*)(const float*, float*, size_t)>(&formats::math::exp2_accurate),
    static_cast<void (*)(const float*, float*, size_t)>(&formats::math::log2_accurate),
    static_cast<void (*)(const float*, const float*, float*, size_t)>(&formats::math::pow_accurate),
    static_cast<void (*)(const float*, float*, size_t)>(&formats::math::sin_accurate),
    static_cast<void (*)(const float*, float*, size_t)>(&formats::math::cos_accurate),
    &formats::math::exp2_fast,
    &formats::math::log2_fast,
    &formats::math::pow_fast,
    &formats::math::sin_fast,
    &formats::math::cos_fast,
    &formats::math::round_to_half,
    static_cast<float (*)(float, float, float)>(&formats::math::perlin_noise),
    static_cast<double (*)(double, double, double)>(&formats::math::perlin_noise),
    static_cast<void (*)(const float*, const float*, const float*, float*, size_t)>(&formats::math::perlin_noise),
    static_cast<void (*)(const double*, const double*, const double*, double*, size_t)>(&formats::math::perlin_noise),
    &sample_trampoline,
};

// A loaded object; dlclose'd when the last engine or worker using it goes.
struct Library {
  void* handle = nullptr;
  const smash_native_program* program = nullptr;
  std::string path;
  ~Library() {
    if (handle) ::dlclose(handle);
  }
};

// Opens `path` (not following a symbolic link when `from_cache`), checks
// what it is and who may write it, and loads it through its descriptor, so
// the file checked is the file loaded.
std::shared_ptr<Library> load_object(const fs::path& path, bool from_cache, std::string* why_not,
                                     const std::string& entry_suffix = {}) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (from_cache ? O_NOFOLLOW : 0));
  if (fd < 0) {
    *why_not = errno == ENOENT ? "there is no " + path.string()
                               : "cannot open " + path.string() + ": " + std::strerror(errno);
    return nullptr;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    *why_not = path.string() + " is not a regular file";
    return nullptr;
  }
  if (from_cache) {
    if (std::string p = ownership_problem(st); !p.empty()) {
      *why_not = path.string() + " is not trusted: " + p;
      return nullptr;
    }
  } else if (st.st_mode & S_IWOTH) {
    *why_not = path.string() + " is not trusted: anyone may write it";
    return nullptr;
  }
  auto lib = std::make_shared<Library>();
  lib->path = path.string();
  const std::string by_fd = "/proc/self/fd/" + std::to_string(fd);
  lib->handle = ::dlopen(by_fd.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) {
    const char* e = ::dlerror();
    *why_not = "cannot load " + path.string() + ": " + (e ? e : "dlopen failed");
    return nullptr;
  }
  const std::string symbol = SMASH_NATIVE_ENTRY + entry_suffix;
  auto entry = reinterpret_cast<smash_native_entry_fn>(::dlsym(lib->handle, symbol.c_str()));
  if (!entry) {
    *why_not = path.string() + " is not a SMASH native object (no " + symbol + ")";
    return nullptr;
  }
  lib->program = entry(&kRuntime);
  if (!lib->program) {
    *why_not = path.string() + " refused this runtime's ABI (version " + std::to_string(SMASH_NATIVE_ABI_VERSION) + ")";
    return nullptr;
  }
  return lib;
}

// ---- the engine ----------------------------------------------------------------

struct SampleContext {
  TextureUnits* textures = nullptr;
  Precision precision = Precision::Accurate;  // the level's mode: its lookups' LOD rule (SPEC 7.6)
  std::exception_ptr error;
};

int sample_trampoline(void* context, uint32_t unit, uint32_t target, const smash_native_lookup* l) {
  auto* c = static_cast<SampleContext*>(context);
  try {
    LookupArgs a;
    a.lanes = l->lanes;
    a.explicit_derivatives = l->explicit_derivatives != 0;
    a.bias = l->bias;
    a.active = l->active;
    a.precision = c->precision;
    for (int k = 0; k < 4; ++k) {
      a.coord[k] = l->coord[k];
      a.ddx[k] = l->ddx[k];
      a.ddy[k] = l->ddy[k];
      a.out[k] = l->out[k];
    }
    c->textures->sample(unit, formats::TextureTarget(target), a);
    return 0;
  } catch (...) {
    c->error = std::current_exception();
    return 1;
  }
}

struct NativeCode {
  std::shared_ptr<Library> library;
  smash_native_run_fn run = nullptr;
  std::vector<formats::Instruction> code;  // for error messages
};

class NativeWorker final : public LevelWorker {
 public:
  NativeWorker(std::shared_ptr<const LevelShape> shape, std::shared_ptr<const NativeCode> code)
      : LevelWorker(std::move(shape)), code_(std::move(code)) {}

 protected:
  void execute(Batch& b, std::span<const formats::Vec4> constants, TextureUnits* textures, Stats* stats) override {
    constants_.resize(shape().constants * 4);
    for (size_t k = 0; k < shape().constants; ++k)
      for (int c = 0; c < 4; ++c) constants_[4 * k + size_t(c)] = constants[k][size_t(c)];
    b.killed.assign(b.count, 0);
    SampleContext sc{textures, shape().precision, nullptr};
    smash_native_run run{};
    run.inputs = b.inputs.data();
    run.outputs = b.outputs.data();
    run.live = b.live.empty() ? nullptr : b.live.data();
    run.killed = b.killed.data();
    run.count = b.count;
    run.constants = constants_.data();
    run.textures = &sc;
    run.budget = shape().options.instruction_budget;
    const int status = code_->run(&kRuntime, &run);
    if (status == SMASH_NATIVE_SAMPLE_FAILED && sc.error) std::rethrow_exception(sc.error);
    if (status == SMASH_NATIVE_BUDGET_EXCEEDED) {
      const size_t pc = std::min<size_t>(run.fault_pc, code_->code.size() - 1);
      throw_budget_exceeded(shape(), code_->code[pc], pc);
    }
    if (status != SMASH_NATIVE_OK)
      throw MachineError("program '" + shape().name + "' level " + std::to_string(shape().level) +
                         ": its native code failed (status " + std::to_string(status) + ")");
    if (stats) {
      stats->batches += run.gangs;
      stats->lanes += b.count;
      stats->instructions += run.instructions;
      stats->lane_instructions += run.lane_instructions;
      stats->lanes_killed += run.lanes_killed;
      stats->texture_lookups += run.texture_lookups;
    }
  }

 private:
  std::shared_ptr<const NativeCode> code_;
  std::vector<float> constants_;
};

class NativeEngine final : public LevelEngine {
 public:
  NativeEngine(std::shared_ptr<const LevelShape> shape, std::shared_ptr<const NativeCode> code)
      : LevelEngine(std::move(shape)), code_(std::move(code)) {}
  EngineKind kind() const override { return EngineKind::Native; }
  std::unique_ptr<LevelWorker> make_worker() const override {
    return std::make_unique<NativeWorker>(shared_shape(), code_);
  }

 private:
  std::shared_ptr<const NativeCode> code_;
};

// The best object for `sha` this CPU can run: from `object_path`, or from
// the cache (best ISA first).
std::shared_ptr<Library> find_object(const std::string& sha, const std::string& object_path, std::string* why_not,
                                     const std::string& entry_suffix) {
  if (!object_path.empty()) {
    std::shared_ptr<Library> lib = load_object(object_path, false, why_not, entry_suffix);
    if (lib && !cpu_supports(lib->program->isa)) {
      *why_not = object_path + " was built for " + lib->program->isa + ", which this CPU does not have";
      return nullptr;
    }
    return lib;
  }
  const fs::path dir = cache_dir();
  if (std::string why = untrusted_cache_dir(dir); !why.empty()) {
    *why_not = why;
    return nullptr;
  }
  std::vector<std::string> order = isas();
  std::string misses;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (!cpu_supports(*it)) continue;
    std::string why;
    const fs::path p = dir / (object_key(sha, *it) + ".so");
    if (std::shared_ptr<Library> lib = load_object(p, true, &why)) return lib;
    misses += (misses.empty() ? "" : "; ") + why;
  }
  *why_not = "no native object for it in the cache " + dir.string() + " (" + misses + ")";
  return nullptr;
}

}  // namespace

std::unique_ptr<LevelEngine> make_native_engine(const formats::Module& m, uint32_t level, std::string name,
                                                Precision precision, UnitOptions options,
                                                const std::string& object_path, std::string* why_not,
                                                const std::string& entry_suffix) {
  auto shape = std::make_shared<const LevelShape>(LevelShape::of(m, level, name, precision, options));
  const std::string sha = program_sha256(m);
  std::shared_ptr<Library> lib = find_object(sha, object_path, why_not, entry_suffix);
  if (!lib) return nullptr;
  const smash_native_program& p = *lib->program;
  if (p.abi_version != SMASH_NATIVE_ABI_VERSION || p.gang != kGang || kEmitterVersion != p.emitter_version) {
    *why_not = lib->path + " was made by another emitter (" + std::string(p.emitter_version) + ", ABI " +
               std::to_string(p.abi_version) + "); rebuild it with this shc";
    return nullptr;
  }
  if (sha != p.program_sha256) {
    *why_not = lib->path + " holds the native code of another program (SHA-256 " + p.program_sha256 + ", not " + sha + ")";
    return nullptr;
  }
  const formats::Level& l = find_level(m, level, name);
  for (uint32_t k = 0; k < p.level_count; ++k) {
    const smash_native_level& nl = p.levels[k];
    if (nl.level != level) continue;
    if (nl.inputs != shape->inputs || nl.outputs != shape->outputs || nl.constants != shape->constants) break;
    auto code = std::make_shared<NativeCode>();
    code->library = lib;
    code->run = nl.run[size_t(precision)];
    code->code = l.program.code;
    if (!code->run) break;
    return std::make_unique<NativeEngine>(shape, std::move(code));
  }
  *why_not = lib->path + " has no code for level " + std::to_string(level) + " in precision " +
             std::string(precision_name(precision));
  return nullptr;
}

}  // namespace smash::native
