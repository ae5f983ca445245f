// Scenes (smash/scene.h): every key parses, camera helpers agree with GLM,
// every mistake names its JSON path, and a scene renders exactly what the
// same scene written in C++ (examples/render/phong_scene.h) renders.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "formats/file_io.h"
#include "formats/manifest.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "phong_scene.h"
#include "smash/scene.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string read_text(const std::string& path) {
  std::vector<uint8_t> b = formats::read_file_bytes(path, 1 << 20);
  return {b.begin(), b.end()};
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Assembles examples/asm/NAME.sasm into DIR/NAME.smb with its manifest.
void assemble_example(const fs::path& dir, const std::string& name) {
  formats::Module m = formats::assemble(read_text(std::string(SH_SOURCE_DIR) + "/examples/asm/" + name + ".sasm"));
  std::vector<uint8_t> bytes = formats::write_smb(m);
  formats::write_file_atomic((dir / (name + ".smb")).string(), bytes);
  write_text(dir / (name + ".json"), formats::make_manifest(m, bytes, name + ".smb").dump(2) + "\n");
}

class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("scene_test_" + std::to_string(getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    assemble_example(dir_, "phong");
    assemble_example(dir_, "julia");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The Phong scene of phong_scene.h, as JSON.
  static json phong() {
    return json::parse(R"({
      "artifact": "phong.smb",
      "attributes": {
        "modelview": [{"translate": [0, 0, -3]}, {"rotate": {"axis": [1, 0, 0], "radians": 0.4}}],
        "perspective": {"perspective": {"fovy": 45, "aspect": "auto", "near": 0.5, "far": 10}},
        "light_position": [3, 3, 0],
        "light_color": [18, 18, 18],
        "phong_exp": 32
      },
      "textures": {
        "phong_kd": {"checkerboard": {"size": 256, "squares": 16, "colors": [[0.9, 0.85, 0.7], [0.8, 0.25, 0.15]]}},
        "phong_ks": {"constant": [0.5, 0.5, 0.5]}
      },
      "geometry": [{"sphere": {"slices": 64, "stacks": 32}}],
      "inputs": ["uv", "normal", "position"],
      "resolution": [512, 512],
      "clear": [0.1, 0.1, 0.15, 1],
      "depth_test": "less",
      "cull": "back"
    })");
  }

  std::string write(const json& j, const std::string& name = "scene.json") {
    fs::path p = dir_ / name;
    write_text(p, j.dump(2));
    return p.string();
  }
  smash::Scene load(const json& j) { return smash::load_scene(write(j)); }

  // Loading `j` fails with a SceneError at `path` whose message holds `detail`.
  void expect_error(const json& j, const std::string& path, const std::string& detail) {
    std::string file = write(j);
    try {
      smash::load_scene(file);
      ADD_FAILURE() << "no error; expected one at " << path;
    } catch (const smash::SceneError& e) {
      EXPECT_EQ(e.json_path(), path) << e.what();
      EXPECT_NE(std::string(e.what()).find(detail), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(std::string(e.what()).rfind(file + ": ", 0), 0u) << e.what();
    }
  }

  fs::path dir_;
};

// A value the compiler cannot fold, so GLM runs here as it runs in the
// library (a folded tan is correctly rounded, the library's tanf may not be).
float opaque(float v) {
  volatile float x = v;
  return x;
}

std::array<float, 16> rows(const glm::mat4& m) {
  std::vector<float> v = phong_scene::rows(m);
  std::array<float, 16> a;
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

// ------------------------------------------------------------------ parsing

TEST_F(SceneTest, ParsesEveryTopLevelKey) {
  json j = phong();
  j["description"] = "every key";
  j["resolution"] = {320, 200};
  j["clear"] = {0.25, 0.5, 0.75};
  j["depth_test"] = "lequal";
  j["cull"] = "front";
  j["precision"] = "half";
  j["threads"] = 3;
  j["output"] = "img/out.png";
  j["tolerance"] = {{"max_abs", 0.01}, {"max_rms", 0.002}, {"max_bad_pixels", 12}, {"psnr", 45}};
  smash::Scene s = load(j);
  EXPECT_EQ(s.file, (dir_ / "scene.json").string());
  EXPECT_EQ(s.artifact, (dir_ / "phong.smb").string());
  EXPECT_EQ(s.manifest, (dir_ / "phong.json").string());
  EXPECT_EQ(s.module.levels.size(), 2u);
  EXPECT_EQ(s.width, 320u);
  EXPECT_EQ(s.height, 200u);
  EXPECT_EQ(s.clear, (std::array<float, 4>{0.25f, 0.5f, 0.75f, 1.0f}));
  EXPECT_EQ(s.depth_test, smash::DepthTest::LessEqual);
  EXPECT_EQ(s.cull, smash::CullMode::Front);
  EXPECT_EQ(s.precision, smash::Precision::Half);
  EXPECT_EQ(s.threads, 3u);
  EXPECT_EQ(s.output, (dir_ / "img" / "out.png").string());
  ASSERT_TRUE(s.tolerance);
  EXPECT_EQ(s.tolerance->max_abs, 0.01);
  EXPECT_EQ(s.tolerance->max_rms, 0.002);
  EXPECT_EQ(s.tolerance->max_bad_pixels, 12u);
  EXPECT_EQ(s.tolerance->min_psnr, 45.0);
  ASSERT_EQ(s.attributes.size(), 5u);
  ASSERT_EQ(s.textures.size(), 2u);
  ASSERT_EQ(s.geometry.size(), 1u);
  EXPECT_EQ(s.geometry[0].kind, "sphere");
  EXPECT_EQ(s.geometry[0].mesh.triangle_count(), 2u * 64 * 31);
  EXPECT_EQ(s.inputs, (std::vector<smash::MeshArray>{smash::MeshArray::Uv, smash::MeshArray::Normal,
                                                      smash::MeshArray::Position}));
}

TEST_F(SceneTest, DefaultsWhenKeysAreLeftOut) {
  json j = {{"artifact", "phong.smb"},
            {"textures", {{"phong_kd", {{"constant", {1, 1, 1}}}}, {"phong_ks", {{"constant", {0, 0, 0}}}}}},
            {"geometry", json::array({{{"sphere", json::object()}}})}};
  smash::Scene s = load(j);
  EXPECT_EQ(s.width, 512u);
  EXPECT_EQ(s.height, 512u);
  EXPECT_EQ(s.clear, (std::array<float, 4>{0, 0, 0, 1}));
  EXPECT_EQ(s.depth_test, smash::DepthTest::Less);
  EXPECT_EQ(s.cull, smash::CullMode::None);
  EXPECT_FALSE(s.precision);
  EXPECT_FALSE(s.threads);
  EXPECT_TRUE(s.output.empty());
  EXPECT_FALSE(s.tolerance);
  EXPECT_TRUE(s.attributes.empty());
  // "inputs" defaults to "auto": texcoord -> uv, normal -> normal, point -> position.
  EXPECT_EQ(s.inputs, (std::vector<smash::MeshArray>{smash::MeshArray::Uv, smash::MeshArray::Normal,
                                                      smash::MeshArray::Position}));
  EXPECT_EQ(s.geometry[0].mesh.triangle_count(), 2u * 32 * 15);
}

TEST_F(SceneTest, AttributeValueForms) {
  json j = phong();
  j["attributes"]["phong_exp"] = 8;
  j["attributes"]["light_position"] = {1, 2, 3};
  j["attributes"]["modelview"] = {1, 0, 0, 4, 0, 1, 0, 5, 0, 0, 1, 6};  // 12 values: affine 3x4
  j["attributes"]["perspective"] = json::array({{1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {13, 14, 15, 16}});
  smash::Scene s = load(j);
  std::map<std::string, std::vector<float>> v;
  for (const auto& a : s.attributes) v[a.name] = smash::attribute_values(a, s.width, s.height);
  EXPECT_EQ(v["phong_exp"], (std::vector<float>{8}));
  EXPECT_EQ(v["light_position"], (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(v["modelview"], (std::vector<float>{1, 0, 0, 4, 0, 1, 0, 5, 0, 0, 1, 6}));
  EXPECT_EQ(v["perspective"].size(), 16u);
  EXPECT_EQ(v["perspective"][4], 5.0f);
  // A matrix step with 12 values gets the row 0 0 0 1.
  j["attributes"]["modelview"] = {{"matrix", {1, 0, 0, 4, 0, 1, 0, 5, 0, 0, 1, 6}}};
  s = load(j);
  for (const auto& a : s.attributes)
    if (a.name == "modelview") {
      EXPECT_EQ(smash::attribute_values(a, 1, 1),
                (std::vector<float>{1, 0, 0, 4, 0, 1, 0, 5, 0, 0, 1, 6, 0, 0, 0, 1}));
    }
}

TEST_F(SceneTest, CameraHelpersAgreeWithGlm) {
  json j = phong();
  j["resolution"] = {640, 480};
  j["attributes"]["modelview"] = json::parse(R"([
    {"lookat": {"eye": [1, 2, 5], "center": [0, 0.5, 0], "up": [0, 1, 0]}},
    {"rotate": {"axis": [0, 1, 1], "degrees": 30}},
    {"translate": [0.5, -1, 2]},
    {"scale": [2, 3, 0.5]},
    {"scale": 1.5}
  ])");
  j["attributes"]["perspective"] = {{"perspective", {{"fovy", 60}, {"aspect", "auto"}, {"near", 0.1}, {"far", 100}}}};
  smash::Scene s = load(j);
  glm::mat4 mv = glm::lookAt(glm::vec3(1, 2, 5), glm::vec3(0, 0.5f, 0), glm::vec3(0, 1, 0));
  mv = glm::rotate(mv, glm::radians(opaque(30)), glm::vec3(0, 1, 1));
  mv = glm::translate(mv, glm::vec3(0.5f, -1, 2));
  mv = glm::scale(mv, glm::vec3(2, 3, 0.5f));
  mv = glm::scale(mv, glm::vec3(1.5f));
  glm::mat4 pr = glm::perspective(glm::radians(opaque(60)), opaque(640.0f / 480.0f), opaque(0.1f), opaque(100));
  for (const auto& a : s.attributes) {
    if (a.name == "modelview") {
      std::array<float, 16> got = smash::evaluate_steps(a.steps, s.width, s.height), want = rows(mv);
      for (size_t i = 0; i < 16; ++i) EXPECT_NEAR(got[i], want[i], 1e-5f) << i;
    }
    if (a.name == "perspective") {
      EXPECT_EQ(smash::evaluate_steps(a.steps, s.width, s.height), rows(pr));
      // "auto" follows the resolution it is rendered at.
      EXPECT_EQ(smash::evaluate_steps(a.steps, 100, 100),
                rows(glm::perspective(glm::radians(opaque(60)), opaque(1), opaque(0.1f), opaque(100))));
    }
  }
  // An explicit aspect.
  j["attributes"]["perspective"]["perspective"]["aspect"] = 2;
  s = load(j);
  for (const auto& a : s.attributes)
    if (a.name == "perspective") {
      EXPECT_EQ(smash::evaluate_steps(a.steps, 640, 480), rows(glm::perspective(glm::radians(opaque(60)), opaque(2), opaque(0.1f), opaque(100))));
    }
  // The Phong camera is bit-exact.
  s = load(phong());
  for (const auto& a : s.attributes) {
    if (a.name == "modelview") {
      EXPECT_EQ(smash::evaluate_steps(a.steps, 512, 512), rows(phong_scene::modelview()));
    }
    if (a.name == "perspective") {
      EXPECT_EQ(smash::evaluate_steps(a.steps, 512, 512), rows(phong_scene::perspective()));
    }
  }
}

TEST_F(SceneTest, ProceduralTextures) {
  smash::Scene s = load(phong());
  const smash::Texture& kd = s.textures[0].texture;
  smash::Texture want = phong_scene::checkerboard(256, 16);
  ASSERT_EQ(kd.width(), 256u);
  ASSERT_EQ(kd.height(), 256u);
  EXPECT_EQ(kd.channels(), 3u);
  EXPECT_EQ(kd.format(), smash::TexelFormat::U8);
  for (uint32_t y = 0; y < 256; y += 7)
    for (uint32_t x = 0; x < 256; x += 5) ASSERT_EQ(kd.texel(x, y, 0), want.texel(x, y, 0)) << x << "," << y;
  const smash::Texture& ks = s.textures[1].texture;
  EXPECT_EQ(ks.width(), 1u);
  EXPECT_EQ(ks.channels(), 3u);

  json j = phong();
  j["textures"]["phong_kd"] = json::parse(R"({
    "gradient": {"size": [16, 8], "from": [0, 0, 0, 1], "to": [1, 0.5, 0, 0], "axis": "y"},
    "format": "f32",
    "sampler": {"filter": "nearest", "mip": "linear", "wrap": ["clamp", "mirror"]}
  })");
  j["textures"]["phong_ks"] = json::parse(R"({"constant": [0.25], "target": "2D",
                                              "sampler": {"mag": "nearest", "min": "linear", "mip": "nearest", "wrap": "mirror"}})");
  s = load(j);
  const smash::Texture& g = s.textures[0].texture;
  EXPECT_EQ(g.width(), 16u);
  EXPECT_EQ(g.height(), 8u);
  EXPECT_EQ(g.channels(), 4u);
  EXPECT_EQ(g.format(), smash::TexelFormat::F32);
  EXPECT_EQ(g.texel(3, 0, 0), (std::array<float, 4>{0, 0, 0, 1}));
  EXPECT_EQ(g.texel(3, 7, 0), (std::array<float, 4>{1, 0.5f, 0, 0}));
  EXPECT_NEAR(g.texel(0, 1, 0)[0], 1.0f / 7, 1e-6f);
  const smash::Sampler& gs = s.textures[0].sampler;
  EXPECT_EQ(gs.mag, smash::Filter::Nearest);
  EXPECT_EQ(gs.min, smash::Filter::Nearest);
  EXPECT_EQ(gs.mip, smash::MipFilter::Linear);
  EXPECT_EQ(gs.wrap, (std::array<smash::Wrap, 3>{smash::Wrap::Clamp, smash::Wrap::Mirror, smash::Wrap::Mirror}));
  const smash::Sampler& cs = s.textures[1].sampler;
  EXPECT_EQ(cs.mag, smash::Filter::Nearest);
  EXPECT_EQ(cs.min, smash::Filter::Linear);
  EXPECT_EQ(cs.mip, smash::MipFilter::Nearest);
  EXPECT_EQ(cs.wrap[2], smash::Wrap::Mirror);
  EXPECT_EQ(s.textures[1].texture.channels(), 1u);
  EXPECT_EQ(s.textures[1].texture.texel(0, 0, 0)[0], 64.0f / 255);  // u8: round(0.25 * 255) = 64
}

TEST_F(SceneTest, OneDimensionalTextureAndQuad) {
  json j = json::parse(R"({
    "artifact": "julia.smb",
    "attributes": {"modelview": {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}, "julia_c": [-0.8, 0.156]},
    "textures": {"julia_map": {"gradient": {"size": 4, "from": [0, 0, 0], "to": [1, 1, 1]}, "target": "1D",
                               "sampler": {"wrap": "clamp"}}},
    "geometry": [{"quad": {"uv": [-1.5, 1.5, 1.5, -1.5]}}]
  })");
  smash::Scene s = load(j);
  EXPECT_EQ(s.textures[0].texture.target(), formats::TextureTarget::Tex1D);
  EXPECT_EQ(s.textures[0].texture.width(), 4u);
  EXPECT_EQ(s.textures[0].texture.height(), 1u);
  EXPECT_EQ(s.inputs, (std::vector<smash::MeshArray>{smash::MeshArray::Uv, smash::MeshArray::Position}));
  const smash::Mesh& q = s.geometry[0].mesh;
  ASSERT_EQ(q.vertex_count(), 4u);
  EXPECT_EQ(q.triangle_count(), 2u);
  // Vertex 0 is the top-left corner (-1, 1), vertex 3 the bottom-right.
  EXPECT_EQ(q.positions[0], -1.0f);
  EXPECT_EQ(q.positions[1], 1.0f);
  EXPECT_EQ(q.uvs[0], -1.5f);
  EXPECT_EQ(q.uvs[1], 1.5f);
  EXPECT_EQ(q.uvs[6], 1.5f);
  EXPECT_EQ(q.uvs[7], -1.5f);
}

TEST_F(SceneTest, FileTexture) {
  smash::Texture t = phong_scene::checkerboard(8, 2);
  t.save((dir_ / "kd.png").string());
  json j = phong();
  j["textures"]["phong_kd"] = {{"file", "kd.png"}};
  smash::Scene s = load(j);
  const smash::Texture& kd = s.textures[0].texture;
  ASSERT_EQ(kd.width(), 8u);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x)
      for (size_t c = 0; c < 3; ++c) EXPECT_NEAR(kd.texel(x, y, 0)[c], t.texel(x, y, 0)[c], 1e-6f);
}

