#include "pipeline/compositor.h"

#include <cstring>

#include "formats/semantics/math.h"
#include "pipeline/stage.h"

namespace smash::detail {

namespace math = formats::math;
using formats::Vec4;

Compositor::Compositor(const formats::PacketLayout& outputs)
    : color_(outputs.params.front()),
      depth_(outputs.params[outputs.params.size() - 2]),
      position_(outputs.params.back()) {}

uint64_t Compositor::composite(const Batch& b, Framebuffer& fb, DepthTest test) const {
  return composite_lanes(b, fb, test, [](uint32_t, const LaneOutcome&) {});
}

uint64_t Compositor::composite(const Batch& b, Framebuffer& fb, DepthTest test,
                               const std::function<void(uint32_t lane, const LaneOutcome&)>& observe) const {
  return composite_lanes(b, fb, test, observe);
}

template <class Observe>
uint64_t Compositor::composite_lanes(const Batch& b, Framebuffer& fb, DepthTest test, Observe&& observe) const {
  const uint32_t nout = b.output_regs;
  const bool xy_normalized = position_.storage != formats::Storage::F32 && position_.normalized;
  const uint32_t w = fb.width(), h = fb.height();
  const StorageRoundTrip color_through(color_), z_through(depth_), xy_through(position_);
  const bool color_f32 = color_.storage == formats::Storage::F32, z_f32 = depth_.storage == formats::Storage::F32;
  const bool all_live = b.live.empty();  // Batch's meaning of no live flags
  uint64_t written = 0;
  for (uint32_t lane = 0; lane < b.count; ++lane) {
    if (!(all_live || b.live[lane])) continue;
    if (b.killed[lane]) {
      observe(lane, LaneOutcome{FragmentFate::Killed, 0, std::nullopt, {}});
      continue;
    }
    Vec4 xy = xy_through({b.out(nout - 1, 0, lane), b.out(nout - 1, 1, lane), 0, 1});
    float fx = xy_normalized ? math::floor_exact(xy[0] * float(w)) : math::floor_exact(xy[0] + 0.5f);
    float fy = xy_normalized ? math::floor_exact(xy[1] * float(h)) : math::floor_exact(xy[1] + 0.5f);
    if (!(fx >= 0 && fy >= 0 && fx < float(w) && fy < float(h))) {  // also drops NaN
      observe(lane, LaneOutcome{FragmentFate::OutsideFramebuffer, 0, std::nullopt, {}});
      continue;
    }
    uint32_t px = uint32_t(fx), py = uint32_t(fy);
    float z = z_f32 ? b.out(nout - 2, 0, lane) : z_through({b.out(nout - 2, 0, lane), 0, 0, 1})[0];
    std::optional<float> before;
    if (test != DepthTest::Off) {
      float* d = fb.depth_at(px, py);
      before = *d;
      bool pass = test == DepthTest::Always || (test == DepthTest::Less ? z < *d : z <= *d);
      if (!pass) {
        observe(lane, LaneOutcome{FragmentFate::DepthFailed, z, before, {}});
        continue;
      }
      *d = z;
    }
    Vec4 color{0, 0, 0, 1};
    for (uint32_t c = 0; c < color_.components; ++c) color[c] = b.out(0, c, lane);
    if (!color_f32) color = color_through(color);
    if (color_.components < 4) color[3] = 1.0f;
    std::memcpy(fb.color_at(px, py), color.data(), 16);
    observe(lane, LaneOutcome{FragmentFate::Written, z, before, color});
    ++written;
  }
  return written;
}

}  // namespace smash::detail
