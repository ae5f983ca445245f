// Packet headers, layout planning (section 3 and 5 of the paper) and packing.
#include "formats/packet.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "formats/error.h"

namespace {

using formats::FormatError;
using formats::LayoutPlan;
using formats::PacketHeader;
using formats::PacketLayout;
using formats::PacketType;
using formats::ParamDecl;
using formats::Semantic;
using formats::Storage;
using Tuple = std::array<float, 4>;

// Runs f and expects a FormatError with the given rule.
template <typename F>
void expect_rule(F&& f, const std::string& rule) {
  try {
    f();
    ADD_FAILURE() << "expected FormatError with rule " << rule;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.rule(), rule) << e.what();
    EXPECT_FALSE(e.detail().empty());
  }
}

ParamDecl param(const char* name, Semantic sem, Storage s, uint8_t n, bool normalized = true) {
  ParamDecl p;
  p.name = name;
  p.semantic = sem;
  p.storage = s;
  p.components = n;
  p.normalized = normalized;
  return p;
}
ParamDecl f32(uint8_t n) { return param("", Semantic::Param, Storage::F32, n); }
ParamDecl u16(uint8_t n, bool normalized = true) {
  return param("", Semantic::Param, Storage::U16, n, normalized);
}
ParamDecl u8(uint8_t n, bool normalized = true) {
  return param("", Semantic::Param, Storage::U8, n, normalized);
}

std::vector<uint32_t> offsets(const LayoutPlan& plan) {
  std::vector<uint32_t> out;
  for (const auto& p : plan.params) out.push_back(p.byte_offset);
  return out;
}
std::vector<uint32_t> sizes(const LayoutPlan& plan) {
  std::vector<uint32_t> out;
  for (const auto& p : plan.params) out.push_back(p.byte_size);
  return out;
}

std::vector<uint32_t> pack(const PacketLayout& layout, const std::vector<Tuple>& values,
                           uint32_t fill = 0) {
  LayoutPlan plan = formats::plan_layout(layout);
  std::vector<uint32_t> words(plan.words, fill);
  formats::pack_packet(layout, plan, values, words);
  return words;
}

std::vector<Tuple> unpack(const PacketLayout& layout, const std::vector<uint32_t>& words) {
  LayoutPlan plan = formats::plan_layout(layout);
  std::vector<Tuple> values(layout.params.size(), Tuple{-7, -7, -7, -7});
  formats::unpack_packet(layout, plan, words, values);
  return values;
}

// The fragment inputs of section 5.1.2.
PacketLayout phong_fragment_inputs() {
  return {{param("hv", Semantic::Vector, Storage::F32, 3),
           param("u", Semantic::TexCoord, Storage::F32, 2),
           param("rv", Semantic::Normal, Storage::F32, 3),
           param("ec", Semantic::Color, Storage::F32, 3),
           param("pdz", Semantic::Param, Storage::F32, 1),
           param("pdxy", Semantic::Param, Storage::U16, 2, false)}};
}

// --- headers ---

constexpr PacketType kAllTypes[] = {
    PacketType::Vertex,         PacketType::Fragment,       PacketType::BeginPrimitive,
    PacketType::EndPrimitive,   PacketType::ProgramChunk,   PacketType::ConstantUpdate,
    PacketType::TextureBind,    PacketType::Flush};

TEST(PacketHeader, RoundTripsEveryTypeAndField) {
  int checked = 0;
  for (PacketType t : kAllTypes)
    for (int length : {0, 1, 13, 128, 255})
      for (bool broadcast : {false, true})
        for (int depth : {0, 1, 2, 127, 255}) {
          PacketHeader h{t, uint8_t(length), broadcast, uint8_t(depth)};
          uint32_t w = formats::encode_packet_header(h);
          EXPECT_EQ(w & 0x00FE0000u, 0u);
          EXPECT_EQ(formats::decode_packet_header(w), h) << std::hex << w;
          ++checked;
        }
  EXPECT_EQ(checked, 8 * 5 * 2 * 5);
}

