// shc native: compiles SMASH artifacts to native code (docs/native.md).
//
// For each artifact and instruction set it writes the emitter's C++
// (smash/native.h), compiles it with the pinned flags into a shared object
// and puts it in the per-user cache under its key, where the runtime looks;
// or, with -o, at a path the user names (and later gives the runtime). The
// compilers run in parallel, one per core. `shc build` calls this for the
// artifacts it writes.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "commands.h"
#include "formats/smb.h"
#include "native_build.h"
#include "smash/native.h"
#include "toolchain.h"

namespace shc {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what, int code = 1) {
  std::cerr << "shc native: " << what << "\n";
  throw Exit{code};
}

// One object: its source in one or more parts (smash/native.h,
// generate_sources), each compiled by a compiler of its own, then linked.
struct Job {
  std::string artifact;
  std::string isa;
  std::vector<fs::path> sources, parts;  // parts: the relocatable objects, when more than one source
  fs::path object, destination;
  size_t parts_left = 0;  // parts not yet compiled
  bool failed = false;
};

// A compiler run: part `part` of job `job`, or its link (part -1).
struct Step {
  size_t job;
  int part;
};

// Starts the compiler for one step (reading the precompiled header
// `precompiled` where not ""); returns its pid.
pid_t start_step(const Job& j, int part, const std::vector<std::string>& includes, const std::string& precompiled,
                 bool verbose) {
  const smash::native::Toolchain& tc = smash::native::toolchain();
  std::vector<std::string> argv{tc.compiler}, args;
  if (part < 0) {
    std::vector<std::string> parts;
    for (const fs::path& p : j.parts) parts.push_back(p.string());
    args = tc.link_arguments(j.isa, parts, j.object.string());
  } else if (j.sources.size() == 1) {
    args = tc.compile_arguments(j.isa, includes, j.sources[0].string(), j.object.string(), precompiled);
  } else {
    args = tc.compile_part_arguments(j.isa, includes, j.sources[part].string(), j.parts[part].string(), precompiled);
  }
  argv.insert(argv.end(), args.begin(), args.end());
  return start_process(argv, verbose);
}

