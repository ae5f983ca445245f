// The readable record of one stream of the pipeline (ContextOptions::trace,
// Context::trace): one packet a line, at most a limit of packets, then a
// line saying the limit was reached. (Internal to libsmash.)
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "smash/stream.h"

namespace smash::detail {

class PacketTrace {
 public:
  // The packets recorded from now on count against `limit` (with those
  // recorded before).
  void set_limit(uint32_t limit) { limit_ = limit; }
  // A line naming the stream the following packets travel on.
  void heading(const std::string& stream) { text_ += stream + "\n"; }
  void packet(const formats::PacketHeader& h, std::span<const uint32_t> payload, const formats::PacketLayout* layout) {
    if (traced_++ < limit_) text_ += format_packet(h, payload, layout) + "\n";
    else if (traced_ == uint64_t(limit_) + 1) text_ += "... (trace_limit reached)\n";
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  uint64_t traced_ = 0;
  uint32_t limit_ = 0;
};

}  // namespace smash::detail
