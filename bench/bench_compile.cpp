// Compilation speed of the paper's examples: for each, the median time from
// the end of its definition to finished .smb bytes and manifest
// (sh::compile: module assembly, cross-level dead outputs, the optimizer,
// lowering, register allocation, code generation, encoding and the
// manifest's SHA-256), over N runs.
//
// Printed next to a baseline measured in the same run: the same compile
// with the optimizer off, so the ratio is the optimizer's cost. The target
// is under 2 ms per example on this machine (a 2-core VM).
//
//   bench_compile [runs]   (default 200)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "paper_listings.h"

namespace {

double median_ms(const std::function<void()>& f, int runs) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    auto a = std::chrono::steady_clock::now();
    f();
    auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
  listings::Globals g;
  listings::Brdf b;
  auto phong = listings::phong(g);
  listings::Phong modular(g, 32.0, "kd", "ks");
  auto hf0 = listings::brdf_vertex(g);
  auto hf1u = listings::brdf_fragment_unrolled(b);
  auto hf1c = listings::brdf_fragment_conditional(b);
  auto pnm0 = listings::noise_vertex(g);
  auto pnm1 = listings::noise_fragment(g, 4);
  auto pnm8 = listings::noise_fragment(g, 8);
  auto julia = listings::julia(g);
  struct Example {
    const char* name;
    std::vector<ShShader> shaders;
  };
  std::vector<Example> examples = {
      {"phong (5.1.1-2)", {phong.vertex, phong.fragment}},
      {"modular phong (5.1.3)", {modular.shaders().vertex, modular.shaders().fragment}},
      {"brdf unrolled (5.2.2)", {hf0, hf1u}},
      {"brdf SH_IF (5.2.3)", {hf0, hf1c}},
      {"noise 4 octaves (5.3)", {pnm0, pnm1}},
      {"noise 8 octaves (5.3)", {pnm0, pnm8}},
      {"julia (5.4)", {julia.vertex, julia.fragment}},
  };
  sh::CompileOptions plain;
  plain.optimize = false;
  std::printf("%-24s %10s %12s %8s %8s %s\n", "example", "ms", "unoptimized", "ratio", "vs 2ms", "instructions");
  for (const Example& e : examples) {
    size_t instructions = 0;
    double opt = median_ms(
        [&] {
          sh::Artifact a = sh::compile("bench", e.shaders);
          instructions = 0;
          for (const auto& l : a.module.levels) instructions += l.program.code.size();
        },
        runs);
    double base = median_ms([&] { sh::compile("bench", e.shaders, sh::current_target(), plain); }, runs);
    std::printf("%-24s %10.3f %12.3f %7.2fx %7.2fx %zu\n", e.name, opt, base, opt / base, opt / 2.0, instructions);
  }
  return 0;
}
