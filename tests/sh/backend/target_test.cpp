// Target descriptions: the shipped default, good and bad JSON.
#include <gtest/gtest.h>

#include <fstream>

#include "sh/error.h"
#include "sh/target.h"

namespace {

std::string error_of(const std::string& json) {
  try {
    sh::parse_target(json, "t.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Target, DefaultMatchesShippedJson) {
  const sh::Target& t = sh::default_target();
  EXPECT_EQ(t.name, "smash-default");
  ASSERT_EQ(t.levels.size(), 2u);
  EXPECT_EQ(t.levels[0].temps, 64u);
  EXPECT_FALSE(t.levels[0].derivatives);
  EXPECT_FALSE(t.levels[0].kill);
  EXPECT_TRUE(t.levels[1].derivatives);
  EXPECT_TRUE(t.levels[1].kill);
  EXPECT_TRUE(t.has_noise(1));
  EXPECT_TRUE(t.has_branching(0));
  sh::Target from_file = sh::load_target(std::string(SH_SOURCE_DIR) + "/libsh/targets/default.json");
  EXPECT_EQ(from_file.levels[1].constants, t.levels[1].constants);
}

TEST(Target, ParsesFieldsAndDefaults) {
  sh::Target t = sh::parse_target(R"({"name": "tiny", "description": "x",
      "levels": [{"temps": 2, "noise": false}, {"branching": false, "texture_units": 1}]})");
  EXPECT_EQ(t.name, "tiny");
  EXPECT_EQ(t.levels[0].temps, 2u);
  EXPECT_FALSE(t.levels[0].noise);
  EXPECT_EQ(t.levels[0].constants, 256u);  // default
  EXPECT_FALSE(t.levels[0].derivatives);   // level 0 default
  EXPECT_FALSE(t.levels[1].branching);
  EXPECT_EQ(t.levels[1].texture_units, 1u);
  EXPECT_TRUE(t.levels[1].derivatives);
  sh::Target one = sh::parse_target(R"({"levels": [{}]})");
  EXPECT_EQ(one.levels.size(), 1u);
  EXPECT_THROW(one.level(1), sh::DefinitionError);
}

TEST(Target, BadJsonNamesFileAndPath) {
  std::string e = error_of("{\"levels\": [");
  EXPECT_NE(e.find("t.json"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;

  e = error_of(R"({"levels": [{}], "speed": 3})");
  EXPECT_NE(e.find("$.speed"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field"), std::string::npos) << e;

  e = error_of(R"({"levels": [{"temps": 4}, {"temp": 4}]})");
  EXPECT_NE(e.find("$.levels[1].temp"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field 'temp'"), std::string::npos) << e;

  e = error_of(R"({"levels": [{"temps": "64"}]})");
  EXPECT_NE(e.find("$.levels[0].temps"), std::string::npos) << e;
  EXPECT_NE(e.find("a string"), std::string::npos) << e;

  e = error_of(R"({"levels": [{"temps": -1}]})");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = error_of(R"({"levels": [{"instructions": 1000000}]})");
  EXPECT_NE(e.find("$.levels[0].instructions"), std::string::npos) << e;
  e = error_of(R"({"levels": [{"temps": 2.5}]})");
  EXPECT_NE(e.find("fraction"), std::string::npos) << e;

  e = error_of(R"({"levels": [{"noise": 1}]})");
  EXPECT_NE(e.find("$.levels[0].noise"), std::string::npos) << e;
  EXPECT_NE(e.find("true or false"), std::string::npos) << e;

  e = error_of(R"({"name": "x"})");
  EXPECT_NE(e.find("$.levels"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  e = error_of(R"({"levels": []})");
  EXPECT_NE(e.find("1 or 2"), std::string::npos) << e;
  e = error_of(R"({"levels": [{}, {}, {}]})");
  EXPECT_NE(e.find("3 entries"), std::string::npos) << e;
  e = error_of(R"({"levels": [3]})");
  EXPECT_NE(e.find("$.levels[0]"), std::string::npos) << e;
  e = error_of(R"([1, 2])");
  EXPECT_NE(e.find("expected an object"), std::string::npos) << e;
  e = error_of(R"({"name": 5, "levels": [{}]})");
  EXPECT_NE(e.find("$.name"), std::string::npos) << e;
  e = error_of(R"({"levels": [{"derivatives": true}]})");
  EXPECT_NE(e.find("$.levels[0].derivatives"), std::string::npos) << e;
  EXPECT_NE(e.find("vertex"), std::string::npos) << e;
}

TEST(Target, LoadMissingFile) {
  try {
    sh::load_target("/nonexistent/target.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/target.json"), std::string::npos);
  }
}

TEST(Target, CurrentTarget) {
  EXPECT_EQ(sh::current_target().name, sh::default_target().name);
  sh::Target t = sh::parse_target(R"({"name": "other", "levels": [{}, {}]})");
  sh::set_current_target(t);
  EXPECT_EQ(sh::current_target().name, "other");
  sh::set_current_target(sh::default_target());
  EXPECT_EQ(sh::current_target().name, "smash-default");
}

}  // namespace