// Every triangle of a closed mesh is counter-clockwise seen from outside:
// its geometric normal points along the vertex normals.
void expect_outward(const smash::Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.positions.size());
  ASSERT_EQ(m.tangents.size(), m.positions.size());
  ASSERT_EQ(m.uvs.size(), size_t(m.vertex_count()) * 2);
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    glm::vec3 p[3], n(0);
    for (int k = 0; k < 3; ++k) {
      uint32_t i = m.indices[t + size_t(k)];
      p[k] = glm::vec3(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]);
      n += glm::vec3(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]);
    }
    ASSERT_GT(glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), n), 0.0f) << "triangle " << t / 3;
  }
}

TEST_F(SceneTest, GeometryShapes) {
  json j = phong();
  j["geometry"] = json::parse(R"([
    {"cube": {}},
    {"torus": {"major": 1, "minor": 0.3, "slices": 24, "stacks": 12}},
    {"plane": {"n": 3}},
    {"sphere": {"slices": 8, "stacks": 4}}
  ])");
  smash::Scene s = load(j);
  ASSERT_EQ(s.geometry.size(), 4u);
  const smash::Mesh& cube = s.geometry[0].mesh;
  EXPECT_EQ(cube.vertex_count(), 24u);
  EXPECT_EQ(cube.triangle_count(), 12u);
  for (float v : cube.positions) EXPECT_EQ(std::fabs(v), 1.0f);
  expect_outward(cube);
  const smash::Mesh& torus = s.geometry[1].mesh;
  EXPECT_EQ(torus.triangle_count(), 2u * 24 * 12);
  expect_outward(torus);
  for (uint32_t i = 0; i < torus.vertex_count(); ++i) {
    glm::vec3 p(torus.positions[3 * i], torus.positions[3 * i + 1], torus.positions[3 * i + 2]);
    float ring = std::hypot(p.x, p.z) - 1.0f;
    EXPECT_NEAR(std::hypot(ring, p.y), 0.3f, 1e-5f);
  }
  EXPECT_EQ(s.geometry[2].mesh.triangle_count(), 18u);
  expect_outward(s.geometry[3].mesh);
  // Renders: the cube and torus cover part of the frame.
  smash::Context ctx;
  smash::render_scene(s, ctx);
  EXPECT_GT(ctx.framebuffer().width(), 0u);
}

