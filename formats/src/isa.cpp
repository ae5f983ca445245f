// The opcode table, expanded from isa.def, and the names of ISA enums.
#include "formats/isa.h"

#include <algorithm>

namespace formats {
namespace {

constexpr OperandKind kind_of(char c) {
  switch (c) {
    case 'D': return OperandKind::Dst;
    case 'S': return OperandKind::Src;
    case 'T': return OperandKind::TexUnit;
    case 'P': return OperandKind::MatDst;
    default: return OperandKind::MatSrc;  // 'Q'
  }
}

constexpr OpInfo make_info(Opcode op, std::string_view mnemonic, std::string_view operands,
                           uint32_t flags, Feature feature) {
  OpInfo info{op, mnemonic, uint8_t(operands.size()), {}, flags, feature};
  for (size_t i = 0; i < operands.size(); ++i) info.operands[i] = kind_of(operands[i]);
  return info;
}

constexpr OpInfo kTable[] = {
#define SMASH_OPCODE(name, code, mnemonic, operands, flags, feature) \
  make_info(Opcode::name, mnemonic, operands, flags, Feature::feature),
#include "formats/isa.def"
#undef SMASH_OPCODE
};

// code -> table index + 1 (0 = unknown), built at compile time.
constexpr std::array<uint8_t, 256> make_index() {
  std::array<uint8_t, 256> index{};
  for (size_t i = 0; i < std::size(kTable); ++i) index[uint8_t(kTable[i].opcode)] = uint8_t(i + 1);
  return index;
}
constexpr std::array<uint8_t, 256> kIndex = make_index();

constexpr std::string_view kFeatureNames[kFeatureCount] = {
    "none", "derivatives", "noise", "kill", "branching", "texture-3d", "texture-cube"};
constexpr std::string_view kTargetNames[kTextureTargetCount] = {"1D", "2D", "3D", "CUBE"};

}  // namespace

const OpInfo* find_op(uint8_t code) {
  uint8_t i = kIndex[code];
  return i == 0 ? nullptr : &kTable[i - 1];
}

const OpInfo& op_info(Opcode op) { return kTable[kIndex[uint8_t(op)] - 1]; }

const OpInfo* find_op_by_mnemonic(std::string_view mnemonic) {
  for (const OpInfo& info : kTable)
    if (info.mnemonic == mnemonic) return &info;
  return nullptr;
}

const OpInfo* op_table_begin() { return std::begin(kTable); }
const OpInfo* op_table_end() { return std::end(kTable); }

std::string_view feature_name(Feature f) { return kFeatureNames[int(f)]; }

std::optional<Feature> feature_from_name(std::string_view name) {
  for (int i = 1; i < kFeatureCount; ++i)
    if (kFeatureNames[i] == name) return Feature(i);
  return std::nullopt;
}

char reg_file_letter(RegFile f) { return "iocrt"[int(f)]; }

std::string_view texture_target_name(TextureTarget t) { return kTargetNames[int(t)]; }

std::optional<TextureTarget> texture_target_from_name(std::string_view name) {
  for (int i = 0; i < kTextureTargetCount; ++i)
    if (kTargetNames[i] == name) return TextureTarget(i);
  return std::nullopt;
}

int texture_target_dims(TextureTarget t) {
  switch (t) {
    case TextureTarget::Tex1D: return 1;
    case TextureTarget::Tex2D: return 2;
    case TextureTarget::Tex3D: return 3;
    case TextureTarget::Cube: return 3;
  }
  return 0;
}

}  // namespace formats
