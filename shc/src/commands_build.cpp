// shc build: compiles the user's C++ shader sources with the stub mainline
// (libsh_stub) into a generator, caches it, runs it, and reports each
// artifact it writes. docs/shc-build.md.
//
// The generator is compiled with the compiler and flags the project was
// configured with, against libsh in the build tree (when this shc is the
// build tree's) or in the install prefix this shc was installed into. It is
// cached under a SHA-256 of everything that goes into it; a second build with
// nothing changed runs the cached generator without invoking the compiler.
// The optimization level (-O0, -O1) is an argument of the generator's run,
// not of its compilation: one cached generator writes both, and its outputs
// are written afresh by every run, so nothing cached mixes the levels.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "commands.h"
#include "native_build.h"
#include "toolchain.h"
#include "formats/manifest.h"
#include "formats/smb.h"
#include "shc_build_config.h"

namespace shc {
namespace {

namespace fs = std::filesystem;
namespace cfg = build_config;

struct BuildOptions {
  std::vector<std::string> files;
  std::string out_dir;
  std::vector<std::string> params;
  std::string target;
  std::vector<std::string> include_dirs;
  std::vector<std::string> only;
  std::string opt_level = "1";
  bool keep_generator = false;
  bool verbose = false;
  bool native = true;
  std::string native_isa = "host";
};

[[noreturn]] void fail(const std::string& what, int code = 1) {
  std::cerr << "shc build: " << what << "\n";
  throw Exit{code};
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@") ==
                        std::string::npos)
    return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string command_text(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + shell_quote(a);
  return s;
}

fs::path self_exe() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("cannot find the shc executable (/proc/self/exe): " + ec.message());
  return p;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

fs::path cache_root() {
  if (const char* d = std::getenv("SHC_CACHE_DIR"); d && *d) return fs::path(d);
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return fs::path(d) / "shc";
  if (const char* d = std::getenv("HOME"); d && *d) return fs::path(d) / ".cache" / "shc";
  return fs::temp_directory_path() / "shc-cache";
}

std::string read_all(const std::string& path) {
  std::vector<uint8_t> bytes = formats::read_file_bytes(path, 256u << 20);
  return std::string(bytes.begin(), bytes.end());
}

// "mtime-ns size" of a file, or "missing".
std::string stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "missing";
  long long ns = (long long)st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec;
  return std::to_string(ns) + " " + std::to_string((long long)st.st_size);
}

// The files a make-style dependency file (-MMD) names, after the target.
std::vector<std::string> parse_depfile(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  bool after_colon = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '\\' && i + 1 < text.size() && (text[i + 1] == '\n' || text[i + 1] == '\r')) {
      ++i;
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      c = ' ';
    } else if (c == '\\' && i + 1 < text.size() && text[i + 1] == ' ') {
      cur += ' ';
      ++i;
      continue;
    }
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      if (!cur.empty()) {
        if (!after_colon && cur.back() == ':') {
          after_colon = true;
        } else if (after_colon) {
          out.push_back(cur);
        }
        cur.clear();
      }
      if (c == '\n') after_colon = false;
      continue;
    }
    cur += c;
  }
  if (after_colon && !cur.empty()) out.push_back(cur);
  return out;
}

// The headers a cached generator was compiled from, with their stamps:
// any change means a rebuild.
bool deps_unchanged(const fs::path& deps_file) {
  std::ifstream in(deps_file);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    size_t tab = line.find('\t');
    if (tab == std::string::npos) return false;
    if (stamp_of(line.substr(tab + 1)) != line.substr(0, tab)) return false;
  }
  return true;
}

void check_out_dir(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) fail("cannot create the output directory '" + dir + "': " + ec.message() + "; give -o a writable directory", 2);
  }
  if (!fs::is_directory(dir, ec)) fail("the output path '" + dir + "' is not a directory; give -o a directory", 2);
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    fail("the output directory '" + dir + "' is not writable: " + std::strerror(errno), 2);
}

// Through formats::write_file_atomic (an unpredictable temporary, O_EXCL |
// O_NOFOLLOW, renamed), as every write of the toolchain.
void copy_atomic(const fs::path& from, const fs::path& to) {
  try {
    std::vector<uint8_t> bytes = formats::read_file_bytes(from.string(), uint64_t(1) << 30);
    formats::write_file_atomic(to.string(), bytes);
  } catch (const formats::FormatError& e) {
    fail("cannot write " + to.string() + ": " + e.what());
  }
  // The copy keeps the permissions of the original (a generator stays executable).
  std::error_code ec;
  fs::permissions(to, fs::status(from, ec).permissions(), ec);
  if (ec) fail("cannot set the permissions of " + to.string() + ": " + ec.message());
}

