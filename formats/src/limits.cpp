// The fields of formats::Limits by name: the one table behind `shc --limit`
// and smash_set_limit, so a new field needs a line here and nowhere else.
#include <array>
#include <string>

#include "formats/limits.h"

namespace formats {

namespace {

// Exactly one of `wide` and `narrow` is set, by the type of the field.
struct Field {
  std::string_view name;
  uint64_t Limits::*wide = nullptr;
  uint32_t Limits::*narrow = nullptr;
};

constexpr std::array<Field, 9> kFields = {{
    {"max_file_bytes", &Limits::max_file_bytes, nullptr},
    {"max_section_bytes", nullptr, &Limits::max_section_bytes},
    {"max_instructions", nullptr, &Limits::max_instructions},
    {"max_temps", nullptr, &Limits::max_temps},
    {"max_constants", nullptr, &Limits::max_constants},
    {"max_texture_units", nullptr, &Limits::max_texture_units},
    {"max_string_bytes", nullptr, &Limits::max_string_bytes},
    {"max_attributes", nullptr, &Limits::max_attributes},
    {"max_debug_entries", nullptr, &Limits::max_debug_entries},
}};

// Catches a field added to Limits without its line above.
static_assert(sizeof(Limits) == sizeof(uint64_t) + 8 * sizeof(uint32_t),
              "formats::Limits changed: give every field a line in kFields (formats/src/limits.cpp)");

constexpr std::array<std::string_view, kFields.size()> kNames = [] {
  std::array<std::string_view, kFields.size()> n{};
  for (size_t i = 0; i < kFields.size(); ++i) n[i] = kFields[i].name;
  return n;
}();

const Field& field(std::string_view name) {
  for (const Field& f : kFields)
    if (f.name == name) return f;
  throw LimitError(LimitError::Kind::UnknownName, "unknown limit '" + std::string(name) + "'; the limits are " +
                                                      limit_names_list() + " (docs/limits.md)");
}

// A reader holds a whole file in memory: 1 TiB is far past any artifact, and
// keeps a typo (an extra digit or two) from disabling the bound altogether.
constexpr uint64_t kMaxFileBytes = uint64_t(1) << 40;

uint64_t max_of(const Field& f) { return f.wide ? kMaxFileBytes : 0xFFFFFFFFu; }

}  // namespace

std::span<const std::string_view> limit_names() { return kNames; }

std::string limit_names_list() {
  std::string out;
  for (std::string_view n : kNames) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

uint64_t max_limit_value(std::string_view name) { return max_of(field(name)); }

void set_limit(Limits& limits, std::string_view name, uint64_t value) {
  const Field& f = field(name);
  uint64_t max = max_of(f);
  if (value < 1 || value > max)
    throw LimitError(LimitError::Kind::BadValue, std::string(name) + "=" + std::to_string(value) +
                                                     ": the value must be a whole number from 1 to " +
                                                     std::to_string(max));
  if (f.wide)
    limits.*f.wide = value;
  else
    limits.*f.narrow = uint32_t(value);
}

uint64_t get_limit(const Limits& limits, std::string_view name) {
  const Field& f = field(name);
  return f.wide ? limits.*f.wide : limits.*f.narrow;
}

}  // namespace formats
