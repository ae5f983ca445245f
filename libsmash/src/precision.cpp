#include "smash/precision.h"

namespace smash {
namespace {
constexpr std::string_view kNames[] = {"reference", "accurate", "fast", "half"};
}

std::string_view precision_name(Precision p) { return kNames[int(p)]; }

std::optional<Precision> precision_from_name(std::string_view name) {
  for (int i = 0; i < 4; ++i)
    if (kNames[i] == name) return Precision(i);
  return std::nullopt;
}

}  // namespace smash
