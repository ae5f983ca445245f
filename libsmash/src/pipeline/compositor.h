// The compositor: shaded fragments in (level 1's outputs: colour first,
// depth and pixel position last), pixels out: the depth test and the
// colour write into the framebuffer, lane by lane in the order given, so
// within a pixel the later primitive wins as the primitive order says.
// (Internal to libsmash.)
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>

#include "formats/packet.h"
#include "smash/context.h"
#include "smash/framebuffer.h"
#include "smash/shader_trace.h"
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

  // What became of one live lane (traces: smash/shader_trace.h).
  struct LaneOutcome {
    FragmentFate fate = FragmentFate::Written;
    float depth = 0;
    std::optional<float> depth_before;  // with a depth test
    std::array<float, 4> color{};       // Written: the colour stored
  };
  // composite(), telling `observe` the outcome of every live lane: the
  // traced draws' form (the untraced composite() has no call per lane).
  uint64_t composite(const Batch& b, Framebuffer& fb, DepthTest test,
                     const std::function<void(uint32_t lane, const LaneOutcome&)>& observe) const;

 private:
  // Both composite()s choose, once per batch, the instance of the depth
  // test and colour storage: one body, so the traced form applies the
  // untraced one's rules lane for lane, with `observe` told each outcome.
  template <class Observe>
  uint64_t dispatch(const Batch& b, Framebuffer& fb, DepthTest test, Observe&& observe) const;
  template <DepthTest kTest, bool kColorF32, class Observe>
  uint64_t composite_lanes(const Batch& b, Framebuffer& fb, Observe&& observe) const;
  formats::ParamDecl color_, depth_, position_;
};

}  // namespace smash::detail
