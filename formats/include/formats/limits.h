// Resource limits a reader enforces, so a hostile artifact cannot make the
// runtime allocate without bound. Each has a default; a host that needs more
// passes its own Limits to read_smb.
#pragma once

#include <cstdint>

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

// The hard limits of format version 1 (not configurable): register indices
// are 16 bits, packets hold 255 words, two levels (vertex, fragment).
inline constexpr uint32_t kMaxLevels = 2;
inline constexpr uint32_t kMaxRegisterIndex = 0xFFFF;

}  // namespace formats
