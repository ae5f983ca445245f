// bench_render [RUNS]: median frame times of the pipeline on the paper's
// scenes at 512x512, per precision mode and thread count, with ratios
// against a baseline measured in the same run (accurate, 1 thread).
// A benchmark, not a test: it asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "formats/smb.h"
#include "formats/text.h"
#include "phong_scene.h"

namespace {

formats::Module assemble_file(const std::string& path) {
  std::vector<uint8_t> b = formats::read_file_bytes(path, 1 << 20);
  return formats::read_smb(formats::write_smb(formats::assemble(std::string(b.begin(), b.end()), path)));
}

// The Julia set of section 5.4 on a full-screen quad: uv in [-1.5, 1.5]^2.
void julia_setup(smash::Context& ctx, uint32_t size) {
  ctx.set_framebuffer(size, size);
  ctx.clear({0, 0, 0, 1});
  std::vector<float> identity = phong_scene::rows(glm::mat4(1));
  ctx.set_attribute("perspective", identity);
  ctx.set_attribute("modelview", identity);
  smash::Texture ramp = smash::Texture::create(formats::TextureTarget::Tex1D, smash::TexelFormat::U8, 3, 256);
  for (uint32_t i = 0; i < 256; ++i) {
    float t = float(i) / 255.0f;
    ramp.set_texel(i, 0, 0, {t, t * t, 0.5f + 0.5f * t, 1});
  }
  ctx.bind_texture("julia_map", ramp, {});
}

void julia_draw(smash::Context& ctx) {
  std::vector<float> uv = {-1.5f, 1.5f, 1.5f, 1.5f, -1.5f, -1.5f, 1.5f, -1.5f};
  std::vector<float> p = {-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0};
  ctx.draw_arrays(formats::PrimitiveMode::TriangleStrip, {{uv, p}, {2, 3}}, 0, 4);
}

double median_ms(int runs, const std::function<void()>& frame) {
  std::vector<double> t;
  frame();  // warm up (MIP chains, pools)
  for (int i = 0; i < runs; ++i) {
    auto a = std::chrono::steady_clock::now();
    frame();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::atoi(argv[1]) : 7;
  std::string src = SH_SOURCE_DIR;
  formats::Module phong = assemble_file(src + "/examples/asm/phong.sasm");
  formats::Module julia = assemble_file(src + "/examples/asm/julia.sasm");
  smash::Mesh sphere = smash::make_sphere(128, 64);  // 16k triangles, as the peer benchmark specifies
  struct Variant {
    const char* name;
    smash::Precision precision;
    uint32_t threads;
  };
  const Variant variants[] = {{"accurate, 1 thread", smash::Precision::Accurate, 1},
                              {"accurate, 2 threads", smash::Precision::Accurate, 2},
                              {"reference, 1 thread", smash::Precision::Reference, 1},
                              {"fast, 1 thread", smash::Precision::Fast, 1},
                              {"half, 1 thread", smash::Precision::Half, 1}};
  std::printf("%-8s %-22s %10s %10s\n", "scene", "variant", "median ms", "vs base");
  for (const char* scene : {"phong", "julia"}) {
    double base = 0;
    for (const Variant& v : variants) {
      smash::ContextOptions o;
      o.precision = v.precision;
      o.threads = v.threads;
      smash::Context ctx(o);
      double ms;
      if (std::string(scene) == "phong") {
        ctx.bind_program(phong, "phong");
        phong_scene::setup(ctx, 512);
        smash::Context::VertexArrays va{{sphere.uvs, sphere.normals, sphere.positions}, {2, 3, 3}};
        ms = median_ms(runs, [&] {
          ctx.clear({0.1f, 0.1f, 0.15f, 1});
          ctx.draw_elements(formats::PrimitiveMode::Triangles, va, sphere.indices);
        });
      } else {
        ctx.bind_program(julia, "julia");
        julia_setup(ctx, 512);
        ms = median_ms(runs, [&] { julia_draw(ctx); });
      }
      if (base == 0) base = ms;
      std::printf("%-8s %-22s %10.2f %9.2fx\n", scene, v.name, ms, base / ms);
    }
  }
  return 0;
}
