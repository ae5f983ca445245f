#include "pipeline/fragment_stage.h"

#include <cstring>

#include "raster/lanes.h"

namespace smash::detail {

using formats::Vec4;
using lanes::Lanes4f;
using lanes::Lanes4u16;

namespace {

// row[lane] = v for the lanes [0, n), four at a time.
void fill_lanes(float* row, uint32_t n, float v) {
  const Lanes4f four = {v, v, v, v};
  uint32_t lane = 0;
  for (; lane + 4 <= n; lane += 4) std::memcpy(row + lane, &four, sizeof four);
  for (; lane < n; ++lane) row[lane] = v;
}

// out[lane] = float(in[lane]) for the lanes [0, n), eight at a time (by
// way of int32, which SSE2 converts in one instruction where u16x4 to f32x4
// took GCC 12 about six a lane), then four.
void float_lanes(const uint16_t* in, float* out, uint32_t n) {
  using Lanes8u16 = uint16_t __attribute__((vector_size(16)));
  using Lanes8i32 = int32_t __attribute__((vector_size(32)));
  using Lanes8f = float __attribute__((vector_size(32)));
  uint32_t lane = 0;
  for (; lane + 8 <= n; lane += 8) {
    Lanes8u16 ints;
    std::memcpy(&ints, in + lane, sizeof ints);
    const Lanes8f floats = __builtin_convertvector(__builtin_convertvector(ints, Lanes8i32), Lanes8f);
    std::memcpy(out + lane, &floats, sizeof floats);
  }
  for (; lane + 4 <= n; lane += 4) {
    Lanes4u16 ints;
    std::memcpy(&ints, in + lane, sizeof ints);
    const Lanes4f floats = __builtin_convertvector(ints, Lanes4f);
    std::memcpy(out + lane, &floats, sizeof floats);
  }
  for (; lane < n; ++lane) out[lane] = float(in[lane]);
}

}  // namespace

FragmentCounters& FragmentCounters::operator+=(const FragmentCounters& o) {
  shaded += o.shaded;
  helpers += o.helpers;
  killed += o.killed;
  written += o.written;
  level += o.level;
  to_fragment += o.to_fragment;
  to_compositor += o.to_compositor;
  return *this;
}

void FragmentCounters::add_to(RenderStats& stats, uint32_t level_index) const {
  stats.fragments_shaded += shaded;
  stats.helper_lanes += helpers;
  stats.fragments_killed += killed;
  stats.fragments_written += written;
  stats.add_level(level_index, level);
  stats.raster_to_fragment += to_fragment;
  stats.fragment_to_compositor += to_compositor;
}

FragmentStage::FragmentStage(const formats::Level& level1)
    : inputs_(level1.inputs),
      in_words_(formats::plan_layout(level1.inputs).words),
      out_words_(formats::plan_layout(level1.outputs).words) {}

void FragmentStage::shade(ShadedFragments& s, LevelWorker& worker, const ProgramInputs& in, uint32_t width,
                          uint32_t height, bool count) const {
  const FragmentBatch& f = s.frags;
  const uint32_t nin = uint32_t(inputs_.params.size()), nout = worker.shape().outputs;
  const uint32_t nv = f.varyings;
  Batch& b = s.batch;
  if (nin == nv + 2)
    b.reshape(f.count, nin, nout);  // every input is written below
  else
    b.resize(f.count, nin, nout);
  b.live.assign(f.live.begin(), f.live.begin() + f.count);
  for (uint32_t v = 0; v < nv; ++v)
    for (uint32_t c = 0; c < 4; ++c)
      std::memcpy(&b.in(v, c, 0), &f.values[(size_t(v) * 4 + c) * f.capacity], f.count * sizeof(float));
  if (!all_f32(inputs_, 0, nv)) {
    for (uint32_t v = 0; v < nv; ++v) {
      const formats::ParamDecl& p = inputs_.params[v];
      if (p.storage == formats::Storage::F32) continue;
      StorageRoundTrip through(p);
      for (uint32_t lane = 0; lane < f.count; ++lane) {
        Vec4 q = through({b.in(v, 0, lane), b.in(v, 1, lane), b.in(v, 2, lane), b.in(v, 3, lane)});
        for (uint32_t c = 0; c < 4; ++c) b.in(v, c, lane) = q[c];
      }
    }
  }
  // Depth and x,y: the rasterizer appends them after the varyings.
  const formats::ParamDecl& pz = inputs_.params[nv];
  const formats::ParamDecl& pxy = inputs_.params[nv + 1];
  const bool xy_normalized = pxy.storage != formats::Storage::F32 && pxy.normalized;
  // The common layouts need no round trip: an f32 depth, and pixel
  // indices (below kMaxFramebufferSize) as f32 or unnormalized u16.
  const bool z_exact = pz.storage == formats::Storage::F32;
  const bool xy_exact = pxy.components >= 2 && (pxy.storage == formats::Storage::F32 ||
                                                (pxy.storage == formats::Storage::U16 && !pxy.normalized));
  static_assert(kMaxFramebufferSize <= 65536);
  if (z_exact && xy_exact) {
    auto row = [&](uint32_t reg, uint32_t c) { return b.inputs.data() + (size_t(reg) * 4 + c) * b.count; };
    std::memcpy(row(nv, 0), f.depth.data(), f.count * sizeof(float));
    float_lanes(f.x.data(), row(nv + 1, 0), f.count);
    float_lanes(f.y.data(), row(nv + 1, 1), f.count);
    for (uint32_t c : {1u, 2u, 3u}) fill_lanes(row(nv, c), f.count, c == 3 ? 1.0f : 0.0f);
    for (uint32_t c : {2u, 3u}) fill_lanes(row(nv + 1, c), f.count, c == 3 ? 1.0f : 0.0f);
  } else {
    StorageRoundTrip z_through(pz), xy_through(pxy);
    for (uint32_t lane = 0; lane < f.count; ++lane) {
      Vec4 z = z_through({f.depth[lane], 0, 0, 1});
      Vec4 xy = xy_normalized ? Vec4{(f.x[lane] + 0.5f) / float(width), (f.y[lane] + 0.5f) / float(height), 0, 1}
                              : Vec4{float(f.x[lane]), float(f.y[lane]), 0, 1};
      xy = xy_through(xy);
      for (uint32_t c = 0; c < 4; ++c) {
        b.in(nv, c, lane) = z[c];
        b.in(nv + 1, c, lane) = xy[c];
      }
    }
  }
  Stats unit_stats;
  worker.run(b, in.constants, in.textures, &unit_stats);
  s.lane_instructions = unit_stats.lane_instructions;
  s.counters = FragmentCounters{};
  if (!count) return;
  FragmentCounters& c = s.counters;
  for (uint32_t lane = 0; lane < b.count; ++lane) {
    if (!b.live[lane]) ++c.helpers;  // shade set live for every lane
    else if (b.killed[lane]) ++c.killed;
  }
  c.shaded = b.count - c.helpers;
  c.level = {b.count, unit_stats.lane_instructions, unit_stats.texture_lookups};
  c.to_fragment = {c.shaded, c.shaded * uint64_t(1 + in_words_)};
  c.to_compositor = {c.shaded - c.killed, (c.shaded - c.killed) * uint64_t(1 + out_words_)};
}

bool position_passes_through(const formats::Level& l1) {
  // The x and y of the last output are written only by a MOV of the same
  // components of the last input (no modifiers), at least once outside any
  // IF or LOOP, and both are stored alike in a way that round-trips pixel
  // indices exactly (f32, or unnormalized integers).
  const size_t nin = l1.inputs.params.size(), nout = l1.outputs.params.size();
  if (nin < 2 || nout < 2) return false;
  const formats::ParamDecl& in = l1.inputs.params[nin - 1];
  const formats::ParamDecl& out = l1.outputs.params[nout - 1];
  const bool exact = in.storage == formats::Storage::F32 || !in.normalized;
  if (!exact || in.storage != out.storage || in.normalized != out.normalized || in.components < 2 ||
      out.components < 2)
    return false;
  int depth = 0;
  uint8_t written = 0;  // of x, y: written unconditionally
  for (const formats::Instruction& ins : l1.program.code) {
    const formats::OpInfo& info = ins.info();
    if (info.flags & (formats::kIfOpen | formats::kLoopOpen)) ++depth;
    if (info.flags & (formats::kIfClose | formats::kLoopClose)) --depth;
    if (!info.has_dst() || ins.dst.file != formats::RegFile::Output || ins.dst.index != nout - 1) continue;
    const uint8_t xy = ins.dst.mask & 3;
    if (!xy) continue;
    const formats::SrcOperand& a = ins.src[0];
    if (ins.op != formats::Opcode::Mov || a.file != formats::RegFile::Input || a.index != nin - 1 || a.negate ||
        a.abs)
      return false;
    for (int c = 0; c < 2; ++c)
      if ((xy >> c & 1) && formats::swizzle_component(a.swizzle, c) != c) return false;
    if (depth == 0) written |= xy;
  }
  return written == 3;
}

bool needs_quads(const formats::Level& l1, const TextureBindings& textures) {
  // Without quads helper lanes are not modelled: only covered pixels are shaded.
  for (const formats::Instruction& ins : l1.program.code) {
    const formats::OpInfo& info = ins.info();
    if (!info.has(formats::kQuadRead)) continue;
    if (!info.has(formats::kTexture)) return true;
    const Sampler* smp = textures.sampler(ins.src[ins.src_count() - 1].index);
    if (!smp || smp->mip != MipFilter::None || smp->min != smp->mag) return true;
  }
  return false;
}

}  // namespace smash::detail
