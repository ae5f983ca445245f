#include "smash/stream.h"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace smash {

void PacketStream::push(const formats::PacketHeader& h, std::span<const uint32_t> payload) {
  if (payload.size() != h.length || payload.size() > formats::kMaxPacketWords)
    throw std::invalid_argument("PacketStream::push: payload size disagrees with the header length");
  words_.push_back(formats::encode_packet_header(h));
  words_.insert(words_.end(), payload.begin(), payload.end());
  ++packets_;
}

std::span<uint32_t> PacketStream::append_packets(const formats::PacketHeader& h, uint64_t count) {
  const uint32_t header = formats::encode_packet_header(h);
  const size_t at = words_.size(), block = 1 + size_t(h.length);
  words_.resize(at + count * block);  // the payloads zero
  for (size_t p = 0; p < count; ++p) words_[at + p * block] = header;
  packets_ += count;
  return std::span<uint32_t>(words_).subspan(at);
}

}  // namespace smash

namespace smash {

std::string format_packet(const formats::PacketHeader& h, std::span<const uint32_t> payload,
                          const formats::PacketLayout* layout) {
  std::string out(formats::packet_type_name(h.type));
  for (char& c : out) c = char(std::toupper(static_cast<unsigned char>(c)));
  out += " [" + std::to_string(h.length) + " words";
  if (h.broadcast) out += ", broadcast";
  if (h.depth) out += ", depth " + std::to_string(h.depth);
  out += "]";
  bool decodable = layout && (h.type == formats::PacketType::Vertex || h.type == formats::PacketType::Fragment);
  if (decodable) {
    formats::LayoutPlan plan = formats::plan_layout(*layout);
    if (plan.words == payload.size()) {
      std::vector<std::array<float, 4>> values(layout->params.size());
      formats::unpack_packet(*layout, plan, payload, values);
      for (size_t i = 0; i < values.size(); ++i) {
        const formats::ParamDecl& p = layout->params[i];
        out += " " + (p.name.empty() ? "p" + std::to_string(i) : p.name) + "=(";
        for (uint32_t c = 0; c < p.components; ++c) {
          char buf[32];
          auto r = std::to_chars(buf, buf + sizeof buf, values[i][c]);
          out += (c ? ", " : "") + std::string(buf, r.ptr);
        }
        out += ")";
      }
      return out;
    }
  }
  if (h.type == formats::PacketType::BeginPrimitive && !payload.empty()) {
    static const char* kModes[] = {"triangles", "triangle-strip", "triangle-fan"};
    out += payload[0] < 3 ? std::string(" mode=") + kModes[payload[0]] : " mode=?";
    return out;
  }
  for (size_t i = 0; i < payload.size() && i < 8; ++i) {
    char buf[16];
    std::snprintf(buf, sizeof buf, " %08x", payload[i]);
    out += buf;
  }
  if (payload.size() > 8) out += " ...";
  return out;
}

}  // namespace smash
