// The disassembly of every listing of the paper, compiled for the default
// target, against tests/golden/sh/NAME.sasm. A change to the compiler that
// changes generated code shows up here; the files change only through
// scripts/regen-sh-golden.sh (which sets SH_REGENERATE_GOLDEN), and each
// change is explained in its commit. What the code computes is checked
// independently by listings_machine_test.
#include <gtest/gtest.h>

#include <formats/smb.h>
#include <formats/text.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "paper_listings.h"

namespace {

std::string golden_path(const std::string& name) {
  return std::string(SH_SOURCE_DIR) + "/tests/golden/sh/" + name + ".sasm";
}

void check(const std::string& name, const std::vector<ShShader>& shaders) {
  sh::CompileOptions o;
  o.debug_info = false;  // source paths differ between checkouts
  sh::Artifact a = sh::compile(name, shaders, sh::default_target(), o);
  // What was written reads back, and decodes to the same module.
  formats::Module back = formats::read_smb(a.smb);
  EXPECT_EQ(back, a.module) << name;
  std::string text = formats::disassemble(a.module);
  if (const char* regen = std::getenv("SH_REGENERATE_GOLDEN"); regen && std::string(regen) == "1") {
    std::vector<uint8_t> bytes(text.begin(), text.end());
    formats::write_file_atomic(golden_path(name), bytes);
    std::printf("regenerated %s\n", golden_path(name).c_str());
    return;
  }
  std::ifstream f(golden_path(name));
  ASSERT_TRUE(f) << golden_path(name) << " is missing: run scripts/regen-sh-golden.sh";
  std::stringstream want;
  want << f.rdbuf();
  EXPECT_EQ(text, want.str()) << name << ": generated code changed; if on purpose, run "
                                          "scripts/regen-sh-golden.sh and explain the change in the commit";
}

TEST(ListingsGolden, Disassembly) {
  listings::Globals g;
  listings::Brdf b;
  auto phong = listings::phong(g);
  check("phong", {phong.vertex, phong.fragment});
  listings::Phong modular(g, 32.0, "kd", "ks");
  check("modular_phong_32", {modular.shaders().vertex, modular.shaders().fragment});
  auto hf0 = listings::brdf_vertex(g);
  check("brdf_unrolled", {hf0, listings::brdf_fragment_unrolled(b)});
  check("brdf_conditional", {hf0, listings::brdf_fragment_conditional(b)});
  auto pnm0 = listings::noise_vertex(g);
  check("noise4", {pnm0, listings::noise_fragment(g, 4)});
  check("noise8", {pnm0, listings::noise_fragment(g, 8)});
  auto julia = listings::julia(g);
  check("julia", {julia.vertex, julia.fragment});
}

}  // namespace
