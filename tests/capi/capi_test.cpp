// Tests of the C ABI (smash.h) through libsmash.so only: every entry point,
// its misuse (NULL and destroyed handles, wrong counts and sizes, unknown
// names, missing state, bad files), the context staying usable after each
// error, and two threads rendering on two contexts at once.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "smash/geometry.h"
#include "smash/smash.h"

#include <nlohmann/json.hpp>

namespace {

const std::string kDir = CAPI_ARTIFACTS;
const std::string kPhong = kDir + "/phong.smb";
const std::string kPhongJson = kDir + "/phong.json";
const std::string kJuliaJson = kDir + "/julia.json";

std::filesystem::path temp_dir() {
  std::filesystem::path p = std::filesystem::temp_directory_path() / ("capi_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p;
}

std::string write_file(const std::string& name, const std::string& contents) {
  std::string path = (temp_dir() / name).string();
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

// Owns a context; fails the test if creation fails.
struct Ctx {
  smash_context* h = nullptr;
  explicit Ctx(uint32_t threads = 1) {
    smash_options o;
    smash_options_init(&o);
    o.threads = threads;
    EXPECT_EQ(smash_context_create(&o, &h), SMASH_OK) << smash_last_global_error();
  }
  ~Ctx() { EXPECT_EQ(smash_context_destroy(h), SMASH_OK); }
  operator smash_context*() const { return h; }
  std::string error() const { return smash_last_error(h); }
};

// Geometry comes from the C++ library; the C ABI is what is under test.
using Mesh = smash::Mesh;
Mesh sphere(uint32_t slices, uint32_t stacks) { return smash::make_sphere(slices, stacks); }

const float kModelview[16] = {1, 0, 0, 0, 0, 0.921061f, -0.389418f, 0, 0, 0.389418f, 0.921061f, -3, 0, 0, 0, 1};
const float kPerspective[16] = {2.414213f, 0, 0, 0, 0, 2.414213f, 0, 0, 0, 0, -1.105263f, -1.052631f, 0, 0, -1, 0};

// Binds the Phong scene's state (not the draw) on a loaded context.
void setup_scene(smash_context* ctx, uint32_t size) {
  ASSERT_EQ(smash_set_framebuffer(ctx, size, size), SMASH_OK) << smash_last_error(ctx);
  ASSERT_EQ(smash_set_depth_test(ctx, SMASH_DEPTH_LESS), SMASH_OK);
  ASSERT_EQ(smash_set_cull(ctx, SMASH_CULL_BACK), SMASH_OK);
  const float clear[4] = {0.1f, 0.1f, 0.15f, 1};
  ASSERT_EQ(smash_clear(ctx, clear), SMASH_OK);
  ASSERT_EQ(smash_set_attribute(ctx, "modelview", kModelview, 16), SMASH_OK) << smash_last_error(ctx);
  ASSERT_EQ(smash_set_attribute(ctx, "perspective", kPerspective, 16), SMASH_OK) << smash_last_error(ctx);
  const float lp[3] = {3, 3, 0}, lc[3] = {18, 18, 18}, e[1] = {32};
  ASSERT_EQ(smash_set_attribute(ctx, "light_position", lp, 3), SMASH_OK);
  ASSERT_EQ(smash_set_attribute(ctx, "light_color", lc, 3), SMASH_OK);
  ASSERT_EQ(smash_set_attribute(ctx, "phong_exp", e, 1), SMASH_OK);
  std::vector<float> check(64 * 64 * 3);
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      bool odd = ((x / 8) + (y / 8)) % 2;
      float* t = &check[(y * 64 + x) * 3];
      t[0] = odd ? 0.8f : 0.9f;
      t[1] = odd ? 0.25f : 0.85f;
      t[2] = odd ? 0.15f : 0.7f;
    }
  smash_texture *kd = nullptr, *ks = nullptr;
  ASSERT_EQ(smash_texture_create(64, 64, 3, SMASH_TEXEL_U8, check.data(), &kd), SMASH_OK);
  const float half[3] = {0.5f, 0.5f, 0.5f};
  ASSERT_EQ(smash_texture_create(1, 1, 3, SMASH_TEXEL_U8, half, &ks), SMASH_OK);
  ASSERT_EQ(smash_bind_texture(ctx, "phong_kd", kd, nullptr), SMASH_OK) << smash_last_error(ctx);
  ASSERT_EQ(smash_bind_texture(ctx, "phong_ks", ks, nullptr), SMASH_OK) << smash_last_error(ctx);
  // The context keeps its own reference: the handles may go.
  ASSERT_EQ(smash_texture_destroy(kd), SMASH_OK);
  ASSERT_EQ(smash_texture_destroy(ks), SMASH_OK);
}

smash_status draw_sphere(smash_context* ctx, const Mesh& m) {
  const float* params[3] = {m.uvs.data(), m.normals.data(), m.positions.data()};
  const uint32_t components[3] = {2, 3, 3};
  return smash_draw_elements(ctx, SMASH_TRIANGLES, 3, params, components, m.vertex_count(), m.indices.data(),
                             m.indices.size());
}

std::vector<uint8_t> read_rgba8(smash_context* ctx) {
  uint32_t w = 0, h = 0;
  EXPECT_EQ(smash_framebuffer_size(ctx, &w, &h), SMASH_OK);
  std::vector<uint8_t> px(size_t(w) * h * 4);
  EXPECT_EQ(smash_read_framebuffer(ctx, px.data(), px.size()), SMASH_OK) << smash_last_error(ctx);
  return px;
}

// Loads phong, sets the scene up and draws the sphere; returns the pixels.
std::vector<uint8_t> render_phong(uint32_t size, uint32_t threads) {
  Ctx ctx(threads);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), kPhongJson.c_str()), SMASH_OK) << ctx.error();
  setup_scene(ctx, size);
  EXPECT_EQ(draw_sphere(ctx, sphere(32, 16)), SMASH_OK) << ctx.error();
  return read_rgba8(ctx);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ---- library -------------------------------------------------------------------

TEST(CApi, VersionAndStatusNames) {
  EXPECT_STREQ(smash_version(), SH_PROJECT_VERSION);  // the VERSION file
  EXPECT_EQ(std::to_string(SMASH_VERSION_MAJOR) + "." + std::to_string(SMASH_VERSION_MINOR) + "." +
                std::to_string(SMASH_VERSION_PATCH),
            SH_PROJECT_VERSION);
  EXPECT_EQ(smash_abi_version(), uint32_t(SMASH_ABI_VERSION));
  EXPECT_STREQ(smash_status_name(SMASH_OK), "SMASH_OK");
  EXPECT_STREQ(smash_status_name(SMASH_ERROR_MISMATCH), "SMASH_ERROR_MISMATCH");
  EXPECT_STREQ(smash_status_name(static_cast<smash_status>(99)), "SMASH_ERROR_?");
  EXPECT_EQ(SMASH_OK, 0);
  EXPECT_EQ(SMASH_ERROR_INTERNAL, 9);
  EXPECT_EQ(SMASH_ERROR_BUSY, 10);
  EXPECT_STREQ(smash_status_name(SMASH_ERROR_BUSY), "SMASH_ERROR_BUSY");
  smash_options_init(nullptr);  // no crash
  smash_sampler_init(nullptr);
  smash_sampler s;
  smash_sampler_init(&s);
  EXPECT_EQ(s.mag, SMASH_FILTER_LINEAR);
  EXPECT_EQ(s.mip, SMASH_MIP_NONE);
  EXPECT_EQ(s.wrap[2], SMASH_WRAP_REPEAT);
}

// ---- contexts -------------------------------------------------------------------

