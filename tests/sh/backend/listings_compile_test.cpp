// The paper's listings (examples/shaders/paper_listings.h) through the
// whole backend, for the default target and for one without NOISE and
// branching: the artifacts validate and read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "paper_listings.h"
#include "formats/smb.h"
#include "sh/compile.h"
#include "machine_runner.h"
#include "sh/error.h"
#include <random>

namespace {

sh::Target reduced() {
  sh::Target t = sh::default_target();
  t.name = "no-noise-no-branching";
  for (auto& l : t.levels) l.noise = l.branching = false;
  return t;
}

void check(const sh::Artifact& a, const char* what) {
  formats::Module m = formats::read_smb(a.smb);
  EXPECT_EQ(m, a.module) << what;
  std::printf("%-28s levels:", what);
  for (const auto& l : m.levels)
    std::printf(" [%zu instructions, %u temps]", l.program.code.size(), l.program.temp_count);
  std::printf(" constants %zu, textures %zu\n", m.constants.size(), m.textures.size());
}

TEST(ListingsCompile, Phong) {
  listings::Globals g;
  auto p = listings::phong(g);
  sh::Artifact a = sh::compile("phong", {p.vertex, p.fragment}, sh::default_target());
  check(a, "phong");
  std::vector<std::string> names;
  for (const auto& b : a.module.attributes) names.push_back(b.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "modelview"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "julia_c"), names.end());
  ASSERT_EQ(a.module.textures.size(), 2u);  // units in order of first use
  EXPECT_EQ(a.module.textures[0].name == "phong_kd" ? a.module.textures[1].name : a.module.textures[0].name,
            "phong_ks");
  check(sh::compile("phong", {p.vertex, p.fragment}, reduced()), "phong (reduced)");
}

TEST(ListingsCompile, NoiseWithAndWithoutTheOpcode) {
  listings::Globals g;
  auto v = listings::noise_vertex(g);
  auto f = listings::noise_fragment(g, 4);
  sh::Artifact a = sh::compile("pnm", {v, f}, sh::default_target());
  check(a, "pnm");
  EXPECT_TRUE(a.generated_textures.empty());
  sh::Artifact r = sh::compile("pnm", {v, f}, reduced());
  check(r, "pnm (reduced)");
  ASSERT_EQ(r.generated_textures.size(), 1u);
  EXPECT_EQ(r.generated_textures[0].name, "sh_noise_hash");

  // The fragment level on the machine: the same colours both ways.
  auto bind_user = [](const sh::Artifact& art, smash::TextureBindings& tb) {
    for (const auto& b : art.module.textures) {
      if (b.name == "sh_noise_hash") continue;
      smash::Texture t = smash::Texture::create(b.target, smash::TexelFormat::F32, b.channels, 16, 1);
      for (uint32_t x = 0; x < 16; ++x) t.set_texel(x, 0, 0, {float(x) / 15.0f, 1 - float(x) / 15.0f, 0.5f, 1});
      tb.bind(b.unit, t, {});
    }
    sh_test::bind_generated(art, tb);
  };
  smash::TextureBindings ta, tr;
  bind_user(a, ta);
  bind_user(r, tr);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-3, 3);
  std::vector<sh_test::Regs> lanes(64);
  for (auto& l : lanes) {
    l.resize(a.module.levels[1].inputs.params.size());
    for (auto& reg : l)
      for (auto& c : reg) c = d(rng);
  }
  auto want = sh_test::run_level(a, 1, lanes, &ta);
  auto got = sh_test::run_level(r, 1, lanes, &tr);
  double max_diff = 0;
  for (size_t l = 0; l < lanes.size(); ++l)
    for (size_t reg = 0; reg < want[l].size(); ++reg)
      for (int c = 0; c < 4; ++c) {
        double diff = std::fabs(double(want[l][reg][size_t(c)]) - got[l][reg][size_t(c)]);
        if (!(diff <= 1e-4)) ADD_FAILURE() << "lane " << l << " reg " << reg << " comp " << c;
        max_diff = std::max(max_diff, diff);
      }
  std::printf("pnm fragment, NOISE vs lowered: max difference %.3g\n", max_diff);
}

TEST(ListingsCompile, BrdfConditionalWithoutBranching) {
  listings::Globals g;
  listings::Brdf b;
  auto v = listings::brdf_vertex(g);
  auto f = listings::brdf_fragment_conditional(b);
  check(sh::compile("brdf", {v, f}, sh::default_target()), "brdf conditional");
  sh::Artifact r = sh::compile("brdf", {v, f}, reduced());
  check(r, "brdf conditional (reduced)");
  for (const auto& l : r.module.levels)
    for (const auto& i : l.program.code) EXPECT_NE(i.op, formats::Opcode::If);
}

TEST(ListingsCompile, JuliaNeedsBranching) {
  listings::Globals g;
  auto j = listings::julia(g);
  check(sh::compile("julia", {j.vertex, j.fragment}, sh::default_target()), "julia");
  try {
    sh::compile("julia", {j.vertex, j.fragment}, reduced());
    FAIL() << "a loop without branching must be refused";
  } catch (const sh::DefinitionError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("loop"), std::string::npos);
    EXPECT_TRUE(e.where().known());
  }
}

}  // namespace