TEST(PacketHeader, FieldPositions) {
  EXPECT_EQ(formats::encode_packet_header({PacketType::Fragment, 13, true, 3}), 0x03010D02u);
  EXPECT_EQ(formats::encode_packet_header({PacketType::Vertex, 0, false, 0}), 0x00000001u);
  EXPECT_EQ(formats::encode_packet_header({PacketType::Flush, 255, false, 255}), 0xFF00FF08u);
  EXPECT_EQ(formats::encode_packet_header({PacketType::ProgramChunk, 0, true, 0}), 0x00010005u);
  PacketHeader h = formats::decode_packet_header(0x7F01FF06u);
  EXPECT_EQ(h.type, PacketType::ConstantUpdate);
  EXPECT_EQ(h.length, 255);
  EXPECT_TRUE(h.broadcast);
  EXPECT_EQ(h.depth, 0x7F);
}

TEST(PacketHeader, RejectsReservedBits) {
  uint32_t good = formats::encode_packet_header({PacketType::Vertex, 8, true, 2});
  for (int bit = 17; bit <= 23; ++bit)
    expect_rule([&] { formats::decode_packet_header(good | (1u << bit)); }, "packet-header");
  expect_rule([&] { formats::decode_packet_header(good | 0x00FE0000u); }, "packet-header");
}

TEST(PacketHeader, RejectsUnknownTypes) {
  for (uint32_t type : {0u, 9u, 10u, 0x80u, 0xFFu})
    expect_rule([&] { formats::decode_packet_header(type | (4u << 8)); }, "packet-header");
}

TEST(PacketNames, TypesStoragesSemantics) {
  EXPECT_EQ(formats::packet_type_name(PacketType::Vertex), "vertex");
  EXPECT_EQ(formats::packet_type_name(PacketType::Fragment), "fragment");
  EXPECT_EQ(formats::packet_type_name(PacketType::Flush), "flush");
  for (PacketType t : kAllTypes) EXPECT_FALSE(formats::packet_type_name(t).empty());

  const char* storages[] = {"f32", "u16", "u8"};
  const uint32_t bytes[] = {4, 2, 1};
  for (int i = 0; i < formats::kStorageCount; ++i) {
    EXPECT_EQ(formats::storage_name(Storage(i)), storages[i]);
    EXPECT_EQ(formats::storage_from_name(storages[i]), Storage(i));
    EXPECT_EQ(formats::storage_bytes(Storage(i)), bytes[i]);
  }
  EXPECT_FALSE(formats::storage_from_name("f16"));
  EXPECT_FALSE(formats::storage_from_name(""));

  const char* semantics[] = {"param", "point", "vector", "normal", "color", "texcoord"};
  for (int i = 0; i < formats::kSemanticCount; ++i) {
    EXPECT_EQ(formats::semantic_name(Semantic(i)), semantics[i]);
    EXPECT_EQ(formats::semantic_from_name(semantics[i]), Semantic(i));
  }
  EXPECT_FALSE(formats::semantic_from_name("Color"));
}

// --- layouts ---

TEST(PlanLayout, PaperPhongFragmentInputs) {
  LayoutPlan plan = formats::plan_layout(phong_fragment_inputs());
  EXPECT_EQ(offsets(plan), (std::vector<uint32_t>{0, 12, 20, 32, 44, 48}));
  EXPECT_EQ(sizes(plan), (std::vector<uint32_t>{12, 8, 12, 12, 4, 4}));
  EXPECT_EQ(plan.bytes, 52u);
  EXPECT_EQ(plan.words, 13u);
}

TEST(PlanLayout, PaperPhongVertexInputs) {  // section 5.1.1: ui, nm, pm
  PacketLayout l{{param("ui", Semantic::TexCoord, Storage::F32, 2),
                  param("nm", Semantic::Normal, Storage::F32, 3),
                  param("pm", Semantic::Point, Storage::F32, 3)}};
  LayoutPlan plan = formats::plan_layout(l);
  EXPECT_EQ(offsets(plan), (std::vector<uint32_t>{0, 8, 20}));
  EXPECT_EQ(plan.bytes, 32u);
  EXPECT_EQ(plan.words, 8u);
}

TEST(PlanLayout, PaperBrdfVertexInputs) {  // section 5.2.1: ui, t1, t2, pm
  PacketLayout l{{param("ui", Semantic::TexCoord, Storage::F32, 2),
                  param("t1", Semantic::Vector, Storage::F32, 3),
                  param("t2", Semantic::Vector, Storage::F32, 3),
                  param("pm", Semantic::Point, Storage::F32, 3)}};
  LayoutPlan plan = formats::plan_layout(l);
  EXPECT_EQ(offsets(plan), (std::vector<uint32_t>{0, 8, 20, 32}));
  EXPECT_EQ(plan.words, 11u);
}