// Removes the half-built entries of shc builds that were killed
// ("KEY.tmp.PID" whose process is gone).
void sweep_stale(const fs::path& root) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
    std::string name = e.path().filename().string();
    size_t at = name.rfind(".tmp.");
    if (at == std::string::npos) continue;
    long pid = std::strtol(name.c_str() + at + 5, nullptr, 10);
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

// Compiles and links the generator into the cache (or finds it there);
// returns its path.
fs::path build_generator(const BuildOptions& o, const Toolchain& t) {
  std::vector<std::string> common = cfg::cxx_flags;
  for (const std::string& d : o.include_dirs) common.push_back("-I" + d);
  for (const std::string& d : t.includes) common.push_back("-I" + d);

  // The key: every input of the generator that shc can see up front.
  std::string key_text = "shc-build 1\nlibsh " SH_SMASH_VERSION "\ncompiler " + cfg::cxx_compiler + " " +
                         stamp_of(cfg::cxx_compiler) + "\n";
  for (const std::string& f : common) key_text += "flag " + f + "\n";
  for (const std::string& d : o.include_dirs) key_text += "include " + fs::absolute(d).string() + "\n";
  for (const std::string& l : t.libs) key_text += "lib " + l + " " + stamp_of(l) + "\n";
  for (const std::string& l : cfg::system_libs) key_text += "syslib " + l + "\n";
  fs::path cwd = fs::current_path();
  for (const std::string& f : o.files) {
    std::string bytes;
    try {
      bytes = read_all(f);
    } catch (const std::exception& e) {
      fail(std::string("cannot read ") + f + ": " + e.what(), 2);
    }
    key_text += "source " + f + " in " + cwd.string() + " " + std::to_string(bytes.size()) + "\n" + bytes + "\n";
  }
  std::string key = formats::sha256_hex(std::span(reinterpret_cast<const uint8_t*>(key_text.data()), key_text.size()));

  fs::path root = cache_root();
  fs::path entry = root / key;
  fs::path generator = entry / "generator";
  std::error_code ec;
  if (fs::exists(generator, ec) && deps_unchanged(entry / "deps")) {
    if (o.verbose) std::cerr << "shc build: generator up to date (cached): " << generator.string() << "\n";
    return generator;
  }
  fs::create_directories(root, ec);
  if (ec) fail("cannot create the cache directory " + root.string() + ": " + ec.message() + " (set SHC_CACHE_DIR)");
  sweep_stale(root);
  fs::path tmp = root / (key + ".tmp." + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) fail("cannot create " + tmp.string() + ": " + ec.message() + " (set SHC_CACHE_DIR)");
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code e;
      if (!p.empty()) fs::remove_all(p, e);
    }
  } cleanup{tmp};

  if (o.verbose) std::cerr << "shc build: compiling the generator (" << entry.string() << ")\n";
  std::vector<std::string> objects;
  std::vector<std::string> depfiles;
  for (size_t i = 0; i < o.files.size(); ++i) {
    std::string obj = (tmp / (std::to_string(i) + ".o")).string();
    std::string dep = (tmp / (std::to_string(i) + ".d")).string();
    std::vector<std::string> argv{cfg::cxx_compiler};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), {"-MMD", "-MF", dep, "-c", o.files[i], "-o", obj});
    int rc = run_process(argv, o.verbose);
    if (rc != 0) fail("the C++ compiler failed on " + o.files[i] + " (exit " + std::to_string(rc) + ")");
    objects.push_back(obj);
    depfiles.push_back(dep);
  }
  std::vector<std::string> link{cfg::cxx_compiler};
  link.insert(link.end(), cfg::cxx_flags.begin(), cfg::cxx_flags.end());
  link.insert(link.end(), objects.begin(), objects.end());
  link.insert(link.end(), {"-o", (tmp / "generator").string()});
  link.insert(link.end(), t.libs.begin(), t.libs.end());
  link.insert(link.end(), cfg::system_libs.begin(), cfg::system_libs.end());
  int rc = run_process(link, o.verbose);
  if (rc != 0) fail("linking the generator failed (exit " + std::to_string(rc) + ")");

  // The headers it was compiled from (the sources are in the key).
  std::string deps;
  for (const std::string& d : depfiles) {
    std::string text;
    try {
      text = read_all(d);
    } catch (const std::exception&) {
      continue;
    }
    for (const std::string& f : parse_depfile(text)) deps += stamp_of(f) + "\t" + f + "\n";
  }
  {
    std::ofstream out(tmp / "deps");
    out << deps;
    if (!out) fail("cannot write " + (tmp / "deps").string());
  }
  for (const std::string& obj : objects) fs::remove(obj, ec);
  // Into place: replace a stale entry; a concurrent build of the same key
  // may have won the race, and its generator is as good as ours.
  fs::remove_all(entry, ec);
  fs::rename(tmp, entry, ec);
  if (ec && !fs::exists(generator)) fail("cannot move the generator into the cache: " + ec.message());
  return generator;
}

