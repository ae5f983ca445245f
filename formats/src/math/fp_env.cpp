// The run-time half of fp_env.h: flush-to-zero, denormals-are-zero and the
// rounding mode of the calling thread.
#include "formats/semantics/fp_env.h"

#include <cfenv>
#include <cstdio>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

namespace formats::math {

std::string fp_environment_problem() {
  std::string what;
#if defined(__x86_64__) || defined(__i386__)
  const unsigned csr = _mm_getcsr();
  constexpr unsigned kFlushToZero = 1u << 15, kDenormalsAreZero = 1u << 6;
  if (csr & (kFlushToZero | kDenormalsAreZero)) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04x", csr);
    what = std::string(csr & kFlushToZero ? "flush-to-zero" : "") +
           (csr & kFlushToZero && csr & kDenormalsAreZero ? " and " : "") +
           (csr & kDenormalsAreZero ? "denormals-are-zero" : "") + " is set in this thread's MXCSR (" + buf + ")";
  }
#elif defined(__aarch64__)
  unsigned long fpcr = 0;
  __asm__ volatile("mrs %0, fpcr" : "=r"(fpcr));
  if (fpcr & (1ul << 24)) what = "flush-to-zero (FPCR.FZ) is set in this thread";
#endif
  if (std::fegetround() != FE_TONEAREST)
    what += std::string(what.empty() ? "" : "; ") + "the rounding mode is not round-to-nearest";
  if (what.empty()) return what;
  return what + ": SMASH's arithmetic is IEEE 754 with denormals and round-to-nearest-even (formats/SPEC.md 7.1), "
                "so results would differ from every other host; restore the default floating-point environment "
                "in this thread (for example _mm_setcsr(0x1f80) and fesetround(FE_TONEAREST)) before rendering "
                "or compiling";
}

}  // namespace formats::math