TEST(PlanLayout, MixedAlignment) {
  struct Case {
    std::vector<ParamDecl> params;
    std::vector<uint32_t> offsets;
    uint32_t bytes, words;
  };
  const Case cases[] = {
      {{u8(3), f32(1)}, {0, 4}, 8, 2},
      {{u8(1), u16(1)}, {0, 2}, 4, 1},
      {{u16(1), u8(1), u8(1), u16(1)}, {0, 2, 3, 4}, 6, 2},
      {{u8(1), u16(3)}, {0, 2}, 8, 2},
      {{u16(1), f32(2)}, {0, 4}, 12, 3},
      {{u8(3), u8(2)}, {0, 3}, 5, 2},
      {{u8(1), u8(1), u8(1), u8(1), u8(1)}, {0, 1, 2, 3, 4}, 5, 2},
      {{u16(3), u8(1)}, {0, 6}, 7, 2},
      {{u16(3), u16(1)}, {0, 6}, 8, 2},
      {{f32(1), u8(1), u16(1), u8(1), f32(1)}, {0, 4, 6, 8, 12}, 16, 4},
      {{u8(1), u8(1), u8(1), u16(2)}, {0, 1, 2, 4}, 8, 2},
      {{}, {}, 0, 0},
  };
  for (const Case& c : cases) {
    LayoutPlan plan = formats::plan_layout(PacketLayout{c.params});
    EXPECT_EQ(offsets(plan), c.offsets);
    EXPECT_EQ(plan.bytes, c.bytes);
    EXPECT_EQ(plan.words, c.words);
  }
}

TEST(PlanLayout, RejectsBadComponentCounts) {
  for (uint8_t n : {uint8_t(0), uint8_t(5), uint8_t(255)}) {
    PacketLayout l{{f32(2), f32(n)}};
    expect_rule([&] { formats::plan_layout(l); }, "layout-components");
  }
}

TEST(PlanLayout, RejectsTooLongPayload) {
  PacketLayout l;
  for (int i = 0; i < 64; ++i) l.params.push_back(f32(4));  // 256 words
  expect_rule([&] { formats::plan_layout(l); }, "layout-too-long");

  l.params.back() = f32(3);  // exactly 255 words
  EXPECT_EQ(formats::plan_layout(l).words, 255u);

  l.params.push_back(u8(1));  // one byte past 255 words
  expect_rule([&] { formats::plan_layout(l); }, "layout-too-long");
}

TEST(PlanLayout, TooLongWithShortStorage) {
  PacketLayout l;
  for (int i = 0; i < 255; ++i) l.params.push_back(u8(4));  // 255 words of u8
  EXPECT_EQ(formats::plan_layout(l).words, 255u);
  l.params.push_back(u16(1));
  expect_rule([&] { formats::plan_layout(l); }, "layout-too-long");
}

// --- packing ---

TEST(Pack, U16NormalizedHandComputed) {
  PacketLayout l{{u16(2)}};
  EXPECT_EQ(pack(l, {{0.0f, 1.0f, 9, 9}}), (std::vector<uint32_t>{0xFFFF0000u}));
  // 0.5 * 65535 + 0.5 = 32768 -> 0x8000; 0.25 * 65535 + 0.5 = 16384.25 -> 0x4000.
  EXPECT_EQ(pack(l, {{0.5f, 0.25f, 0, 0}}), (std::vector<uint32_t>{0x40008000u}));
}

TEST(Pack, U8NormalizedHandComputed) {
  PacketLayout l{{u8(4)}};
  // bytes FF 00 80 FF: 0.5 * 255 + 0.5 = 128 -> 0x80.
  std::vector<uint32_t> w = pack(l, {{1.0f, 0.0f, 0.5f, 1.0f}});
  EXPECT_EQ(w, (std::vector<uint32_t>{0xFF8000FFu}));
  std::vector<Tuple> v = unpack(l, w);
  EXPECT_EQ(v[0], (Tuple{1.0f, 0.0f, 128.0f / 255.0f, 1.0f}));
}

