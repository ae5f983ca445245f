// The triggers of docs/errors.md's runtime sections ("Scenes", "The machine
// API (C++)", "The C ABI"): one small bad scene, bad call or bad C ABI use
// per user-facing error of libsmash. Prints one line per trigger:
//
//   ID<TAB>message                 (scenes, the C++ API)
//   ID<TAB>STATUS<TAB>message      (the C ABI: smash_status_name, smash_last_error)
//
// with the temporary directory the triggers work in removed from the
// messages (so files appear by their basenames and the catalogue does not
// depend on where it ran) and newlines written as "\n".
// scripts/gen-errors-doc.py runs it; a trigger that raises no error makes it
// fail.
//
// argv[1], when given, is the source tree (for examples/asm/*.sasm);
// otherwise the tree this program was built from.
#include <sys/stat.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/manifest.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "smash/context.h"
#include "smash/geometry.h"
#include "smash/scene.h"
#include "smash/sm.h"
#include "smash/smash.h"
#include "smash/texture.h"

#ifndef SMASH_SOURCE_DIR
#define SMASH_SOURCE_DIR "."
#endif

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using smash::SM_TRIANGLES, smash::SmPrimitive, smash::smBegin, smash::smEnd, smash::smMakeCurrent, smash::smColor3fv,
    smash::smNormal3fv, smash::smTexCoord2fv, smash::smVertex3fv;

std::string g_work;  // the temporary directory, without a trailing slash
bool g_failed = false;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "error_catalogue: cannot read %s\n", p.c_str());
    std::exit(2);
  }
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const std::string& name, const std::string& text) {
  std::ofstream out(g_work + "/" + name, std::ios::binary);
  out << text;
}

void write_bytes(const std::string& name, const std::vector<uint8_t>& bytes) {
  std::ofstream out(g_work + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::string path(const std::string& name) { return g_work + "/" + name; }

// The message as the catalogue shows it: the work directory removed,
// newlines escaped.
std::string shown(std::string m) {
  for (const std::string& dir : {g_work + "/", fs::path(g_work).lexically_normal().string() + "/"}) {
    for (size_t at; (at = m.find(dir)) != std::string::npos;) m.erase(at, dir.size());
  }
  std::string out;
  for (char c : m) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += ' ';
    else
      out += c;
  }
  return out;
}

void print(const char* id, const std::string& message) { std::printf("%s\t%s\n", id, shown(message).c_str()); }

void no_error(const char* id) {
  std::fprintf(stderr, "error_catalogue: trigger '%s' raised no error\n", id);
  g_failed = true;
}

// ------------------------------------------------------------------ scenes

// A scene that loads: phong.smb (with its manifest beside it), both textures,
// a sphere. A trigger changes it by a JSON merge patch (null removes a key).
json base_scene() {
  return json::parse(R"({
    "artifact": "phong.smb",
    "textures": {"phong_kd": {"constant": [1, 1, 1]}, "phong_ks": {"constant": [1, 1, 1]}},
    "geometry": [{"sphere": {}}]
  })");
}

struct SceneTrigger {
  const char* id;
  const char* patch;  // a merge patch of base_scene(), or the whole text when raw
  bool raw = false;
};

