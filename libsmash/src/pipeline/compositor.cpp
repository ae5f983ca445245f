#include "pipeline/compositor.h"

#include <algorithm>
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

namespace {

// The largest pixel index a position component stored as `s` (unnormalized)
// can hold exactly: an integer in [0, this] survives the round trip as it is.
float exact_index_limit(formats::Storage s) {
  switch (s) {
    case formats::Storage::U8: return 255.0f;
    case formats::Storage::U16: return 65535.0f;
    case formats::Storage::F32: break;
  }
  return 8388608.0f;  // 2^23: every float from here on is an integer, and v + 0.5f rounds
}

}  // namespace

template <class Observe>
uint64_t Compositor::composite_lanes(const Batch& b, Framebuffer& fb, DepthTest test, Observe&& observe) const {
  const uint32_t nout = b.output_regs;
  const bool xy_normalized = position_.storage != formats::Storage::F32 && position_.normalized;
  const uint32_t w = fb.width(), h = fb.height();
  const StorageRoundTrip color_through(color_), z_through(depth_), xy_through(position_);
  const bool color_f32 = color_.storage == formats::Storage::F32, z_f32 = depth_.storage == formats::Storage::F32;
  const bool all_live = b.live.empty();  // Batch's meaning of no live flags
  // A position component that is an integer v with 0 <= v < bound is the
  // pixel index v: its storage round trip gives v back (an integer code
  // within range, or f32), and floor(v + 0.5f) = v (v < 2^23). Those are the
  // positions the rasterizer hands out and a program passes through, so
  // only other values take the round trip and the floor below.
  // (A position of one component reads y = 0 through its storage: no fast path.)
  const float limit =
      xy_normalized || position_.components < 2 ? -1.0f : exact_index_limit(position_.storage) + 1.0f;
  const float x_bound = std::min(float(w), limit), y_bound = std::min(float(h), limit);
  const auto row = [&](uint32_t reg, uint32_t comp) { return b.outputs.data() + (size_t(reg) * 4 + comp) * b.count; };
  const float *x_out = row(nout - 1, 0), *y_out = row(nout - 1, 1), *z_out = row(nout - 2, 0);
  const float* color_out[4] = {};
  for (uint32_t c = 0; c < color_.components && c < 4; ++c) color_out[c] = row(0, c);
  const uint32_t color_components = std::min<uint32_t>(color_.components, 4);
  uint64_t written = 0;
  for (uint32_t lane = 0; lane < b.count; ++lane) {
    if (!(all_live || b.live[lane])) continue;
    if (b.killed[lane]) {
      observe(lane, LaneOutcome{FragmentFate::Killed, 0, std::nullopt, {}});
      continue;
    }
    const float vx = x_out[lane], vy = y_out[lane];
    uint32_t px, py;
    if (vx >= 0 && vx < x_bound && vy >= 0 && vy < y_bound && float(uint32_t(vx)) == vx &&
        float(uint32_t(vy)) == vy) {
      px = uint32_t(vx);
      py = uint32_t(vy);
    } else {
      Vec4 xy = xy_through({vx, vy, 0, 1});
      float fx = xy_normalized ? math::floor_exact(xy[0] * float(w)) : math::floor_exact(xy[0] + 0.5f);
      float fy = xy_normalized ? math::floor_exact(xy[1] * float(h)) : math::floor_exact(xy[1] + 0.5f);
      if (!(fx >= 0 && fy >= 0 && fx < float(w) && fy < float(h))) {  // also drops NaN
        observe(lane, LaneOutcome{FragmentFate::OutsideFramebuffer, 0, std::nullopt, {}});
        continue;
      }
      px = uint32_t(fx);
      py = uint32_t(fy);
    }
    float z = z_f32 ? z_out[lane] : z_through({z_out[lane], 0, 0, 1})[0];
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
    for (uint32_t c = 0; c < color_components; ++c) color[c] = color_out[c][lane];
    if (!color_f32) color = color_through(color);
    if (color_.components < 4) color[3] = 1.0f;
    std::memcpy(fb.color_at(px, py), color.data(), 16);
    observe(lane, LaneOutcome{FragmentFate::Written, z, before, color});
    ++written;
  }
  return written;
}

}  // namespace smash::detail
