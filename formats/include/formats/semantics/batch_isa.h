// The batch forms of math.h (the accurate transcendentals over lanes and
// Perlin noise over lanes) are compiled twice: for baseline x86-64 (SSE2),
// as the rest of the library, and for AVX2, which the public functions run
// where the CPU has it (chosen once, by the CPU's features). Both are the
// same source with the same operations in the same order: no fused
// multiply-add (the AVX2 code is built without FMA, and -ffp-contract=off
// holds anyway) and no instruction that rounds otherwise, so both give the
// same bits for every input; only the vector width differs.
//
// This header names the variants so that tests can run each and compare
// them (tests/smash_math/batch_test.cpp), and holds the one test of the
// CPU's features (cpu_has_avx2) that every second code path of the
// project chooses by: these batches, fast mode's fused MAD rows
// (fma_rows), libsmash's scan conversion and its native objects.
#pragma once

#include <cstddef>

#if defined(__x86_64__) && defined(__GNUC__)
#define SMASH_MATH_HAS_AVX2_BATCHES 1
// AVX2 alone: not "fma", so that no instruction fuses a multiply and an add.
#define SMASH_MATH_AVX2 [[gnu::target("avx2")]]
#else
#define SMASH_MATH_HAS_AVX2_BATCHES 0
#define SMASH_MATH_AVX2
#endif

namespace formats::math::detail {

// Whether this CPU runs code built for AVX2 ([[gnu::target("avx2")]],
// -mavx2) and, with `and_fma`, for AVX2 and FMA together (-mavx2 -mfma:
// fast mode's fused MAD as one instruction). False off x86-64 and where
// the compiler has no __builtin_cpu_supports.
inline bool cpu_has_avx2(bool and_fma) {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx2") && (!and_fma || __builtin_cpu_supports("fma"));
#else
  (void)and_fma;
  return false;
#endif
}

enum class BatchIsa { Baseline, Avx2 };

// Avx2 where this CPU has AVX2 (and the library was built with that
// variant), else Baseline.
inline BatchIsa best_batch_isa() {
#if SMASH_MATH_HAS_AVX2_BATCHES
  if (cpu_has_avx2(false)) return BatchIsa::Avx2;
#endif
  return BatchIsa::Baseline;
}

// The batch forms of the accurate transcendentals compiled for `isa`
// (Baseline where the library has no code for it). Call the Avx2 ones only
// where best_batch_isa() is Avx2.
struct AccurateBatches {
  void (*exp2)(const float*, float*, std::size_t);
  void (*log2)(const float*, float*, std::size_t);
  void (*pow)(const float*, const float*, float*, std::size_t);
  void (*sin)(const float*, float*, std::size_t);
  void (*cos)(const float*, float*, std::size_t);
};
const AccurateBatches& accurate_batches(BatchIsa isa);

// perlin_noise over lanes, for float and double, compiled for `isa`.
struct NoiseBatches {
  void (*noise_f)(const float*, const float*, const float*, float*, std::size_t);
  void (*noise_d)(const double*, const double*, const double*, double*, std::size_t);
};
const NoiseBatches& noise_batches(BatchIsa isa);

}  // namespace formats::math::detail