TEST_F(SceneTest, ObjFile) {
  write_text(dir_ / "tri.obj",
             "# two triangles\n"
             "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
             "vn 0 0 1\n"
             "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n");
  json j = phong();
  j["geometry"] = json::parse(R"([{"obj": "tri.obj"}])");
  smash::Scene s;
  try {
    s = load(j);
  } catch (const smash::SceneError& e) {
    if (std::string(e.what()).find("cannot read OBJ files") != std::string::npos) GTEST_SKIP() << e.what();
    throw;
  }
  const smash::Mesh& m = s.geometry[0].mesh;
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.uvs[1], 1.0f);  // OBJ's v = 0 is the bottom row: v flips
  EXPECT_EQ(m.uvs[5], 0.0f);
  // Without tangents, an input reading them is refused.
  write_text(dir_ / "bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  j["geometry"] = json::parse(R"([{"obj": "bare.obj"}])");
  expect_error(j, "/geometry/0", "no uv array");
  j["geometry"] = json::parse(R"([{"obj": "missing.obj"}])");
  expect_error(j, "/geometry/0/obj", "does not exist");
}

// ------------------------------------------------------------------ errors

TEST_F(SceneTest, MalformedJsonNamesLineAndColumn) {
  fs::path p = dir_ / "bad.json";
  write_text(p, "{\n  \"artifact\": \"phong.smb\",\n  \"geometry\": [}\n");
  try {
    smash::load_scene(p.string());
    FAIL() << "no error";
  } catch (const smash::SceneError& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("malformed JSON"), std::string::npos) << w;
    EXPECT_NE(w.find("line 3, column 16"), std::string::npos) << w;
  }
}

