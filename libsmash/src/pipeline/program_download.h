// Program downloads (section 4 of the paper): a module travels down the
// pipeline's stream as ProgramChunk packets, one download per level, the
// download of level l with depth counter l. Each unit along the stream
// absorbs the chunks whose counter is zero and forwards the others with the
// counter decremented, so unit l ends up holding the download meant for it.
// (Internal to libsmash.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "formats/module.h"
#include "smash/stream.h"

namespace smash::detail {

// The download of `m` as packets: its .smb bytes once per level.
PacketStream program_download_packets(const formats::Module& m);

// A unit's program store.
class ProgramReceiver {
 public:
  // Absorbs a ProgramChunk of depth 0 (returns true); forwards any other
  // packet to `forward`, a ProgramChunk with its depth decremented.
  bool accept(const formats::PacketHeader& h, std::span<const uint32_t> payload, PacketStream& forward);
  // Whether the last chunk absorbed completed the program.
  bool complete() const { return complete_; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  bool complete_ = false;
};

// Sends `stream` through a chain of `units` receivers (unit k forwards to
// unit k + 1) and returns what each absorbed: element k is the bytes of the
// program unit k holds afterwards.
std::vector<std::vector<uint8_t>> deliver_programs(const PacketStream& stream, uint32_t units);

}  // namespace smash::detail
