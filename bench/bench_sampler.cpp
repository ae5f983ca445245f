// bench_sampler [RUNS [FILTER [MODE]]]: texture lookups per second of the specialized
// sampler (plan_sampler, libsmash/src/texture/sample.cpp) and of the
// reference sampler it replaced (sample_reference), measured in the same
// run, for the samplers the scenes use and a few others. Each lookup is a
// batch of 64 lanes of one 8x8 pixel block, with the quad derivatives a
// fragment lookup has. FILTER: only the lookups whose name contains it.
// MODE: the precision mode of the lookups (accurate unless given), which
// chooses the LOD rule (SPEC 7.6); the last column is the specialized
// sampler in reference mode (the exact LOD rule), measured in the same run.
// A benchmark, not a test: it asserts nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "machine_info.h"
#include "texture/texture_data.h"

namespace {

using formats::TextureTarget;
using smash::Filter;
using smash::MipFilter;
using smash::Sampler;
using smash::TexelFormat;
using smash::Texture;
using smash::Wrap;

constexpr uint32_t kLanes = 64;
constexpr uint32_t kBatches = 256;

// kBatches batches of an 8x8 block each, at random places and scales of a
// textured surface: coordinates and their derivatives across the block.
struct Lookups {
  std::vector<float> coord[3], ddx[3], ddy[3], out[4];
  Lookups() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> place(-2.0f, 3.0f), scale(-10.0f, -4.0f);
    for (auto* v : {coord, ddx, ddy}) for (int c = 0; c < 3; ++c) v[c].resize(size_t(kLanes) * kBatches);
    for (auto& o : out) o.resize(kLanes);
    for (uint32_t b = 0; b < kBatches; ++b) {
      float origin[3], step[3][2];
      for (int c = 0; c < 3; ++c) {
        origin[c] = place(rng);
        step[c][0] = std::exp2(scale(rng)), step[c][1] = std::exp2(scale(rng)) * 0.3f;
      }
      for (uint32_t l = 0; l < kLanes; ++l) {
        const float x = float(l % 8), y = float(l / 8);
        for (int c = 0; c < 3; ++c) {
          const size_t i = size_t(b) * kLanes + l;
          coord[c][i] = origin[c] + x * step[c][0] + y * step[c][1];
          ddx[c][i] = step[c][0];
          ddy[c][i] = step[c][1];
        }
      }
    }
  }
  smash::LookupArgs args(uint32_t b, smash::Precision mode) {
    smash::LookupArgs a;
    a.lanes = kLanes;
    a.precision = mode;
    for (int c = 0; c < 4; ++c) {
      const int k = c < 3 ? c : 2;
      a.coord[c] = coord[k].data() + size_t(b) * kLanes;
      a.ddx[c] = ddx[k].data() + size_t(b) * kLanes;
      a.ddy[c] = ddy[k].data() + size_t(b) * kLanes;
      a.out[c] = out[c].data();
    }
    return a;
  }
};

// Million lookups (lanes) per second: the best of `runs` passes over every batch.
double mlookups_per_s(int runs, Lookups& in, smash::Precision mode,
                      const std::function<void(const smash::LookupArgs&)>& sample) {
  double best = 1e30;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int rep = 0; rep < 4; ++rep)
      for (uint32_t b = 0; b < kBatches; ++b) sample(in.args(b, mode));
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 4.0 * kBatches * kLanes / best / 1e6;
}

Texture make_texture(TextureTarget target, TexelFormat format, uint32_t channels, uint32_t size) {
  const uint32_t h = target == TextureTarget::Tex1D ? 1 : size;
  const uint32_t d = target == TextureTarget::Tex3D ? size : (target == TextureTarget::Cube ? 6 : 1);
  Texture t = Texture::create(target, format, channels, size, h, d);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (uint32_t z = 0; z < d; ++z)
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < size; ++x) t.set_texel(x, y, z, {unit(rng), unit(rng), unit(rng), unit(rng)});
  t.build_mips();
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const std::string filter = argc > 2 ? argv[2] : "";
  const auto mode = smash::precision_from_name(argc > 3 ? argv[3] : "accurate");
  if (!mode) {
    std::fprintf(stderr, "bench_sampler: MODE must be reference, accurate, fast or half, not '%s'\n", argv[3]);
    return 2;
  }
  std::printf("bench_sampler: %d runs, mode %s, CPU %s, load average %s\n", runs,
              std::string(smash::precision_name(*mode)).c_str(), bench::cpu_model().c_str(),
              bench::load_average().c_str());
  struct Case {
    const char* name;
    TextureTarget target;
    TexelFormat format;
    uint32_t channels, size;
    Filter filter;
    MipFilter mip;
    Wrap wrap;
  };
  const Case cases[] = {
      {"2D u8 rgb 256, trilinear, repeat (Phong)", TextureTarget::Tex2D, TexelFormat::U8, 3, 256, Filter::Linear,
       MipFilter::Linear, Wrap::Repeat},
      {"1D u8 rgb 256, linear, repeat (marble)", TextureTarget::Tex1D, TexelFormat::U8, 3, 256, Filter::Linear,
       MipFilter::None, Wrap::Repeat},
      {"2D u8 rgba 256, nearest, clamp", TextureTarget::Tex2D, TexelFormat::U8, 4, 256, Filter::Nearest,
       MipFilter::None, Wrap::Clamp},
      {"2D f32 rgba 256, linear, mip nearest, mirror", TextureTarget::Tex2D, TexelFormat::F32, 4, 256,
       Filter::Linear, MipFilter::Nearest, Wrap::Mirror},
      {"2D f16 rgb 128, trilinear, repeat", TextureTarget::Tex2D, TexelFormat::F16, 3, 128, Filter::Linear,
       MipFilter::Linear, Wrap::Repeat},
      {"3D u8 rgba 32, trilinear, repeat", TextureTarget::Tex3D, TexelFormat::U8, 4, 32, Filter::Linear,
       MipFilter::Linear, Wrap::Repeat},
      {"cube f32 rgb 16, linear (BRDF)", TextureTarget::Cube, TexelFormat::F32, 3, 16, Filter::Linear,
       MipFilter::None, Wrap::Clamp},
      {"cube u8 rgba 64, trilinear", TextureTarget::Cube, TexelFormat::U8, 4, 64, Filter::Linear, MipFilter::Linear,
       Wrap::Clamp},
  };
  Lookups in;
  std::printf("%-46s %14s %14s %8s %18s\n", "lookup", "reference M/s", "planned M/s", "ratio",
              "planned exact M/s");
  for (const Case& c : cases) {
    if (std::string(c.name).find(filter) == std::string::npos) continue;
    Texture t = make_texture(c.target, c.format, c.channels, c.size);
    Sampler s;
    s.mag = s.min = c.filter;
    s.mip = c.mip;
    s.wrap = {c.wrap, c.wrap, c.wrap};
    const smash::SamplePlan plan = smash::plan_sampler(*t.data, s);
    const auto planned = [&](const smash::LookupArgs& a) { smash::sample_planned(*t.data, plan, a); };
    const double ref =
        mlookups_per_s(runs, in, *mode, [&](const smash::LookupArgs& a) { smash::sample_reference(*t.data, s, a); });
    const double fast = mlookups_per_s(runs, in, *mode, planned);
    const double exact = mlookups_per_s(runs, in, smash::Precision::Reference, planned);
    std::printf("%-46s %14.1f %14.1f %7.2fx %18.1f\n", c.name, ref, fast, fast / ref, exact);
  }
  return 0;
}