TEST(CApi, CreateAndDestroy) {
  smash_context* ctx = nullptr;
  ASSERT_EQ(smash_context_create(nullptr, &ctx), SMASH_OK);
  EXPECT_NE(ctx, nullptr);
  EXPECT_STREQ(smash_last_error(ctx), "");
  EXPECT_EQ(smash_context_destroy(ctx), SMASH_OK);
  EXPECT_EQ(smash_context_destroy(ctx), SMASH_ERROR_INVALID_HANDLE);  // twice
  EXPECT_TRUE(contains(smash_last_global_error(), "not a live context")) << smash_last_global_error();
  EXPECT_EQ(smash_context_destroy(nullptr), SMASH_OK);
  EXPECT_EQ(smash_context_create(nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(smash_last_global_error(), "smash_context_create: out is NULL"));
}

TEST(CApi, BadOptions) {
  smash_options o;
  smash_options_init(&o);
  EXPECT_EQ(o.precision, SMASH_PRECISION_ACCURATE);
  EXPECT_EQ(o.threads, 1u);
  EXPECT_EQ(o.instruction_budget, uint64_t(1) << 20);
  o.precision = static_cast<smash_precision>(7);
  smash_context* ctx = reinterpret_cast<smash_context*>(1);
  EXPECT_EQ(smash_context_create(&o, &ctx), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(ctx, nullptr);
  EXPECT_TRUE(contains(smash_last_global_error(), "options.precision 7")) << smash_last_global_error();
  smash_options_init(&o);
  o.instruction_budget = 0;
  EXPECT_EQ(smash_context_create(&o, &ctx), SMASH_ERROR_INVALID_ARGUMENT);
  smash_options_init(&o);
  o.threads = 5000;
  EXPECT_EQ(smash_context_create(&o, &ctx), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(smash_last_global_error(), "at most 1024")) << smash_last_global_error();
}

// Every entry point that takes a context, called with `ctx`.
std::vector<std::pair<const char*, std::function<smash_status(smash_context*)>>> context_calls() {
  static float values[16] = {};
  static uint8_t px[16];
  static float fpx[16];
  static const uint32_t idx[3] = {0, 0, 0};
  static const float* params[3] = {values, values, values};
  static const uint32_t comps[3] = {2, 3, 3};
  return {
      {"load", [](smash_context* c) { return smash_load(c, kPhong.c_str(), nullptr); }},
      {"set_limit", [](smash_context* c) { return smash_set_limit(c, "max_temps", 100); }},
      {"set_budget", [](smash_context* c) { return smash_set_budget(c, "memory_bytes", 1 << 30); }},
      {"get_budget", [](smash_context* c) { uint64_t v; return smash_get_budget(c, "memory_bytes", &v); }},
      {"set_progress_callback", [](smash_context* c) { return smash_set_progress_callback(c, nullptr, nullptr); }},
      {"get_limit", [](smash_context* c) { uint64_t v; return smash_get_limit(c, "max_temps", &v); }},
      {"attribute_count", [](smash_context* c) { uint32_t n; return smash_attribute_count(c, &n); }},
      {"attribute_info",
       [](smash_context* c) {
         const char* n;
         return smash_attribute_info(c, 0, &n, nullptr, nullptr);
       }},
      {"texture_binding_count", [](smash_context* c) { uint32_t n; return smash_texture_binding_count(c, &n); }},
      {"texture_binding_info",
       [](smash_context* c) {
         const char* n;
         return smash_texture_binding_info(c, 0, &n, nullptr, nullptr);
       }},
      {"set_attribute", [](smash_context* c) { return smash_set_attribute(c, "phong_exp", values, 1); }},
      {"get_attribute",
       [](smash_context* c) {
         size_t n;
         return smash_get_attribute(c, "phong_exp", values, 16, &n);
       }},
      {"bind_texture", [](smash_context* c) { return smash_bind_texture(c, "phong_kd", nullptr, nullptr); }},
      {"set_framebuffer", [](smash_context* c) { return smash_set_framebuffer(c, 2, 2); }},
      {"framebuffer_size",
       [](smash_context* c) {
         uint32_t w, h;
         return smash_framebuffer_size(c, &w, &h);
       }},
      {"clear", [](smash_context* c) { return smash_clear(c, nullptr); }},
      {"set_depth_test", [](smash_context* c) { return smash_set_depth_test(c, SMASH_DEPTH_LESS); }},
      {"set_cull", [](smash_context* c) { return smash_set_cull(c, SMASH_CULL_BACK); }},
      {"set_precision", [](smash_context* c) { return smash_set_precision(c, SMASH_PRECISION_FAST); }},
      {"set_engine", [](smash_context* c) { return smash_set_engine(c, SMASH_ENGINE_INTERPRETER); }},
      {"get_engine",
       [](smash_context* c) {
         smash_engine e;
         return smash_get_engine(c, &e);
       }},
      {"last_engine",
       [](smash_context* c) {
         smash_engine e;
         return smash_last_engine(c, 0, &e);
       }},
      {"set_threads", [](smash_context* c) { return smash_set_threads(c, 2); }},
      {"set_instruction_budget", [](smash_context* c) { return smash_set_instruction_budget(c, 100); }},
      {"draw_elements",
       [](smash_context* c) { return smash_draw_elements(c, SMASH_TRIANGLES, 3, params, comps, 1, idx, 3); }},
      {"draw_arrays", [](smash_context* c) { return smash_draw_arrays(c, SMASH_TRIANGLES, 3, params, comps, 0, 1); }},
      {"read_framebuffer", [](smash_context* c) { return smash_read_framebuffer(c, px, 16); }},
      {"read_framebuffer_float", [](smash_context* c) { return smash_read_framebuffer_float(c, fpx, 16); }},
      {"write_image", [](smash_context* c) { return smash_write_image(c, "/nonexistent/x.png"); }},
      {"write_image_channels", [](smash_context* c) { return smash_write_image_channels(c, "/nonexistent/x.png", 3); }},
      {"set_stats", [](smash_context* c) { return smash_set_stats(c, 1); }},
      {"get_stats",
       [](smash_context* c) {
         smash_stats s;
         return smash_get_stats(c, &s);
       }},
      {"get_level_stats",
       [](smash_context* c) {
         smash_level_stats l[2];
         uint32_t n = 0;
         return smash_get_level_stats(c, l, 2, &n);
       }},
      {"get_indices_referenced",
       [](smash_context* c) {
         uint64_t n = 0;
         return smash_get_indices_referenced(c, &n);
       }},
  };
}

TEST(CApi, NullContextIsAnInvalidArgument) {
  for (auto& [name, call] : context_calls()) {
    EXPECT_EQ(call(nullptr), SMASH_ERROR_INVALID_ARGUMENT) << name;
    EXPECT_TRUE(contains(smash_last_global_error(), "the context is NULL")) << name << ": " << smash_last_global_error();
  }
  EXPECT_STREQ(smash_last_error(nullptr), smash_last_global_error());
}

TEST(CApi, DestroyedContextIsAnInvalidHandle) {
  smash_context* ctx = nullptr;
  ASSERT_EQ(smash_context_create(nullptr, &ctx), SMASH_OK);
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  ASSERT_EQ(smash_context_destroy(ctx), SMASH_OK);
  for (auto& [name, call] : context_calls()) {
    EXPECT_EQ(call(ctx), SMASH_ERROR_INVALID_HANDLE) << name;
    std::string msg = smash_last_global_error();
    EXPECT_TRUE(contains(msg, "not a live context handle")) << name << ": " << msg;
    EXPECT_TRUE(contains(msg, "smash_")) << msg;  // names the call
  }
  // The message of a dead handle is the thread's last error.
  EXPECT_STREQ(smash_last_error(ctx), smash_last_global_error());
  // A handle never created, and a texture handle passed as a context.
  smash_context* forged = reinterpret_cast<smash_context*>(uintptr_t(0xdead0));
  EXPECT_EQ(smash_set_threads(forged, 1), SMASH_ERROR_INVALID_HANDLE);
  smash_texture* tex = nullptr;
  ASSERT_EQ(smash_texture_create(1, 1, 1, SMASH_TEXEL_F32, nullptr, &tex), SMASH_OK);
  EXPECT_EQ(smash_set_threads(reinterpret_cast<smash_context*>(tex), 1), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_TRUE(contains(smash_last_global_error(), "is a texture handle, not a context handle"));
  EXPECT_EQ(smash_context_destroy(reinterpret_cast<smash_context*>(tex)), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(smash_texture_destroy(tex), SMASH_OK);
}

TEST(CApi, HandlesAreNeverReused) {
  std::vector<smash_context*> seen;
  for (int i = 0; i < 8; ++i) {
    smash_context* ctx = nullptr;
    ASSERT_EQ(smash_context_create(nullptr, &ctx), SMASH_OK);
    for (smash_context* s : seen) EXPECT_NE(s, ctx);
    seen.push_back(ctx);
    ASSERT_EQ(smash_context_destroy(ctx), SMASH_OK);
  }
}

// ---- loading --------------------------------------------------------------------

TEST(CApi, LoadWithAndWithoutManifest) {
  Ctx ctx;
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), kPhongJson.c_str()), SMASH_OK) << ctx.error();
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();  // phong.json beside it
  // An .smb alone (no manifest beside it) loads too.
  std::filesystem::path alone = temp_dir() / "alone.smb";
  std::filesystem::copy_file(kPhong, alone, std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(smash_load(ctx, alone.c_str(), nullptr), SMASH_OK) << ctx.error();
  EXPECT_EQ(smash_load(ctx, nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "smb_path is NULL"));
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), ""), SMASH_ERROR_INVALID_ARGUMENT);
}

