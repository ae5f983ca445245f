#include "pipeline/program_download.h"

#include <algorithm>

#include "formats/smb.h"

namespace smash::detail {

using formats::PacketHeader;
using formats::PacketType;

namespace {

uint32_t pack_word(const uint8_t* b) {
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}

}  // namespace

PacketStream program_download_packets(const formats::Module& m) {
  std::vector<uint8_t> bytes = formats::write_smb(m);
  bytes.resize((bytes.size() + 3) & ~size_t(3), 0);
  PacketStream stream;
  // Payload word 0: the chunk's byte offset, word 1: the program's size.
  constexpr size_t kDataWords = formats::kMaxPacketWords - 2;
  for (uint32_t lvl = 0; lvl < m.levels.size(); ++lvl) {
    for (size_t off = 0; off < bytes.size(); off += kDataWords * 4) {
      std::vector<uint32_t> payload = {uint32_t(off), uint32_t(bytes.size())};
      for (size_t w = off; w < std::min(bytes.size(), off + kDataWords * 4); w += 4) payload.push_back(pack_word(&bytes[w]));
      stream.push({PacketType::ProgramChunk, uint8_t(payload.size()), true, uint8_t(lvl)}, payload);
    }
  }
  return stream;
}

bool ProgramReceiver::accept(const PacketHeader& h, std::span<const uint32_t> payload, PacketStream& forward) {
  if (h.type != PacketType::ProgramChunk) {
    forward.push(h, payload);
    return false;
  }
  if (h.depth > 0) {
    PacketHeader down = h;
    --down.depth;
    forward.push(down, payload);
    return false;
  }
  uint32_t offset = payload[0], total = payload[1];
  if (offset == 0) bytes_.assign(total, 0);
  for (size_t w = 2; w < payload.size(); ++w)
    for (int k = 0; k < 4; ++k) {
      size_t at = size_t(offset) + (w - 2) * 4 + k;
      if (at < bytes_.size()) bytes_[at] = uint8_t(payload[w] >> (8 * k));
    }
  complete_ = size_t(offset) + (payload.size() - 2) * 4 >= total;
  return true;
}

std::vector<std::vector<uint8_t>> deliver_programs(const PacketStream& stream, uint32_t units) {
  std::vector<std::vector<uint8_t>> held(units);
  PacketStream arriving = stream;
  for (uint32_t u = 0; u < units; ++u) {
    ProgramReceiver store;
    PacketStream forwarded;
    arriving.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) { store.accept(h, p, forwarded); });
    held[u] = store.bytes();
    arriving = std::move(forwarded);
  }
  return held;
}

}  // namespace smash::detail
