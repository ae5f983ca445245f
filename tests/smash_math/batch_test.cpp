// The lane-parallel (batch) transcendentals against the scalar functions,
// bit for bit: the batch forms run vector code over blocks of lanes and a
// one-lane tail, the scalar ones the one-lane case, so every lane count the
// shader unit passes (64, 8, 1) and counts with a tail are checked.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "formats/semantics/batch_isa.h"
#include "formats/semantics/math.h"

namespace sm = formats::math;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Values where the special cases, the reductions and the scalings change.
std::vector<float> special_values() {
  std::vector<float> v = {0.0f, 1.0f, 2.0f, 3.0f, 0.5f, 0.25f, 1.0000001f, 0.99999994f,
                          kInf, kNaN, std::bit_cast<float>(0x7fa00000u),  // signalling-NaN pattern
                          std::numeric_limits<float>::denorm_min(), 1e-40f, FLT_MIN, FLT_MAX,
                          0x1p23f, 0x1p23f - 0.5f, 0x1p24f, 0x1p24f + 2.0f, 8388609.0f, 16777215.0f,
                          127.99f, 128.0f, 126.0f, 149.0f, 149.5f, 150.0f, 1000.0f, 4096.0f, 4097.0f,
                          1.41421354f, 1.41421368f, 0.785398185f, 1.57079637f, 3.14159274f, 1e10f, 1e30f};
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) v.push_back(-v[i]);
  return v;
}

// Special values, then random bit patterns, then random moderate values.
std::vector<float> inputs(std::uint32_t seed, std::size_t random_count) {
  std::vector<float> v = special_values();
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i < random_count; ++i) v.push_back(std::bit_cast<float>(static_cast<std::uint32_t>(rng())));
  std::uniform_real_distribution<float> moderate(-200.0f, 200.0f);
  for (std::size_t i = 0; i < random_count; ++i) v.push_back(moderate(rng));
  return v;
}

// Lane counts: the shader unit's (64, 8, 1), and counts with a tail.
constexpr std::size_t kLaneCounts[] = {64, 8, 1, 3, 13, 67};

using Scalar1 = float (*)(float);
using Batch1 = void (*)(const float*, float*, std::size_t);

// Runs `batch` over every window of each lane count through `xs`, in place
// and into a separate array, and compares each lane with `scalar`.
void expect_same_as_scalar(const char* name, Batch1 batch, Scalar1 scalar) {
  const std::vector<float> xs = inputs(1, 50000);
  for (std::size_t n : kLaneCounts) {
    std::size_t bad = 0;
    for (std::size_t base = 0; base + n <= xs.size(); base += n) {
      std::vector<float> out(n), in_place(xs.begin() + base, xs.begin() + base + n);
      batch(xs.data() + base, out.data(), n);
      batch(in_place.data(), in_place.data(), n);
      for (std::size_t i = 0; i < n; ++i) {
        const float x = xs[base + i];
        const std::uint32_t want = std::bit_cast<std::uint32_t>(scalar(x));
        if (std::bit_cast<std::uint32_t>(out[i]) != want || std::bit_cast<std::uint32_t>(in_place[i]) != want) {
          if (++bad <= 5)
            ADD_FAILURE() << name << " n=" << n << " x=0x" << std::hex << std::bit_cast<std::uint32_t>(x)
                          << ": batch 0x" << std::bit_cast<std::uint32_t>(out[i]) << ", in place 0x"
                          << std::bit_cast<std::uint32_t>(in_place[i]) << ", scalar 0x" << want;
        }
      }
    }
    EXPECT_EQ(bad, 0u) << name << " n=" << n;
  }
}

}  // namespace

TEST(Batch, Exp2MatchesScalar) { expect_same_as_scalar("exp2", sm::exp2_accurate, sm::exp2_accurate); }
TEST(Batch, Log2MatchesScalar) { expect_same_as_scalar("log2", sm::log2_accurate, sm::log2_accurate); }
TEST(Batch, SinMatchesScalar) { expect_same_as_scalar("sin", sm::sin_accurate, sm::sin_accurate); }
TEST(Batch, CosMatchesScalar) { expect_same_as_scalar("cos", sm::cos_accurate, sm::cos_accurate); }

TEST(Batch, PowMatchesScalar) {
  // Pairs: every special value with every other (negative bases with
  // integer, odd, even and non-integer exponents, +-0, +-inf, NaN, 1,
  // exponents beyond 2^24 and overflowing products), random bit patterns,
  // random bases with integer exponents, and moderate random pairs.
  std::vector<float> x, y;
  const std::vector<float> sp = special_values();
  for (float a : sp)
    for (float b : sp) {
      x.push_back(a);
      y.push_back(b);
    }
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> base(-4.0f, 4.0f), exponent(-60.0f, 60.0f);
  for (int i = 0; i < 40000; ++i) {
    x.push_back(std::bit_cast<float>(static_cast<std::uint32_t>(rng())));
    y.push_back(std::bit_cast<float>(static_cast<std::uint32_t>(rng())));
    x.push_back(base(rng));
    y.push_back(static_cast<float>(static_cast<int>(exponent(rng))));
    x.push_back(base(rng));
    y.push_back(exponent(rng));
    x.push_back(sp[rng() % sp.size()]);
    y.push_back(std::bit_cast<float>(static_cast<std::uint32_t>(rng())));
  }
  for (std::size_t n : kLaneCounts) {
    std::size_t bad = 0;
    for (std::size_t b = 0; b + n <= x.size(); b += n) {
      std::vector<float> out(n), in_place(x.begin() + b, x.begin() + b + n);
      sm::pow_accurate(x.data() + b, y.data() + b, out.data(), n);
      sm::pow_accurate(in_place.data(), y.data() + b, in_place.data(), n);
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t want = std::bit_cast<std::uint32_t>(sm::pow_accurate(x[b + i], y[b + i]));
        if (std::bit_cast<std::uint32_t>(out[i]) != want || std::bit_cast<std::uint32_t>(in_place[i]) != want) {
          if (++bad <= 5)
            ADD_FAILURE() << "pow n=" << n << " x=0x" << std::hex << std::bit_cast<std::uint32_t>(x[b + i])
                          << " y=0x" << std::bit_cast<std::uint32_t>(y[b + i]) << ": batch 0x"
                          << std::bit_cast<std::uint32_t>(out[i]) << ", scalar 0x" << want;
        }
      }
    }
    EXPECT_EQ(bad, 0u) << "pow n=" << n;
  }
}