TEST(CApi, LoadErrorsKeepThePreviousProgram) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  const float e[1] = {7};
  ASSERT_EQ(smash_set_attribute(ctx, "phong_exp", e, 1), SMASH_OK);

  EXPECT_EQ(smash_load(ctx, "/nonexistent/phong.smb", nullptr), SMASH_ERROR_IO);
  EXPECT_TRUE(contains(ctx.error(), "/nonexistent/phong.smb")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "smash_load")) << ctx.error();

  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), "/nonexistent/phong.json"), SMASH_ERROR_IO);
  EXPECT_TRUE(contains(ctx.error(), "/nonexistent/phong.json")) << ctx.error();

  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), kJuliaJson.c_str()), SMASH_ERROR_MISMATCH);
  EXPECT_TRUE(contains(ctx.error(), "manifest-hash-mismatch")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "julia.json")) << ctx.error();

  // A manifest beside the .smb that describes another one.
  std::filesystem::path d = temp_dir() / "mismatch";
  std::filesystem::create_directories(d);
  std::filesystem::copy_file(kPhong, d / "p.smb", std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(kJuliaJson, d / "p.json", std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(smash_load(ctx, (d / "p.smb").c_str(), nullptr), SMASH_ERROR_MISMATCH);

  std::string junk = write_file("junk.smb", "this is not an artifact");
  EXPECT_EQ(smash_load(ctx, junk.c_str(), nullptr), SMASH_ERROR_FORMAT);
  EXPECT_TRUE(contains(ctx.error(), "junk.smb")) << ctx.error();
  std::string bad_json = write_file("bad.json", "{ not json");
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), bad_json.c_str()), SMASH_ERROR_FORMAT);
  EXPECT_EQ(smash_load(ctx, temp_dir().c_str(), nullptr), SMASH_ERROR_IO);  // a directory

  // The program loaded first is still bound, with its attribute values.
  float out[1] = {0};
  size_t n = 0;
  ASSERT_EQ(smash_get_attribute(ctx, "phong_exp", out, 1, &n), SMASH_OK) << ctx.error();
  EXPECT_EQ(out[0], 7);
}

// ---- the limits of a context's loads ---------------------------------------------------

uint64_t limit(smash_context* ctx, const char* name) {
  uint64_t v = 0;
  EXPECT_EQ(smash_get_limit(ctx, name, &v), SMASH_OK) << smash_last_error(ctx);
  return v;
}

TEST(CApi, LimitNames) {
  Ctx ctx;
  std::vector<std::string> names;
  for (uint32_t i = 0; smash_limit_name(i); ++i) names.push_back(smash_limit_name(i));
  EXPECT_EQ(names, (std::vector<std::string>{"max_file_bytes", "max_section_bytes", "max_instructions", "max_temps",
                                             "max_constants", "max_texture_units", "max_string_bytes",
                                             "max_attributes", "max_debug_entries"}));
  EXPECT_EQ(smash_limit_name(uint32_t(names.size())), nullptr);
  EXPECT_EQ(smash_limit_name(0xFFFFFFFFu), nullptr);
  // The documented defaults (docs/limits.md); every name can be set and read back.
  EXPECT_EQ(limit(ctx, "max_file_bytes"), uint64_t(64) << 20);
  EXPECT_EQ(limit(ctx, "max_instructions"), 65536u);
  EXPECT_EQ(limit(ctx, "max_debug_entries"), uint64_t(1) << 20);
  for (size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(smash_set_limit(ctx, names[i].c_str(), 1000 + i), SMASH_OK) << ctx.error();
    EXPECT_EQ(limit(ctx, names[i].c_str()), 1000 + i) << names[i];
  }
  EXPECT_EQ(smash_set_limit(ctx, "max_file_bytes", uint64_t(1) << 40), SMASH_OK) << ctx.error();
  EXPECT_EQ(limit(ctx, "max_file_bytes"), uint64_t(1) << 40);
}

TEST(CApi, LimitLoweredBelowAnArtifactRefusesItsLoad) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();
  const float e[1] = {7};
  ASSERT_EQ(smash_set_attribute(ctx, "phong_exp", e, 1), SMASH_OK);
  uint64_t size = std::filesystem::file_size(kPhong);

  // One byte short of the file: refused before it is read, naming the limit.
  ASSERT_EQ(smash_set_limit(ctx, "max_file_bytes", size - 1), SMASH_OK) << ctx.error();
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_ERROR_FORMAT);
  std::string msg = ctx.error();
  EXPECT_TRUE(contains(msg, "smash_load: " + kPhong + ": the file is " + std::to_string(size) +
                                " bytes; the limit is " + std::to_string(size - 1) + " [limit-exceeded]"))
      << msg;
  EXPECT_TRUE(contains(msg, "raise max_file_bytes with smash_set_limit")) << msg;  // how to load it anyway
  // Another context keeps its own (default) limits.
  {
    Ctx other;
    EXPECT_EQ(smash_load(other, kPhong.c_str(), nullptr), SMASH_OK) << other.error();
  }
  // Exactly the file's size is enough.
  ASSERT_EQ(smash_set_limit(ctx, "max_file_bytes", size), SMASH_OK);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();

  // A limit inside the file: the Phong fragment program has more than 4
  // instructions.
  ASSERT_EQ(smash_set_attribute(ctx, "phong_exp", e, 1), SMASH_OK);
  ASSERT_EQ(smash_set_limit(ctx, "max_instructions", 4), SMASH_OK);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), kPhongJson.c_str()), SMASH_ERROR_FORMAT);
  EXPECT_TRUE(contains(ctx.error(), "instruction count is")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "the limit is 4")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "[limit-exceeded]")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "smash_set_limit")) << ctx.error();
  // The program bound before stays, with its attribute values.
  float out[1] = {0};
  size_t n = 0;
  ASSERT_EQ(smash_get_attribute(ctx, "phong_exp", out, 1, &n), SMASH_OK) << ctx.error();
  EXPECT_EQ(out[0], 7);
  ASSERT_EQ(smash_set_limit(ctx, "max_instructions", 65536), SMASH_OK);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), kPhongJson.c_str()), SMASH_OK) << ctx.error();

  // A string limit below the length of the program's names.
  ASSERT_EQ(smash_set_limit(ctx, "max_string_bytes", 2), SMASH_OK);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_ERROR_FORMAT);
  EXPECT_TRUE(contains(ctx.error(), "[string-length]; to load it anyway, raise max_string_bytes")) << ctx.error();
  ASSERT_EQ(smash_set_limit(ctx, "max_string_bytes", 4096), SMASH_OK);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();
}

TEST(CApi, LimitMisuse) {
  Ctx ctx;
  EXPECT_EQ(smash_set_limit(ctx, "max_instruction", 10), SMASH_ERROR_UNKNOWN_NAME);
  std::string msg = ctx.error();
  EXPECT_TRUE(contains(msg, "smash_set_limit: unknown limit 'max_instruction'; the limits are max_file_bytes, "
                            "max_section_bytes, max_instructions, max_temps, max_constants, max_texture_units, "
                            "max_string_bytes, max_attributes, max_debug_entries"))
      << msg;
  uint64_t v = 0;
  EXPECT_EQ(smash_get_limit(ctx, "bogus", &v), SMASH_ERROR_UNKNOWN_NAME);
  EXPECT_TRUE(contains(ctx.error(), "unknown limit 'bogus'")) << ctx.error();
  EXPECT_EQ(smash_set_limit(ctx, "", 10), SMASH_ERROR_UNKNOWN_NAME);

  EXPECT_EQ(smash_set_limit(ctx, "max_temps", 0), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "max_temps=0: the value must be a whole number from 1 to 4294967295"))
      << ctx.error();
  EXPECT_EQ(smash_set_limit(ctx, "max_temps", uint64_t(1) << 32), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_limit(ctx, "max_file_bytes", (uint64_t(1) << 40) + 1), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "from 1 to 1099511627776")) << ctx.error();
  EXPECT_EQ(smash_set_limit(ctx, nullptr, 10), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "name is NULL")) << ctx.error();
  EXPECT_EQ(smash_get_limit(ctx, "max_temps", nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_get_limit(ctx, nullptr, &v), SMASH_ERROR_INVALID_ARGUMENT);

  // Nothing changed, and the context is usable.
  EXPECT_EQ(limit(ctx, "max_temps"), 4096u);
  EXPECT_EQ(limit(ctx, "max_file_bytes"), uint64_t(64) << 20);
  EXPECT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();
}

// ---- attributes -------------------------------------------------------------------

