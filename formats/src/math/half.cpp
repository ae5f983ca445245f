// fp16 storage: float -> IEEE 754 binary16 (round to nearest, ties to even)
// -> float, done on the float's bits so no host half type is needed.
#include "formats/semantics/math.h"

#include <bit>
#include <cstdint>

namespace formats::math {

float round_to_half(float x) {
  const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
  const std::uint32_t sign = b & 0x80000000u;
  std::uint32_t mag = b & 0x7fffffffu;
  if (mag > 0x7f800000u) return std::bit_cast<float>(b | 0x00400000u);  // NaN stays (quiet) NaN
  if (mag >= 0x477ff000u) return std::bit_cast<float>(sign | 0x7f800000u);  // >= 65520 (or inf): inf
  if (mag < 0x38800000u) {
    // Below 2^-14: half subnormals, multiples of 2^-24. Adding 0.5 (whose
    // float ulp is 2^-24) rounds to that grid, ties to even, exactly.
    const float a = std::bit_cast<float>(mag);
    const float r = (a + 0.5f) - 0.5f;
    return std::bit_cast<float>(sign | std::bit_cast<std::uint32_t>(r));
  }
  // Normal halfs: keep 10 of the 23 fraction bits, round to nearest even; a
  // carry into the exponent is the correct result (up to 65504).
  mag += 0x0fffu + ((mag >> 13) & 1u);
  mag &= ~0x1fffu;
  return std::bit_cast<float>(sign | mag);
}

}  // namespace formats::math