TEST(Pack, ByteOrderWithinWord) {
  PacketLayout l{{u8(1, false), u8(1, false), u16(1, false)}};
  EXPECT_EQ(pack(l, {{1, 0, 0, 0}, {2, 0, 0, 0}, {0x0304, 0, 0, 0}}),
            (std::vector<uint32_t>{0x03040201u}));
  // u16x3 spans two words: low half of word 0, high half, low half of word 1.
  PacketLayout l3{{u16(3, false)}};
  EXPECT_EQ(pack(l3, {{1, 2, 3, 4}}), (std::vector<uint32_t>{0x00020001u, 0x00000003u}));
}

TEST(Pack, PaperFragmentPacket) {
  PacketLayout l = phong_fragment_inputs();
  std::vector<Tuple> in = {{0.1f, 0.2f, 0.3f, 0},   {0.25f, 0.75f, 0, 0}, {-1, 0, 1, 0},
                           {0.5f, 0.5f, 0.5f, 0}, {0.625f, 0, 0, 0},    {640, 480, 0, 0}};
  std::vector<uint32_t> w = pack(l, in);
  ASSERT_EQ(w.size(), 13u);
  EXPECT_EQ(w[0], std::bit_cast<uint32_t>(0.1f));
  EXPECT_EQ(w[3], std::bit_cast<uint32_t>(0.25f));
  EXPECT_EQ(w[5], std::bit_cast<uint32_t>(-1.0f));
  EXPECT_EQ(w[11], std::bit_cast<uint32_t>(0.625f));
  EXPECT_EQ(w[12], (480u << 16) | 640u);  // x in the low half, y in the high half

  std::vector<Tuple> out = unpack(l, w);
  EXPECT_EQ(out[0], (Tuple{0.1f, 0.2f, 0.3f, 1}));
  EXPECT_EQ(out[1], (Tuple{0.25f, 0.75f, 0, 1}));
  EXPECT_EQ(out[2], (Tuple{-1, 0, 1, 1}));
  EXPECT_EQ(out[3], (Tuple{0.5f, 0.5f, 0.5f, 1}));
  EXPECT_EQ(out[4], (Tuple{0.625f, 0, 0, 1}));
  EXPECT_EQ(out[5], (Tuple{640, 480, 0, 1}));
}

TEST(Pack, UnnormalizedKeepsIntegers) {
  PacketLayout l{{u16(1, false)}};
  std::vector<uint32_t> w = pack(l, {{640, 0, 0, 0}});
  EXPECT_EQ(w, (std::vector<uint32_t>{640u}));
  EXPECT_EQ(unpack(l, w)[0][0], 640.0f);
  EXPECT_EQ(pack(l, {{2.5f, 0, 0, 0}})[0], 3u);   // floor(2.5 + 0.5)
  EXPECT_EQ(pack(l, {{2.49f, 0, 0, 0}})[0], 2u);
  EXPECT_EQ(pack(l, {{65535, 0, 0, 0}})[0], 65535u);
}

TEST(Pack, Clamps) {
  // u8 at bytes 0 and 1, u16 at bytes 2 and 4: bytes 00 FF 00 00 | FF FF 00 00.
  PacketLayout norm{{u8(2), u16(2)}};
  std::vector<uint32_t> w = pack(norm, {{-0.5f, 2.0f, 0, 0}, {-1e30f, 1e30f, 0, 0}});
  EXPECT_EQ(w, (std::vector<uint32_t>{0x0000FF00u, 0x0000FFFFu}));

  PacketLayout raw{{u8(2, false), u16(2, false)}};
  w = pack(raw, {{-3, 300, 0, 0}, {-1, 70000, 0, 0}});
  EXPECT_EQ(w, (std::vector<uint32_t>{0x0000FF00u, 0x0000FFFFu}));

  float inf = std::numeric_limits<float>::infinity();
  w = pack(raw, {{-inf, inf, 0, 0}, {-inf, inf, 0, 0}});
  EXPECT_EQ(w, (std::vector<uint32_t>{0x0000FF00u, 0x0000FFFFu}));
  w = pack(norm, {{-inf, inf, 0, 0}, {-inf, inf, 0, 0}});
  EXPECT_EQ(w, (std::vector<uint32_t>{0x0000FF00u, 0x0000FFFFu}));
}