const std::vector<SceneTrigger>& scene_triggers() {
  static const std::vector<SceneTrigger> all = {
      {"scene-malformed-json", R"({"artifact": "phong.smb", })", true},
      {"scene-unreadable-json", R"({"resolution": [1e999, 1]})", true},
      {"scene-not-an-object", R"(["phong.smb"])", true},
      {"scene-duplicate-key", R"({"artifact": "phong.smb", "geometry": [{"sphere": {}}], "artifact": "julia.smb"})", true},
      {"scene-key-nul", R"({"artifact": "phong.smb", "geometry": [{"sphere": {}}], "out\u0000put": "x.png"})", true},
      {"scene-unknown-key", R"({"colour": [1, 0, 0]})"},
      {"scene-missing-artifact", R"({"artifact": null})"},
      {"scene-wrong-type", R"({"artifact": 42})"},
      {"scene-tolerance-negative", R"({"tolerance": {"psnr": -3}})"},
      {"scene-artifact-not-found", R"({"artifact": "sphere.smb"})"},
      {"scene-artifact-invalid", R"({"artifact": "notes.smb"})"},
      {"scene-artifact-vertex-only", R"({"artifact": "vertex_only.smb"})"},
      {"scene-manifest-mismatch", R"({"artifact": "other.smb"})"},
      {"scene-manifest-field-mismatch", R"({"artifact": "edited.smb"})"},
      {"scene-artifact-not-regular", R"({"artifact": "fifo.smb"})"},
      {"scene-unknown-attribute", R"({"attributes": {"light_colour": [1, 1, 1]}})"},
      {"scene-hidden-attribute",
       R"j({"attributes": {"inverse(modelview)": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}})j"},
      {"scene-attribute-value-count", R"({"attributes": {"light_color": [1, 1]}})"},
      {"scene-matrix-value-count", R"({"attributes": {"perspective": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]}})"},
      {"scene-attribute-value-type", R"({"attributes": {"light_color": "white"}})"},
      {"scene-number-out-of-range", R"({"attributes": {"phong_exp": 1e39}})"},
      {"scene-helper-on-tuple", R"({"attributes": {"light_position": {"translate": [0, 0, 5]}}})"},
      {"scene-unknown-matrix-step", R"({"attributes": {"modelview": {"shear": [1, 0, 0]}}})"},
      {"scene-matrix-step-keys", R"({"attributes": {"modelview": {"translate": [0, 0, -5], "scale": 2}}})"},
      {"scene-lookat-missing-key",
       R"({"attributes": {"modelview": {"lookat": {"eye": [0, 0, 5], "center": [0, 0, 0]}}}})"},
      {"scene-lookat-no-direction",
       R"({"attributes": {"modelview": {"lookat": {"eye": [0, 0, 5], "center": [0, 0, 5], "up": [0, 1, 0]}}}})"},
      {"scene-rotate-angle", R"({"attributes": {"modelview": {"rotate": {"axis": [0, 1, 0]}}}})"},
      {"scene-rotate-zero-axis", R"({"attributes": {"modelview": {"rotate": {"axis": [0, 0, 0], "degrees": 30}}}})"},
      {"scene-perspective-fovy",
       R"({"attributes": {"perspective": {"perspective": {"fovy": 180, "near": 0.1, "far": 10}}}})"},
      {"scene-perspective-planes",
       R"({"attributes": {"perspective": {"perspective": {"fovy": 45, "near": 10, "far": 1}}}})"},
      {"scene-unknown-texture", R"({"textures": {"phong_kx": {"constant": [1, 1, 1]}}})"},
      {"scene-texture-not-given", R"({"textures": {"phong_ks": null}})"},
      {"scene-texture-sources",
       R"({"textures": {"phong_kd": {"constant": null, "checkerboard": {}, "gradient": {}}}})"},
      {"scene-texture-target", R"({"textures": {"phong_kd": {"target": "cube"}}})"},
      {"scene-texture-file-not-found", R"({"textures": {"phong_kd": {"constant": null, "file": "wood.png"}}})"},
      {"scene-texture-not-regular", R"({"textures": {"phong_kd": {"constant": null, "file": "/dev/zero"}}})"},
      {"scene-texture-format", R"({"textures": {"phong_kd": {"constant": null, "file": "notes.png"}}})"},
      {"scene-texture-header-lies", R"({"textures": {"phong_kd": {"constant": null, "file": "lie.png"}}})"},
      {"scene-bad-enum-value", R"({"textures": {"phong_kd": {"sampler": {"wrap": "repeated"}}}})"},
      {"scene-texture-color-channels",
       R"({"textures": {"phong_kd": {"constant": null, "checkerboard": {"colors": [[1, 1, 1], [0, 0, 0, 1]]}}}})"},
      {"scene-missing-geometry", R"({"geometry": null})"},
      {"scene-unknown-shape", R"({"geometry": [{"teapot": {}}]})"},
      {"scene-shape-parameter-range", R"({"geometry": [{"sphere": {"slices": 2}}]})"},
      {"scene-torus-radii", R"({"geometry": [{"torus": {"major": 0.5, "minor": 1}}]})"},
      {"scene-too-many-vertices", R"({"geometry": [{"plane": {"n": 4096}}]})"},
      {"scene-obj-not-found", R"({"geometry": [{"obj": "bunny.obj"}]})"},
      {"scene-mesh-array-missing", R"({"geometry": [{"obj": "triangle.obj"}]})"},
      {"scene-obj-not-regular", R"({"geometry": [{"obj": "fifo.obj"}]})"},
      {"scene-inputs-count", R"({"inputs": ["uv", "position"]})"},
      {"scene-inputs-array-name", R"({"inputs": ["uv", "normal", "vertex"]})"},
      {"scene-resolution", R"({"resolution": 512})"},
      {"scene-resolution-budget", R"({"resolution": [16384, 16384]})"},
      {"scene-texture-budget",
       R"({"textures": {"phong_kd": {"constant": null, "format": "f32", "checkerboard": {"size": [16384, 16384], )"
       R"("colors": [[1, 1, 1, 1], [0, 0, 0, 1]]}}}})"},
      {"scene-clear-value-count", R"({"clear": [0, 0]})"},
      {"scene-precision", R"({"precision": "double"})"},
      {"scene-threads", R"({"threads": 100})"},
  };
  return all;
}