// The precompiled header of each instruction set the jobs compile for
// (smash/native.h, docs/native.md "Build cost"): taken from the cache
// where it is there and trusted, else built in `work` (the compilers in
// parallel, before the objects' own) and moved into the cache. "" for an
// instruction set without one (no trusted cache folder, or its build
// failed): the object is the same without it, only slower to compile.
std::map<std::string, std::string> precompiled_headers(const std::vector<Job>& jobs, const fs::path& work,
                                                       const std::vector<std::string>& includes, bool verbose) {
  std::map<std::string, std::string> found;
  for (const Job& j : jobs) found[j.isa] = "";
  const fs::path cache = smash::native::cache_dir();
  if (!smash::native::untrusted_cache_dir(cache).empty()) return found;
  struct Build {
    std::string isa;
    fs::path header, destination;
    pid_t pid;
  };
  std::vector<Build> builds;
  const smash::native::Toolchain& tc = smash::native::toolchain();
  std::set<std::string> seen;
  for (const Job& j : jobs) {
    if (!seen.insert(j.isa).second) continue;
    const fs::path destination = smash::native::precompiled_header_path(cache, j.isa);
    if (smash::native::untrusted_precompiled_header(destination).empty()) {
      found[j.isa] = destination.string();
      continue;
    }
    const fs::path header = work / ("precompiled-" + std::to_string(builds.size()) + ".h");
    std::ofstream(header) << smash::native::precompiled_header_source();
    std::vector<std::string> argv{tc.compiler};
    for (std::string& a : tc.precompile_arguments(j.isa, includes, header.string(), header.string() + ".gch"))
      argv.push_back(std::move(a));
    builds.push_back({j.isa, header, destination, start_process(argv, verbose)});
  }
  for (const Build& b : builds) {
    int status = 0;
    while (::waitpid(b.pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::error_code ec;
    const fs::path compiled = b.header.string() + ".gch", compiled_destination = b.destination.string() + ".gch";
    // Only its owner may write it (the runtime's rule for objects); the
    // header first, so that a compiled form is never seen without it.
    const bool built = exit_status(status) == 0 && ::chmod(b.header.c_str(), 0600) == 0 &&
                       ::chmod(compiled.c_str(), 0600) == 0;
    if (built) fs::rename(b.header, b.destination, ec);
    if (built && !ec) fs::rename(compiled, compiled_destination, ec);
    if (!built || ec) {
      if (verbose) std::cerr << "shc native: no precompiled header for " << b.isa << " (compiling without one)\n";
      continue;
    }
    found[b.isa] = b.destination.string();
  }
  return found;
}

struct NativeCli {
  std::vector<std::string> files;
  std::string output;
  std::string isa = "host";
  bool verbose = false;
};

}  // namespace

void build_native(const std::vector<std::string>& artifacts, const NativeOptions& o) {
  const std::vector<std::string> all = smash::native::isas();
  std::vector<std::string> isas;
  if (o.isa == "all") {
    isas = all;
  } else if (o.isa == "host") {
    isas = {all.front()};
    for (const std::string& i : all)
      if (smash::native::cpu_supports(i)) isas = {i};
  } else if (std::find(all.begin(), all.end(), o.isa) != all.end()) {
    isas = {o.isa};
  } else {
    std::string names;
    for (const std::string& i : all) names += ", " + i;
    fail("--isa " + o.isa + ": not an instruction set; use all, host" + names, 2);
  }
  if (!o.output.empty() && (artifacts.size() != 1 || isas.size() != 1))
    fail("-o names one object: give one artifact and one --isa (host, or an instruction set)", 2);

  fs::path cache;
  if (o.output.empty()) {
    cache = smash::native::cache_dir();
    try {
      smash::native::prepare_cache_dir(cache);
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  // The work folder: in the cache (so the rename into place is atomic and
  // the object is never seen half-written), or beside -o's file.
  const fs::path work_parent = o.output.empty() ? cache : fs::absolute(o.output).parent_path();
  std::string pattern = (work_parent / "native.tmp.XXXXXX").string();
  if (!::mkdtemp(pattern.data()))
    fail("cannot create a work folder in " + work_parent.string() + ": " + std::strerror(errno));
  const fs::path work = pattern;
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{work};

  // A folder stands for the .smb files in it (sh_add_shaders passes its
  // OUTPUT_DIR).
  std::vector<std::string> files;
  for (const std::string& a : artifacts) {
    std::error_code ec;
    if (!fs::is_directory(a, ec)) {
      files.push_back(a);
      continue;
    }
    std::vector<std::string> in_dir;
    for (const fs::directory_entry& e : fs::directory_iterator(a, ec))
      if (e.path().extension() == ".smb" && e.is_regular_file(ec)) in_dir.push_back(e.path().string());
    std::sort(in_dir.begin(), in_dir.end());
    files.insert(files.end(), in_dir.begin(), in_dir.end());
  }
  if (!o.output.empty() && files.size() != 1)
    fail("-o names one object: give one artifact and one --isa (host, or an instruction set)", 2);
  // Every core busy: where there are fewer objects than cores, each
  // object's modes are split over several compilers (1 to 4), which only
  // adds a link and the headers' parse where cores would idle.
  const size_t parallel = std::max<size_t>(1, std::thread::hardware_concurrency());
  std::vector<Job> jobs;
  std::vector<std::pair<formats::Module, size_t>> pending;  // module, index into jobs
  for (const std::string& file : files) {
    formats::ReadOptions ro;
    ro.limits = reader_limits();
    ro.source_name = file;
    formats::Module m;
    try {
      m = formats::read_smb(formats::read_file_bytes(file, ro.limits.max_file_bytes), ro);
    } catch (const std::exception& e) {
      fail(std::string(e.what()) + " (nothing compiled)");
    }
    for (const std::string& isa : isas) {
      Job j;
      j.artifact = file;
      j.isa = isa;
      j.destination = o.output.empty() ? smash::native::cache_path(m, isa) : fs::path(o.output);
      std::error_code ec;
      if (o.output.empty() && fs::exists(j.destination, ec)) {
        if (o.verbose) std::cerr << "shc native: " << file << " (" << isa << ") up to date: " << j.destination.string() << "\n";
        continue;
      }
      j.object = work / (std::to_string(jobs.size()) + ".so");
      pending.emplace_back(m, jobs.size());
      jobs.push_back(std::move(j));
    }
  }
  if (jobs.empty()) return;
  const uint32_t parts = static_cast<uint32_t>(std::clamp<size_t>(parallel / jobs.size(), 1, 4));
  for (const auto& [m, index] : pending) {
    Job& j = jobs[index];
    const std::vector<std::string> sources =
        smash::native::generate_sources(m, j.isa, fs::path(j.artifact).filename().string(), parts);
    for (size_t k = 0; k < sources.size(); ++k) {
      const std::string stem = std::to_string(index) + (sources.size() > 1 ? "-" + std::to_string(k) : "");
      j.sources.push_back(work / (stem + ".cpp"));
      if (sources.size() > 1) j.parts.push_back(work / (stem + ".o"));
      std::ofstream out(j.sources.back());
      out << sources[k];
      if (!out) fail("cannot write " + j.sources.back().string());
    }
    j.parts_left = sources.size();
  }
  const Toolchain tc = find_toolchain(o.verbose);
  const std::map<std::string, std::string> precompiled = precompiled_headers(jobs, work, tc.includes, o.verbose);
  std::vector<Step> ready;
  for (size_t k = 0; k < jobs.size(); ++k)
    for (size_t p = 0; p < jobs[k].sources.size(); ++p) ready.push_back({k, static_cast<int>(p)});
  std::reverse(ready.begin(), ready.end());  // taken from the back: in the order of the jobs
  std::map<pid_t, Step> running;
  size_t failed = 0;
  auto install = [&](Job& j) {
    // Only its owner may write it: the runtime refuses anything else.
    ::chmod(j.object.c_str(), 0700);
    std::error_code ec;
    fs::rename(j.object, j.destination, ec);
    if (ec) {
      std::cerr << "shc native: cannot move the object to " << j.destination.string() << ": " << ec.message() << "\n";
      ++failed;
      return;
    }
    std::cout << "native " << j.artifact << " (" << j.isa << "): " << j.destination.string() << "\n";
  };
  while (!ready.empty() || !running.empty()) {
    while (!ready.empty() && running.size() < parallel) {
      const Step s = ready.back();
      ready.pop_back();
      running[start_step(jobs[s.job], s.part, tc.includes, precompiled.at(jobs[s.job].isa), o.verbose)] = s;
    }
    int status = 0;
    const pid_t done = ::wait(&status);
    if (done < 0) {
      if (errno == EINTR) continue;
      break;
    }
    auto it = running.find(done);
    if (it == running.end()) continue;
    const Step s = it->second;
    running.erase(it);
    Job& j = jobs[s.job];
    if (exit_status(status) != 0) {
      if (s.part < 0)
        std::cerr << "shc native: linking the native code of " << j.artifact << " (" << j.isa << ") failed\n";
      else
        std::cerr << "shc native: the C++ compiler failed on the native code of " << j.artifact << " (" << j.isa
                  << "); the generated source was " << j.sources[s.part].string() << "\n";
      if (!j.failed) ++failed;
      j.failed = true;
      continue;
    }
    if (s.part >= 0 && --j.parts_left > 0) continue;
    if (j.failed) continue;
    if (s.part >= 0 && !j.parts.empty()) {
      ready.push_back({s.job, -1});  // every part compiled: link them
      continue;
    }
    install(j);
  }
  if (failed) fail(std::to_string(failed) + " native object(s) not built");
}

void add_native_command(CLI::App& app) {
  auto o = std::make_shared<NativeCli>();
  CLI::App* cmd = app.add_subcommand(
      "native",
      "Compile SMASH artifacts to native code: each level program in every precision mode, for this CPU (or, with "
      "--isa all, for the baseline x86-64 and AVX2), into the per-user cache the runtime loads it from "
      "(docs/native.md)");
  cmd->add_option("files", o->files, ".smb artifacts, or folders of them")->required()->check(CLI::ExistingPath);
  cmd->add_option("-o,--output", o->output,
                  "write the object to this path instead of the cache (one artifact, one --isa); the runtime loads "
                  "it only when the host names it (shc render --native-object)");
  cmd->add_option("--isa", o->isa, "host (the default: the best this CPU has, what its runtime loads), all (both, for a cache that "
                  "CPUs with and without AVX2 share), x86-64 or x86-64-avx2");
  cmd->add_flag("-v,--verbose", o->verbose, "print the compiler commands");
  add_limit_option(cmd);
  cmd->callback([o] {
    NativeOptions n;
    n.output = o->output;
    n.isa = o->isa;
    n.verbose = o->verbose;
    build_native(o->files, n);
  });
}

}  // namespace shc
