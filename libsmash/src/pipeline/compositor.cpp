#include "pipeline/compositor.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "formats/semantics/math.h"
#include "pipeline/stage.h"
#include "raster/lanes.h"

namespace smash::detail {

namespace math = formats::math;
using formats::Vec4;

Compositor::Compositor(const formats::PacketLayout& outputs)
    : color_(outputs.params.front()),
      depth_(outputs.params[outputs.params.size() - 2]),
      position_(outputs.params.back()) {}

uint64_t Compositor::composite(const Batch& b, Framebuffer& fb, DepthTest test) const {
  return dispatch(b, fb, test, [](uint32_t, const LaneOutcome&) {});
}

uint64_t Compositor::composite(const Batch& b, Framebuffer& fb, DepthTest test,
                               const std::function<void(uint32_t lane, const LaneOutcome&)>& observe) const {
  return dispatch(b, fb, test, observe);
}

template <class Observe>
uint64_t Compositor::dispatch(const Batch& b, Framebuffer& fb, DepthTest test, Observe&& observe) const {
  const auto with_test = [&]<bool kColorF32>() {
    switch (test) {
      case DepthTest::Off: return composite_lanes<DepthTest::Off, kColorF32>(b, fb, observe);
      case DepthTest::Less: return composite_lanes<DepthTest::Less, kColorF32>(b, fb, observe);
      case DepthTest::LessEqual: return composite_lanes<DepthTest::LessEqual, kColorF32>(b, fb, observe);
      case DepthTest::Always: break;
    }
    return composite_lanes<DepthTest::Always, kColorF32>(b, fb, observe);
  };
  return color_.storage == formats::Storage::F32 ? with_test.template operator()<true>()
                                                 : with_test.template operator()<false>();
}

namespace {

using lanes::Lanes4f;
using Lanes4i32 = int32_t __attribute__((vector_size(16)));  // masks of Lanes4f comparisons, pixel indices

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

template <DepthTest kTest, bool kColorF32, class Observe>
uint64_t Compositor::composite_lanes(const Batch& b, Framebuffer& fb, Observe&& observe) const {
  const uint32_t nout = b.output_regs;
  const bool xy_normalized = position_.storage != formats::Storage::F32 && position_.normalized;
  const uint32_t w = fb.width(), h = fb.height();
  const StorageRoundTrip color_through(color_), z_through(depth_), xy_through(position_);
  const bool z_f32 = depth_.storage == formats::Storage::F32;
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
  const uint32_t color_components = std::min<uint32_t>(color_.components, 4);
  const float* color_out[4] = {};
  for (uint32_t c = 0; c < color_components; ++c) color_out[c] = row(0, c);
  uint64_t written = 0;
  // Pixel p's colour and depth (the pointers read once: the stores below
  // could alias the framebuffer's members as far as the compiler knows).
  // (A framebuffer of no pixels, or a test without a depth buffer, which
  // the context does not draw with, has none to point at.)
  float* const color_base = w && h ? fb.color_at(0, 0) : nullptr;
  float* const depth_base = kTest != DepthTest::Off && fb.has_depth() ? fb.depth_at(0, 0) : nullptr;

  // The rules from the pixel on: the depth test, then the colour as the
  // program left it (`color`: the components of the layout, then 0, 0, 1)
  // through its storage into the pixel.
  const auto write = [&](uint32_t lane, size_t pixel, float z, const Vec4& color) __attribute__((always_inline)) {
    std::optional<float> before;
    if constexpr (kTest != DepthTest::Off) {
      float* d = depth_base + pixel;
      before = *d;
      const bool pass = kTest == DepthTest::Always || (kTest == DepthTest::Less ? z < *d : z <= *d);
      if (!pass) {
        observe(lane, LaneOutcome{FragmentFate::DepthFailed, z, before, {}});
        return;
      }
      *d = z;
    }
    // (StorageRoundTrip gives the missing components 0, 0, 0, 1 as well.)
    const Vec4 stored = kColorF32 ? color : color_through(color);
    std::memcpy(color_base + pixel * 4, stored.data(), 16);
    observe(lane, LaneOutcome{FragmentFate::Written, z, before, stored});
    ++written;
  };
  // The depth through its storage, and the colour as write() takes it.
  const auto lane_depth = [&](uint32_t lane) __attribute__((always_inline)) {
    return z_f32 ? z_out[lane] : z_through({z_out[lane], 0, 0, 1})[0];
  };
  const auto lane_color = [&](uint32_t lane) __attribute__((always_inline)) {
    Vec4 color{0, 0, 0, 1};
    for (uint32_t c = 0; c < color_components; ++c) color[c] = color_out[c][lane];
    return color;
  };
  // A position that is not a pixel index: through its storage and the floor
  // (dropped outside the framebuffer), then write().
  const auto write_through_storage = [&](uint32_t lane) __attribute__((noinline)) {
    Vec4 xy = xy_through({x_out[lane], y_out[lane], 0, 1});
    float fx = xy_normalized ? math::floor_exact(xy[0] * float(w)) : math::floor_exact(xy[0] + 0.5f);
    float fy = xy_normalized ? math::floor_exact(xy[1] * float(h)) : math::floor_exact(xy[1] + 0.5f);
    if (!(fx >= 0 && fy >= 0 && fx < float(w) && fy < float(h))) {  // also drops NaN
      observe(lane, LaneOutcome{FragmentFate::OutsideFramebuffer, 0, std::nullopt, {}});
      return;
    }
    write(lane, size_t(fy) * w + size_t(fx), lane_depth(lane), lane_color(lane));
  };
  // Every rule of one lane: helper and killed lanes dropped, the pixel its
  // position names, then write().
  const auto composite_lane = [&](uint32_t lane) __attribute__((always_inline)) {
    if (!(all_live || b.live[lane])) return;
    if (b.killed[lane]) {
      observe(lane, LaneOutcome{FragmentFate::Killed, 0, std::nullopt, {}});
      return;
    }
    const float vx = x_out[lane], vy = y_out[lane];
    // (int32_t(v) is v's truncation: v < bound <= 2^23 + 1 here.)
    if (vx >= 0 && vx < x_bound && vy >= 0 && vy < y_bound && float(int32_t(vx)) == vx && float(int32_t(vy)) == vy)
      return write(lane, size_t(vy) * w + size_t(vx), lane_depth(lane), lane_color(lane));
    write_through_storage(lane);
  };

  // Four lanes at a time, in lane order: the test composite_lane() starts
  // with (live, not killed, a position that is a pixel index) made for the
  // four at once, their colours gathered as lane_color() does, by a
  // transposition, and an f32 depth loaded as lane_depth() does; a lane
  // that passes goes to write() directly, any other through
  // composite_lane(), which then takes one of its other branches.
  static_assert(std::endian::native == std::endian::little, "byte_of_lane: lane k's flag is byte k of a word");
  const Lanes4i32 byte_of_lane = {0xff, 0xff00, 0xff0000, int32_t(0xff000000u)};
  // The colour rows to transpose: the layout's components, then rows of
  // 0, 0 and 1 (four lanes read at `lane & mask`, which is 0 for those).
  static constexpr float kZeros[4] = {0, 0, 0, 0}, kOnes[4] = {1, 1, 1, 1};
  const float* color_rows[4] = {kZeros, kZeros, kZeros, kOnes};
  uint32_t color_lane_mask[4] = {0, 0, 0, 0};
  for (uint32_t c = 0; c < color_components; ++c) {
    color_rows[c] = color_out[c];
    color_lane_mask[c] = ~0u;
  }
  uint32_t lane = 0;
  for (; lane + 4 <= b.count; lane += 4) {
    uint32_t live4 = ~0u, killed4;
    if (!all_live) std::memcpy(&live4, b.live.data() + lane, 4);
    std::memcpy(&killed4, b.killed.data() + lane, 4);
    Lanes4f x, y;
    std::memcpy(&x, x_out + lane, sizeof x);
    std::memcpy(&y, y_out + lane, sizeof y);
    const Lanes4i32 inside = (x >= 0) & (x < x_bound) & (y >= 0) & (y < y_bound);  // false for NaN
    // Converted only inside, where int32_t holds the truncation.
    const Lanes4i32 ix = __builtin_convertvector(inside ? x : Lanes4f{}, Lanes4i32);
    const Lanes4i32 iy = __builtin_convertvector(inside ? y : Lanes4f{}, Lanes4i32);
    const Lanes4i32 pixel = ((int32_t(live4) & byte_of_lane) != 0) & ((int32_t(killed4) & byte_of_lane) == 0) &
                            inside & (__builtin_convertvector(ix, Lanes4f) == x) &
                            (__builtin_convertvector(iy, Lanes4f) == y);
    Lanes4f z{};
    if (z_f32) std::memcpy(&z, z_out + lane, sizeof z);
    Lanes4f rows[4];
#pragma GCC unroll 4
    for (uint32_t c = 0; c < 4; ++c) std::memcpy(&rows[c], color_rows[c] + (lane & color_lane_mask[c]), sizeof rows[c]);
    const Lanes4f rg01 = __builtin_shufflevector(rows[0], rows[1], 0, 4, 1, 5);
    const Lanes4f ba01 = __builtin_shufflevector(rows[2], rows[3], 0, 4, 1, 5);
    const Lanes4f rg23 = __builtin_shufflevector(rows[0], rows[1], 2, 6, 3, 7);
    const Lanes4f ba23 = __builtin_shufflevector(rows[2], rows[3], 2, 6, 3, 7);
    const Lanes4f colors[4] = {
        __builtin_shufflevector(rg01, ba01, 0, 1, 4, 5), __builtin_shufflevector(rg01, ba01, 2, 3, 6, 7),
        __builtin_shufflevector(rg23, ba23, 0, 1, 4, 5), __builtin_shufflevector(rg23, ba23, 2, 3, 6, 7)};
    const auto write_pixel = [&](uint32_t k) __attribute__((always_inline)) {
      Vec4 color;
      std::memcpy(color.data(), &colors[k], sizeof color);
      write(lane + k, size_t(iy[k]) * w + size_t(ix[k]), z_f32 ? z[k] : lane_depth(lane + k), color);
    };
    uint64_t mask[2];  // the four lanes' -1 or 0 in two words
    std::memcpy(mask, &pixel, sizeof mask);
    if ((mask[0] & mask[1]) == ~uint64_t(0)) {  // the common case: no branch per lane
#pragma GCC unroll 4
      for (uint32_t k = 0; k < 4; ++k) write_pixel(k);
      continue;
    }
#pragma GCC unroll 4
    for (uint32_t k = 0; k < 4; ++k) {
      if (pixel[k])
        write_pixel(k);
      else
        composite_lane(lane + k);
    }
  }
  for (; lane < b.count; ++lane) composite_lane(lane);
  return written;
}

}  // namespace smash::detail
