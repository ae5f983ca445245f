#include "smash/stream.h"

#include <stdexcept>

namespace smash {

void PacketStream::push(const formats::PacketHeader& h, std::span<const uint32_t> payload) {
  if (payload.size() != h.length || payload.size() > formats::kMaxPacketWords)
    throw std::invalid_argument("PacketStream::push: payload size disagrees with the header length");
  words_.push_back(formats::encode_packet_header(h));
  words_.insert(words_.end(), payload.begin(), payload.end());
  ++packets_;
}

}  // namespace smash
