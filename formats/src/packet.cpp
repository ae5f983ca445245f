// Packet headers, parameter layouts, and packing of parameters into words.
#include "formats/packet.h"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "formats/error.h"

namespace formats {
namespace {

constexpr std::string_view kPacketTypeNames[] = {
    "vertex", "fragment", "begin-primitive", "end-primitive",
    "program-chunk", "constant-update", "texture-bind", "flush"};
constexpr uint8_t kFirstPacketType = 1;
constexpr uint8_t kLastPacketType = 8;

constexpr std::string_view kStorageNames[kStorageCount] = {"f32", "u16", "u8"};
constexpr std::string_view kSemanticNames[kSemanticCount] = {"param",  "point", "vector",
                                                             "normal", "color", "texcoord"};

// Header fields.
constexpr uint32_t kTypeMask = 0xFFu;
constexpr int kLengthShift = 8;
constexpr uint32_t kBroadcastBit = 1u << 16;
constexpr uint32_t kHeaderReserved = 0x00FE0000u;  // bits 17-23
constexpr int kDepthShift = 24;

std::string hex32(uint32_t v) {
  constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  for (int shift = 28; shift >= 0; shift -= 4) s += kDigits[(v >> shift) & 0xF];
  return s;
}

uint32_t storage_max(Storage s) { return s == Storage::U16 ? 0xFFFFu : 0xFFu; }

// Rounds v to the nearest integer code of storage s: clamp, then floor(x + 0.5).
// Done in double so x * 65535 + 0.5 is exact for every float x in 0..1.
uint32_t quantize(float v, Storage s, bool normalized) {
  if (std::isnan(v)) return 0;
  double max = storage_max(s);
  double x = v;
  if (normalized) {
    x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
    x *= max;
  } else {
    x = x < 0.0 ? 0.0 : (x > max ? max : x);
  }
  return static_cast<uint32_t>(std::floor(x + 0.5));
}

float dequantize(uint32_t code, Storage s, bool normalized) {
  if (!normalized) return static_cast<float>(code);
  return static_cast<float>(code) / static_cast<float>(storage_max(s));
}

}  // namespace

float storage_round_trip(float v, Storage s, bool normalized) {
  if (s == Storage::F32) return v;
  // Integer codes (pixel coordinates, the common case) come back as they
  // are, as +0 for -0: the rounding below would give the same.
  if (!normalized && v >= 0.0f && v <= static_cast<float>(storage_max(s))) {
    const float code = static_cast<float>(static_cast<uint32_t>(v));
    if (code == v) return code;
  }
  return dequantize(quantize(v, s, normalized), s, normalized);
}

namespace {

void check_sizes(const PacketLayout& layout, const LayoutPlan& plan, size_t values, size_t words,
                 const char* fn) {
  if (plan.params.size() != layout.params.size())
    throw std::invalid_argument(std::string(fn) + ": the plan was not made for this layout");
  if (values < layout.params.size())
    throw std::invalid_argument(std::string(fn) + ": fewer values than layout parameters");
  if (words < plan.words)
    throw std::invalid_argument(std::string(fn) + ": payload shorter than the plan's words");
}

std::string param_label(const PacketLayout& layout, size_t i) {
  std::string s = "parameter " + std::to_string(i);
  if (!layout.params[i].name.empty()) s += " ('" + layout.params[i].name + "')";
  return s;
}

}  // namespace

std::string_view packet_type_name(PacketType t) {
  auto code = static_cast<uint8_t>(t);
  if (code < kFirstPacketType || code > kLastPacketType) return "unknown";
  return kPacketTypeNames[code - kFirstPacketType];
}

uint32_t encode_packet_header(const PacketHeader& h) {
  return uint32_t(static_cast<uint8_t>(h.type)) | (uint32_t(h.length) << kLengthShift) |
         (h.broadcast ? kBroadcastBit : 0u) | (uint32_t(h.depth) << kDepthShift);
}

PacketHeader decode_packet_header(uint32_t word) {
  auto type = static_cast<uint8_t>(word & kTypeMask);
  if (type < kFirstPacketType || type > kLastPacketType)
    throw FormatError("packet-header", "packet header " + hex32(word),
                      "unknown packet type " + std::to_string(type) + "; known types are " +
                          std::to_string(kFirstPacketType) + " to " +
                          std::to_string(kLastPacketType));
  if ((word & kHeaderReserved) != 0)
    throw FormatError("packet-header", "packet header " + hex32(word),
                      "reserved bits 17-23 are set (" + hex32(word & kHeaderReserved) +
                          "); they must be zero");
  PacketHeader h;
  h.type = PacketType(type);
  h.length = static_cast<uint8_t>((word >> kLengthShift) & 0xFFu);
  h.broadcast = (word & kBroadcastBit) != 0;
  h.depth = static_cast<uint8_t>(word >> kDepthShift);
  return h;
}

std::string_view storage_name(Storage s) {
  auto i = static_cast<int>(s);
  return i < kStorageCount ? kStorageNames[i] : std::string_view("unknown");
}

std::optional<Storage> storage_from_name(std::string_view name) {
  for (int i = 0; i < kStorageCount; ++i)
    if (kStorageNames[i] == name) return Storage(i);
  return std::nullopt;
}

uint32_t storage_bytes(Storage s) {
  switch (s) {
    case Storage::F32: return 4;
    case Storage::U16: return 2;
    case Storage::U8: return 1;
  }
  return 4;
}

std::string_view semantic_name(Semantic s) {
  auto i = static_cast<int>(s);
  return i < kSemanticCount ? kSemanticNames[i] : std::string_view("unknown");
}

std::optional<Semantic> semantic_from_name(std::string_view name) {
  for (int i = 0; i < kSemanticCount; ++i)
    if (kSemanticNames[i] == name) return Semantic(i);
  return std::nullopt;
}

LayoutPlan plan_layout(const PacketLayout& layout) {
  LayoutPlan plan;
  plan.params.reserve(layout.params.size());
  uint64_t ptr = 0;  // 64 bits: a hostile layout cannot wrap it
  for (size_t i = 0; i < layout.params.size(); ++i) {
    const ParamDecl& p = layout.params[i];
    if (p.components < 1 || p.components > 4)
      throw FormatError("layout-components", "packet layout " + param_label(layout, i),
                        "has " + std::to_string(p.components) +
                            " components; a parameter has 1 to 4");
    uint32_t align = storage_bytes(p.storage);
    ptr = (ptr + align - 1) / align * align;
    ParamPlacement place;
    place.byte_size = align * p.components;
    uint64_t end = ptr + place.byte_size;
    if (end > uint64_t(kMaxPacketWords) * 4)
      throw FormatError("layout-too-long", "packet layout " + param_label(layout, i),
                        "ends at byte " + std::to_string(end) + ", past the " +
                            std::to_string(kMaxPacketWords) + "-word (" +
                            std::to_string(kMaxPacketWords * 4) +
                            "-byte) packet payload; use fewer parameters or shorter storage "
                            "(u16, u8)");
    place.byte_offset = static_cast<uint32_t>(ptr);
    plan.params.push_back(place);
    ptr = end;
  }
  plan.bytes = static_cast<uint32_t>(ptr);
  plan.words = (plan.bytes + 3) / 4;
  return plan;
}

void pack_packet(const PacketLayout& layout, const LayoutPlan& plan,
                 std::span<const std::array<float, 4>> values, std::span<uint32_t> out) {
  check_sizes(layout, plan, values.size(), out.size(), "pack_packet");
  for (uint32_t w = 0; w < plan.words; ++w) out[w] = 0;  // padding bytes are zero
  for (size_t i = 0; i < layout.params.size(); ++i) {
    const ParamDecl& p = layout.params[i];
    uint32_t size = storage_bytes(p.storage);
    uint32_t byte = plan.params[i].byte_offset;
    for (int c = 0; c < p.components && c < 4; ++c, byte += size) {
      float v = values[i][c];
      if (p.storage == Storage::F32) {
        out[byte / 4] = std::bit_cast<uint32_t>(v);
      } else {
        uint32_t code = quantize(v, p.storage, p.normalized);
        out[byte / 4] |= code << (8 * (byte % 4));
      }
    }
  }
}

void unpack_packet(const PacketLayout& layout, const LayoutPlan& plan, std::span<const uint32_t> in,
                   std::span<std::array<float, 4>> values) {
  check_sizes(layout, plan, values.size(), in.size(), "unpack_packet");
  for (size_t i = 0; i < layout.params.size(); ++i) {
    const ParamDecl& p = layout.params[i];
    uint32_t size = storage_bytes(p.storage);
    uint32_t byte = plan.params[i].byte_offset;
    std::array<float, 4> v = {0.0f, 0.0f, 0.0f, 1.0f};
    for (int c = 0; c < p.components && c < 4; ++c, byte += size) {
      uint32_t word = in[byte / 4];
      if (p.storage == Storage::F32) {
        v[c] = std::bit_cast<float>(word);
      } else {
        uint32_t code = (word >> (8 * (byte % 4))) & storage_max(p.storage);
        v[c] = dequantize(code, p.storage, p.normalized);
      }
    }
    values[i] = v;
  }
}

}  // namespace formats