// What only shc build knows of how the artifacts are built, for their
// manifests' "provenance" (the generator adds -p, --target and -O): the
// sources it compiled (absolute, with their SHA-256), the compiler and the
// options it compiled them with, this shc's version.
nlohmann::json build_provenance(const BuildOptions& o, const Toolchain& t) {
  nlohmann::json sources = nlohmann::json::array();
  for (const std::string& f : o.files) {
    std::string bytes = read_all(f);
    sources.push_back({{"file", fs::absolute(f).lexically_normal().string()},
                       {"sha256", formats::sha256_hex(std::span(reinterpret_cast<const uint8_t*>(bytes.data()),
                                                                bytes.size()))}});
  }
  std::vector<std::string> options = cfg::cxx_flags;
  for (const std::string& d : o.include_dirs) options.push_back("-I" + fs::absolute(d).lexically_normal().string());
  for (const std::string& d : t.includes) options.push_back("-I" + d);
  return {{"sources", sources},
          {"toolchain",
           {{"shc", SH_SMASH_VERSION},
            {"compiler", cfg::cxx_compiler_version + " (" + cfg::cxx_compiler + ")"},
            {"compile_options", options}}}};
}

// The .smb files in `dir` with their stamps.
std::map<std::string, std::string> artifact_stamps(const std::string& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".smb") out[e.path().string()] = stamp_of(e.path().string());
  return out;
}

void run_build(const BuildOptions& o) {
  // Checked before anything is compiled: a typo must not cost a build.
  if (o.opt_level != "0" && o.opt_level != "1")
    fail("-O" + o.opt_level + ": unknown optimization level '" + o.opt_level +
             "'; the levels are 0 (optimizer off) and 1 (optimizer on, the default): give -O0 or -O1",
         2);
  // A closed pipe on stdout or stderr (shc build ... | head) must not kill
  // shc in the middle of filling the cache; the children get the default.
  std::signal(SIGPIPE, SIG_IGN);
  check_out_dir(o.out_dir);
  Toolchain t = find_toolchain(o.verbose);
  fs::path generator = build_generator(o, t);
  if (o.keep_generator) {
    fs::path kept = fs::path(o.out_dir) / (fs::path(o.files.front()).stem().string() + "-generator");
    copy_atomic(generator, kept);
    std::cout << "kept the generator: " << kept.string() << " (run it with --help)\n";
  }
  std::vector<std::string> argv{generator.string(), "-o", o.out_dir};
  for (const std::string& p : o.params) argv.insert(argv.end(), {"-p", p});
  if (!o.target.empty()) argv.insert(argv.end(), {"--target", o.target});
  for (const std::string& m : o.only) argv.insert(argv.end(), {"--only", m});
  argv.push_back("-O" + o.opt_level);
  argv.insert(argv.end(), {"--provenance", build_provenance(o, t).dump()});  // what the manifests record
  const std::map<std::string, std::string> before = artifact_stamps(o.out_dir);
  int rc = run_process(argv, o.verbose);
  if (rc > 128) fail("the generator was killed by signal " + std::to_string(rc - 128), 1);
  if (rc != 0) throw Exit{rc};
  if (!o.native) return;
  // The artifacts this run wrote: new, or rewritten (every run writes its
  // outputs afresh, so their stamps change).
  std::vector<std::string> written;
  for (const auto& [path, stamp] : artifact_stamps(o.out_dir)) {
    auto it = before.find(path);
    if (it == before.end() || it->second != stamp) written.push_back(path);
  }
  NativeOptions n;
  n.isa = o.native_isa;
  n.verbose = o.verbose;
  build_native(written, n);
}

}  // namespace