void scenes() {
  for (const SceneTrigger& t : scene_triggers()) {
    std::string text;
    if (t.raw) {
      text = t.patch;
    } else {
      json s = base_scene();
      s.merge_patch(json::parse(t.patch));
      text = s.dump();
    }
    try {
      smash::parse_scene(text, path("scene.json"));
      no_error(t.id);
    } catch (const smash::SceneError& e) {
      print(t.id, e.what());
    }
  }
  try {
    smash::load_scene(path("missing.json"));
    no_error("scene-file-not-found");
  } catch (const smash::SceneError& e) {
    print("scene-file-not-found", e.what());
  }
  try {
    smash::load_scene(path("fifo.json"));
    no_error("scene-file-not-regular");
  } catch (const smash::SceneError& e) {
    print("scene-file-not-regular", e.what());
  }
  try {
    // A scene in scenes/ whose output climbs out of it.
    json s = base_scene();
    s["artifact"] = "../phong.smb";
    s["output"] = "../victim/important.png";
    fs::create_directories(path("scenes"));
    smash::check_output_inside_scene_folder(smash::parse_scene(s.dump(), path("scenes/scene.json")));
    no_error("scene-output-outside");
  } catch (const smash::SceneError& e) {
    // The folder is named resolved (symbolic links followed): show it as the
    // work directory, which shown() removes.
    std::string m = e.what();
    const std::string real = fs::weakly_canonical(g_work).string();
    for (size_t at = 0; (at = m.find(real, at)) != std::string::npos; at += g_work.size())
      m.replace(at, real.size(), g_work);
    print("scene-output-outside", m);
  }
  // shc render --set NAME=VALUE (smash::set_scene_attribute).
  for (const auto& [id, assignment] : std::vector<std::pair<const char*, const char*>>{
           {"scene-set-value-count", "light_color=[1,2]"}, {"scene-set-syntax", "phong_exp"},
           {"scene-set-value-text", "phong_exp=bright"}}) {
    try {
      smash::Scene scene = smash::parse_scene(base_scene().dump(), path("scene.json"));
      smash::set_scene_attribute(scene, assignment);
      no_error(id);
    } catch (const smash::SceneError& e) {
      print(id, e.what());
    }
  }
}

// --------------------------------------------------------- the C++ API

struct ApiTrigger {
  const char* id;
  std::function<void()> run;
};

formats::Module g_phong, g_vertex_only;

// A context with phong.smb bound (as "phong.smb").
struct Bound {
  explicit Bound(smash::ContextOptions o = {}) : ctx(o) { ctx.bind_program(g_phong, "phong.smb"); }
  smash::Context ctx;
};

