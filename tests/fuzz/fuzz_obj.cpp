// libFuzzer target: OBJ meshes through the scene reader (a scene whose only
// shape is the fuzzed file): the regular-file and size checks, tinyobjloader
// from memory, and the conversion to indexed triangles.
// Property: any bytes are a mesh or a SceneError; no other exception, no
// crash, no unbounded allocation.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "smash/scene.h"

namespace {

const std::string& obj_path() {
  static const std::string p = "/tmp/fuzz_obj_" + std::to_string(::getpid()) + ".obj";
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = obj_path();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  static const std::string scene = std::string(R"({"artifact": ")") + SH_SOURCE_DIR +
                                   R"(/tests/golden/phong.smb", "textures": {"phong_kd": {"constant": [1, 1, 1]},)"
                                   R"( "phong_ks": {"constant": [1, 1, 1]}}, "inputs": ["uv", "normal", "position"],)"
                                   R"( "geometry": [{"obj": ")" + path + R"("}]})";
  try {
    smash::parse_scene(scene, std::string(SH_SOURCE_DIR) + "/tests/golden/fuzz_obj.json");
  } catch (const smash::SceneError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped as a non-SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