TEST(Pack, NanBecomesZero) {
  float nan = std::numeric_limits<float>::quiet_NaN();
  PacketLayout l{{u8(2), u8(2, false), u16(1), u16(1, false)}};
  std::vector<uint32_t> w = pack(l, {{nan, 1, 0, 0}, {nan, 7, 0, 0}, {nan, 0, 0, 0}, {nan, 0, 0, 0}},
                                 0xDEADBEEFu);
  EXPECT_EQ(w, (std::vector<uint32_t>{0x0700FF00u, 0x00000000u}));
}

TEST(Pack, F32IsBitExact) {
  PacketLayout l{{f32(4)}};
  const uint32_t bits[] = {0x7FC00001u, 0x80000000u, 0x7F800000u, 0x00000001u};
  Tuple v;
  for (int i = 0; i < 4; ++i) v[i] = std::bit_cast<float>(bits[i]);
  std::vector<uint32_t> w = pack(l, {v});
  EXPECT_EQ(w, (std::vector<uint32_t>(std::begin(bits), std::end(bits))));
  Tuple back = unpack(l, w)[0];
  for (int i = 0; i < 4; ++i) EXPECT_EQ(std::bit_cast<uint32_t>(back[i]), bits[i]);
}

TEST(Pack, PaddingIsZeroAndExtraComponentsIgnored) {
  PacketLayout l{{u8(3), f32(1), u16(1)}};
  std::vector<uint32_t> w = pack(l, {{1, 1, 1, 1}, {2, 3, 4, 5}, {1, 1, 1, 1}}, 0xDEADBEEFu);
  EXPECT_EQ(w, (std::vector<uint32_t>{0x00FFFFFFu, std::bit_cast<uint32_t>(2.0f), 0x0000FFFFu}));
}

TEST(Unpack, MissingComponentsReadZeroZeroZeroOne) {
  PacketLayout l{{f32(2), u8(1), u16(3, false)}};
  std::vector<uint32_t> w = pack(l, {{5, 6, 7, 8}, {1, 1, 1, 1}, {10, 20, 30, 40}});
  std::vector<Tuple> v = unpack(l, w);
  EXPECT_EQ(v[0], (Tuple{5, 6, 0, 1}));
  EXPECT_EQ(v[1], (Tuple{1, 0, 0, 1}));
  EXPECT_EQ(v[2], (Tuple{10, 20, 30, 1}));
}

TEST(Pack, EveryU8AndU16CodeRoundTrips) {
  PacketLayout l8{{u8(1)}};
  for (uint32_t q = 0; q <= 0xFF; ++q) {
    Tuple v = unpack(l8, {q})[0];
    EXPECT_EQ(v[0], float(q) / 255.0f);
    EXPECT_EQ(pack(l8, {v})[0], q);
  }
  PacketLayout l16{{u16(1)}};
  PacketLayout r16{{u16(1, false)}};
  int bad = 0;
  for (uint32_t q = 0; q <= 0xFFFF; ++q) {
    if (pack(l16, {unpack(l16, {q})[0]})[0] != q) ++bad;
    if (pack(r16, {unpack(r16, {q})[0]})[0] != q) ++bad;
  }
  EXPECT_EQ(bad, 0);
}

TEST(Pack, RoundsToNearest) {
  PacketLayout l{{u8(4)}};
  // 0.1 * 255 = 25.5 (25.500000372...) -> 26; 0.2 * 255 = 51.0000007 -> 51;
  // 1/510 * 255 = 0.5 (just above) -> 1; 0.998 * 255 = 254.49 -> 254.
  EXPECT_EQ(pack(l, {{0.1f, 0.2f, 1.0f / 510.0f, 0.998f}})[0], 0xFE01331Au);
}

TEST(Pack, RejectsShortBuffers) {
  PacketLayout l{{f32(4)}};
  LayoutPlan plan = formats::plan_layout(l);
  std::vector<uint32_t> words(3);
  std::vector<Tuple> values(1);
  EXPECT_THROW(formats::pack_packet(l, plan, values, words), std::invalid_argument);
  EXPECT_THROW(formats::unpack_packet(l, plan, words, values), std::invalid_argument);
  std::vector<uint32_t> enough(4);
  std::vector<Tuple> none;
  EXPECT_THROW(formats::pack_packet(l, plan, none, enough), std::invalid_argument);
}

}  // namespace