// Runs argv (no shell), stdout and stderr inherited; returns the exit
// status, or 128 + the signal that ended it.
pid_t start_process(const std::vector<std::string>& argv, bool verbose) {
  if (verbose) std::cerr << "+ " << command_text(argv) << "\n";
  std::cout << std::flush;
  std::cerr << std::flush;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = ::fork();
  if (pid < 0) fail(std::string("cannot start a process: ") + std::strerror(errno));
  if (pid == 0) {
    std::signal(SIGPIPE, SIG_DFL);
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "shc: cannot run %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  return pid;
}

int exit_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

int run_process(const std::vector<std::string>& argv, bool verbose) {
  const pid_t pid = start_process(argv, verbose);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) fail(std::string("waiting for a process failed: ") + std::strerror(errno));
  return exit_status(status);
}

Toolchain find_toolchain(bool verbose) {
  fs::path exe = self_exe();
  Toolchain t;
  if (same_file(exe, cfg::build_shc)) {
    t.where = "build tree";
    t.includes = cfg::build_includes;
    t.libs = cfg::build_libs;
  } else {
    fs::path prefix = exe.parent_path();
    for (const auto& part : fs::path(cfg::install_bindir)) {
      (void)part;
      prefix = prefix.parent_path();
    }
    t.where = "install at " + prefix.string();
    t.includes = {(prefix / cfg::install_includedir).string()};
    for (const std::string& lib : cfg::install_libs) t.libs.push_back((prefix / cfg::install_libdir / lib).string());
    std::error_code ec;
    if (!fs::exists(prefix / cfg::install_includedir / "sh" / "stub.h", ec))
      fail("cannot find libsh's headers for the shc at " + exe.string() + " (no " +
           (prefix / cfg::install_includedir / "sh/stub.h").string() +
           "); install Sh with `cmake --install BUILD --prefix PREFIX` and run PREFIX/" + cfg::install_bindir +
           "/shc, or run shc from its build tree");
  }
  for (const std::string& lib : t.libs) {
    std::error_code ec;
    if (!fs::exists(lib, ec))
      fail("the library " + lib + " that generators link with is missing (" + t.where +
           "); build the target sh_stub (or reinstall)");
  }
  for (const std::string& d : cfg::dep_includes) t.includes.push_back(d);
  if (verbose) std::cerr << "shc build: libsh from the " << t.where << "\n";
  return t;
}

void add_build_command(CLI::App& app) {
  auto o = std::make_shared<BuildOptions>();
  CLI::App* cmd = app.add_subcommand(
      "build",
      "Compile C++ shader sources (SH_MODULE definitions, #include <sh/stub.h>) into a generator and run it: "
      "writes NAME.smb and NAME.json for each module (docs/shc-build.md)");
  cmd->add_option("files", o->files, "C++ source files")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->out_dir, "output directory (created if missing)")->required();
  cmd->add_option("-p,--param", o->params, "set a parameter the sources declare: NAME=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--target", o->target, "target description (JSON) to compile for")->check(CLI::ExistingFile);
  cmd->add_option("-I", o->include_dirs, "add an include directory for the sources (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--only", o->only, "build only this module (repeatable)")->allow_extra_args(false);
  cmd->add_option("-O", o->opt_level,
                  "optimization level: -O1 (the default) runs the optimizer, -O0 compiles without it. The "
                  "optimizer never changes an image in any precision mode; -O0 is there to check that on "
                  "your shaders (compare `shc dis` and the renders of both)")
      ->type_name("LEVEL")
      ->allow_extra_args(false);
  cmd->add_flag("--keep-generator", o->keep_generator,
                "also copy the compiled generator into the output directory as STEM-generator");
  cmd->add_flag("-v,--verbose", o->verbose, "print the commands run and whether the cached generator was used");
  cmd->add_flag("!--no-native", o->native,
                "do not compile the artifacts to native code (by default each is compiled into the per-user cache "
                "the runtime loads native code from, as `shc native` does)");
  cmd->add_option("--native-isa", o->native_isa, "the instruction sets of the native code: host (the default: the best this CPU "
                  "has), all (for a cache that CPUs of both kinds read), x86-64 or x86-64-avx2");
  cmd->callback([o] { run_build(*o); });
}

std::filesystem::path shc_cache_root() { return cache_root(); }

}  // namespace shc