TEST_F(SceneTest, MissingSceneFile) {
  EXPECT_THROW(smash::load_scene((dir_ / "nope.json").string()), smash::SceneError);
}

TEST_F(SceneTest, ErrorsNameTheirJsonPath) {
  struct Case {
    std::function<void(json&)> edit;
    std::string path, detail;
  };
  std::vector<Case> cases = {
      {[](json& j) { j["resolutoin"] = {1, 1}; }, "/resolutoin", "unknown key 'resolutoin'"},
      {[](json& j) { j["textures"]["phong_kd"]["sampler"] = {{"wrap", "repet"}}; }, "/textures/phong_kd/sampler/wrap",
       "'repet' is not a wrap mode"},
      {[](json& j) { j["textures"]["phong_kd"]["sampler"] = {{"wrapp", "repeat"}}; }, "/textures/phong_kd/sampler/wrapp",
       "unknown key"},
      {[](json& j) { j["attributes"]["light_pos"] = {1, 2, 3}; }, "/attributes/light_pos",
       "no attribute named 'light_pos'"},
      {[](json& j) { j["attributes"]["light_position"] = {1, 2}; }, "/attributes/light_position",
       "3 components, 2 values given"},
      {[](json& j) { j["attributes"]["modelview"] = {1, 2, 3}; }, "/attributes/modelview", "give 16 values"},
      {[](json& j) { j["attributes"]["inverse(modelview)"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}; },
       "/attributes/inverse(modelview)", "cannot be set"},
      {[](json& j) { j["attributes"]["phong_exp"] = {{"translate", {1, 2, 3}}}; }, "/attributes/phong_exp",
       "matrix helpers"},
      {[](json& j) { j["attributes"]["modelview"] = json::array({{{"rotat", {{"axis", {1, 0, 0}}}}}}); },
       "/attributes/modelview/0/rotat", "unknown matrix step 'rotat'"},
      {[](json& j) { j["attributes"]["modelview"] = {{"rotate", {{"axis", {1, 0, 0}}}}}; }, "/attributes/modelview/rotate",
       "'degrees' or 'radians'"},
      {[](json& j) { j["attributes"]["perspective"]["perspective"]["near"] = -1; },
       "/attributes/perspective/perspective/near", "positive"},
      {[](json& j) { j["attributes"]["perspective"]["perspective"]["aspect"] = "wide"; },
       "/attributes/perspective/perspective/aspect", "\"auto\""},
      {[](json& j) { j["attributes"]["modelview"] = {{"lookat", {{"eye", {0, 0, 1}}, {"center", {0, 0, 0}}}}}; },
       "/attributes/modelview/lookat", "missing 'up'"},
      {[](json& j) { j["textures"]["phong_kx"] = {{"constant", {1}}}; }, "/textures/phong_kx",
       "no texture named 'phong_kx'"},
      {[](json& j) { j["textures"].erase("phong_ks"); }, "/textures", "'phong_ks'"},
      {[](json& j) { j["textures"]["phong_kd"] = {{"checkerboard", {{"colors", {{1, 1, 1}, {0, 0}}}}}}; },
       "/textures/phong_kd/checkerboard/colors/1", "expected 3 components"},
      {[](json& j) { j["textures"]["phong_kd"] = {{"constant", {1}}, {"target", "1D"}}; }, "/textures/phong_kd/target",
       "as a 2D texture"},
      {[](json& j) { j["textures"]["phong_kd"] = {{"file", "missing.png"}}; }, "/textures/phong_kd/file",
       "does not exist"},
      {[](json& j) { j["textures"]["phong_kd"] = json::object(); }, "/textures/phong_kd", "exactly one source"},
      {[](json& j) { j["geometry"] = json::array({{{"sphere", {{"slices", 2}}}}}); }, "/geometry/0/sphere/slices",
       "from 3 to 4096"},
      {[](json& j) { j["geometry"] = json::array({{{"teapot", json::object()}}}); }, "/geometry/0/teapot",
       "unknown shape 'teapot'"},
      {[](json& j) { j["geometry"] = json::array({{{"torus", {{"minor", 2}}}}}); }, "/geometry/0/torus", "minor < major"},
      {[](json& j) { j.erase("geometry"); }, "", "missing 'geometry'"},
      {[](json& j) { j.erase("artifact"); }, "", "missing 'artifact'"},
      {[](json& j) { j["artifact"] = "nothere.smb"; }, "/artifact", "does not exist"},
      {[](json& j) { j["inputs"] = {"uv", "position"}; }, "/inputs", "3 inputs"},
      {[](json& j) { j["inputs"] = {"uv", "normal", "pos"}; }, "/inputs/2", "'pos' is not a mesh array"},
      {[](json& j) { j["resolution"] = {0, 10}; }, "/resolution/0", "whole number from 1 to 16384"},
      {[](json& j) { j["resolution"] = {10.5, 10}; }, "/resolution/0", "whole number"},
      {[](json& j) { j["clear"] = "black"; }, "/clear", "expected an array"},
      {[](json& j) { j["depth_test"] = "greater"; }, "/depth_test", "'greater' is not a depth test"},
      {[](json& j) { j["cull"] = "both"; }, "/cull", "'both' is not a cull mode"},
      {[](json& j) { j["precision"] = "double"; }, "/precision", "not a precision mode"},
      {[](json& j) { j["threads"] = -1; }, "/threads", "whole number"},
      {[](json& j) { j["tolerance"] = {{"max_err", 1}}; }, "/tolerance/max_err", "unknown key"},
      {[](json& j) { j["tolerance"] = {{"psnr", -3}}; }, "/tolerance/psnr", "expected a number >= 0"},
      {[](json& j) { j["tolerance"] = {{"max_abs", -0.5}}; }, "/tolerance/max_abs", "expected a number >= 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path + " / " + c.detail);
    json j = phong();
    c.edit(j);
    expect_error(j, c.path, c.detail);
  }
}

TEST_F(SceneTest, UnreadableImage) {
  write_text(dir_ / "garbage.png", "this is not a PNG");
  json j = phong();
  j["textures"]["phong_kd"] = {{"file", "garbage.png"}};
  expect_error(j, "/textures/phong_kd/file", "garbage.png");
}

TEST_F(SceneTest, MismatchedManifest) {
  fs::copy_file(dir_ / "julia.json", dir_ / "phong.json", fs::copy_options::overwrite_existing);
  expect_error(phong(), "/artifact", "manifest-hash-mismatch");
  // Without a manifest beside it the artifact alone is enough.
  fs::remove(dir_ / "phong.json");
  EXPECT_TRUE(load(phong()).manifest.empty());
}

TEST_F(SceneTest, CorruptArtifact) {
  write_text(dir_ / "phong.smb", "this file is not an artifact at all, only text");
  fs::remove(dir_ / "phong.json");
  expect_error(phong(), "/artifact", "bad-magic");
}

// Files that are not regular files (issue 23): a FIFO with no writer, a
// device, a folder. Each is refused at once, naming the file and the rule,
// where reading it would block forever or never end.
TEST_F(SceneTest, OnlyRegularFilesAreRead) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The scene file itself.
  for (const std::string& f : {fifo.string(), std::string("/dev/zero"), dir_.string()}) {
    try {
      smash::load_scene(f);
      ADD_FAILURE() << f << ": no error";
    } catch (const smash::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("[file-not-regular]"), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), f);
    }
  }
  // The artifact, a texture, an OBJ mesh: each a FIFO, then a device.
  for (const std::string& bad : {std::string("fifo"), std::string("/dev/zero")}) {
    json j = phong();
    j["artifact"] = bad;
    expect_error(j, "/artifact", "[file-not-regular]");
    j = phong();
    j["textures"]["phong_kd"] = {{"file", bad}};
    expect_error(j, "/textures/phong_kd/file", "[file-not-regular]");
    j = phong();
    j["geometry"] = json::array({{{"obj", bad}}});
    expect_error(j, "/geometry/0/obj", "[file-not-regular]");
  }
  // The manifest beside the artifact.
  fs::remove(dir_ / "phong.json");
  ASSERT_EQ(::mkfifo((dir_ / "phong.json").c_str(), 0600), 0);
  expect_error(phong(), "/artifact", "[file-not-regular]");
}

