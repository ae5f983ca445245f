// Streams of packets between pipeline stages (section 4 of the paper).
//
// A PacketStream is a sequence of self-identifying packets: a header word
// (formats::PacketHeader: type, length, broadcast flag, depth counter) and
// up to 255 payload words. Stages read a stream, rewrite the packets they
// understand and forward the others unchanged.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "formats/packet.h"

namespace smash {

class PacketStream {
 public:
  void push(const formats::PacketHeader& h, std::span<const uint32_t> payload);
  void clear() {
    words_.clear();
    packets_ = 0;
  }
  // Appends `count` packets of header `h` and returns their words, count
  // blocks of 1 + h.length: each block's header written, its payload (the
  // h.length words after it) zero for the caller to fill. For a draw's
  // vertices, packed in parallel (Context::draw_elements).
  std::span<uint32_t> append_packets(const formats::PacketHeader& h, uint64_t count);
  uint64_t packets() const { return packets_; }
  uint64_t words() const { return words_.size(); }
  const std::vector<uint32_t>& data() const { return words_; }

  // Visits every packet in order: f(header, payload).
  template <typename F>
  void for_each(F&& f) const {
    size_t at = 0;
    while (at < words_.size()) {
      formats::PacketHeader h = formats::decode_packet_header(words_[at]);
      f(h, std::span<const uint32_t>(words_.data() + at + 1, h.length));
      at += 1 + h.length;
    }
  }

 private:
  std::vector<uint32_t> words_;
  uint64_t packets_ = 0;
};

// One packet in readable form: "VERTEX [8 words] ui=(0, 0.5) nm=(0, 1, 0)".
// Vertex and fragment payloads are decoded with `layout` when given.
std::string format_packet(const formats::PacketHeader& h, std::span<const uint32_t> payload,
                          const formats::PacketLayout* layout);

// Words moved between two stages, for the statistics.
struct StreamStats {
  uint64_t packets = 0;
  uint64_t words = 0;  // headers included
  StreamStats& operator+=(const StreamStats& o) {
    packets += o.packets;
    words += o.words;
    return *this;
  }
};

}  // namespace smash
