// The SMASH instruction set: opcodes, operand encoding, register files.
//
// Everything here is derived from isa.def. The binary encoding of one
// instruction (all words little-endian, 32 bits):
//
//   word 0     31      24 23      16 15       8 7        0
//             +----------+----------+----------+----------+
//             | reserved | control  |  words   |  opcode  |
//             +----------+----------+----------+----------+
//   word 1..n  one word per operand letter of the opcode's row:
//
//   source     31 30 29  28  27        20 19 18  16 15              0
//   (S, T, Q) +-----+---+---+------------+--+------+-----------------+
//             | res |abs|neg|  swizzle   |r | file |      index      |
//             +-----+---+---+------------+--+------+-----------------+
//   dest       31           24 23   20 19 18  16 15                 0
//   (D, P)    +---------------+-------+--+------+--------------------+
//             |   reserved    | mask  |r | file |       index        |
//             +---------------+-------+--+------+--------------------+
//
// "words" is the instruction's total word count (1 + operand letters), so
// a reader in another language can step over an instruction without the
// table. Reserved bits are zero. Swizzle: two bits per destination
// component, x in bits 20-21. Write mask: bit 20 = x ... bit 23 = w.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace formats {

enum class Opcode : uint8_t {
#define SMASH_OPCODE(name, code, mnemonic, operands, flags, feature, cls, reads, fold) name = code,
#include "formats/isa.def"
#undef SMASH_OPCODE
};

// Where an opcode may appear and how it behaves; see isa.def.
enum OpFlag : uint32_t {
  kLevel = 1u << 0,         // allowed in a shader level program
  kHost = 1u << 1,          // allowed in the host program
  kScalar = 1u << 2,        // reads the x component of each source, replicates
  kFragmentOnly = 1u << 3,  // needs a 2x2 quad: levels >= 1 only
  kTexture = 1u << 4,       // control field = TextureTarget
  kProjective = 1u << 5,    // first d coordinates divided by component d (d = target dims)
  kNoiseDim = 1u << 6,      // control field = dimension 1..3
  kIfOpen = 1u << 7,
  kIfElse = 1u << 8,
  kIfClose = 1u << 9,
  kLoopOpen = 1u << 10,
  kLoopBreak = 1u << 11,
  kLoopClose = 1u << 12,
  kQuadRead = 1u << 13,     // reads neighbouring lanes of its quad at fragment levels
};

// How an opcode forms its result (isa.def's class column).
enum class OpClass : uint8_t { PerComponent, Scalar, Dot, Vec3, Quad, Texture, Noise, Effect, Control, Matrix };

// The components one source operand reads (isa.def's reads column): kind
// in the top bits, a fixed component set in bits 0-3.
enum class ReadKind : uint8_t { Fixed, WriteMask, TexCoord, ProjCoord, NoiseCoord };
struct SourceReads {
  ReadKind kind = ReadKind::Fixed;
  uint8_t fixed = 0;  // ReadKind::Fixed: bit c = component c
};

// Capabilities an artifact may require; the .smb header lists them by name
// and a reader refuses one it does not know.
enum class Feature : uint8_t {
  None,
  Derivatives,   // DDX/DDY
  Noise,         // NOISE
  Kill,          // KIL
  Branching,     // IF/ELSE/ENDIF, LOOP/BRK/ENDLOOP
  Texture3D,     // a lookup into a 3D texture
  TextureCube,   // a lookup into a cube map
};
inline constexpr int kFeatureCount = 7;
std::string_view feature_name(Feature f);
std::optional<Feature> feature_from_name(std::string_view name);

enum class OperandKind : uint8_t { Dst, Src, TexUnit, MatDst, MatSrc };

struct OpInfo {
  Opcode opcode;
  std::string_view mnemonic;
  uint8_t operand_count;
  std::array<OperandKind, 5> operands;
  uint32_t flags;
  Feature feature;
  OpClass cls;
  std::array<SourceReads, 4> reads;  // per source operand (S, T, Q), in order
  bool foldable;