const std::vector<ApiTrigger>& api_triggers() {
  static const std::vector<ApiTrigger> all = {
      {"api-no-current-context", [] { smBegin(SM_TRIANGLES); }},
      {"api-no-program",
       [] {
         smash::Context ctx;
         ctx.set_framebuffer(64, 64);
         smMakeCurrent(&ctx);
         smBegin(SM_TRIANGLES);
       }},
      {"api-unknown-primitive",
       [] {
         Bound b;
         smMakeCurrent(&b.ctx);
         smBegin(SmPrimitive(7));
       }},
      {"api-null-pointer",
       [] {
         Bound b;
         smMakeCurrent(&b.ctx);
         smBegin(SM_TRIANGLES);
         smVertex3fv(nullptr);
       }},
      {"api-unknown-attribute",
       [] {
         Bound b;
         float v[3] = {1, 1, 1};
         b.ctx.set_attribute("light_colour", v);
       }},
      {"api-hidden-attribute",
       [] {
         Bound b;
         float v[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         b.ctx.set_attribute("inverse(modelview)", v);
       }},
      {"api-attribute-value-count",
       [] {
         Bound b;
         float v[2] = {1, 1};
         b.ctx.set_attribute("light_color", v);
       }},
      {"api-matrix-value-count",
       [] {
         Bound b;
         float v[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
         b.ctx.set_attribute("perspective", v);
       }},
      {"api-unknown-texture",
       [] {
         Bound b;
         b.ctx.bind_texture("phong_kx", smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::U8,
                                                                3, 1, 1, 1));
       }},
      {"api-texture-target",
       [] {
         Bound b;
         b.ctx.bind_texture("phong_kd", smash::Texture::create(formats::TextureTarget::Tex3D, smash::TexelFormat::U8,
                                                                3, 2, 2, 2));
       }},
      {"api-framebuffer-size", [] { smash::Context().set_framebuffer(0, 480); }},
      {"api-memory-budget",
       [] {
         smash::Context ctx;
         ctx.set_depth_test(smash::DepthTest::Less);
         ctx.set_framebuffer(16384, 16384);
       }},
      {"api-draw-instruction-budget",
       [] {
         smash::ContextOptions o;
         o.draw_instruction_budget = 10;
         Bound b(o);
         b.ctx.set_framebuffer(64, 64);
         std::vector<float> uv(6), n(9), p(9);
         smash::Context::VertexArrays a;
         a.params = {uv, n, p};
         a.components = {2, 3, 3};
         b.ctx.draw_arrays(formats::PrimitiveMode::Triangles, a, 0, 3);
       }},
      {"api-draw-cancelled",
       [] {
         smash::ContextOptions o;
         o.progress = [](uint64_t, uint64_t) { return false; };
         Bound b(o);
         b.ctx.set_framebuffer(64, 64);
         std::vector<float> uv(6), n(9), p(9);
         smash::Context::VertexArrays a;
         a.params = {uv, n, p};
         a.components = {2, 3, 3};
         b.ctx.draw_arrays(formats::PrimitiveMode::Triangles, a, 0, 3);
       }},
      {"api-no-framebuffer",
       [] {
         Bound b;
         smMakeCurrent(&b.ctx);
         smBegin(SM_TRIANGLES);
         smEnd();
       }},
      {"api-no-fragment-level",
       [] {
         smash::Context ctx;
         ctx.bind_program(g_vertex_only, "vertex_only.smb");
         ctx.set_framebuffer(64, 64);
         smMakeCurrent(&ctx);
         smBegin(SM_TRIANGLES);
         smEnd();
       }},
      {"api-begin-inside-begin",
       [] {
         Bound b;
         smMakeCurrent(&b.ctx);
         smBegin(SM_TRIANGLES);
         smBegin(SM_TRIANGLES);
       }},
      {"api-end-without-begin",
       [] {
         Bound b;
         smMakeCurrent(&b.ctx);
         smEnd();
       }},
      {"api-param-outside-begin",
       [] {
         Bound b;
         smMakeCurrent(&b.ctx);
         smTexCoord2fv(std::array<float, 2>{0, 0}.data());
       }},
      {"api-bind-inside-begin",
       [] {
         Bound b;
         b.ctx.begin(formats::PrimitiveMode::Triangles);
         b.ctx.bind_program(g_phong, "phong.smb");
       }},
      {"api-vertex-parameter-count",
       [] {
         smash::ContextOptions o;
         o.debug = true;
         Bound b(o);
         b.ctx.set_framebuffer(64, 64);
         smMakeCurrent(&b.ctx);
         smBegin(SM_TRIANGLES);
         float p[3] = {0, 0, 0};
         smVertex3fv(p);
       }},
      {"api-vertex-parameter-semantic",
       [] {
         smash::ContextOptions o;
         o.debug = true;
         Bound b(o);
         b.ctx.set_framebuffer(64, 64);
         smMakeCurrent(&b.ctx);
         smBegin(SM_TRIANGLES);
         float c[3] = {1, 0, 0}, n[3] = {0, 0, 1}, p[3] = {0, 0, 0};
         smColor3fv(c);
         smNormal3fv(n);
         smVertex3fv(p);
       }},
      {"api-index-past-end",
       [] {
         Bound b;
         b.ctx.set_framebuffer(64, 64);
         std::vector<float> uv(6), n(9), p(9);
         smash::Context::VertexArrays a;
         a.params = {uv, n, p};
         a.components = {2, 3, 3};
         std::vector<uint32_t> indices = {0, 1, 3};
         b.ctx.draw_elements(formats::PrimitiveMode::Triangles, a, indices);
       }},
  };
  return all;
}

void api() {
  for (const ApiTrigger& t : api_triggers()) {
    try {
      t.run();
      no_error(t.id);
    } catch (const smash::ApiError& e) {
      print(t.id, e.what());
    } catch (const smash::BudgetExceeded& e) {
      print(t.id, e.what());
    } catch (const smash::DrawCancelled& e) {
      print(t.id, e.what());
    }
    smMakeCurrent(nullptr);
  }
}

// ------------------------------------------------------------------ C ABI

struct CapiTrigger {
  const char* id;
  // Returns the failing call's status. ctx comes in as a fresh context; the
  // trigger sets it to the handle it passed (NULL for the texture calls,
  // whose messages are the thread's: smash_last_error(NULL)).
  std::function<smash_status(smash_context*&)> run;
};

smash_status load_phong(smash_context* ctx) { return smash_load(ctx, path("phong.smb").c_str(), nullptr); }

// The Phong program's vertex arrays for 3 vertices.
struct Arrays {
  std::vector<float> uv = std::vector<float>(6), n = std::vector<float>(9), p = std::vector<float>(9);
  const float* params[3] = {uv.data(), n.data(), p.data()};
  uint32_t components[3] = {2, 3, 3};
};

const std::vector<CapiTrigger>& capi_triggers() {
  static const std::vector<CapiTrigger> all = {
      {"capi-null-handle",
       [](smash_context*& ctx) {
         ctx = nullptr;
         return smash_set_framebuffer(ctx, 64, 64);
       }},
      {"capi-destroyed-handle",
       [](smash_context*& ctx) {
         smash_context* dead = nullptr;
         smash_context_create(nullptr, &dead);
         smash_context_destroy(dead);
         ctx = dead;
         return smash_set_framebuffer(dead, 64, 64);
       }},
      {"capi-wrong-kind-handle",
       [](smash_context*& ctx) {
         smash_texture* t = nullptr;
         smash_texture_create(1, 1, 3, SMASH_TEXEL_U8, nullptr, &t);
         ctx = reinterpret_cast<smash_context*>(t);
         smash_status s = smash_set_framebuffer(ctx, 64, 64);
         smash_texture_destroy(t);
         return s;
       }},
      {"capi-null-argument", [](smash_context*& ctx) { return smash_load(ctx, nullptr, nullptr); }},
      {"capi-bad-enum-value",
       [](smash_context*& ctx) { return smash_set_depth_test(ctx, static_cast<smash_depth_test>(9)); }},
      {"capi-smb-not-found",
       [](smash_context*& ctx) { return smash_load(ctx, path("sphere.smb").c_str(), nullptr); }},
      {"capi-smb-malformed",
       [](smash_context*& ctx) { return smash_load(ctx, path("notes.smb").c_str(), nullptr); }},
      {"capi-manifest-not-found",
       [](smash_context*& ctx) {
         return smash_load(ctx, path("phong.smb").c_str(), path("phong-manifest.json").c_str());
       }},
      {"capi-manifest-field-mismatch",
       [](smash_context*& ctx) { return smash_load(ctx, path("edited.smb").c_str(), nullptr); }},
      {"capi-smb-not-regular",
       [](smash_context*& ctx) { return smash_load(ctx, path("fifo.smb").c_str(), nullptr); }},
      {"capi-context-busy",
       [](smash_context*& ctx) {
         // One thread draws (again and again) while this one calls on the
         // same context, until a call of this one is refused.
         load_phong(ctx);
         smash_set_framebuffer(ctx, 256, 256);
         smash_texture* t = nullptr;
         const float white[3] = {1, 1, 1};
         smash_texture_create(1, 1, 3, SMASH_TEXEL_U8, white, &t);
         smash_bind_texture(ctx, "phong_kd", t, nullptr);
         smash_bind_texture(ctx, "phong_ks", t, nullptr);
         smash_texture_destroy(t);
         smash::Mesh m = smash::make_sphere(64, 32);
         std::atomic<bool> stop{false}, drawing{false};
         std::thread drawer([&] {
           const float* params[3] = {m.uvs.data(), m.normals.data(), m.positions.data()};
           const uint32_t components[3] = {2, 3, 3};
           for (int i = 0; i < 10000 && !stop.load(); ++i) {
             drawing = true;
             smash_draw_elements(ctx, SMASH_TRIANGLES, 3, params, components, m.vertex_count(), m.indices.data(),
                                 m.indices.size());
             drawing = false;
           }
           stop = true;  // never refused: the catalogue reports the missing error
         });
         smash_status s = SMASH_OK;
         while (s != SMASH_ERROR_BUSY && !stop.load()) {
           if (!drawing.load()) {
             std::this_thread::yield();
             continue;
           }
           s = smash_set_cull(ctx, SMASH_CULL_BACK);
           if (s != SMASH_OK && s != SMASH_ERROR_BUSY) break;
         }
         stop = true;
         drawer.join();
         // The refusal is the calling thread's message (the context's belongs
         // to the call in progress): shown as smash_last_error(NULL) shows it.
         ctx = nullptr;
         return s;
       }},
      {"capi-manifest-malformed",
       [](smash_context*& ctx) { return smash_load(ctx, path("phong.smb").c_str(), path("broken.json").c_str()); }},
      {"capi-manifest-mismatch",
       [](smash_context*& ctx) { return smash_load(ctx, path("phong.smb").c_str(), path("julia.json").c_str()); }},
      {"capi-limit-exceeded",
       [](smash_context*& ctx) {
         smash_set_limit(ctx, "max_file_bytes", 64);
         return load_phong(ctx);
       }},
      {"capi-unknown-limit", [](smash_context*& ctx) { return smash_set_limit(ctx, "max_instruction", 10); }},
      {"capi-limit-value", [](smash_context*& ctx) { return smash_set_limit(ctx, "max_temps", 0); }},
      {"capi-no-program",
       [](smash_context*& ctx) {
         float v[3] = {1, 1, 1};
         return smash_set_attribute(ctx, "light_color", v, 3);
       }},
      {"capi-unknown-attribute",
       [](smash_context*& ctx) {
         load_phong(ctx);
         float v[3] = {1, 1, 1};
         return smash_set_attribute(ctx, "light_colour", v, 3);
       }},
      {"capi-hidden-attribute",
       [](smash_context*& ctx) {
         load_phong(ctx);
         float v[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         return smash_set_attribute(ctx, "inverse(modelview)", v, 16);
       }},
      {"capi-attribute-value-count",
       [](smash_context*& ctx) {
         load_phong(ctx);
         float v[4] = {1, 1, 1, 1};
         return smash_set_attribute(ctx, "light_color", v, 4);
       }},
      {"capi-matrix-value-count",
       [](smash_context*& ctx) {
         load_phong(ctx);
         float v[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
         return smash_set_attribute(ctx, "modelview", v, 9);
       }},
      {"capi-attribute-buffer-small",
       [](smash_context*& ctx) {
         load_phong(ctx);
         float v[4];
         size_t n = 0;
         return smash_get_attribute(ctx, "perspective", v, 4, &n);
       }},
      {"capi-unknown-texture",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_texture* t = nullptr;
         smash_texture_create(1, 1, 3, SMASH_TEXEL_U8, nullptr, &t);
         smash_status s = smash_bind_texture(ctx, "phong_kx", t, nullptr);
         smash_texture_destroy(t);
         return s;
       }},
      {"capi-texture-target",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_texture* t = nullptr;
         smash_texture_create_ex(SMASH_TEXTURE_1D, SMASH_TEXEL_U8, 3, 4, 1, 1, nullptr, &t);
         smash_status s = smash_bind_texture(ctx, "phong_kd", t, nullptr);
         smash_texture_destroy(t);
         return s;
       }},
      {"capi-texture-file-not-found",
       [](smash_context*& ctx) {
         ctx = nullptr;
         smash_texture* t = nullptr;
         return smash_texture_load(path("wood.png").c_str(), SMASH_TEXTURE_2D, &t);
       }},
      {"capi-texel-count",
       [](smash_context*& ctx) {
         ctx = nullptr;
         smash_texture* t = nullptr;
         smash_texture_create(2, 2, 3, SMASH_TEXEL_U8, nullptr, &t);
         float v[4] = {0, 0, 0, 0};
         smash_status s = smash_texture_write(t, v, 4);
         smash_texture_destroy(t);
         return s;
       }},
      {"capi-framebuffer-size", [](smash_context*& ctx) { return smash_set_framebuffer(ctx, 64, 0); }},
      {"capi-draw-without-program",
       [](smash_context*& ctx) {
         Arrays a;
         smash_set_framebuffer(ctx, 64, 64);
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-draw-without-framebuffer",
       [](smash_context*& ctx) {
         load_phong(ctx);
         Arrays a;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-draw-array-count",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         Arrays a;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 2, a.params + 1, a.components + 1, 0, 3);
       }},
      {"capi-draw-components",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         Arrays a;
         a.components[1] = 5;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-draw-index-range",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         Arrays a;
         uint32_t indices[3] = {0, 1, 3};
         return smash_draw_elements(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 3, indices, 3);
       }},
      {"capi-instruction-budget",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         smash_set_instruction_budget(ctx, 4);
         Arrays a;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-memory-budget",
       [](smash_context*& ctx) {
         smash_set_depth_test(ctx, SMASH_DEPTH_LESS);
         return smash_set_framebuffer(ctx, 16384, 16384);
       }},
      {"capi-draw-instruction-budget",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         smash_set_budget(ctx, "draw_instructions", 10);
         Arrays a;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-draw-cancelled",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         smash_set_progress_callback(ctx, [](void*, uint64_t, uint64_t) { return 1; }, nullptr);
         Arrays a;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-unknown-budget", [](smash_context*& ctx) { return smash_set_budget(ctx, "memory", 1 << 30); }},
      {"capi-budget-range", [](smash_context*& ctx) { return smash_set_budget(ctx, "memory_bytes", 0); }},
      {"capi-engine-unavailable",
       [](smash_context*& ctx) {
         load_phong(ctx);
         smash_set_framebuffer(ctx, 64, 64);
         smash_set_engine(ctx, SMASH_ENGINE_NATIVE);
         Arrays a;
         return smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, a.params, a.components, 0, 3);
       }},
      {"capi-read-framebuffer-size",
       [](smash_context*& ctx) {
         smash_set_framebuffer(ctx, 64, 48);
         std::vector<uint8_t> rgba(64 * 48 * 3);
         return smash_read_framebuffer(ctx, rgba.data(), rgba.size());
       }},
      {"capi-read-without-framebuffer",
       [](smash_context*& ctx) {
         std::vector<float> rgba(16);
         return smash_read_framebuffer_float(ctx, rgba.data(), rgba.size());
       }},
      {"capi-image-channels",
       [](smash_context*& ctx) {
         smash_set_framebuffer(ctx, 8, 8);
         return smash_write_image_channels(ctx, path("out.png").c_str(), 2);
       }},
      // Scenes (smash_render_scene): a scene's own mistakes are the Scenes
      // section's, with the scene file named in front.
      {"capi-scene-not-found",
       [](smash_context*& ctx) { return smash_render_scene(ctx, path("scene-missing.json").c_str(), 0, 0); }},
      {"capi-scene-invalid",
       [](smash_context*& ctx) {
         json s = base_scene();
         s["cul"] = "back";
         write_file("capi-scene.json", s.dump());
         return smash_render_scene(ctx, path("capi-scene.json").c_str(), 0, 0);
       }},
      {"capi-scene-size",
       [](smash_context*& ctx) {
         write_file("capi-scene.json", base_scene().dump());
         return smash_render_scene(ctx, path("capi-scene.json").c_str(), 64, 0);
       }},
  };
  return all;
}

void capi() {
  for (const CapiTrigger& t : capi_triggers()) {
    smash_context* fresh = nullptr;
    if (smash_context_create(nullptr, &fresh) != SMASH_OK) {
      std::fprintf(stderr, "error_catalogue: smash_context_create failed: %s\n", smash_last_global_error());
      std::exit(2);
    }
    smash_context* ctx = fresh;
    smash_status s = t.run(ctx);
    if (s == SMASH_OK) {
      no_error(t.id);
    } else {
      std::printf("%s\t%s\t%s\n", t.id, smash_status_name(s), shown(smash_last_error(ctx)).c_str());
    }
    smash_context_destroy(fresh);
  }
}

// The files the triggers name, in the work directory.
void prepare(const fs::path& source) {
  g_phong = formats::assemble(read_text(source / "examples/asm/phong.sasm"), "phong.sasm");
  formats::Module julia = formats::assemble(read_text(source / "examples/asm/julia.sasm"), "julia.sasm");
  std::vector<uint8_t> phong_bytes = formats::write_smb(g_phong), julia_bytes = formats::write_smb(julia);
  write_bytes("phong.smb", phong_bytes);
  write_file("phong.json", formats::make_manifest(g_phong, phong_bytes, "phong.smb").dump(2));
  write_file("julia.json", formats::make_manifest(julia, julia_bytes, "julia.smb").dump(2));
  // other.smb: phong.smb with, beside it, a manifest of another artifact.
  write_bytes("other.smb", phong_bytes);
  write_file("other.json", formats::make_manifest(julia, julia_bytes, "julia.smb").dump(2));
  write_file("broken.json", "{ not json");
  write_file("notes.smb", "these are notes, not a SMASH artifact\n");
  g_vertex_only = formats::assemble(
      ".smash 1.0\n.host temps 0\n.level 0 temps 0\n.input \"pm\" point f32x4\n.output \"pd\" point f32x4\n"
      "  MOV o0, i0\n",
      "vertex_only.sasm");
  write_bytes("vertex_only.smb", formats::write_smb(g_vertex_only));
  write_file("triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  // edited.smb: phong.smb beside a manifest with the right hash but an
  // attribute renamed.
  write_bytes("edited.smb", phong_bytes);
  json edited = formats::make_manifest(g_phong, phong_bytes, "edited.smb");
  edited["attributes"][2]["name"] = "light_colour";
  write_file("edited.json", edited.dump(2));
  write_file("notes.png", "these are notes, not an image\n");
  // lie.png: a PNG header claiming 8192 x 8192 RGBA texels, in 65 bytes.
  {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    auto be32 = [](std::vector<uint8_t>& v, uint32_t x) {
      for (int sh = 24; sh >= 0; sh -= 8) v.push_back(uint8_t(x >> sh));
    };
    auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
      be32(png, uint32_t(data.size()));
      std::vector<uint8_t> body(type, type + 4);
      body.insert(body.end(), data.begin(), data.end());
      png.insert(png.end(), body.begin(), body.end());
      be32(png, formats::crc32(body));
    };
    std::vector<uint8_t> ihdr;
    be32(ihdr, 8192);
    be32(ihdr, 8192);
    ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});
    chunk("IHDR", ihdr);
    chunk("IDAT", {0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
    chunk("IEND", {});
    write_bytes("lie.png", png);
  }
  for (const char* f : {"fifo.smb", "fifo.obj", "fifo.json"})
    if (::mkfifo(path(f).c_str(), 0600) != 0) {
      std::perror("error_catalogue: mkfifo");
      std::exit(2);
    }
}

}  // namespace

int main(int argc, char** argv) {
  fs::path source = argc > 1 ? fs::path(argv[1]) : fs::path(SMASH_SOURCE_DIR);
  std::string tmpl = (fs::temp_directory_path() / "smash-errors-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) {
    std::perror("error_catalogue: mkdtemp");
    return 2;
  }
  g_work = tmpl;
  int rc = 0;
  try {
    prepare(source);
    scenes();
    api();
    capi();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error_catalogue: unexpected error: %s\n", e.what());
    rc = 2;
  }
  std::error_code ec;
  fs::remove_all(g_work, ec);
  if (g_failed && rc == 0) rc = 1;
  return rc;
}
