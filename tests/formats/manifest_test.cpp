// The JSON manifest: SHA-256, building from a module, parsing and checking,
// and pairing with an .smb.
//
// If SH_MANIFEST_OUT_DIR is set, the manifest built here is written there as
// formats_manifest_test.json, so tests/formats/check_manifests.py can check
// it against formats/manifest.schema.json.
#include "formats/manifest.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "formats/error.h"

namespace {

using formats::FormatError;
using nlohmann::json;

template <typename F>
FormatError expect_rule(F&& f, const std::string& rule) {
  try {
    f();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.rule(), rule) << e.what();
    return e;
  }
  ADD_FAILURE() << "expected FormatError with rule " << rule;
  return FormatError(rule, "", "(not thrown)");
}

std::vector<uint8_t> bytes_of(std::string_view s) { return {s.begin(), s.end()}; }

formats::ParamDecl param(const char* name, formats::Semantic sem, formats::Storage s, uint8_t n,
                         bool normalized = true) {
  formats::ParamDecl p;
  p.name = name;
  p.semantic = sem;
  p.storage = s;
  p.components = n;
  p.normalized = normalized;
  return p;
}

formats::Instruction ins(formats::Opcode op, uint8_t control = 0) {
  formats::Instruction i;
  i.op = op;
  i.control = control;
  return i;
}

// A small module in the shape of the paper's Phong example (5.1).
formats::Module sample_module() {
  using formats::Semantic;
  using formats::Storage;
  formats::Module m;
  m.producer = {"manifest_test", "1.2.3"};
  float inf = std::numeric_limits<float>::infinity();
  m.constants = {
      {0.5f, 0.25f, 0.0f, 1.0f},        // 0: literals
      {1.0f, 0.5f, 0.25f, 7.0f},        // 1: light_color (3 components)
      {1, 2, 3, 4},     {5, 6, 7, 8},   // 2..5: mvp (hidden projective matrix)
      {9, 10, 11, 12},  {13, 14, 15, 16},
      {inf, -inf, std::numeric_limits<float>::quiet_NaN(), -0.5f},  // 6: odd
  };
  m.attributes = {
      {"light_color", formats::AttributeKind::Tuple, Semantic::Color, 3, 1, false},
      {"mvp", formats::AttributeKind::ProjXform, Semantic::Param, 4, 2, true},
      {"odd", formats::AttributeKind::Tuple, Semantic::Param, 4, 6, false},
  };
  m.textures = {{"kd", 0, formats::TextureTarget::Tex2D, 3},
                {"env", 1, formats::TextureTarget::Cube, 4}};
  m.host.temp_count = 2;
  m.host.code = {ins(formats::Opcode::Mmul)};

  formats::Level v;
  v.level = 0;
  v.inputs.params = {param("ui", Semantic::TexCoord, Storage::F32, 2),
                     param("nm", Semantic::Normal, Storage::F32, 3),
                     param("pm", Semantic::Point, Storage::F32, 3)};
  v.outputs.params = {param("hv", Semantic::Vector, Storage::F32, 3),
                      param("ec", Semantic::Color, Storage::U8, 3),
                      param("pd", Semantic::Point, Storage::F32, 4)};
  v.program.temp_count = 3;
  v.program.code = {ins(formats::Opcode::Dp4), ins(formats::Opcode::Dp4),
                    ins(formats::Opcode::Mov)};

  formats::Level f;
  f.level = 1;
  f.inputs.params = {param("hv", Semantic::Vector, Storage::F32, 3),
                     param("u", Semantic::TexCoord, Storage::F32, 2),
                     param("rv", Semantic::Normal, Storage::F32, 3),
                     param("ec", Semantic::Color, Storage::F32, 3),
                     param("pdz", Semantic::Param, Storage::F32, 1),
                     param("pdxy", Semantic::Param, Storage::U16, 2, false)};
  f.outputs.params = {param("fc", Semantic::Color, Storage::U8, 3),
                      param("fpdz", Semantic::Param, Storage::F32, 1),
                      param("fpdxy", Semantic::Param, Storage::U16, 2, false)};
  f.program.temp_count = 5;
  f.program.code = {ins(formats::Opcode::Tex, uint8_t(formats::TextureTarget::Tex2D)),
                    ins(formats::Opcode::Tex, uint8_t(formats::TextureTarget::Cube)),
                    ins(formats::Opcode::Ddx), ins(formats::Opcode::Kil),
                    ins(formats::Opcode::Mov)};
  m.levels = {v, f};
  return m;
}

const std::vector<uint8_t> kSmbBytes = bytes_of("SMB\x01 stand-in bytes of an artifact");

json sample_manifest() { return formats::make_manifest(sample_module(), kSmbBytes, "phong.smb"); }