TEST(CApi, AttributesByName) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  uint32_t count = 0;
  ASSERT_EQ(smash_attribute_count(ctx, &count), SMASH_OK);
  EXPECT_EQ(count, 6u);
  std::vector<std::string> names;
  for (uint32_t i = 0; i < count; ++i) {
    const char* name = nullptr;
    uint32_t values = 0;
    int32_t hidden = -1;
    ASSERT_EQ(smash_attribute_info(ctx, i, &name, &values, &hidden), SMASH_OK);
    names.push_back(name);
    if (names.back() == "modelview") {
      EXPECT_EQ(values, 16u);
    }
    if (names.back() == "phong_exp") {
      EXPECT_EQ(values, 1u);
    }
    EXPECT_EQ(hidden, names.back() == "inverse(modelview)" ? 1 : 0) << names.back();
  }
  EXPECT_EQ(names[0], "modelview");
  const char* name = nullptr;
  EXPECT_EQ(smash_attribute_info(ctx, count, &name, nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_attribute_info(ctx, 0, nullptr, nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  ASSERT_EQ(smash_texture_binding_count(ctx, &count), SMASH_OK);
  EXPECT_EQ(count, 2u);
  smash_texture_target target = SMASH_TEXTURE_CUBE;
  uint32_t channels = 0;
  ASSERT_EQ(smash_texture_binding_info(ctx, 1, &name, &target, &channels), SMASH_OK);
  EXPECT_STREQ(name, "phong_ks");
  EXPECT_EQ(target, SMASH_TEXTURE_2D);
  EXPECT_EQ(channels, 3u);
  EXPECT_EQ(smash_texture_binding_info(ctx, 2, &name, nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  const float lp[3] = {1, 2, 3};
  ASSERT_EQ(smash_set_attribute(ctx, "light_position", lp, 3), SMASH_OK);
  size_t n = 0;
  ASSERT_EQ(smash_get_attribute(ctx, "light_position", nullptr, 0, &n), SMASH_OK);  // size query
  EXPECT_EQ(n, 3u);
  float got[16] = {};
  ASSERT_EQ(smash_get_attribute(ctx, "light_position", got, 16, &n), SMASH_OK);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(got[0], 1);
  EXPECT_EQ(got[2], 3);

  // A matrix, row-major; the hidden inverse follows.
  const float mv[16] = {2, 0, 0, 1, 0, 2, 0, 2, 0, 0, 2, 3, 0, 0, 0, 1};
  ASSERT_EQ(smash_set_attribute(ctx, "modelview", mv, 16), SMASH_OK);
  ASSERT_EQ(smash_get_attribute(ctx, "modelview", got, 16, &n), SMASH_OK);
  EXPECT_EQ(n, 16u);
  EXPECT_EQ(got[3], 1);
  EXPECT_EQ(got[11], 3);
  ASSERT_EQ(smash_get_attribute(ctx, "inverse(modelview)", got, 16, &n), SMASH_OK);
  EXPECT_FLOAT_EQ(got[0], 0.5f);
  EXPECT_FLOAT_EQ(got[3], -0.5f);
  ASSERT_EQ(smash_set_attribute(ctx, "modelview", mv, 12), SMASH_OK) << ctx.error();  // affine 3x4
}

TEST(CApi, AttributeMisuse) {
  Ctx ctx;
  const float v[16] = {1, 2, 3, 4};
  EXPECT_EQ(smash_set_attribute(ctx, "phong_exp", v, 1), SMASH_ERROR_STATE);  // no program yet
  EXPECT_TRUE(contains(ctx.error(), "smash_load")) << ctx.error();
  size_t n = 0;
  EXPECT_EQ(smash_get_attribute(ctx, "phong_exp", nullptr, 0, &n), SMASH_ERROR_STATE);
  uint32_t count = 0;
  EXPECT_EQ(smash_attribute_count(ctx, &count), SMASH_ERROR_STATE);

  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  EXPECT_EQ(smash_set_attribute(ctx, "no_such", v, 1), SMASH_ERROR_UNKNOWN_NAME);
  EXPECT_TRUE(contains(ctx.error(), "'no_such'")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "'light_color'")) << ctx.error();  // lists the known names
  EXPECT_EQ(smash_get_attribute(ctx, "no_such", nullptr, 0, &n), SMASH_ERROR_UNKNOWN_NAME);

  EXPECT_EQ(smash_set_attribute(ctx, "light_color", v, 4), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "'light_color' takes 3 values; 4 given")) << ctx.error();
  EXPECT_EQ(smash_set_attribute(ctx, "perspective", v, 12), SMASH_ERROR_INVALID_ARGUMENT);  // not affine
  EXPECT_EQ(smash_set_attribute(ctx, "inverse(modelview)", v, 16), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "hidden")) << ctx.error();
  EXPECT_EQ(smash_set_attribute(ctx, "light_color", nullptr, 3), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_attribute(ctx, nullptr, v, 3), SMASH_ERROR_INVALID_ARGUMENT);

  float out[2];
  EXPECT_EQ(smash_get_attribute(ctx, "light_color", out, 2, &n), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(n, 3u);  // the count is reported with the error
  EXPECT_TRUE(contains(ctx.error(), "has 3 values; the buffer holds 2")) << ctx.error();
  EXPECT_EQ(smash_get_attribute(ctx, "light_color", out, 2, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  // Still usable.
  EXPECT_EQ(smash_set_attribute(ctx, "light_color", v, 3), SMASH_OK) << ctx.error();
}

// ---- textures ---------------------------------------------------------------------

TEST(CApi, TextureCreateReadWrite) {
  const float texels[2 * 2 * 3] = {0, 0.25f, 0.5f, 1, 0.8f, 0.15f, 0.3f, 0.6f, 0.9f, 0.1f, 0.2f, 0.7f};
  smash_texture* f = nullptr;
  ASSERT_EQ(smash_texture_create(2, 2, 3, SMASH_TEXEL_F32, texels, &f), SMASH_OK);
  float back[12];
  ASSERT_EQ(smash_texture_read(f, back, 12), SMASH_OK);
  EXPECT_EQ(std::memcmp(back, texels, sizeof back), 0);  // f32: exact
  smash_texture_target t;
  smash_texel_format fmt;
  uint32_t ch, w, h, d;
  ASSERT_EQ(smash_texture_info(f, &t, &fmt, &ch, &w, &h, &d), SMASH_OK);
  EXPECT_EQ(t, SMASH_TEXTURE_2D);
  EXPECT_EQ(fmt, SMASH_TEXEL_F32);
  EXPECT_EQ(ch, 3u);
  EXPECT_EQ(w, 2u);
  EXPECT_EQ(h, 2u);
  EXPECT_EQ(d, 1u);
  EXPECT_EQ(smash_texture_info(f, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), SMASH_OK);

  smash_texture* u8 = nullptr;
  ASSERT_EQ(smash_texture_create(2, 2, 3, SMASH_TEXEL_U8, texels, &u8), SMASH_OK);
  ASSERT_EQ(smash_texture_read(u8, back, 12), SMASH_OK);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(back[i], std::floor(texels[i] * 255.0f + 0.5f) / 255.0f) << i;
  ASSERT_EQ(smash_texture_write(u8, back, 12), SMASH_OK);  // quantized values round trip
  float again[12];
  ASSERT_EQ(smash_texture_read(u8, again, 12), SMASH_OK);
  EXPECT_EQ(std::memcmp(back, again, sizeof back), 0);

  EXPECT_EQ(smash_texture_write(u8, back, 11), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(smash_last_global_error(), "needs 12")) << smash_last_global_error();
  EXPECT_EQ(smash_texture_read(u8, back, 13), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_texture_write(u8, nullptr, 12), SMASH_ERROR_INVALID_ARGUMENT);

  smash_texture* zeros = nullptr;
  ASSERT_EQ(smash_texture_create_ex(SMASH_TEXTURE_3D, SMASH_TEXEL_F16, 1, 2, 2, 2, nullptr, &zeros), SMASH_OK);
  ASSERT_EQ(smash_texture_read(zeros, back, 8), SMASH_OK);
  EXPECT_EQ(back[7], 0);

  for (smash_texture* x : {f, u8, zeros}) EXPECT_EQ(smash_texture_destroy(x), SMASH_OK);
}

TEST(CApi, TextureMisuse) {
  smash_texture* t = reinterpret_cast<smash_texture*>(1);
  EXPECT_EQ(smash_texture_create(2, 2, 5, SMASH_TEXEL_U8, nullptr, &t), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(t, nullptr);
  EXPECT_TRUE(contains(smash_last_global_error(), "1 to 4 channels")) << smash_last_global_error();
  EXPECT_EQ(smash_texture_create(0, 2, 3, SMASH_TEXEL_U8, nullptr, &t), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_texture_create(2, 2, 3, static_cast<smash_texel_format>(9), nullptr, &t),
            SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_texture_create_ex(SMASH_TEXTURE_CUBE, SMASH_TEXEL_U8, 3, 2, 3, 6, nullptr, &t),
            SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_texture_create(2, 2, 3, SMASH_TEXEL_U8, nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  // NULL, destroyed and forged texture handles.
  float v[4];
  EXPECT_EQ(smash_texture_read(nullptr, v, 4), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_texture_destroy(nullptr), SMASH_OK);
  ASSERT_EQ(smash_texture_create(1, 1, 4, SMASH_TEXEL_F32, nullptr, &t), SMASH_OK);
  ASSERT_EQ(smash_texture_destroy(t), SMASH_OK);
  EXPECT_EQ(smash_texture_read(t, v, 4), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_TRUE(contains(smash_last_global_error(), "not a live texture handle")) << smash_last_global_error();
  EXPECT_EQ(smash_texture_write(t, v, 4), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(smash_texture_info(t, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(smash_texture_save(t, "/tmp/x.png"), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(smash_texture_destroy(t), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(smash_texture_read(reinterpret_cast<smash_texture*>(uintptr_t(0x1230)), v, 4), SMASH_ERROR_INVALID_HANDLE);

  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  EXPECT_EQ(smash_bind_texture(ctx, "phong_kd", t, nullptr), SMASH_ERROR_INVALID_HANDLE);
  EXPECT_TRUE(contains(ctx.error(), "smash_bind_texture")) << ctx.error();
  EXPECT_EQ(smash_bind_texture(ctx, "phong_kd", nullptr, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_bind_texture(ctx, "phong_kd", reinterpret_cast<smash_texture*>(ctx.h), nullptr),
            SMASH_ERROR_INVALID_HANDLE);

  smash_texture* good = nullptr;
  ASSERT_EQ(smash_texture_create(1, 1, 3, SMASH_TEXEL_U8, nullptr, &good), SMASH_OK);
  EXPECT_EQ(smash_bind_texture(ctx, "no_such", good, nullptr), SMASH_ERROR_UNKNOWN_NAME);
  EXPECT_TRUE(contains(ctx.error(), "'phong_kd', 'phong_ks'")) << ctx.error();
  smash_sampler bad;
  smash_sampler_init(&bad);
  bad.wrap[1] = static_cast<smash_wrap>(5);
  EXPECT_EQ(smash_bind_texture(ctx, "phong_kd", good, &bad), SMASH_ERROR_INVALID_ARGUMENT);
  smash_texture* one_d = nullptr;
  ASSERT_EQ(smash_texture_create_ex(SMASH_TEXTURE_1D, SMASH_TEXEL_U8, 3, 4, 1, 1, nullptr, &one_d), SMASH_OK);
  EXPECT_EQ(smash_bind_texture(ctx, "phong_kd", one_d, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "is a 2D texture, but a 1D texture was given")) << ctx.error();
  smash_sampler nearest;
  smash_sampler_init(&nearest);
  nearest.mag = nearest.min = SMASH_FILTER_NEAREST;
  nearest.wrap[0] = SMASH_WRAP_CLAMP;
  EXPECT_EQ(smash_bind_texture(ctx, "phong_kd", good, &nearest), SMASH_OK) << ctx.error();
  EXPECT_EQ(smash_texture_destroy(good), SMASH_OK);
  EXPECT_EQ(smash_texture_destroy(one_d), SMASH_OK);
}

TEST(CApi, TextureFiles) {
  smash_texture* t = nullptr;
  EXPECT_EQ(smash_texture_load("/nonexistent/kd.png", SMASH_TEXTURE_2D, &t), SMASH_ERROR_IO);
  EXPECT_TRUE(contains(smash_last_global_error(), "/nonexistent/kd.png")) << smash_last_global_error();
  EXPECT_EQ(t, nullptr);
  std::string junk = write_file("junk.png", "not an image at all");
  EXPECT_EQ(smash_texture_load(junk.c_str(), SMASH_TEXTURE_2D, &t), SMASH_ERROR_FORMAT);
  EXPECT_TRUE(contains(smash_last_global_error(), "junk.png")) << smash_last_global_error();
  EXPECT_EQ(smash_texture_load(temp_dir().c_str(), SMASH_TEXTURE_2D, &t), SMASH_ERROR_IO);
  EXPECT_EQ(smash_texture_load(nullptr, SMASH_TEXTURE_2D, &t), SMASH_ERROR_INVALID_ARGUMENT);

  const float texels[3 * 2 * 4] = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 0.5f, 0, 0, 0, 1, 0.2f, 0.4f, 0.6f, 0.8f};
  smash_texture* src = nullptr;
  ASSERT_EQ(smash_texture_create(3, 2, 4, SMASH_TEXEL_U8, texels, &src), SMASH_OK);
  std::string path = (temp_dir() / "round.png").string();
  ASSERT_EQ(smash_texture_save(src, path.c_str()), SMASH_OK) << smash_last_global_error();
  EXPECT_EQ(smash_texture_save(src, "/nonexistent/dir/x.png"), SMASH_ERROR_IO);
  ASSERT_EQ(smash_texture_load(path.c_str(), SMASH_TEXTURE_2D, &t), SMASH_OK) << smash_last_global_error();
  float a[24], b[24];
  ASSERT_EQ(smash_texture_read(src, a, 24), SMASH_OK);
  ASSERT_EQ(smash_texture_read(t, b, 24), SMASH_OK);
  EXPECT_EQ(std::memcmp(a, b, sizeof a), 0);
  EXPECT_EQ(smash_texture_destroy(src), SMASH_OK);
  EXPECT_EQ(smash_texture_destroy(t), SMASH_OK);
}

// ---- render state, drawing and results ------------------------------------------------

TEST(CApi, FramebufferReads) {
  Ctx ctx;
  uint8_t px[64];
  EXPECT_EQ(smash_read_framebuffer(ctx, px, 64), SMASH_ERROR_STATE);  // no framebuffer yet
  EXPECT_EQ(smash_clear(ctx, nullptr), SMASH_ERROR_STATE);
  EXPECT_EQ(smash_set_framebuffer(ctx, 0, 4), SMASH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(smash_set_framebuffer(ctx, 4, 3), SMASH_OK);
  uint32_t w = 0, h = 0;
  ASSERT_EQ(smash_framebuffer_size(ctx, &w, &h), SMASH_OK);
  EXPECT_EQ(w, 4u);
  EXPECT_EQ(h, 3u);
  EXPECT_EQ(smash_framebuffer_size(ctx, nullptr, &h), SMASH_ERROR_INVALID_ARGUMENT);
  const float red[4] = {1, 0, 0, 0.5f};
  ASSERT_EQ(smash_clear(ctx, red), SMASH_OK);

  EXPECT_EQ(smash_read_framebuffer(ctx, px, 47), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "47 bytes given; the 4x3 RGBA framebuffer needs exactly 48 bytes")) << ctx.error();
  EXPECT_EQ(smash_read_framebuffer(ctx, px, 64), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_read_framebuffer(ctx, nullptr, 48), SMASH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(smash_read_framebuffer(ctx, px, 48), SMASH_OK);
  EXPECT_EQ(px[0], 255);
  EXPECT_EQ(px[1], 0);
  EXPECT_EQ(px[3], 128);
  float f[48];
  EXPECT_EQ(smash_read_framebuffer_float(ctx, f, 48 * sizeof(float)), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "needs exactly 48 floats")) << ctx.error();
  ASSERT_EQ(smash_read_framebuffer_float(ctx, f, 48), SMASH_OK);
  EXPECT_EQ(f[47], 0.5f);

  ASSERT_EQ(smash_clear(ctx, nullptr), SMASH_OK);  // default black
  ASSERT_EQ(smash_read_framebuffer(ctx, px, 48), SMASH_OK);
  EXPECT_EQ(px[0], 0);
  EXPECT_EQ(px[3], 255);
}

TEST(CApi, RenderStateMisuse) {
  Ctx ctx;
  EXPECT_EQ(smash_set_depth_test(ctx, static_cast<smash_depth_test>(4)), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_cull(ctx, static_cast<smash_cull>(3)), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_precision(ctx, static_cast<smash_precision>(4)), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_threads(ctx, 100000), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_instruction_budget(ctx, 0), SMASH_ERROR_INVALID_ARGUMENT);
  for (smash_precision p : {SMASH_PRECISION_REFERENCE, SMASH_PRECISION_ACCURATE, SMASH_PRECISION_FAST,
                            SMASH_PRECISION_HALF})
    EXPECT_EQ(smash_set_precision(ctx, p), SMASH_OK);
  EXPECT_EQ(smash_set_threads(ctx, 0), SMASH_OK);
  EXPECT_EQ(smash_set_depth_test(ctx, SMASH_DEPTH_ALWAYS), SMASH_OK);
  EXPECT_EQ(smash_set_cull(ctx, SMASH_CULL_FRONT), SMASH_OK);
}

TEST(CApi, WriteImage) {
  Ctx ctx;
  EXPECT_EQ(smash_write_image(ctx, (temp_dir() / "none.png").c_str()), SMASH_ERROR_STATE);
  ASSERT_EQ(smash_set_framebuffer(ctx, 8, 8), SMASH_OK);
  ASSERT_EQ(smash_clear(ctx, nullptr), SMASH_OK);
  std::string png = (temp_dir() / "out.png").string();
  ASSERT_EQ(smash_write_image(ctx, png.c_str()), SMASH_OK) << ctx.error();
  EXPECT_TRUE(std::filesystem::file_size(png) > 0);
  ASSERT_EQ(smash_write_image_channels(ctx, png.c_str(), 4), SMASH_OK) << ctx.error();
  EXPECT_EQ(smash_write_image_channels(ctx, png.c_str(), 2), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_write_image(ctx, "/nonexistent/dir/out.png"), SMASH_ERROR_IO);
  EXPECT_TRUE(contains(ctx.error(), "/nonexistent/dir/out.png")) << ctx.error();
  EXPECT_EQ(smash_write_image(ctx, (temp_dir() / "out.unknownext").c_str()), SMASH_ERROR_IO);
  EXPECT_EQ(smash_write_image(ctx, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  // The written image loads back as a texture with the framebuffer's bytes.
  smash_texture* t = nullptr;
  ASSERT_EQ(smash_texture_load(png.c_str(), SMASH_TEXTURE_2D, &t), SMASH_OK) << smash_last_global_error();
  uint32_t ch = 0;
  ASSERT_EQ(smash_texture_info(t, nullptr, nullptr, &ch, nullptr, nullptr, nullptr), SMASH_OK);
  EXPECT_EQ(ch, 4u);
  EXPECT_EQ(smash_texture_destroy(t), SMASH_OK);
}

TEST(CApi, DrawMisuseLeavesTheContextUsable) {
  Ctx ctx;
  Mesh m = sphere(16, 8);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_ERROR_STATE);  // no program
  EXPECT_TRUE(contains(ctx.error(), "no program is loaded")) << ctx.error();
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_ERROR_STATE);  // no framebuffer
  EXPECT_TRUE(contains(ctx.error(), "smash_set_framebuffer")) << ctx.error();
  ASSERT_EQ(smash_set_framebuffer(ctx, 32, 32), SMASH_OK);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_ERROR_STATE);  // no textures bound
  EXPECT_TRUE(contains(ctx.error(), "no texture bound")) << ctx.error();

  const float* params[3] = {m.uvs.data(), m.normals.data(), m.positions.data()};
  uint32_t components[3] = {2, 3, 3};
  EXPECT_EQ(smash_draw_elements(ctx, SMASH_TRIANGLES, 2, params, components, m.vertex_count(), m.indices.data(),
                                m.indices.size()),
            SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "2 parameter arrays given; the vertex program has 3 inputs")) << ctx.error();
  uint32_t bad_idx[3] = {0, 1, m.vertex_count()};
  EXPECT_EQ(smash_draw_elements(ctx, SMASH_TRIANGLES, 3, params, components, m.vertex_count(), bad_idx, 3),
            SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "indices[2]")) << ctx.error();
  EXPECT_EQ(smash_draw_elements(ctx, SMASH_TRIANGLES, 3, params, components, m.vertex_count(), nullptr, 3),
            SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_draw_elements(ctx, SMASH_TRIANGLES, 3, nullptr, components, m.vertex_count(), bad_idx, 3),
            SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_draw_elements(ctx, static_cast<smash_primitive>(7), 3, params, components, m.vertex_count(),
                                m.indices.data(), m.indices.size()),
            SMASH_ERROR_INVALID_ARGUMENT);
  components[0] = 5;
  EXPECT_EQ(smash_draw_elements(ctx, SMASH_TRIANGLES, 3, params, components, m.vertex_count(), m.indices.data(),
                                m.indices.size()),
            SMASH_ERROR_INVALID_ARGUMENT);
  components[0] = 2;
  const float* null_param[3] = {m.uvs.data(), nullptr, m.positions.data()};
  EXPECT_EQ(smash_draw_arrays(ctx, SMASH_TRIANGLES, 3, null_param, components, 0, 3), SMASH_ERROR_INVALID_ARGUMENT);

  // After all that, the scene renders.
  setup_scene(ctx, 32);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_OK) << ctx.error();
  std::vector<uint8_t> px = read_rgba8(ctx);
  size_t lit = 0;
  for (size_t i = 0; i < px.size(); i += 4) lit += px[i] > 40;
  EXPECT_GT(lit, 100u);
}

TEST(CApi, InstructionBudget) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  setup_scene(ctx, 16);
  ASSERT_EQ(smash_set_instruction_budget(ctx, 2), SMASH_OK);
  Mesh m = sphere(8, 4);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_ERROR_MACHINE) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "smash_draw_elements")) << ctx.error();
  ASSERT_EQ(smash_set_instruction_budget(ctx, 1u << 20), SMASH_OK);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_OK) << ctx.error();
}

TEST(CApi, DrawArraysMatchesDrawElements) {
  Mesh m = sphere(24, 12);
  // The same triangles, expanded into plain arrays.
  Mesh flat;
  for (uint32_t i : m.indices) {
    flat.uvs.insert(flat.uvs.end(), &m.uvs[2 * i], &m.uvs[2 * i + 2]);
    flat.normals.insert(flat.normals.end(), &m.normals[3 * i], &m.normals[3 * i + 3]);
    flat.positions.insert(flat.positions.end(), &m.positions[3 * i], &m.positions[3 * i + 3]);
  }
  Ctx a, b;
  ASSERT_EQ(smash_load(a, kPhong.c_str(), nullptr), SMASH_OK);
  ASSERT_EQ(smash_load(b, kPhong.c_str(), nullptr), SMASH_OK);
  setup_scene(a, 64);
  setup_scene(b, 64);
  ASSERT_EQ(draw_sphere(a, m), SMASH_OK) << a.error();
  const float* params[3] = {flat.uvs.data(), flat.normals.data(), flat.positions.data()};
  const uint32_t components[3] = {2, 3, 3};
  ASSERT_EQ(smash_draw_arrays(b, SMASH_TRIANGLES, 3, params, components, 0, flat.vertex_count()), SMASH_OK)
      << b.error();
  EXPECT_EQ(read_rgba8(a), read_rgba8(b));
}

TEST(CApi, Stats) {
  smash_options o;
  smash_options_init(&o);
  o.stats = 1;
  smash_context* ctx = nullptr;
  ASSERT_EQ(smash_context_create(&o, &ctx), SMASH_OK);
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  setup_scene(ctx, 32);
  Mesh m = sphere(16, 8);
  ASSERT_EQ(draw_sphere(ctx, m), SMASH_OK);
  smash_stats s;
  ASSERT_EQ(smash_get_stats(ctx, &s), SMASH_OK);
  EXPECT_EQ(s.triangles, m.indices.size() / 3);
  EXPECT_GT(s.fragments_written, 0u);
  EXPECT_GT(s.texture_lookups, 0u);
  EXPECT_EQ(smash_get_stats(ctx, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  // Every index of the draw is referenced once; each distinct one is shaded
  // once: the sphere's 17 x 9 vertices but the two no triangle uses.
  uint64_t referenced = 0;
  ASSERT_EQ(smash_get_indices_referenced(ctx, &referenced), SMASH_OK);
  EXPECT_EQ(referenced, m.indices.size());
  EXPECT_EQ(s.vertices, 17u * 9u - 2u);
  EXPECT_EQ(smash_get_indices_referenced(ctx, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  // Per level, as many levels as the program has; the count alone first.
  uint32_t count = 0;
  ASSERT_EQ(smash_get_level_stats(ctx, nullptr, 0, &count), SMASH_OK);
  EXPECT_EQ(count, 2u);
  smash_level_stats levels[3] = {};
  levels[2].invocations = 99;  // past the count: left alone
  ASSERT_EQ(smash_get_level_stats(ctx, levels, 3, &count), SMASH_OK);
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(levels[0].invocations, s.vertices);
  EXPECT_EQ(levels[0].instructions, s.instructions[0]);
  EXPECT_EQ(levels[1].invocations, s.fragments_shaded + s.helper_lanes);
  EXPECT_EQ(levels[1].instructions, s.instructions[1]);
  EXPECT_EQ(levels[0].texture_lookups + levels[1].texture_lookups, s.texture_lookups);
  EXPECT_EQ(levels[2].invocations, 99u);
  smash_level_stats first = {};
  ASSERT_EQ(smash_get_level_stats(ctx, &first, 1, &count), SMASH_OK);  // a shorter array: its part
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(first.instructions, s.instructions[0]);
  EXPECT_EQ(smash_get_level_stats(ctx, nullptr, 1, &count), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(smash_last_error(ctx), "smash_get_level_stats: levels (with a capacity above 0) is NULL");
  EXPECT_EQ(smash_get_level_stats(ctx, levels, 3, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  EXPECT_EQ(smash_set_stats(ctx, 0), SMASH_OK);
  EXPECT_EQ(smash_context_destroy(ctx), SMASH_OK);
}

// Shader traces (smash_trace_pixel, smash_trace_result): the traced draw's
// image is the untraced one's bytes; the JSON's colour is the pixel's; the
// hand-assembled phong.smb has no debug section, so no step names a line.
TEST(CApi, TracePixel) {
  const std::vector<uint8_t> untraced = render_phong(32, 1);
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), kPhongJson.c_str()), SMASH_OK) << ctx.error();
  const char* text = nullptr;
  EXPECT_EQ(smash_trace_result(ctx, SMASH_TRACE_JSON, &text), SMASH_ERROR_STATE);
  EXPECT_TRUE(contains(ctx.error(), "call smash_trace_pixel before the draws")) << ctx.error();
  EXPECT_EQ(smash_trace_pixel(ctx, SMASH_TRACE_NONE, SMASH_TRACE_NONE, SMASH_TRACE_NONE), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_trace_pixel(ctx, 16, SMASH_TRACE_NONE, SMASH_TRACE_NONE), SMASH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(smash_trace_pixel(ctx, 16, 16, 20), SMASH_OK) << ctx.error();
  setup_scene(ctx, 32);
  ASSERT_EQ(draw_sphere(ctx, sphere(32, 16)), SMASH_OK) << ctx.error();
  EXPECT_EQ(read_rgba8(ctx), untraced);
  EXPECT_EQ(smash_trace_result(ctx, static_cast<smash_trace_format>(7), &text), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_trace_result(ctx, SMASH_TRACE_JSON, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(smash_trace_result(ctx, SMASH_TRACE_JSON, &text), SMASH_OK) << ctx.error();
  const nlohmann::json t = nlohmann::json::parse(text);
  ASSERT_EQ(t["fragments"].size(), 1u);  // the sphere covers the centre once (back faces culled)
  const nlohmann::json& f = t["fragments"][0];
  EXPECT_EQ(f["fate"], "written");
  EXPECT_TRUE(f["outputs_match"].get<bool>());
  EXPECT_FALSE(f["program"]["steps"].empty());
  for (const nlohmann::json& st : f["program"]["steps"]) EXPECT_FALSE(st.contains("line"));
  std::vector<float> rgba(32 * 32 * 4);
  ASSERT_EQ(smash_read_framebuffer_float(ctx, rgba.data(), rgba.size()), SMASH_OK);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(f["color"][size_t(c)].get<float>(), rgba[(16 * 32 + 16) * 4 + size_t(c)]);
  ASSERT_TRUE(t.contains("vertex"));
  EXPECT_EQ(t.at("vertex").at("index"), 20);
  // The trace ended with the result.
  EXPECT_EQ(smash_trace_result(ctx, SMASH_TRACE_TEXT, &text), SMASH_ERROR_STATE);
}

TEST(CApi, EngineChoice) {
  Ctx ctx;
  smash_engine e = SMASH_ENGINE_NATIVE;
  ASSERT_EQ(smash_get_engine(ctx, &e), SMASH_OK);
  EXPECT_EQ(e, SMASH_ENGINE_AUTO);
  EXPECT_EQ(smash_set_engine(ctx, static_cast<smash_engine>(3)), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(ctx.error(), "smash_set_engine: engine 3 is not one of 0..2")) << ctx.error();
  EXPECT_EQ(smash_set_engine(ctx, SMASH_ENGINE_MAX_ENUM), SMASH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(smash_get_engine(ctx, &e), SMASH_OK);
  EXPECT_EQ(e, SMASH_ENGINE_AUTO);  // refused values change nothing
  EXPECT_EQ(smash_get_engine(ctx, nullptr), SMASH_ERROR_INVALID_ARGUMENT);

  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  EXPECT_EQ(smash_last_engine(ctx, 0, &e), SMASH_ERROR_STATE);  // nothing drawn yet
  EXPECT_TRUE(contains(ctx.error(), "no draw has completed")) << ctx.error();
  setup_scene(ctx, 32);
  Mesh m = sphere(16, 8);
  ASSERT_EQ(draw_sphere(ctx, m), SMASH_OK) << ctx.error();
  for (uint32_t level : {0u, 1u}) {
    e = SMASH_ENGINE_AUTO;
    ASSERT_EQ(smash_last_engine(ctx, level, &e), SMASH_OK) << ctx.error();
    EXPECT_EQ(e, SMASH_ENGINE_INTERPRETER) << "AUTO reports what it picked, level " << level;
  }
  EXPECT_EQ(smash_last_engine(ctx, 2, &e), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_last_engine(ctx, 0, nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  const std::vector<uint8_t> auto_image = read_rgba8(ctx);

  // Native is a valid choice; the draw that needs it fails and draws nothing.
  ASSERT_EQ(smash_set_engine(ctx, SMASH_ENGINE_NATIVE), SMASH_OK) << ctx.error();
  ASSERT_EQ(smash_get_engine(ctx, &e), SMASH_OK);
  EXPECT_EQ(e, SMASH_ENGINE_NATIVE);
  const float red[4] = {1, 0, 0, 1};
  ASSERT_EQ(smash_clear(ctx, red), SMASH_OK);
  const std::vector<uint8_t> before = read_rgba8(ctx);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_ERROR_STATE);
  EXPECT_TRUE(contains(ctx.error(), "smash_draw_elements: no trusted native code for program")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "level 0")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "'auto' or 'interpreter'")) << ctx.error();
  EXPECT_EQ(read_rgba8(ctx), before);
  ASSERT_EQ(smash_last_engine(ctx, 1, &e), SMASH_OK);  // still the last completed draw's
  EXPECT_EQ(e, SMASH_ENGINE_INTERPRETER);

  // The choice outlives the program: a load with Native chosen succeeds (it
  // needs no engine), and its first draw fails the same way.
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();
  EXPECT_EQ(smash_last_engine(ctx, 0, &e), SMASH_ERROR_STATE);  // a new program has run nowhere yet
  setup_scene(ctx, 32);
  EXPECT_EQ(draw_sphere(ctx, m), SMASH_ERROR_STATE);
  EXPECT_TRUE(contains(ctx.error(), "no trusted native code for program")) << ctx.error();

  // Interpreter gives Auto's bytes, and the context is usable again.
  ASSERT_EQ(smash_set_engine(ctx, SMASH_ENGINE_INTERPRETER), SMASH_OK);
  setup_scene(ctx, 32);
  ASSERT_EQ(draw_sphere(ctx, m), SMASH_OK) << ctx.error();
  EXPECT_EQ(read_rgba8(ctx), auto_image);
  ASSERT_EQ(smash_last_engine(ctx, 0, &e), SMASH_OK);
  EXPECT_EQ(e, SMASH_ENGINE_INTERPRETER);
}

// ---- errors are per context and per thread; contexts run in parallel --------------------

TEST(CApi, ErrorsArePerContextAndPerThread) {
  Ctx a, b;
  ASSERT_EQ(smash_load(b, kPhong.c_str(), nullptr), SMASH_OK);
  const float v[1] = {1};
  EXPECT_EQ(smash_set_attribute(b, "nope", v, 1), SMASH_ERROR_UNKNOWN_NAME);
  std::string b_error = b.error();
  EXPECT_EQ(smash_set_attribute(a, "phong_exp", v, 1), SMASH_ERROR_STATE);
  EXPECT_EQ(b.error(), b_error);  // a's failure does not touch b's message
  EXPECT_TRUE(contains(a.error(), "no program"));
  std::string here = smash_last_global_error();
  std::thread([] {
    EXPECT_STREQ(smash_last_global_error(), "");  // a new thread has no error yet
    EXPECT_EQ(smash_set_framebuffer(nullptr, 1, 1), SMASH_ERROR_INVALID_ARGUMENT);
  }).join();
  EXPECT_EQ(smash_last_global_error(), here);  // untouched by the other thread
}

TEST(CApi, ThreadsCountsGiveTheSameImage) {
  std::vector<uint8_t> one = render_phong(96, 1);
  EXPECT_EQ(render_phong(96, 4), one);
}

TEST(CApi, TwoContextsOnTwoThreads) {
  std::vector<uint8_t> reference = render_phong(128, 1);
  std::vector<uint8_t> r1, r2;
  std::thread t1([&] {
    for (int i = 0; i < 3; ++i) r1 = render_phong(128, 1);
  });
  std::thread t2([&] {
    for (int i = 0; i < 3; ++i) r2 = render_phong(128, 2);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(r1, reference);
  EXPECT_EQ(r2, reference);
}

// Files that are not regular files (issue 23): an artifact, or the manifest
// beside it, that is a FIFO is refused at once with SMASH_ERROR_IO.
TEST(CApi, FifosAreRefusedNotRead) {
  std::filesystem::path dir = temp_dir() / "fifos";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Ctx ctx;
  ASSERT_EQ(::mkfifo((dir / "fifo.smb").c_str(), 0600), 0);
  EXPECT_EQ(smash_load(ctx, (dir / "fifo.smb").c_str(), nullptr), SMASH_ERROR_IO);
  EXPECT_TRUE(contains(ctx.error(), "[file-not-regular]")) << ctx.error();
  std::filesystem::copy_file(kPhong, dir / "phong.smb");
  ASSERT_EQ(::mkfifo((dir / "phong.json").c_str(), 0600), 0);
  EXPECT_EQ(smash_load(ctx, (dir / "phong.smb").c_str(), nullptr), SMASH_ERROR_IO);
  EXPECT_TRUE(contains(ctx.error(), "phong.json: is a FIFO")) << ctx.error();
  std::filesystem::remove_all(dir);
}

// smash_last_error(ctx) while another thread fails on ctx (issue 23): every
// read is a whole message of one of the failures (a copy, never the other
// thread's string being replaced or freed), and each failing thread's own
// message (smash_last_global_error) is always that of its own call. Run
// under ThreadSanitizer by ./test.sh (--gtest_filter=*Thread*).
TEST(CApi, LastErrorIsSafeWhileAnotherThreadFailsOnTheContext) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK) << ctx.error();
  const std::string unknown = "smash_set_attribute: the program has no attribute named 'nope'";
  const std::string threads = "smash_set_threads: 100000 threads; at most 1024";
  std::atomic<bool> done{false};
  std::atomic<int> bad_reads{0}, reads{0};
  std::thread reader([&] {
    while (!done.load()) {
      std::string m = smash_last_error(ctx);
      ++reads;
      if (!m.empty() && m.rfind(unknown, 0) != 0 && m != threads) ++bad_reads;
    }
  });
  int own_mismatch = 0;
  const float v[1] = {1};
  for (int i = 0; i < 2000; ++i) {
    if (i % 2 == 0) {
      EXPECT_EQ(smash_set_attribute(ctx, "nope", v, 1), SMASH_ERROR_UNKNOWN_NAME);
      own_mismatch += std::string(smash_last_global_error()).rfind(unknown, 0) == 0 ? 0 : 1;
    } else {
      EXPECT_EQ(smash_set_threads(ctx, 100000), SMASH_ERROR_INVALID_ARGUMENT);
      own_mismatch += smash_last_global_error() == threads ? 0 : 1;
    }
  }
  done = true;
  reader.join();
  EXPECT_EQ(bad_reads.load(), 0) << "of " << reads.load() << " reads";
  EXPECT_EQ(own_mismatch, 0);
  EXPECT_EQ(ctx.error(), threads);  // the last failure, read after the threads are done
}

// Calls on one context must not overlap (issue 23): while one thread draws,
// another thread's call on the same context is refused at once with
// SMASH_ERROR_BUSY, recorded on that thread only, and changes nothing; the
// drawing thread's results are unaffected. No timing: the drawing thread
// keeps drawing until the other has been refused at least once.
TEST(CApi, OverlappingCallsFromAnotherThreadAreRefusedAsBusy) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), kPhongJson.c_str()), SMASH_OK) << ctx.error();
  setup_scene(ctx, 64);
  const Mesh m = sphere(32, 16);
  ASSERT_EQ(draw_sphere(ctx, m), SMASH_OK) << ctx.error();
  const std::vector<uint8_t> reference = read_rgba8(ctx);
  std::atomic<bool> refused{false}, drawing{false}, drawing_done{false};
  std::string busy_message;
  smash_status other_status = SMASH_OK;
  std::thread other([&] {
    while (!drawing_done.load()) {
      if (!drawing.load()) {  // call only while a draw is under way
        std::this_thread::yield();
        continue;
      }
      smash_status st = smash_set_cull(ctx, SMASH_CULL_BACK);  // the state it already has
      if (st == SMASH_OK) continue;
      other_status = st;
      busy_message = smash_last_global_error();
      refused = true;
      return;
    }
  });
  int draws = 0;
  for (; draws < 2000 && !refused.load(); ++draws) {
    drawing = true;
    smash_status st = draw_sphere(ctx, m);
    drawing = false;
    if (st == SMASH_ERROR_BUSY) continue;  // the other thread's short call was in progress: nothing drawn
    ASSERT_EQ(st, SMASH_OK) << smash_last_global_error();
  }
  drawing_done = true;
  other.join();
  ASSERT_TRUE(refused.load()) << "never refused in " << draws << " draws";
  EXPECT_EQ(other_status, SMASH_ERROR_BUSY);
  EXPECT_TRUE(contains(busy_message, "smash_set_cull: the context is in use by another thread")) << busy_message;
  EXPECT_TRUE(contains(busy_message, "calls on one context must not overlap")) << busy_message;
  EXPECT_FALSE(contains(ctx.error(), "in use by another thread")) << ctx.error();  // the context's message is not the refusal's
  EXPECT_EQ(read_rgba8(ctx), reference);
}

TEST(CApi, ContextDestroyedWhileAnotherThreadCreatesAndDestroys) {
  // The registry under concurrent creation and destruction from many threads.
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([] {
      for (int i = 0; i < 50; ++i) {
        smash_context* c = nullptr;
        smash_texture* x = nullptr;
        ASSERT_EQ(smash_context_create(nullptr, &c), SMASH_OK);
        ASSERT_EQ(smash_texture_create(1, 1, 1, SMASH_TEXEL_U8, nullptr, &x), SMASH_OK);
        EXPECT_EQ(smash_set_framebuffer(c, 2, 2), SMASH_OK);
        EXPECT_EQ(smash_texture_destroy(x), SMASH_OK);
        EXPECT_EQ(smash_context_destroy(c), SMASH_OK);
        EXPECT_EQ(smash_set_framebuffer(c, 2, 2), SMASH_ERROR_INVALID_HANDLE);
      }
    });
  for (auto& t : threads) t.join();
}

}  // namespace

// ---- budgets, progress and cancelling (docs/limits.md) ------------------------------

TEST(CApi, BudgetsByNameAndTheirErrors) {
  Ctx ctx;
  EXPECT_STREQ(smash_budget_name(0), "memory_bytes");
  EXPECT_STREQ(smash_budget_name(1), "draw_instructions");
  EXPECT_EQ(smash_budget_name(2), nullptr);
  EXPECT_STREQ(smash_status_name(SMASH_ERROR_BUDGET), "SMASH_ERROR_BUDGET");
  EXPECT_STREQ(smash_status_name(SMASH_ERROR_CANCELLED), "SMASH_ERROR_CANCELLED");
  uint64_t v = 0;
  ASSERT_EQ(smash_get_budget(ctx, "memory_bytes", &v), SMASH_OK);
  EXPECT_EQ(v, uint64_t(4) << 30);
  EXPECT_EQ(smash_set_budget(ctx, "memory", 1), SMASH_ERROR_UNKNOWN_NAME);
  EXPECT_TRUE(contains(ctx.error(), "the budgets are memory_bytes, draw_instructions")) << ctx.error();
  EXPECT_EQ(smash_set_budget(ctx, "scene_pixels", 1), SMASH_ERROR_UNKNOWN_NAME);  // a scene's, not a context's
  EXPECT_EQ(smash_set_budget(ctx, "draw_instructions", 0), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_set_budget(ctx, nullptr, 1), SMASH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(smash_get_budget(ctx, "memory_bytes", nullptr), SMASH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(smash_get_budget(ctx, "memory_bytes", &v), SMASH_OK);
  EXPECT_EQ(v, uint64_t(4) << 30);  // unchanged by the failures

  // Issue 23's 16384 x 16384: refused at once by the default budget.
  ASSERT_EQ(smash_set_depth_test(ctx, SMASH_DEPTH_LESS), SMASH_OK);
  EXPECT_EQ(smash_set_framebuffer(ctx, 16384, 16384), SMASH_ERROR_BUDGET);
  EXPECT_TRUE(contains(ctx.error(), "smash_set_framebuffer: set_framebuffer: 16384x16384")) << ctx.error();
  EXPECT_TRUE(contains(ctx.error(), "1.0 GiB (1073741824 bytes) over the memory budget of 4.0 GiB")) << ctx.error();
  // Raised, it would be accepted; lowered, a small one is refused.
  ASSERT_EQ(smash_set_budget(ctx, "memory_bytes", 64 * 64 * 20 - 1), SMASH_OK);
  EXPECT_EQ(smash_set_framebuffer(ctx, 64, 64), SMASH_ERROR_BUDGET);
  EXPECT_TRUE(contains(ctx.error(), "1 bytes over the memory budget of 81919 bytes")) << ctx.error();
  ASSERT_EQ(smash_set_budget(ctx, "memory_bytes", 64 * 64 * 20), SMASH_OK);
  EXPECT_EQ(smash_set_framebuffer(ctx, 64, 64), SMASH_OK) << ctx.error();
}

TEST(CApi, DrawInstructionBudget) {
  Ctx ctx;
  ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
  setup_scene(ctx, 32);
  ASSERT_EQ(smash_set_budget(ctx, "draw_instructions", 1000), SMASH_OK);
  EXPECT_EQ(draw_sphere(ctx, sphere(16, 8)), SMASH_ERROR_BUDGET);
  EXPECT_TRUE(contains(ctx.error(), "budget of 1000 (draw_instructions")) << ctx.error();
  ASSERT_EQ(smash_set_budget(ctx, "draw_instructions", uint64_t(1) << 36), SMASH_OK);
  EXPECT_EQ(draw_sphere(ctx, sphere(16, 8)), SMASH_OK) << ctx.error();
}

// The callback runs on the drawing thread; a nonzero answer cancels with
// SMASH_ERROR_CANCELLED, and the context then draws the image it draws
// without a callback.
TEST(CApi, ProgressCallbackCancelsOnTheDrawingThread) {
  for (uint32_t threads : {1u, 4u}) {
    struct Seen {
      std::thread::id drawing = std::this_thread::get_id();
      bool other_thread = false;
      uint64_t calls = 0, last_done = 0, last_total = 0;
      int answer = 0;
    } seen;
    auto callback = [](void* user, uint64_t done, uint64_t total) -> int {
      Seen& s = *static_cast<Seen*>(user);
      s.other_thread = s.other_thread || std::this_thread::get_id() != s.drawing;
      ++s.calls;
      s.last_done = done;
      s.last_total = total;
      return s.answer;
    };
    Ctx ctx(threads);
    ASSERT_EQ(smash_load(ctx, kPhong.c_str(), nullptr), SMASH_OK);
    setup_scene(ctx, 64);
    ASSERT_EQ(smash_set_progress_callback(ctx, callback, &seen), SMASH_OK);
    ASSERT_EQ(draw_sphere(ctx, sphere(32, 16)), SMASH_OK) << ctx.error();
    EXPECT_FALSE(seen.other_thread);
    EXPECT_GE(seen.calls, 2u);
    EXPECT_EQ(seen.last_done, seen.last_total);
    seen.answer = 1;
    EXPECT_EQ(draw_sphere(ctx, sphere(32, 16)), SMASH_ERROR_CANCELLED);
    EXPECT_TRUE(contains(ctx.error(), "cancelled by the progress callback")) << ctx.error();
    ASSERT_EQ(smash_set_progress_callback(ctx, nullptr, nullptr), SMASH_OK);
    setup_scene(ctx, 64);
    ASSERT_EQ(draw_sphere(ctx, sphere(32, 16)), SMASH_OK) << ctx.error();
    EXPECT_EQ(read_rgba8(ctx), render_phong(64, 1)) << threads;
  }
}
