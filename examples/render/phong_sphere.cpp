// phong_sphere ARTIFACT.smb OUT.png [SIZE] [THREADS]: renders the Phong
// sphere of section 5.1 from a .smb through the sm* API and writes a PNG.
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "formats/smb.h"
#include "phong_scene.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: phong_sphere ARTIFACT.smb OUT.png [SIZE] [THREADS]\n";
    return 2;
  }
  try {
    formats::ReadOptions ro;
    ro.source_name = argv[1];
    formats::Module m = formats::read_smb(formats::read_file_bytes(argv[1], ro.limits.max_file_bytes), ro);
    smash::ContextOptions o;
    o.threads = argc > 4 ? uint32_t(std::atoi(argv[4])) : 0;
    o.stats = true;
    smash::Context ctx(o);
    ctx.bind_program(m, argv[1]);
    uint32_t size = argc > 3 ? uint32_t(std::atoi(argv[3])) : 512;
    auto start = std::chrono::steady_clock::now();
    phong_scene::render(ctx, size);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ctx.framebuffer().write_image(argv[2]);
    const smash::RenderStats& s = ctx.stats();
    std::cout << argv[2] << ": " << size << "x" << size << ", " << s.triangles << " triangles, "
              << s.fragments_written << " fragments written, " << s.texture_lookups << " texture lookups, "
              << ms << " ms (setup and draw, " << (o.threads ? o.threads : std::thread::hardware_concurrency())
              << " threads)\n";
  } catch (const std::exception& e) {
    std::cerr << "phong_sphere: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
