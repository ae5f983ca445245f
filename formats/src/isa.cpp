// The opcode table, expanded from isa.def, and the names of ISA enums.
#include "formats/isa.h"

#include <algorithm>
#include <bit>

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

// isa.def's fold column.
constexpr bool Fold = true, Keep = false;

// One word of the reads column.
constexpr SourceReads reads_of(std::string_view w) {
  if (w == "m") return {ReadKind::WriteMask, 0};
  if (w == "t") return {ReadKind::TexCoord, 0};
  if (w == "p") return {ReadKind::ProjCoord, 0};
  if (w == "n") return {ReadKind::NoiseCoord, 0};
  SourceReads r;
  for (char c : w) r.fixed = uint8_t(r.fixed | (1u << (c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : 3)));
  return r;
}

constexpr OpInfo make_info(Opcode op, std::string_view mnemonic, std::string_view operands,
                           uint32_t flags, Feature feature, OpClass cls, std::string_view reads, bool fold) {
  OpInfo info{op, mnemonic, uint8_t(operands.size()), {}, flags, feature, cls, {}, fold};
  for (size_t i = 0; i < operands.size(); ++i) info.operands[i] = kind_of(operands[i]);
  // One reads word per source operand, texture units included (they read
  // nothing: a fixed empty set).
  size_t src = 0;
  for (size_t i = 0; i < operands.size(); ++i) {
    if (operands[i] == 'D' || operands[i] == 'P') continue;
    if (operands[i] == 'T') {
      ++src;
      continue;
    }
    while (!reads.empty() && reads.front() == ' ') reads.remove_prefix(1);
    const size_t end = reads.find(' ');
    info.reads[src++] = reads_of(reads.substr(0, end));
    reads.remove_prefix(end == std::string_view::npos ? reads.size() : end);
  }
  return info;
}

constexpr OpInfo kTable[] = {
#define SMASH_OPCODE(name, code, mnemonic, operands, flags, feature, cls, reads, fold) \
  make_info(Opcode::name, mnemonic, operands, flags, Feature::feature, OpClass::cls, reads, fold),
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

uint8_t OpInfo::source_reads(int src, uint8_t write_mask, uint8_t control) const {
  const SourceReads& r = reads[size_t(src)];
  switch (r.kind) {
    case ReadKind::Fixed: return r.fixed;
    case ReadKind::WriteMask: return uint8_t(write_mask & 0xF);
    case ReadKind::TexCoord:
    case ReadKind::ProjCoord: {
      const int dims = texture_target_dims(TextureTarget(control & 3)) + (r.kind == ReadKind::ProjCoord ? 1 : 0);
      return uint8_t((1u << std::min(dims, 4)) - 1u);
    }
    case ReadKind::NoiseCoord: return uint8_t((1u << (control >= 1 && control <= 3 ? control : 3)) - 1u);
  }
  return 0xF;
}

int OpInfo::dot_length() const { return std::popcount(unsigned(reads[0].fixed)); }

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