// Keys json::parse would accept silently (issue 23): a key given twice (the
// last would win), a NUL or an ESC in a key. Each is refused at its JSON
// pointer, and the message holds no control character.
TEST_F(SceneTest, DuplicateKeysAndControlCharactersInKeysAreRefused) {
  auto error_of = [&](const std::string& text) {
    write_text(dir_ / "keys.json", text);
    try {
      smash::load_scene((dir_ / "keys.json").string());
    } catch (const smash::SceneError& e) {
      return std::make_pair(e.json_path(), std::string(e.what()));
    }
    return std::make_pair(std::string("no error"), std::string());
  };
  auto [path, what] = error_of(R"({"artifact": "phong.smb", "geometry": [{"sphere": {}}], "artifact": "julia.smb"})");
  EXPECT_EQ(path, "/artifact");
  EXPECT_NE(what.find("given twice"), std::string::npos) << what;
  std::tie(path, what) = error_of(R"({"artifact": "phong.smb", "geometry": [{"sphere": {}}, )"
                                  R"({"torus": {"slices": 8, "slices": 9}}]})");
  EXPECT_EQ(path, "/geometry/1/torus/slices");
  std::tie(path, what) = error_of(R"({"artifact": "phong.smb", "geometry": [{"sphere": {}}], "a\u0000b": 1})");
  EXPECT_EQ(path, std::string("/a\0b", 4));
  EXPECT_NE(what.find("NUL"), std::string::npos) << what;
  EXPECT_NE(what.find("/a\\x00b"), std::string::npos) << what;  // the whole message, the NUL escaped
  std::tie(path, what) = error_of(R"({"artifact": "phong.smb", "geometry": [{"sphere": {}}], "\u001b[31mred": 1})");
  EXPECT_NE(what.find("not printable text"), std::string::npos) << what;
  for (char c : what) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << what;
  // An unknown key with an ESC is refused as unknown, its ESC escaped.
  std::tie(path, what) = error_of("{\"artifact\": \"phong.smb\", \"geometry\": [{\"sphere\": {}}], "
                                  "\"textures\": {\"k\\u007fd\": {\"constant\": [1]}}}");
  for (char c : what) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << what;
}

// An image file is given to OpenImageIO only when its first bytes are those
// of a supported format: a large sparse file of zeros is refused at once,
// without running OpenImageIO's fallback readers over it.
TEST_F(SceneTest, ImagesOfUnsupportedFormatsAreRefusedByTheirMagic) {
  const fs::path zeros = dir_ / "zeros.png";
  { std::ofstream(zeros.string()).flush(); }
  fs::resize_file(zeros, uint64_t(256) << 20);  // sparse: no disk is used
  json j = phong();
  j["textures"]["phong_kd"] = {{"file", "zeros.png"}};
  expect_error(j, "/textures/phong_kd/file", "[image-format]");
  // A texture file over the size limit is refused before it is opened as an image.
  fs::resize_file(zeros, formats::kMaxTextureFileBytes + 1);
  expect_error(j, "/textures/phong_kd/file", "[limit-exceeded]");
}

// ------------------------------------------------------------------ render

std::vector<float> render_direct(uint32_t threads) {
  smash::ContextOptions o;
  o.threads = threads;
  smash::Context ctx(o);
  ctx.bind_program(formats::read_smb(formats::write_smb(formats::assemble(
                       read_text(std::string(SH_SOURCE_DIR) + "/examples/asm/phong.sasm")))),
                   "phong.smb");
  phong_scene::render(ctx, 512);
  return ctx.framebuffer().color();
}

TEST_F(SceneTest, PhongSceneRendersExactlyAsPhongSceneH) {
  std::vector<float> want = render_direct(1);
  smash::Scene s = load(phong());
  smash::ContextOptions o;
  o.threads = 1;
  smash::Context ctx(o);
  smash::render_scene(s, ctx);
  ASSERT_EQ(ctx.framebuffer().width(), 512u);
  ASSERT_EQ(ctx.framebuffer().color().size(), want.size());
  EXPECT_TRUE(ctx.framebuffer().color() == want);
  // Rendering the same scene again in the same context, with threads, gives the same bytes.
  ctx.options().threads = 2;
  smash::render_scene(s, ctx);
  EXPECT_TRUE(ctx.framebuffer().color() == want);
}

TEST_F(SceneTest, ExamplePhongSceneIsPhongSceneH) {
  // examples/scenes/phong.json with its artifact pointed at the one built here.
  std::string example = std::string(SH_SOURCE_DIR) + "/examples/scenes/phong.json";
  json j = json::parse(read_text(example));
  j["artifact"] = (dir_ / "phong.smb").string();
  smash::Scene s = smash::parse_scene(j.dump(), example);
  EXPECT_EQ(s.output, fs::path(std::string(SH_SOURCE_DIR) + "/out/phong_scene.png").lexically_normal().string());
  smash::Context ctx;
  smash::render_scene(s, ctx);
  EXPECT_TRUE(ctx.framebuffer().color() == render_direct(0));
}

TEST_F(SceneTest, ExampleJuliaSceneRenders) {
  std::string example = std::string(SH_SOURCE_DIR) + "/examples/scenes/julia.json";
  json j = json::parse(read_text(example));
  j["artifact"] = (dir_ / "julia.smb").string();
  j["resolution"] = {64, 64};
  smash::Scene s = smash::parse_scene(j.dump(), example);
  smash::Context ctx;
  smash::render_scene(s, ctx);
  std::vector<uint8_t> img = ctx.framebuffer().rgba8();
  // The set (bright) is in the middle, the escaping corners are dark.
  auto lum = [&](uint32_t x, uint32_t y) { return int(img[(size_t(y) * 64 + x) * 4 + 1]); };
  EXPECT_LT(lum(0, 0), 40);
  EXPECT_GT(lum(32, 32), 100);
}

}  // namespace

