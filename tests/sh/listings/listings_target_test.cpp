// The listings against targets: the debug section names the user's lines,
// a target too small for a shader is a definition error naming the shader
// and the values live where it overflowed, and introspection of the target
// happens while the shader is defined.
#include <gtest/gtest.h>

#include <string>

#include "paper_listings.h"

namespace {

TEST(ListingsTarget, DebugSectionNamesTheUsersLines) {
  listings::Globals g;
  auto s = listings::phong(g);
  sh::Artifact a = sh::compile("phong", {s.vertex, s.fragment});
  ASSERT_TRUE(a.module.debug.has_value());
  bool names_listing = false;
  for (const auto& f : a.module.debug->files) names_listing |= f.find("paper_listings.h") != std::string::npos;
  EXPECT_TRUE(names_listing);
  // Most instructions of each level have a line.
  for (uint32_t level = 0; level < 2; ++level) {
    size_t located = 0;
    for (const auto& l : a.module.debug->locations) located += l.level == level;
    EXPECT_GE(located * 10, a.module.levels[level].program.code.size() * 8) << "level " << level;
  }
}

TEST(ListingsTarget, RegisterOverflowNamesShaderAndLiveValues) {
  listings::Globals g;
  auto s = listings::phong(g);
  sh::Target small = sh::default_target();
  small.levels[0].temps = 2;
  try {
    sh::compile("phong", {s.vertex, s.fragment}, small);
    FAIL() << "compiled into 2 temporaries";
  } catch (const sh::DefinitionError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("phong0"), std::string::npos) << m;
    EXPECT_NE(m.find("paper_listings.h:"), std::string::npos) << m;
    EXPECT_NE(m.find("live"), std::string::npos) << m;
  }
}

TEST(ListingsTarget, JuliaNeedsBranching) {
  listings::Globals g;
  auto s = listings::julia(g);
  sh::Target flat = sh::default_target();
  flat.levels[1].branching = false;
  try {
    sh::compile("julia", {s.vertex, s.fragment}, flat);
    FAIL() << "a loop compiled without branching";
  } catch (const sh::DefinitionError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("paper_listings.h:"), std::string::npos) << m;
    EXPECT_NE(m.find("loop"), std::string::npos) << m;
  }
}

TEST(ListingsTarget, ConditionalBrdfWithoutBranchingSelects) {
  listings::Globals g;
  listings::Brdf b;
  auto hf0 = listings::brdf_vertex(g);
  auto hf1 = listings::brdf_fragment_conditional(b);
  sh::Target flat = sh::default_target();
  flat.levels[1].branching = false;
  sh::Artifact a = sh::compile("hf", {hf0, hf1}, flat);
  for (const auto& ins : a.module.levels[1].program.code) EXPECT_NE(ins.op, formats::Opcode::If);
}

TEST(ListingsTarget, AShaderNeverEndedIsAnError) {
  ShShader s = shBeginShader(1);
  shAbandonShader();
  try {
    sh::compile("open", {s});
    FAIL();
  } catch (const sh::DefinitionError& e) {
    EXPECT_NE(std::string(e.what()).find("never ended"), std::string::npos) << e.what();
  }
}

}  // namespace
