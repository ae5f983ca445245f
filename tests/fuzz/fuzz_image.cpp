// libFuzzer target: image files through the project's texture loader
// (smash::Texture::load): the regular-file and size checks, the choice of a
// reader by the file's magic, OpenImageIO's readers of the supported formats
// behind an IOProxy, and the header checks made before any texel is
// allocated (sizes, the limit with the MIP chain, a PNG's plausible size).
// Property: any bytes are a texture or a TextureError; no other exception,
// no crash, no allocation beyond the limits (-rss_limit_mb).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "smash/texture.h"

namespace {

const std::string& image_path() {
  static const std::string p = "/tmp/fuzz_image_" + std::to_string(::getpid()) + ".img";
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = image_path();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  for (formats::TextureTarget target : {formats::TextureTarget::Tex2D, formats::TextureTarget::Cube}) {
    try {
      smash::Texture::load(path, target);
    } catch (const smash::TextureError&) {
    } catch (const std::exception& e) {
      std::fprintf(stderr, "escaped as a non-TextureError: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