TEST_F(SceneTest, ProceduralMeshesAreBoundedInTotal) {
  json j = phong();
  j["geometry"] = json::parse(R"([{"sphere": {"slices": 4096, "stacks": 4096}}])");
  expect_error(j, "/geometry/0/sphere", "use fewer segments");
  j["geometry"] = json::parse(R"([{"plane": {"n": 4096}}])");
  expect_error(j, "/geometry/0/plane", "use fewer segments");
  j["geometry"] = json::parse(R"([{"sphere": {"slices": 2048, "stacks": 1024}}])");  // 2M vertices: allowed
  EXPECT_NO_THROW(load(j));
}

// The scene budgets (issue 23, docs/limits.md): a resolution or textures
// over them are refused, naming the limit and by how much, before anything
// is allocated.
TEST_F(SceneTest, SceneBudgetsAreCheckedBeforeAllocation) {
  json j = phong();
  j["resolution"] = {16384, 16384};
  expect_error(j, "/resolution", "268435456, 201326592 over the limit of 67108864 pixels");
  j["resolution"] = {8192, 8192};  // exactly the budget: accepted (and not allocated by loading)
  EXPECT_NO_THROW(load(j));
  // 16384^2 RGBA f32 is 4 GiB (over the 1 GiB of one texture, too): the
  // scene budget refuses it first, without allocating it.
  j = phong();
  j["textures"]["phong_kd"] = {{"checkerboard", {{"size", {16384, 16384}}, {"colors", {{1, 1, 1, 1}, {0, 0, 0, 1}}}}},
                               {"format", "f32"}};
  expect_error(j, "/textures/phong_kd", "over the limit of 2147483648 bytes in all with their MIP chains");
  // render_scene checks the resolution again (shc render --size changes it).
  smash::Scene s = load(phong());
  s.width = s.height = 16384;
  smash::Context ctx;
  EXPECT_THROW(smash::render_scene(s, ctx), smash::SceneError);
}