// The AVX2 build of every batch form against the baseline x86-64 build
// (batch_isa.h), bit for bit, on the inputs above and on noise's random
// coordinates: the public functions run the AVX2 one where the CPU has
// AVX2, so it must be the same function. (Above, the public batch forms
// are also checked against the scalar functions, which are neither.)
TEST(Batch, Avx2BuildMatchesBaselineBuild) {
  namespace d = sm::detail;
  if (d::best_batch_isa() != d::BatchIsa::Avx2) GTEST_SKIP() << "this CPU has no AVX2";
  const d::AccurateBatches &base = d::accurate_batches(d::BatchIsa::Baseline),
                           &avx2 = d::accurate_batches(d::BatchIsa::Avx2);
  ASSERT_NE(base.pow, avx2.pow);
  const std::vector<float> x = inputs(3, 30000), y = inputs(4, 30000);
  const std::size_t n = x.size();
  std::vector<float> a(n), b(n);
  const auto same = [&](const char* name) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i]) && ++bad <= 5)
        ADD_FAILURE() << name << " x=0x" << std::hex << std::bit_cast<std::uint32_t>(x[i]) << ": baseline 0x"
                      << std::bit_cast<std::uint32_t>(a[i]) << ", avx2 0x" << std::bit_cast<std::uint32_t>(b[i]);
    EXPECT_EQ(bad, 0u) << name;
  };
  for (auto f : {&d::AccurateBatches::exp2, &d::AccurateBatches::log2, &d::AccurateBatches::sin,
                 &d::AccurateBatches::cos}) {
    (base.*f)(x.data(), a.data(), n);
    (avx2.*f)(x.data(), b.data(), n);
    same("exp2/log2/sin/cos");
  }
  base.pow(x.data(), y.data(), a.data(), n);
  avx2.pow(x.data(), y.data(), b.data(), n);
  same("pow");
  // Noise: coordinates of every scale (a lattice of moderate values, the
  // special values, random bits), float and double.
  std::vector<float> nx(n), ny(n), nz(n);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coord(-300.0f, 300.0f);
  for (std::size_t i = 0; i < n; ++i) {
    nx[i] = i % 3 == 0 ? x[i] : coord(rng);
    ny[i] = i % 5 == 0 ? y[i] : coord(rng);
    nz[i] = coord(rng);
  }
  d::noise_batches(d::BatchIsa::Baseline).noise_f(nx.data(), ny.data(), nz.data(), a.data(), n);
  d::noise_batches(d::BatchIsa::Avx2).noise_f(nx.data(), ny.data(), nz.data(), b.data(), n);
  same("noise (float)");
  std::vector<double> dx(nx.begin(), nx.end()), dy(ny.begin(), ny.end()), dz(nz.begin(), nz.end()), da(n), db(n);
  d::noise_batches(d::BatchIsa::Baseline).noise_d(dx.data(), dy.data(), dz.data(), da.data(), n);
  d::noise_batches(d::BatchIsa::Avx2).noise_d(dx.data(), dy.data(), dz.data(), db.data(), n);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) bad += std::bit_cast<std::uint64_t>(da[i]) != std::bit_cast<std::uint64_t>(db[i]);
  EXPECT_EQ(bad, 0u) << "noise (double)";
}

namespace {

// Whether the kernel lists `flag` among the CPU's flags (/proc/cpuinfo's
// first "flags" line): the features as the kernel saw them, read without
// the compiler's __builtin_cpu_supports. nullopt where there is no such
// file or line (not Linux on x86).
std::optional<bool> cpuinfo_has(const std::string& flag) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line.substr(line.find(':') + 1));
    for (std::string w; words >> w;)
      if (w == flag) return true;
    return false;
  }
  return std::nullopt;
}

}  // namespace

// The one test of the CPU's features that every second code path chooses
// by (the batches here, fma_rows, scan conversion, native objects): AVX2,
// and AVX2 with FMA, as the kernel reports them.
TEST(Batch, CpuFeaturesAreTheKernelsFlags) {
  namespace d = sm::detail;
  const std::optional<bool> avx2 = cpuinfo_has("avx2"), fma = cpuinfo_has("fma");
#if !defined(__x86_64__)
  GTEST_SKIP() << "not x86-64";
#endif
  if (!avx2 || !fma) GTEST_SKIP() << "no flags line in /proc/cpuinfo";
  EXPECT_EQ(d::cpu_has_avx2(false), *avx2);
  EXPECT_EQ(d::cpu_has_avx2(true), *avx2 && *fma);
  EXPECT_EQ(d::best_batch_isa() == d::BatchIsa::Avx2, *avx2);
}
