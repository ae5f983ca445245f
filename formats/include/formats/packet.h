// Packets and packet layouts (section 3 and 4 of the paper).
//
// A packet is a header word and up to 255 payload words. The header:
//
//   31        24 23     17  16  15        8 7         0
//  +------------+---------+---+-----------+-----------+
//  |   depth    | reserved| B |  length   |   type    |
//  +------------+---------+---+-----------+-----------+
//
// type: PacketType; length: payload words (0..255); B: broadcast over
// parallel streams; depth: the pipeline-depth counter of program downloads
// (a unit decrements a non-zero counter and forwards the packet, and absorbs
// it at zero).
//
// A PacketLayout is the ordered list of parameters a level reads or writes.
// Parameters pack into the payload in declaration order: an f32 component
// takes a word; u16 components take two bytes, u8 components one byte. The
// byte pointer rounds up to the alignment of each component's storage
// (4, 2 or 1) before it is placed, so mixed lengths never straddle a word
// (the paper's "rounded up to the next alignment boundary"). Parameters
// unpack to f32: normalized u8/u16 map 0..max to 0..1, unnormalized ones
// keep their integer value.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace formats {

inline constexpr uint32_t kMaxPacketWords = 255;

enum class PacketType : uint8_t {
  Vertex = 1,          // a vertex: payload packed by the level-0 input layout
  Fragment = 2,        // a fragment: payload packed by a fragment layout
  BeginPrimitive = 3,  // payload word 0: PrimitiveMode
  EndPrimitive = 4,
  ProgramChunk = 5,    // a piece of a program download (depth counter used)
  ConstantUpdate = 6,  // word 0: first slot, then 4 words per slot
  TextureBind = 7,     // word 0: unit, word 1: texture handle
  Flush = 8,
};
std::string_view packet_type_name(PacketType t);

// How the rasterizer assembles the vertices between BeginPrimitive and
// EndPrimitive.
enum class PrimitiveMode : uint32_t { Triangles = 0, TriangleStrip = 1, TriangleFan = 2 };

struct PacketHeader {
  PacketType type = PacketType::Vertex;
  uint8_t length = 0;  // payload words
  bool broadcast = false;
  uint8_t depth = 0;
  bool operator==(const PacketHeader&) const = default;
};
uint32_t encode_packet_header(const PacketHeader& h);
// Throws FormatError (rule packet-header) on an unknown type or reserved bits.
PacketHeader decode_packet_header(uint32_t word);

enum class Storage : uint8_t { F32 = 0, U16 = 1, U8 = 2 };
inline constexpr int kStorageCount = 3;
std::string_view storage_name(Storage s);  // "f32" "u16" "u8"
std::optional<Storage> storage_from_name(std::string_view name);
uint32_t storage_bytes(Storage s);
// The value one component reads back after packing v into storage s and
// unpacking it (f32: v itself; u8/u16: clamped and rounded to the nearest
// code, NaN to 0), as pack_packet followed by unpack_packet gives it.
float storage_round_trip(float v, Storage s, bool normalized);

enum class Semantic : uint8_t { Param = 0, Point = 1, Vector = 2, Normal = 3, Color = 4, TexCoord = 5 };
inline constexpr int kSemanticCount = 6;
std::string_view semantic_name(Semantic s);  // "param" "point" ...
std::optional<Semantic> semantic_from_name(std::string_view name);

struct ParamDecl {
  std::string name;  // may be empty; names reach the manifest
  Semantic semantic = Semantic::Param;
  Storage storage = Storage::F32;
  uint8_t components = 4;  // 1..4
  bool normalized = true;  // u8/u16 only: unpack to 0..1
  bool operator==(const ParamDecl&) const = default;
};

struct PacketLayout {
  std::vector<ParamDecl> params;
  bool operator==(const PacketLayout&) const = default;
};

// Where each parameter lies in the payload.
struct ParamPlacement {
  uint32_t byte_offset = 0;  // from the start of the payload
  uint32_t byte_size = 0;
};
struct LayoutPlan {
  std::vector<ParamPlacement> params;
  uint32_t bytes = 0;  // used bytes
  uint32_t words = 0;  // payload words: bytes rounded up to 4
};
LayoutPlan plan_layout(const PacketLayout& layout);

// Packs one f32 4-tuple per parameter into payload words (components past a
// parameter's size are ignored). Integer storage rounds to nearest, clamps
// to the storage's range, and maps NaN to 0. `out` must hold plan.words.
void pack_packet(const PacketLayout& layout, const LayoutPlan& plan,
                 std::span<const std::array<float, 4>> values, std::span<uint32_t> out);
// Unpacks payload words into one f32 4-tuple per parameter; missing
// components read (0, 0, 0, 1).
void unpack_packet(const PacketLayout& layout, const LayoutPlan& plan, std::span<const uint32_t> in,
                   std::span<std::array<float, 4>> values);

}  // namespace formats