TEST(Sha256, NistVectors) {
  EXPECT_EQ(formats::sha256_hex({}),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(formats::sha256_hex(bytes_of("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(formats::sha256_hex(bytes_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(MakeManifest, TopLevel) {
  json j = sample_manifest();
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_EQ(j["producer"], (json{{"name", "manifest_test"}, {"version", "1.2.3"}}));
  EXPECT_EQ(j["artifact"]["file"], "phong.smb");
  EXPECT_EQ(j["artifact"]["sha256"], formats::sha256_hex(kSmbBytes));
  EXPECT_EQ(j["artifact"]["bytes"], kSmbBytes.size());
  EXPECT_EQ(j["artifact"]["format_version"], "1.0");
  EXPECT_EQ(j["capabilities"], (json{"derivatives", "kill", "texture-cube"}));
  EXPECT_EQ(j["host_program"], (json{{"instructions", 1}, {"temps", 2}}));
  EXPECT_EQ(j.size(), 8u);
}

TEST(MakeManifest, Attributes) {
  json a = sample_manifest()["attributes"];
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], (json{{"name", "light_color"},
                        {"kind", "tuple"},
                        {"semantic", "color"},
                        {"components", 3},
                        {"slot", 1},
                        {"slots", 1},
                        {"hidden", false},
                        {"default", {1.0, 0.5, 0.25}}}));
  EXPECT_EQ(a[1]["name"], "mvp");
  EXPECT_EQ(a[1]["kind"], "projxform4x4");
  EXPECT_EQ(a[1]["slot"], 2);
  EXPECT_EQ(a[1]["slots"], 4);
  EXPECT_EQ(a[1]["hidden"], true);
  EXPECT_EQ(a[1]["default"], (json{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}));
  EXPECT_EQ(a[2]["default"], (json{"inf", "-inf", "nan", -0.5}));
}

TEST(MakeManifest, TexturesAndLevels) {
  json j = sample_manifest();
  EXPECT_EQ(j["textures"],
            (json{{{"name", "kd"}, {"unit", 0}, {"target", "2D"}, {"channels", 3}},
                  {{"name", "env"}, {"unit", 1}, {"target", "CUBE"}, {"channels", 4}}}));
  json levels = j["levels"];
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels[0]["level"], 0);
  EXPECT_EQ(levels[0]["stage"], "vertex");
  EXPECT_EQ(levels[0]["instructions"], 3);
  EXPECT_EQ(levels[0]["temps"], 3);
  EXPECT_EQ(levels[0]["inputs"]["words"], 8);
  // hv f32x3 at 0, ec u8x3 at 12, pd f32x4 rounds up to 16: 32 bytes.
  EXPECT_EQ(levels[0]["outputs"]["words"], 8);
  EXPECT_EQ(levels[0]["outputs"]["params"][1]["byte_offset"], 12);
  EXPECT_EQ(levels[0]["outputs"]["params"][1]["byte_size"], 3);
  EXPECT_EQ(levels[0]["outputs"]["params"][2]["byte_offset"], 16);

  EXPECT_EQ(levels[1]["stage"], "fragment");
  EXPECT_EQ(levels[1]["instructions"], 5);
  EXPECT_EQ(levels[1]["temps"], 5);
  json in = levels[1]["inputs"];
  EXPECT_EQ(in["words"], 13);
  ASSERT_EQ(in["params"].size(), 6u);
  EXPECT_EQ(in["params"][5], (json{{"name", "pdxy"},
                                   {"semantic", "param"},
                                   {"storage", "u16"},
                                   {"components", 2},
                                   {"normalized", false},
                                   {"byte_offset", 48},
                                   {"byte_size", 4}}));
  EXPECT_EQ(in["params"][4]["byte_offset"], 44);
  EXPECT_EQ(levels[1]["outputs"]["words"], 3);  // fc 0..2, fpdz 4, fpdxy 8
}

TEST(MakeManifest, EmptyModuleHasEmptyArrays) {
  formats::Module m;
  json j = formats::make_manifest(m, {}, "empty.smb");
  EXPECT_TRUE(j["attributes"].is_array() && j["attributes"].empty());
  EXPECT_TRUE(j["textures"].is_array() && j["textures"].empty());
  EXPECT_TRUE(j["levels"].is_array() && j["levels"].empty());
  EXPECT_TRUE(j["capabilities"].is_array() && j["capabilities"].empty());
  EXPECT_EQ(j["artifact"]["sha256"],
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_NO_THROW(formats::parse_manifest(j.dump()));
}

TEST(MakeManifest, WritesForSchemaCheck) {
  const char* dir = std::getenv("SH_MANIFEST_OUT_DIR");
  if (dir == nullptr || *dir == 0) GTEST_SKIP() << "SH_MANIFEST_OUT_DIR not set";
  std::ofstream out(std::string(dir) + "/formats_manifest_test.json");
  ASSERT_TRUE(out) << "cannot write into " << dir;
  out << sample_manifest().dump(2) << "\n";
  std::ofstream empty(std::string(dir) + "/formats_manifest_test_empty.json");
  ASSERT_TRUE(empty) << "cannot write into " << dir;
  empty << formats::make_manifest(formats::Module{}, {}, "empty.smb").dump(2) << "\n";
}

TEST(ParseManifest, AcceptsItsOwnDump) {
  json j = sample_manifest();
  for (int indent : {-1, 2}) {
    json back = formats::parse_manifest(j.dump(indent), "phong.json");
    // NaN strings and numbers survive as written; every float survives exactly.
    EXPECT_EQ(back, j);
  }
}

TEST(ParseManifest, RejectsNonJson) {
  FormatError e = expect_rule([] { formats::parse_manifest("{\"schema_version\": 1,", "x.json"); },
                              "manifest-json");
  EXPECT_EQ(e.where(), "x.json");
  EXPECT_NE(e.detail().find("byte"), std::string::npos) << e.detail();
  expect_rule([] { formats::parse_manifest(""); }, "manifest-json");
  expect_rule([] { formats::parse_manifest("not json"); }, "manifest-json");
}

TEST(ParseManifest, RejectsNonObject) {
  expect_rule([] { formats::parse_manifest("[1, 2]"); }, "manifest-field");
}

TEST(ParseManifest, RejectsMissingSchemaVersion) {
  json j = sample_manifest();
  j.erase("schema_version");
  FormatError e = expect_rule([&] { formats::parse_manifest(j.dump()); }, "manifest-field");
  EXPECT_NE(e.detail().find("/schema_version"), std::string::npos) << e.detail();
}

TEST(ParseManifest, RejectsNewerSchemaVersion) {
  json j = sample_manifest();
  j["schema_version"] = 2;
  FormatError e =
      expect_rule([&] { formats::parse_manifest(j.dump(), "new.json"); }, "manifest-schema-version");
  EXPECT_EQ(e.where(), "new.json");
  EXPECT_NE(e.detail().find("version 1"), std::string::npos) << e.detail();
  EXPECT_NE(e.detail().find("upgrade"), std::string::npos) << e.detail();
}

TEST(ParseManifest, RejectsBadSchemaVersionTypes) {
  for (json v : {json("1"), json(1.5), json(0), json(-1), json(true), json(nullptr)}) {
    json j = sample_manifest();
    j["schema_version"] = v;
    FormatError e = expect_rule([&] { formats::parse_manifest(j.dump()); }, "manifest-field");
    EXPECT_NE(e.detail().find("/schema_version"), std::string::npos) << e.detail();
  }
}

// Each edit breaks one field; the message must name its JSON path.
TEST(ParseManifest, NamesThePathAtFault) {
  struct Case {
    const char* path;
    void (*edit)(json&);
  };
  const Case cases[] = {
      {"/attributes/1/slot", [](json& j) { j["attributes"][1]["slot"] = "two"; }},
      {"/attributes/2/slot", [](json& j) { j["attributes"][2]["slot"] = -1; }},
      {"/attributes/0/name", [](json& j) { j["attributes"][0].erase("name"); }},
      {"/attributes/0/kind", [](json& j) { j["attributes"][0]["kind"] = "quaternion"; }},
      {"/attributes/1/hidden", [](json& j) { j["attributes"][1]["hidden"] = 1; }},
      {"/attributes/2/default/1", [](json& j) { j["attributes"][2]["default"][1] = "-infinity"; }},
      {"/attributes", [](json& j) { j["attributes"] = json::object(); }},
      {"/artifact/sha256", [](json& j) { j["artifact"]["sha256"] = std::string(64, 'A'); }},
      {"/artifact/sha256", [](json& j) { j["artifact"]["sha256"] = "abc"; }},
      {"/artifact/bytes", [](json& j) { j["artifact"]["bytes"] = 1.5; }},
      {"/artifact", [](json& j) { j.erase("artifact"); }},
      {"/producer/name", [](json& j) { j["producer"]["name"] = nullptr; }},
      {"/capabilities/0", [](json& j) { j["capabilities"][0] = 3; }},
      {"/textures/1/target", [](json& j) { j["textures"][1]["target"] = "cube"; }},
      {"/textures/0/unit", [](json& j) { j["textures"][0].erase("unit"); }},
      {"/levels/1/stage", [](json& j) { j["levels"][1]["stage"] = "geometry"; }},
      {"/levels/0/inputs", [](json& j) { j["levels"][0]["inputs"] = json::array(); }},
      {"/levels/1/inputs/params/5/byte_offset",
       [](json& j) { j["levels"][1]["inputs"]["params"][5].erase("byte_offset"); }},
      {"/levels/1/outputs/params/0/storage",
       [](json& j) { j["levels"][1]["outputs"]["params"][0]["storage"] = "f16"; }},
      {"/levels/0", [](json& j) { j["levels"][0] = 0; }},
      {"/host_program/temps", [](json& j) { j["host_program"]["temps"] = "2"; }},
  };
  for (const Case& c : cases) {
    json j = sample_manifest();
    c.edit(j);
    FormatError e =
        expect_rule([&] { formats::parse_manifest(j.dump(), "bad.json"); }, "manifest-field");
    EXPECT_EQ(e.where(), "bad.json");
    EXPECT_NE(e.detail().find(std::string(c.path) + " "), std::string::npos)
        << c.path << " not in: " << e.detail();
    EXPECT_NE(e.detail().find("expected"), std::string::npos) << e.detail();
  }
}

TEST(CheckPair, AcceptsMatchingBytes) {
  json j = formats::parse_manifest(sample_manifest().dump(), "phong.json");
  EXPECT_NO_THROW(formats::check_pair(j, kSmbBytes, "phong.json", "phong.smb"));
}

TEST(CheckPair, RejectsOtherBytes) {
  json j = sample_manifest();
  std::vector<uint8_t> other = kSmbBytes;
  other.back() ^= 1;
  FormatError e = expect_rule(
      [&] { formats::check_pair(j, other, "phong.json", "other.smb"); }, "manifest-hash-mismatch");
  EXPECT_EQ(e.where(), "phong.json");
  const std::string& d = e.detail();
  EXPECT_NE(d.find(formats::sha256_hex(kSmbBytes)), std::string::npos) << d;
  EXPECT_NE(d.find(formats::sha256_hex(other)), std::string::npos) << d;
  EXPECT_NE(d.find("other.smb"), std::string::npos) << d;
  EXPECT_NE(d.find("rebuild"), std::string::npos) << d;
}

TEST(CheckPair, RejectsManifestWithoutHash) {
  json j = sample_manifest();
  j["artifact"].erase("sha256");
  expect_rule([&] { formats::check_pair(j, kSmbBytes, "phong.json", "phong.smb"); },
              "manifest-field");
}

// A manifest that keeps the right SHA-256 but says something else than the
// artifact (issue 23) is refused, naming the field; a renamed pair is not.
TEST(CheckManifestMatches, EveryFieldIsCheckedAgainstTheArtifact) {
  const formats::Module m = sample_module();
  json good = formats::parse_manifest(sample_manifest().dump(2), "phong.json");
  EXPECT_NO_THROW(formats::check_manifest_matches(good, m, kSmbBytes, "phong.json", "phong.smb"));
  json renamed = good;
  renamed["artifact"]["file"] = "other-name.smb";
  EXPECT_NO_THROW(formats::check_manifest_matches(renamed, m, kSmbBytes, "phong.json", "phong.smb"));
  struct Case {
    std::function<void(json&)> edit;
    std::string path;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["attributes"][0]["name"] = "renamed"; }, "/attributes/0/name"},
      {[](json& j) { j["attributes"][0]["hidden"] = !j["attributes"][0]["hidden"].get<bool>(); }, "/attributes/0/hidden"},
      {[](json& j) { j["textures"][0]["unit"] = 7; }, "/textures/0/unit"},
      {[](json& j) { j["capabilities"].push_back("noise"); }, "/capabilities"},
      {[](json& j) { j["artifact"]["bytes"] = 1; }, "/artifact/bytes"},
      {[](json& j) { j["levels"][0]["inputs"]["params"][0]["name"] = "q"; }, "/levels/0/inputs/params/0/name"},
      {[](json& j) { j["host_program"]["temps"] = 99; }, "/host_program/temps"},
      {[](json& j) { j["attributes"].erase(0); }, "/attributes/0"},
  };
  for (const Case& c : cases) {
    json j = good;
    c.edit(j);
    FormatError e = expect_rule([&] { formats::check_manifest_matches(j, m, kSmbBytes, "phong.json", "phong.smb"); },
                                "manifest-field-mismatch");
    EXPECT_EQ(e.where(), "phong.json");
    EXPECT_EQ(e.detail().rfind(c.path, 0), 0u) << c.path << " not first in: " << e.detail();
    EXPECT_NE(e.detail().find("regenerate it"), std::string::npos) << e.detail();
  }
  // The hash is checked first: another artifact's manifest is still a hash mismatch.
  std::vector<uint8_t> other = kSmbBytes;
  other.back() ^= 1;
  expect_rule([&] { formats::check_manifest_matches(good, m, other, "phong.json", "other.smb"); },
              "manifest-hash-mismatch");
}

}  // namespace