// Issue 23's sixteen spheres, with the scene budgets lowered (SceneBudgets,
// shc render --budget) so that the case stays small: the vertices of all
// shapes count together and the shape that goes over is named; raising the
// budget lets the same scene load.
TEST_F(SceneTest, LoweredSceneBudgetsAreCheckedBeforeAllocation) {
  json j = phong();
  j["geometry"] = json::array();
  for (int i = 0; i < 16; ++i) j["geometry"].push_back({{"sphere", {{"slices", 15}, {"stacks", 7}}}});  // 128 vertices
  const std::string file = write(j);
  smash::SceneBudgets b;
  b.vertices = 128 * 15 + 100;
  try {
    smash::load_scene(file, {}, b);
    ADD_FAILURE() << "no error";
  } catch (const smash::SceneError& e) {
    EXPECT_EQ(e.json_path(), "/geometry/15/sphere") << e.what();
    EXPECT_NE(std::string(e.what()).find("2048, 28 over the limit of 2020 vertices in all (the scene budget "
                                         "scene_vertices"), std::string::npos) << e.what();
  }
  b.vertices = 2048;
  EXPECT_EQ(smash::load_scene(file, {}, b).geometry.size(), 16u);
  b.pixels = 512 * 512 - 1;
  try {
    smash::load_scene(file, {}, b);
    ADD_FAILURE() << "no error";
  } catch (const smash::SceneError& e) {
    EXPECT_EQ(e.json_path(), "/resolution") << e.what();
    EXPECT_NE(std::string(e.what()).find("262144, 1 over the limit of 262143 pixels"), std::string::npos) << e.what();
  }
}

