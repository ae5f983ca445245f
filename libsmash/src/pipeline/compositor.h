// The compositor: shaded fragments in (level 1's outputs: colour first,
// depth and pixel position last), pixels out: the depth test and the
// colour write into the framebuffer, lane by lane in the order given, so
// within a pixel the later primitive wins as the primitive order says.
// (Internal to libsmash.)
#pragma once

#include <cstdint>

#include "formats/packet.h"
#include "smash/context.h"
#include "smash/framebuffer.h"
#include "smash/shader_unit.h"

namespace smash::detail {

class Compositor {
 public:
  // `outputs`: level 1's output layout, at least colour, depth and position.
  explicit Compositor(const formats::PacketLayout& outputs);

  // Writes the live, surviving lanes of `b` to `fb` in lane order: each
  // through its storage, at the pixel its position output names (dropped
  // outside the framebuffer), colour components past the layout's read 0
  // and alpha 1. Returns the fragments written (those that passed `test`).
  uint64_t composite(const Batch& b, Framebuffer& fb, DepthTest test) const;

 private:
  formats::ParamDecl color_, depth_, position_;
};

}  // namespace smash::detail
