// bench_half [check]: formats::math::round_to_half (the half mode's
// rounding on every load and store) in a fixed-length loop over lanes, as
// the half mode's loads and stores run it (16 lanes here; a native gang has
// 64), for baseline x86-64 (SSE2) and AVX2, against
// the CPU's own conversion one lane at a time (F16C vcvtps2ph/vcvtph2ps,
// which GCC does not vectorize), measured in the same run. With `check` it
// also compares round_to_half with the F16C conversion on all 2^32 float
// bit patterns (about 15 s of CPU; too long for ctest, whose half_test checks
// a strided million). A benchmark: it asserts nothing, it reports.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "formats/semantics/math.h"
#include "machine_info.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BENCH_HALF_X86 1
#else
#define BENCH_HALF_X86 0
#endif

namespace {

constexpr uint32_t kLanes = 16;
using Loop = void (*)(float*, const float*);

[[gnu::noinline]] void inline_baseline(float* __restrict d, const float* __restrict s) {
  for (uint32_t i = 0; i < kLanes; ++i) d[i] = formats::math::round_to_half(s[i]);
}

#if BENCH_HALF_X86
[[gnu::noinline, gnu::target("avx2")]] void inline_avx2(float* __restrict d, const float* __restrict s) {
  for (uint32_t i = 0; i < kLanes; ++i) d[i] = formats::math::round_to_half(s[i]);
}
[[gnu::target("f16c")]] inline float f16c_round(float x) {
  return _cvtsh_ss(_cvtss_sh(x, _MM_FROUND_TO_NEAREST_INT));
}
[[gnu::noinline, gnu::target("avx2,f16c")]] void f16c_per_lane(float* __restrict d, const float* __restrict s) {
  for (uint32_t i = 0; i < kLanes; ++i) d[i] = f16c_round(s[i]);
}
#endif

// ns per lane of `loop` over `in` (best of 5 passes).
double time_loop(Loop loop, const std::vector<float>& in, std::vector<float>& out) {
  double best = 1e30;
  for (int pass = 0; pass < 5; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int rep = 0; rep < 50; ++rep)
      for (size_t i = 0; i < in.size(); i += kLanes) loop(out.data() + i, in.data() + i);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, ns / (50.0 * double(in.size())));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const bool check = argc > 1 && std::strcmp(argv[1], "check") == 0;
  std::printf("# bench_half on %s, load average %s\n", bench::cpu_model().c_str(), bench::load_average().c_str());
  // Register values as a shader has them: mostly in [-4, 4], some large.
  std::vector<float> in(16 * 4096), out(in.size());
  uint32_t state = 1;
  for (float& x : in) {
    state = state * 1664525u + 1013904223u;
    x = float(int32_t(state >> 8) - (1 << 23)) * ((state & 15) == 0 ? 0x1p-8f : 0x1p-21f);
  }
  const double base = time_loop(inline_baseline, in, out);
  std::printf("round_to_half, 16-lane loop, baseline x86-64: %.3f ns/lane\n", base);
#if BENCH_HALF_X86
  if (__builtin_cpu_supports("avx2"))
    std::printf("round_to_half, 16-lane loop, AVX2:            %.3f ns/lane\n", time_loop(inline_avx2, in, out));
  if (!__builtin_cpu_supports("f16c") || !__builtin_cpu_supports("avx2")) {
    std::printf("no F16C/AVX2 on this CPU: nothing to compare with\n");
    return 0;
  }
  std::printf("F16C one lane at a time, AVX2:                %.3f ns/lane\n", time_loop(f16c_per_lane, in, out));
  if (check) {
    uint64_t differ = 0;
    for (uint64_t b = 0; b < (uint64_t(1) << 32); ++b) {
      const float x = std::bit_cast<float>(uint32_t(b));
      if (std::bit_cast<uint32_t>(formats::math::round_to_half(x)) != std::bit_cast<uint32_t>(f16c_round(x))) {
        if (differ < 10) std::printf("differs from F16C at 0x%08x\n", uint32_t(b));
        ++differ;
      }
    }
    std::printf("all 2^32 floats: %llu differ from F16C\n", static_cast<unsigned long long>(differ));
  }
#else
  (void)check;
#endif
  return 0;
}
