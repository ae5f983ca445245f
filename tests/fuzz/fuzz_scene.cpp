// libFuzzer target: the scene reader.
// Property: any text is a scene or a SceneError; no other exception, no
// crash, no unbounded allocation. Relative paths resolve against
// tests/golden, which holds the artifacts the seed scenes name.
#include <cstdlib>
#include <cstdio>

#include "smash/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    smash::parse_scene(text, std::string(SH_SOURCE_DIR) + "/tests/golden/fuzz_scene.json");
  } catch (const smash::SceneError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped as a non-SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