  bool has(uint32_t flag) const { return (flags & flag) != 0; }
  // Bit c set: source `src` (0-based among the sources) reads its component
  // c, after swizzle, for an instruction with this write mask and control
  // field. A texture-unit operand reads nothing.
  uint8_t source_reads(int src, uint8_t write_mask, uint8_t control) const;
  // Dot: the number of components of the first source the sum runs over.
  int dot_length() const;
  // The value reaches every written component (Scalar and Dot classes).
  bool replicates() const { return cls == OpClass::Scalar || cls == OpClass::Dot; }
  bool has_dst() const {
    return operand_count > 0 &&
           (operands[0] == OperandKind::Dst || operands[0] == OperandKind::MatDst);
  }
  // The instruction's total size in words.
  uint32_t word_count() const { return 1u + operand_count; }
};

// The table entry for a known opcode code, or nullptr.
const OpInfo* find_op(uint8_t code);
const OpInfo& op_info(Opcode op);
const OpInfo* find_op_by_mnemonic(std::string_view mnemonic);
// Every opcode in table order, for tools that list them.
const OpInfo* op_table_begin();
const OpInfo* op_table_end();

enum class RegFile : uint8_t {
  Input = 0,     // i: unpacked from the incoming packet
  Output = 1,    // o: packed into the outgoing packet
  Constant = 2,  // c: attributes, hidden attributes, literals
  Temp = 3,      // r: temporaries
  TexUnit = 4,   // t: texture units
};
inline constexpr int kRegFileCount = 5;
char reg_file_letter(RegFile f);

enum class TextureTarget : uint8_t { Tex1D = 0, Tex2D = 1, Tex3D = 2, Cube = 3 };
inline constexpr int kTextureTargetCount = 4;
std::string_view texture_target_name(TextureTarget t);  // "1D" "2D" "3D" "CUBE"
std::optional<TextureTarget> texture_target_from_name(std::string_view name);
// The number of coordinate components a lookup into the target uses.
int texture_target_dims(TextureTarget t);

inline constexpr uint8_t kIdentitySwizzle = 0xE4;  // x y z w
inline constexpr uint8_t kFullMask = 0xF;

constexpr int swizzle_component(uint8_t swizzle, int i) { return (swizzle >> (2 * i)) & 3; }

struct DstOperand {
  RegFile file = RegFile::Temp;
  uint16_t index = 0;
  uint8_t mask = kFullMask;
  bool operator==(const DstOperand&) const = default;
};

struct SrcOperand {
  RegFile file = RegFile::Temp;
  uint16_t index = 0;
  uint8_t swizzle = kIdentitySwizzle;
  bool negate = false;
  bool abs = false;
  bool operator==(const SrcOperand&) const = default;
};

// One decoded instruction. Operands follow the row's letters: the
// destination (D or P) in dst when the opcode has one, every other operand
// (S, T, Q) in src in order.
struct Instruction {
  Opcode op = Opcode::Mov;
  uint8_t control = 0;
  DstOperand dst;
  std::array<SrcOperand, 4> src{};
  bool operator==(const Instruction&) const = default;

  const OpInfo& info() const { return op_info(op); }
  int src_count() const { return info().operand_count - (info().has_dst() ? 1 : 0); }
};

// Field packing shared by the encoder and decoder.
namespace encoding {
inline constexpr uint32_t kIndexMask = 0xFFFF;
inline constexpr int kFileShift = 16;
inline constexpr uint32_t kFileMask = 0x7;
inline constexpr int kSwizzleShift = 20;
inline constexpr int kMaskShift = 20;
inline constexpr uint32_t kNegateBit = 1u << 28;
inline constexpr uint32_t kAbsBit = 1u << 29;
inline constexpr uint32_t kSrcReserved = 0xC0080000u;  // bits 31,30,19
inline constexpr uint32_t kDstReserved = 0xFF080000u;  // bits 31-24, 19
inline constexpr uint32_t kWord0Reserved = 0xFF000000u;

inline uint32_t word0(Opcode op, uint8_t control) {
  return uint32_t(op) | (op_info(op).word_count() << 8) | (uint32_t(control) << 16);
}
inline uint32_t dst_word(const DstOperand& d) {
  return d.index | (uint32_t(d.file) << kFileShift) | (uint32_t(d.mask & 0xF) << kMaskShift);
}
inline uint32_t src_word(const SrcOperand& s) {
  return s.index | (uint32_t(s.file) << kFileShift) | (uint32_t(s.swizzle) << kSwizzleShift) |
         (s.negate ? kNegateBit : 0) | (s.abs ? kAbsBit : 0);
}
}  // namespace encoding

}  // namespace formats
