// Precision modes of the SMASH machine, chosen per render for the same
// artifact (docs/precision.md gives the bounds).
#pragma once

#include <optional>
#include <string_view>

namespace smash {

enum class Precision {
  Reference,  // every operation in fp64: the ground truth
  Accurate,   // fp32; transcendentals within documented ULP bounds (<= Vulkan's)
  Fast,       // fp32 with cheap approximations and flush-to-zero
  Half,       // fp32 arithmetic, fp16 storage of temporaries and outputs
};

std::string_view precision_name(Precision p);  // "reference" "accurate" "fast" "half"
std::optional<Precision> precision_from_name(std::string_view name);

}  // namespace smash
