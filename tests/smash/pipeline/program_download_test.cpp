// Program downloads (pipeline/program_download.h): the module's packets
// reach each unit of the chain with the counter meant for it, other
// packets pass through, and a program split over several chunks is put
// back together byte for byte.
#include <gtest/gtest.h>

#include "formats/smb.h"
#include "pipeline/program_download.h"
#include "pipeline_test_util.h"

using namespace smash_test;
using formats::PacketHeader;
using formats::PacketType;
using smash::PacketStream;
using smash::detail::ProgramReceiver;

namespace {

std::vector<uint8_t> padded_smb(const formats::Module& m) {
  std::vector<uint8_t> bytes = formats::write_smb(m);
  bytes.resize((bytes.size() + 3) & ~size_t(3), 0);
  return bytes;
}

}  // namespace

TEST(ProgramDownload, EveryUnitReceivesTheWholeModule) {
  const formats::Module m = load(fragment_text("", "  MOV o0, i0\n  MOV o1, i2\n  MOV o2, i3\n"));
  const PacketStream stream = smash::detail::program_download_packets(m);
  const std::vector<std::vector<uint8_t>> held = smash::detail::deliver_programs(stream, 2);
  ASSERT_EQ(held.size(), 2u);
  for (uint32_t unit = 0; unit < 2; ++unit) {
    SCOPED_TRACE("unit " + std::to_string(unit));
    EXPECT_EQ(held[unit], padded_smb(m));
    EXPECT_EQ(formats::read_smb(held[unit]), m);
  }
  // A unit past the module's levels receives nothing.
  EXPECT_TRUE(smash::detail::deliver_programs(stream, 3)[2].empty());
}

TEST(ProgramDownload, ChunksCarryTheirLevelAsDepth) {
  const formats::Module m = load(fragment_text("", "  MOV o0, i0\n  MOV o1, i2\n  MOV o2, i3\n"));
  std::vector<uint8_t> depths;
  smash::detail::program_download_packets(m).for_each([&](const PacketHeader& h, std::span<const uint32_t>) {
    EXPECT_EQ(h.type, PacketType::ProgramChunk);
    EXPECT_TRUE(h.broadcast);
    depths.push_back(h.depth);
  });
  ASSERT_EQ(depths.size() % 2, 0u);  // the same chunks for either level
  for (size_t i = 0; i < depths.size(); ++i) EXPECT_EQ(depths[i], i < depths.size() / 2 ? 0 : 1) << i;
}

TEST(ProgramDownload, AReceiverForwardsWhatIsNotItsOwn) {
  ProgramReceiver store;
  PacketStream forwarded;
  const uint32_t vertex[2] = {7, 8};
  EXPECT_FALSE(store.accept({PacketType::Vertex, 2, false, 0}, vertex, forwarded));
  const uint32_t chunk[3] = {0, 4, 0x04030201};
  EXPECT_FALSE(store.accept({PacketType::ProgramChunk, 3, true, 2}, chunk, forwarded));
  EXPECT_TRUE(store.bytes().empty());
  std::vector<PacketHeader> seen;
  std::vector<std::vector<uint32_t>> payloads;
  forwarded.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) {
    seen.push_back(h);
    payloads.emplace_back(p.begin(), p.end());
  });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], (PacketHeader{PacketType::Vertex, 2, false, 0}));
  EXPECT_EQ(payloads[0], (std::vector<uint32_t>{7, 8}));
  EXPECT_EQ(seen[1], (PacketHeader{PacketType::ProgramChunk, 3, true, 1}));  // one unit nearer
  EXPECT_EQ(payloads[1], (std::vector<uint32_t>{0, 4, 0x04030201}));
}

TEST(ProgramDownload, ChunksAreReassembledInPlace) {
  ProgramReceiver store;
  PacketStream forwarded;
  // 12 bytes in two chunks: bytes 0..7, then 8..11; words little-endian.
  const uint32_t first[4] = {0, 12, 0x03020100, 0x07060504};
  const uint32_t second[3] = {8, 12, 0x0b0a0908};
  EXPECT_TRUE(store.accept({PacketType::ProgramChunk, 4, true, 0}, first, forwarded));
  EXPECT_FALSE(store.complete());
  EXPECT_TRUE(store.accept({PacketType::ProgramChunk, 3, true, 0}, second, forwarded));
  EXPECT_TRUE(store.complete());
  EXPECT_EQ(store.bytes(), (std::vector<uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(forwarded.packets(), 0u);
}
