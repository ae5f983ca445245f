// libFuzzer target: a random valid program (tests/native/differential.h's
// generator, seeded from the input), compiled to native code with the
// pinned flags, run by both engines on batches of special values; any
// difference in bits aborts (docs/native.md). Each input costs a compiler
// run (about a second), so a bounded run sees tens of programs: the
// differential test's 500 are the breadth, this is the open-ended search.
#include <cstdio>
#include <cstdlib>

#include "differential.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uint32_t seed = 2166136261u;  // FNV-1a of the input
  for (size_t i = 0; i < size; ++i) seed = (seed ^ data[i]) * 16777619u;
  const bool fragment = (seed & 1) != 0;
  const std::string text = native_test::ProgramWriter(seed, fragment).program();
  const formats::Module m =
      native_test::load(fragment ? native_test::fragment_module(text, 8) : native_test::vertex_module(text, 8));
  native_test::TempDir dir;
  const native_test::fs::path object = dir.path / "p.so";
  native_test::compile(smash::native::generate_source(m, native_test::best_isa(), "fuzz"), object);
  for (int mode = 0; mode < 4; ++mode) {
    const std::string diff =
        native_test::compare_engines(m, fragment ? 1 : 0, native_test::kModes[mode], object, {}, seed);
    if (!diff.empty()) {
      std::fprintf(stderr, "native and interpreter differ: %s\nprogram:\n%s\n", diff.c_str(), text.c_str());
      std::abort();
    }
  }
  return 0;
}
