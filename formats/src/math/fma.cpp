// fma_rows (formats/semantics/math.h): fast mode's fused MAD over rows of
// lanes, for the interpreter, which is built for baseline x86-64: there
// std::fma is a call of the C library's fmaf per lane. Where the CPU has
// FMA, a loop compiled for it (one instruction per lane, vectorized); else
// that call. Both are correctly rounded, so both give the same bits.
#include "formats/semantics/math.h"

#include <cmath>

#include "formats/semantics/batch_isa.h"

namespace formats::math {

namespace {

void fma_rows_libm(const float* a, const float* b, const float* c, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::fma(a[i], b[i], c[i]);
}

#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx2,fma")]] void fma_rows_fma(const float* a, const float* b, const float* c, float* out,
                                             std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::fma(a[i], b[i], c[i]);
}
#endif

using RowsFn = void (*)(const float*, const float*, const float*, float*, std::size_t);

RowsFn choose_fma_rows() {
#if defined(__x86_64__) && defined(__GNUC__)  // fma_rows_fma exists
  if (detail::cpu_has_avx2(true)) return &fma_rows_fma;
#endif
  return &fma_rows_libm;
}

}  // namespace

void fma_rows(const float* a, const float* b, const float* c, float* out, std::size_t n) {
  static const RowsFn rows = choose_fma_rows();
  rows(a, b, c, out, n);
}

}  // namespace formats::math