// shc render --set: the scene reader's own checks, the JSON path "--set NAME".
TEST_F(SceneTest, SetSceneAttributeChecksLikeTheScene) {
  smash::Scene s = load(phong());
  smash::set_scene_attribute(s, "light_color=1,2,3");
  smash::set_scene_attribute(s, "phong_exp=[8]");
  smash::set_scene_attribute(s, R"(modelview={"translate": [0, 0, -4]})");
  auto value = [&](const std::string& name) {
    for (const auto& a : s.attributes)
      if (a.name == name) return smash::attribute_values(a, s.width, s.height);
    return std::vector<float>{};
  };
  EXPECT_EQ(value("light_color"), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(value("phong_exp"), (std::vector<float>{8}));
  EXPECT_EQ(value("modelview")[11], -4.0f);
  const size_t count = s.attributes.size();
  auto fails = [&](const std::string& assignment, const std::string& path, const std::string& detail) {
    try {
      smash::set_scene_attribute(s, assignment);
      ADD_FAILURE() << assignment;
    } catch (const smash::SceneError& e) {
      EXPECT_EQ(e.json_path(), path) << e.what();
      EXPECT_NE(std::string(e.what()).find(detail), std::string::npos) << e.what();
    }
  };
  fails("light_color=1,2", "--set light_color", "'light_color' has 3 components, 2 values given");
  fails("phong_exp={\"rotate\": {}}", "--set phong_exp", "matrix helpers (lookat, rotate, ...) are for matrix");
  fails("nosuch=1", "--set nosuch", "no attribute named 'nosuch'");
  fails("=1", "--set ", "expected NAME=VALUE");
  fails("phong_exp=x", "--set phong_exp", "neither JSON nor numbers separated by commas");
  EXPECT_EQ(s.attributes.size(), count);  // replaced, not added; failures change nothing
  EXPECT_EQ(value("light_color"), (std::vector<float>{1, 2, 3}));
}

// Every scene case in tests/regression/ is answered with a SceneError, never
// another exception.
TEST(SceneRegression, EveryCaseIsASceneError) {
  int cases = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SH_SOURCE_DIR) + "/tests/regression")) {
    std::string name = e.path().filename().string();
    if (name.rfind("scene-", 0) != 0) continue;
    ++cases;
    std::ifstream in(e.path());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THROW(smash::parse_scene(text, e.path().string()), smash::SceneError) << name;
  }
  EXPECT_GE(cases, 1);
}
