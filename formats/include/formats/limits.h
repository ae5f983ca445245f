// Resource limits a reader enforces, so a hostile artifact cannot make the
// runtime allocate without bound. Each has a default; a host that needs more
// passes its own Limits to read_smb.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace formats {

struct Limits {
  uint64_t max_file_bytes = 64u << 20;        // a whole .smb
  uint32_t max_section_bytes = 16u << 20;     // one section's payload
  uint32_t max_instructions = 65536;          // per program
  uint32_t max_temps = 4096;                  // per program
  uint32_t max_constants = 16384;             // constant registers
  uint32_t max_texture_units = 32;
  uint32_t max_string_bytes = 4096;           // names, producer, file paths
  uint32_t max_attributes = 16384;
  uint32_t max_debug_entries = 1u << 20;
};

// The fields of Limits by name, for the hosts and tools that change them by
// name (`shc --limit NAME=VALUE`, smash_set_limit of the C ABI): one table,
// so every front end accepts the same names and values (docs/limits.md).

// The names, in the order of the fields above (views of NUL-terminated
// strings of static storage: a C ABI can hand them out as they are).
std::span<const std::string_view> limit_names();
// "max_file_bytes, max_section_bytes, ...": the names for a message.
std::string limit_names_list();

// A name that is not a field, or a value out of the field's range.
class LimitError : public std::invalid_argument {
 public:
  enum class Kind { UnknownName, BadValue };
  LimitError(Kind kind, const std::string& what) : std::invalid_argument(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// The largest value `name` takes (2^40 for max_file_bytes: a reader holds a
// whole file in memory; 2^32 - 1 for the 32-bit fields); the smallest is 1.
// Throws LimitError (UnknownName) for a name that is not a field.
uint64_t max_limit_value(std::string_view name);
// Sets the field `name` of `limits` to `value`. Throws LimitError, naming the
// field and listing the valid names (UnknownName) or the valid range
// (BadValue), and leaves `limits` unchanged.
void set_limit(Limits& limits, std::string_view name, uint64_t value);
// The value of the field `name`; throws LimitError (UnknownName).
uint64_t get_limit(const Limits& limits, std::string_view name);

// The hard limits of format version 1 (not configurable): register indices
// are 16 bits, packets hold 255 words, two levels (vertex, fragment).
inline constexpr uint32_t kMaxLevels = 2;
inline constexpr uint32_t kMaxRegisterIndex = 0xFFFF;

}  // namespace formats
