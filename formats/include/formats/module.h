// The in-memory form of a SMASH artifact: what a .smb file holds.
//
// libsh builds a Module and writes it; libsmash reads and validates one and
// runs it. Nothing here is derived state: the features an artifact requires,
// the packet plans and the slot counts of matrix attributes are computed from
// these fields when needed.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "formats/isa.h"
#include "formats/packet.h"

namespace formats {

inline constexpr uint16_t kFormatMajor = 1;
inline constexpr uint16_t kFormatMinor = 0;

using Vec4 = std::array<float, 4>;

// A straight-line program: one per level, and the host program.
struct Program {
  uint32_t temp_count = 0;
  std::vector<Instruction> code;
  bool operator==(const Program&) const = default;
};

// One pipeline level: 0 is the vertex level, 1 the fragment level.
struct Level {
  uint32_t level = 0;
  PacketLayout inputs;
  PacketLayout outputs;
  Program program;
  bool operator==(const Level&) const = default;
};

enum class AttributeKind : uint8_t {
  Tuple = 0,          // one register, 1..4 components
  AffineXform = 1,    // 3x4 affine matrix (4 registers, last row 0 0 0 1)
  ProjXform = 2,      // 4x4 projective matrix (4 registers)
  Matrix = 3,         // generic 4x4 matrix (4 registers)
};
inline constexpr int kAttributeKindCount = 4;
std::string_view attribute_kind_name(AttributeKind k);  // "tuple" "affxform3x4" ...
std::optional<AttributeKind> attribute_kind_from_name(std::string_view name);
inline uint32_t attribute_slot_count(AttributeKind k) { return k == AttributeKind::Tuple ? 1 : 4; }

// A named constant-register range. A hidden attribute is computed by the
// host program from others (inverse(modelview), perspective * modelview).
struct AttributeBinding {
  std::string name;
  AttributeKind kind = AttributeKind::Tuple;
  Semantic semantic = Semantic::Param;
  uint8_t components = 4;  // tuples: 1..4; matrices: 4
  uint32_t slot = 0;       // first constant register
  bool hidden = false;
  bool operator==(const AttributeBinding&) const = default;
};

struct TextureBinding {
  std::string name;
  uint32_t unit = 0;
  TextureTarget target = TextureTarget::Tex2D;
  uint8_t channels = 4;  // components a lookup returns before (0,0,0,1) fill
  bool operator==(const TextureBinding&) const = default;
};

inline constexpr uint32_t kHostLevel = 0xFFFFFFFFu;

// Maps one instruction to the source line that created it.
struct DebugLocation {
  uint32_t level = 0;  // kHostLevel for the host program
  uint32_t instruction = 0;
  uint32_t file = 0;  // index into DebugInfo::files
  uint32_t line = 0;
  bool operator==(const DebugLocation&) const = default;
};
struct DebugInfo {
  std::vector<std::string> files;
  std::vector<DebugLocation> locations;
  bool operator==(const DebugInfo&) const = default;
};

struct Producer {
  std::string name = "unknown";
  std::string version = "0";
  bool operator==(const Producer&) const = default;
};

struct Module {
  Producer producer;
  std::vector<Vec4> constants;  // initial values of every constant register
  std::vector<AttributeBinding> attributes;
  std::vector<TextureBinding> textures;
  Program host;                 // recomputes hidden attributes
  std::vector<Level> levels;    // ascending, 0..n-1
  std::optional<DebugInfo> debug;
  bool operator==(const Module&) const = default;
};

// The features the module's code requires, in Feature order; the writer
// stores exactly these names in the header.
std::vector<Feature> required_features(const Module& m);

}  // namespace formats
