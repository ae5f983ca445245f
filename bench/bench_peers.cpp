// bench_peers [--runs N] [--sizes 512,1024] [--threads 1,2] [--scenes phong,julia,marble,phong1m]
//             [--softpipe-runs N] [--no-softpipe] [--images DIR]
//
// The peer benchmark of issue 8: the Figure 1 scenes rendered through our
// pipeline (smash::load_scene + the scene's draws), through Mesa's software
// rasterizers (EGL surfaceless, desktop GL 3.3 core, GLSL ports of the
// paper's shaders; GALLIUM_DRIVER=softpipe and llvmpipe, LP_NUM_THREADS =
// our thread count), and, for the full-screen Julia set, through a plain
// C++ per-pixel loop. The renderers run alternately within each run, and
// the table reports medians per frame over the runs with our time ratio to
// each peer, and the PSNR of each image against llvmpipe's (rows flipped to
// our top-left origin). A benchmark, not a test: it asserts nothing.
//
// The Mesa side takes everything but the shaders from the loaded scene: the
// same mesh, the same attribute values (smash::attribute_values, matrices
// row-major, uploaded with transpose), the same texels and samplers. The
// hidden attribute of the vertex shaders (inverse(modelview), which our
// compiler lifts to the host) is computed on the host for Mesa too.
#include "machine_info.h"
#include "formats/noise_permutation.h"
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "smash/context.h"
#include "smash/framebuffer.h"
#include "smash/geometry.h"
#include "smash/scene.h"

#if SH_HAVE_MESA
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#endif

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point a) { return std::chrono::duration<double, std::milli>(Clock::now() - a).count(); }

struct Options {
  int runs = 5;
  int softpipe_runs = -1;  // -1: same as runs
  bool softpipe = true;
  std::vector<uint32_t> sizes = {512, 1024};
  std::vector<uint32_t> threads = {1, 2};
  std::vector<std::string> scenes = {"phong", "julia", "marble"};
  std::string images;  // folder for the last run's images, or empty
  // Which rows to measure (--renderers), empty for all: a profile of one
  // renderer (perf record) then holds no other's samples.
  std::vector<std::string> renderers;
  bool wants(const std::string& key) const {
    return renderers.empty() || std::find(renderers.begin(), renderers.end(), key) != renderers.end();
  }
};

const std::vector<std::string> kRendererKeys = {"interpreter", "native",   "native-fast", "interp-fast",
                                                "softpipe",    "llvmpipe", "loop"};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// An RGBA8 image, rows top to bottom.
struct Image {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

// PSNR over the RGB channels of two 8-bit images (inf when identical).
double psnr(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) return std::nan("");
  double se = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4) {
    for (size_t c = 0; c < 3; ++c) {
      double d = double(a.rgba[i + c]) - double(b.rgba[i + c]);
      se += d * d;
      ++n;
    }
  }
  if (se == 0) return INFINITY;
  return 10.0 * std::log10(255.0 * 255.0 / (se / double(n)));
}

void save_image(const Image& im, const std::string& path) {
  smash::Framebuffer fb(im.width, im.height, false);
  for (uint32_t y = 0; y < im.height; ++y) {
    for (uint32_t x = 0; x < im.width; ++x) {
      float* p = fb.color_at(x, y);
      for (size_t c = 0; c < 4; ++c) p[c] = float(im.rgba[(size_t(y) * im.width + x) * 4 + c]) / 255.0f;
    }
  }
  fb.write_image(path);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

const smash::SceneAttribute* find_attribute(const smash::Scene& s, const std::string& name) {
  for (const auto& a : s.attributes) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

const smash::SceneTexture* find_texture(const smash::Scene& s, const std::string& name) {
  for (const auto& t : s.textures) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const std::vector<float>& mesh_array(const smash::Mesh& m, smash::MeshArray a) {
  switch (a) {
    case smash::MeshArray::Position: return m.positions;
    case smash::MeshArray::Normal: return m.normals;
    case smash::MeshArray::Tangent: return m.tangents;
    case smash::MeshArray::Bitangent: return m.bitangents;
    case smash::MeshArray::Uv: break;
  }
  return m.uvs;
}

// 16 row-major values of a matrix attribute (a 12-value affine one gains 0 0 0 1).
[[maybe_unused]] std::array<float, 16> matrix16(const std::vector<float>& v) {
  std::array<float, 16> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  for (size_t i = 0; i < v.size() && i < 16; ++i) m[i] = v[i];
  return m;
}

// ------------------------------------------------------------------ ours

struct Ours {
  smash::Scene scene;
  std::unique_ptr<smash::Context> ctx;
  std::vector<smash::Context::VertexArrays> arrays;

  Ours(const smash::Scene& s, uint32_t threads, smash::EngineKind engine = smash::EngineKind::Interpreter,
       smash::Precision precision = smash::Precision::Accurate)
      : scene(s) {
    smash::ContextOptions o;
    o.precision = precision;
    o.engine = engine;
    o.threads = threads;
    ctx = std::make_unique<smash::Context>(o);
    smash::render_scene(scene, *ctx);  // binds, sets state, and draws once (warm-up: MIP chains, pools)
    for (const auto& obj : scene.geometry) {
      smash::Context::VertexArrays va;
      for (smash::MeshArray a : scene.inputs) {
        va.params.push_back(mesh_array(obj.mesh, a));
        va.components.push_back(a == smash::MeshArray::Uv ? 2u : 3u);
      }
      arrays.push_back(std::move(va));
    }
  }
  double frame() {
    auto t0 = Clock::now();
    ctx->clear(scene.clear);
    for (size_t i = 0; i < scene.geometry.size(); ++i) {
      ctx->draw_elements(formats::PrimitiveMode::Triangles, arrays[i], scene.geometry[i].mesh.indices);
    }
    return ms_since(t0);
  }
  Image image() const {
    const smash::Framebuffer& fb = ctx->framebuffer();
    return {fb.width(), fb.height(), fb.rgba8()};
  }
};

// ------------------------------------------------------------------ the plain C++ loop (Julia)

// The Julia set of section 5.4 per pixel, scalar float, one row band per
// thread: uv interpolated across the full-screen quad as the rasterizer
// does at pixel centres, the loop of the shader, and a linear clamped 1D
// lookup of the gradient (texel centres at (i + 0.5) / n).
struct JuliaLoop {
  uint32_t width = 0, height = 0;
  float u_left = -1.5f, u_right = 1.5f, v_top = 1.5f, v_bottom = -1.5f;
  float cx = -0.8f, cy = 0.156f, max_iter = 256, scale = 1.0f / 64;
  std::vector<std::array<float, 3>> ramp;
  Image out;

  explicit JuliaLoop(const smash::Scene& s) : width(s.width), height(s.height) {
    const smash::Mesh& m = s.geometry.at(0).mesh;
    for (uint32_t i = 0; i < m.vertex_count(); ++i) {
      float x = m.positions[3 * i], y = m.positions[3 * i + 1];
      (x < 0 ? u_left : u_right) = m.uvs[2 * i];
      (y > 0 ? v_top : v_bottom) = m.uvs[2 * i + 1];
    }
    if (const auto* a = find_attribute(s, "julia_c")) {
      std::vector<float> v = smash::attribute_values(*a, width, height);
      cx = v.at(0);
      cy = v.at(1);
    }
    if (const auto* a = find_attribute(s, "julia_max_iter")) max_iter = smash::attribute_values(*a, width, height).at(0);
    if (const auto* a = find_attribute(s, "julia_scale")) scale = smash::attribute_values(*a, width, height).at(0);
    const smash::SceneTexture* t = find_texture(s, "julia_map");
    for (uint32_t i = 0; t && i < t->texture.width(); ++i) {
      std::array<float, 4> c = t->texture.texel(i, 0, 0);
      ramp.push_back({c[0], c[1], c[2]});
    }
    if (ramp.empty()) ramp.push_back({1, 1, 1});
    out.width = width;
    out.height = height;
    out.rgba.assign(size_t(width) * height * 4, 255);
  }

  void rows(uint32_t y0, uint32_t y1) {
    const float n = float(ramp.size());
    const int last = int(ramp.size()) - 1;
    for (uint32_t y = y0; y < y1; ++y) {
      float fy = (float(y) + 0.5f) / float(height);
      float v0 = v_top + (v_bottom - v_top) * fy;
      uint8_t* row = &out.rgba[size_t(y) * width * 4];
      for (uint32_t x = 0; x < width; ++x) {
        float u = u_left + (u_right - u_left) * (float(x) + 0.5f) / float(width);
        float v = v0;
        float i = 0;
        while (u * u + v * v < 4.0f && i < max_iter) {
          float re = u * u - v * v + cx;
          v = 2 * u * v + cy;
          u = re;
          i += 1;
        }
        float s = scale * i * n - 0.5f;
        float fl = std::floor(s);
        float a = s - fl;
        int i0 = std::clamp(int(fl), 0, last), i1 = std::clamp(int(fl) + 1, 0, last);
        for (size_t c = 0; c < 3; ++c) {
          float value = ramp[size_t(i0)][c] + a * (ramp[size_t(i1)][c] - ramp[size_t(i0)][c]);
          row[4 * x + c] = uint8_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f));
        }
      }
    }
  }

  double frame(uint32_t threads) {
    auto t0 = Clock::now();
    if (threads <= 1) {
      rows(0, height);
    } else {
      std::vector<std::thread> pool;
      for (uint32_t k = 0; k < threads; ++k) {
        uint32_t y0 = height * k / threads, y1 = height * (k + 1) / threads;
        pool.emplace_back([this, y0, y1] { rows(y0, y1); });
      }
      for (auto& th : pool) th.join();
    }
    return ms_since(t0);
  }
};

// ------------------------------------------------------------------ GLSL ports

const char* kPhongVs = R"(#version 330 core
in vec2 a_uv;
in vec3 a_normal;
in vec3 a_position;
uniform mat4 modelview;
uniform mat4 perspective;
uniform mat3 normal_matrix;  // inverse(modelview), upper 3x3, from the host
uniform vec3 light_position;
uniform vec3 light_color;
out vec3 hv;
out vec2 uo;
out vec3 nv;
out vec3 ec;
void main() {
  vec3 pv = (modelview * vec4(a_position, 1.0)).xyz;
  gl_Position = perspective * vec4(pv, 1.0);
  nv = normalize(a_normal * normal_matrix);  // row vector times inverse(modelview)
  vec3 lvv = light_position - pv;
  float rsq = 1.0 / dot(lvv, lvv);
  lvv *= sqrt(rsq);
  float ct = max(0.0, dot(nv, lvv));
  ec = light_color * rsq * ct;
  vec3 vvv = -normalize(pv);
  hv = normalize(lvv + vvv);
  uo = a_uv;
}
)";

const char* kPhongFs = R"(#version 330 core
in vec3 hv;
in vec2 uo;
in vec3 nv;
in vec3 ec;
uniform sampler2D phong_kd;
uniform sampler2D phong_ks;
uniform float phong_exp;
out vec4 color;
void main() {
  vec3 fc = texture(phong_kd, uo).rgb + texture(phong_ks, uo).rgb * pow(dot(normalize(hv), normalize(nv)), phong_exp);
  fc *= ec;
  color = vec4(fc, 1.0);
}
)";

const char* kJuliaVs = R"(#version 330 core
in vec2 a_uv;
in vec3 a_position;
uniform mat4 modelview;
uniform mat4 perspective;
out vec2 uo;
void main() {
  uo = a_uv;
  gl_Position = (perspective * modelview) * vec4(a_position, 1.0);
}
)";

const char* kJuliaFs = R"(#version 330 core
in vec2 uo;
uniform float julia_max_iter;
uniform vec2 julia_c;
uniform float julia_scale;
uniform sampler1D julia_map;
out vec4 color;
void main() {
  vec2 u = uo;
  float i = 0.0;
  while (dot(u, u) < 4.0 && i < julia_max_iter) {
    float re = u.x * u.x - u.y * u.y + julia_c.x;
    u.y = 2.0 * u.x * u.y + julia_c.y;
    u.x = re;
    i += 1.0;
  }
  color = vec4(texture(julia_map, julia_scale * i).rgb, 1.0);
}
)";

const char* kMarbleVs = R"(#version 330 core
in vec3 a_normal;
in vec3 a_position;
uniform mat4 modelview;
uniform mat4 perspective;
uniform mat3 normal_matrix;
uniform vec3 light_position;
uniform vec3 light_color;
uniform mat4 quadric_coefficients;
out vec4 ax;
out vec4 x;
out vec3 hv;
out vec3 nv;
out vec3 ec;
void main() {
  vec3 pv = (modelview * vec4(a_position, 1.0)).xyz;
  gl_Position = perspective * vec4(pv, 1.0);
  nv = normalize(a_normal * normal_matrix);
  vec3 lvv = light_position - pv;
  float rsq = 1.0 / dot(lvv, lvv);
  lvv *= sqrt(rsq);
  float ct = max(0.0, dot(nv, lvv));
  ec = light_color * rsq * ct;
  vec3 vvv = -normalize(pv);
  hv = normalize(lvv + vvv);
  x = vec4(a_position, 1.0);
  ax = quadric_coefficients * x;
}
)";

// Ken Perlin's improved noise (the machine's NOISE, formats/src/math/noise.cpp),
// the permutation table in a uniform array.
const char* kMarbleFs = R"(#version 330 core
in vec4 ax;
in vec4 x;
in vec3 hv;
in vec3 nv;
in vec3 ec;
uniform int perm[256];
uniform vec4 pnm_alpha0;
uniform vec4 pnm_alpha1;
uniform sampler1D pnm_cd;
uniform sampler1D pnm_cs;
uniform float phong_exp;
out vec4 color;
int P(int i) { return perm[i & 255]; }
float fade(float t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
float lerp(float t, float a, float b) { return a + t * (b - a); }
float grad(int hash, float x, float y, float z) {
  int h = hash & 15;
  float u = h < 8 ? x : y;
  float v = h < 4 ? y : ((h == 12 || h == 14) ? x : z);
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}
float pnoise(vec3 p) {
  vec3 f = floor(p);
  ivec3 c = ivec3(f) & 255;
  p -= f;
  float u = fade(p.x), v = fade(p.y), w = fade(p.z);
  int A = P(c.x) + c.y, AA = P(A) + c.z, AB = P(A + 1) + c.z;
  int B = P(c.x + 1) + c.y, BA = P(B) + c.z, BB = P(B + 1) + c.z;
  float x = p.x, y = p.y, z = p.z;
  return lerp(w,
              lerp(v, lerp(u, grad(P(AA), x, y, z), grad(P(BA), x - 1.0, y, z)),
                   lerp(u, grad(P(AB), x, y - 1.0, z), grad(P(BB), x - 1.0, y - 1.0, z))),
              lerp(v, lerp(u, grad(P(AA + 1), x, y, z - 1.0), grad(P(BA + 1), x - 1.0, y, z - 1.0)),
                   lerp(u, grad(P(AB + 1), x, y - 1.0, z - 1.0), grad(P(BB + 1), x - 1.0, y - 1.0, z - 1.0))));
}
// NOISE: component c is noise(2^c p).
vec4 noise4(vec3 p) { return vec4(pnoise(p), pnoise(2.0 * p), pnoise(4.0 * p), pnoise(8.0 * p)); }
void main() {
  // 8 octaves: t_{0:3}(x) + t_{4:7}(16 x)
  float u = dot(x, ax) + dot(pnm_alpha0, abs(noise4(x.xyz))) + dot(pnm_alpha1, abs(noise4((16.0 * x).xyz)));
  vec3 fc = texture(pnm_cd, u).rgb + texture(pnm_cs, u).rgb * pow(dot(normalize(hv), normalize(nv)), phong_exp);
  fc *= ec;
  color = vec4(fc, 1.0);
}
)";

// The machine's permutation (formats/noise_permutation.h), as GLSL ints.
const std::array<int, 256> kPermutation = [] {
  std::array<int, 256> p{};
  for (int i = 0; i < 256; ++i) p[size_t(i)] = formats::kNoisePermutation[i];
  return p;
}();

// ------------------------------------------------------------------ Mesa

#if SH_HAVE_MESA

// The threads of this process (entries of /proc/self/task), to check that
// LP_NUM_THREADS took effect.
int thread_count() {
  int n = 0;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      if (std::strncmp(line, "Threads:", 8) == 0) n = std::atoi(line + 8);
    }
    std::fclose(f);
  }
  return n;
}

// One Mesa context on the surfaceless platform, with GALLIUM_DRIVER and
// LP_NUM_THREADS set before the display is initialized (the driver reads
// them when it creates its screen), so every open chooses afresh.
class Mesa {
 public:
  bool open(const std::string& driver, uint32_t threads, std::string& error) {
    const int threads_before = thread_count();
    setenv("EGL_PLATFORM", "surfaceless", 1);
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
    setenv("GALLIUM_DRIVER", driver.c_str(), 1);
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    display_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) return fail(error, "eglGetPlatformDisplay(surfaceless) failed");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) return fail(error, "eglInitialize failed");
    if (!eglBindAPI(EGL_OPENGL_API)) return fail(error, "eglBindAPI(OpenGL) failed");
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (context_ == EGL_NO_CONTEXT) return fail(error, "eglCreateContext(GL 3.3 core, no config) failed");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      return fail(error, "eglMakeCurrent(surfaceless) failed");
    const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    new_threads_ = thread_count() - threads_before;
    renderer_ = r ? r : "?";
    return true;
  }
  void close() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
    eglReleaseThread();
    display_ = EGL_NO_DISPLAY;
    context_ = EGL_NO_CONTEXT;
  }
  ~Mesa() { close(); }
  const std::string& renderer() const { return renderer_; }
  int new_threads() const { return new_threads_; }

 private:
  bool fail(std::string& error, const std::string& what) {
    error = what + " (EGL error 0x" + hex(eglGetError()) + ")";
    close();
    return false;
  }
  static std::string hex(EGLint v) {
    char b[16];
    std::snprintf(b, sizeof b, "%x", unsigned(v));
    return b;
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string renderer_;
  int new_threads_ = 0;
};

GLuint compile(GLenum type, const char* src, std::string& error) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    error = std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log;
  }
  return s;
}

GLint gl_wrap(smash::Wrap w) {
  switch (w) {
    case smash::Wrap::Clamp: return GL_CLAMP_TO_EDGE;
    case smash::Wrap::Mirror: return GL_MIRRORED_REPEAT;
    case smash::Wrap::Repeat: break;
  }
  return GL_REPEAT;
}

GLint gl_min_filter(const smash::Sampler& s) {
  bool lin = s.min == smash::Filter::Linear;
  switch (s.mip) {
    case smash::MipFilter::None: return lin ? GL_LINEAR : GL_NEAREST;
    case smash::MipFilter::Nearest: return lin ? GL_LINEAR_MIPMAP_NEAREST : GL_NEAREST_MIPMAP_NEAREST;
    case smash::MipFilter::Linear: break;
  }
  return lin ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_LINEAR;
}

// The scene on the current GL context: a framebuffer object of the scene's
// size, the scene's buffers, uniforms and textures, and the GLSL program.
struct GlScene {
  const smash::Scene& scene;
  GLuint fbo = 0, color_rb = 0, depth_rb = 0, program = 0, vao = 0;
  GLsizei index_count = 0;

  GlScene(const smash::Scene& s, const char* vs, const char* fs, std::string& error) : scene(s) {
    const GLsizei w = GLsizei(s.width), h = GLsizei(s.height);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      error = "framebuffer incomplete";
      return;
    }
    glViewport(0, 0, w, h);

    GLuint v = compile(GL_VERTEX_SHADER, vs, error);
    GLuint f = compile(GL_FRAGMENT_SHADER, fs, error);
    if (!error.empty()) return;
    program = glCreateProgram();
    glAttachShader(program, v);
    glAttachShader(program, f);
    glBindAttribLocation(program, 0, "a_position");
    glBindAttribLocation(program, 1, "a_normal");
    glBindAttribLocation(program, 2, "a_uv");
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      glGetProgramInfoLog(program, sizeof log, nullptr, log);
      error = std::string("link: ") + log;
      return;
    }
    glUseProgram(program);

    // Geometry: the scene's first object (every Figure 1 scene has one).
    const smash::Mesh& m = s.geometry.at(0).mesh;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    const std::pair<const std::vector<float>*, GLint> arrays[] = {{&m.positions, 3}, {&m.normals, 3}, {&m.uvs, 2}};
    for (GLuint loc = 0; loc < 3; ++loc) {
      const auto& [data, comps] = arrays[loc];
      if (data->empty()) continue;
      GLuint vbo = 0;
      glGenBuffers(1, &vbo);
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data->size() * sizeof(float)), data->data(), GL_STATIC_DRAW);
      glVertexAttribPointer(loc, comps, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(loc);
    }
    GLuint ebo = 0;
    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(uint32_t)), m.indices.data(),
                 GL_STATIC_DRAW);
    index_count = GLsizei(m.indices.size());

    // Uniforms: every scene attribute by name, plus the host-computed
    // inverse(modelview) and the noise permutation.
    for (const auto& a : s.attributes) {
      GLint loc = glGetUniformLocation(program, a.name.c_str());
      if (loc < 0) continue;
      std::vector<float> val = smash::attribute_values(a, s.width, s.height);
      if (val.size() == 16 || val.size() == 12) {
        std::array<float, 16> mat = matrix16(val);
        glUniformMatrix4fv(loc, 1, GL_TRUE, mat.data());
        if (a.name == "modelview") {
          glm::mat3 m3;  // column-major: m3[c][r]
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) m3[c][r] = mat[size_t(r * 4 + c)];
          }
          glm::mat3 inv = glm::inverse(m3);
          GLint nl = glGetUniformLocation(program, "normal_matrix");
          if (nl >= 0) glUniformMatrix3fv(nl, 1, GL_FALSE, &inv[0][0]);
        }
      } else if (val.size() == 1) {
        glUniform1f(loc, val[0]);
      } else if (val.size() == 2) {
        glUniform2fv(loc, 1, val.data());
      } else if (val.size() == 3) {
        glUniform3fv(loc, 1, val.data());
      } else if (val.size() == 4) {
        glUniform4fv(loc, 1, val.data());
      }
    }
    if (GLint pl = glGetUniformLocation(program, "perm"); pl >= 0) glUniform1iv(pl, 256, kPermutation.data());

    // Textures: the scene's texels and samplers (row 0 first: texture
    // coordinate (0, 0) is the first texel in both).
    GLint unit = 0;
    for (const auto& t : s.textures) {
      GLint loc = glGetUniformLocation(program, t.name.c_str());
      if (loc < 0) continue;
      const smash::Texture& tex = t.texture;
      const uint32_t tw = tex.width(), th = tex.height();
      std::vector<float> texels(size_t(tw) * th * 4);
      for (uint32_t y = 0; y < th; ++y) {
        for (uint32_t x = 0; x < tw; ++x) {
          std::array<float, 4> c = tex.texel(x, y, 0);
          if (tex.channels() < 4) c[3] = 1;
          std::copy(c.begin(), c.end(), texels.begin() + std::ptrdiff_t((size_t(y) * tw + x) * 4));
        }
      }
      const bool is1d = tex.target() == formats::TextureTarget::Tex1D;
      const GLenum target = is1d ? GL_TEXTURE_1D : GL_TEXTURE_2D;
      const GLint internal = tex.format() == smash::TexelFormat::U8 ? GL_RGBA8 : GL_RGBA32F;
      GLuint id = 0;
      glActiveTexture(GLenum(GL_TEXTURE0 + unit));
      glGenTextures(1, &id);
      glBindTexture(target, id);
      if (is1d)
        glTexImage1D(target, 0, internal, GLsizei(tw), 0, GL_RGBA, GL_FLOAT, texels.data());
      else
        glTexImage2D(target, 0, internal, GLsizei(tw), GLsizei(th), 0, GL_RGBA, GL_FLOAT, texels.data());
      if (t.sampler.mip != smash::MipFilter::None) glGenerateMipmap(target);
      glTexParameteri(target, GL_TEXTURE_MIN_FILTER, gl_min_filter(t.sampler));
      glTexParameteri(target, GL_TEXTURE_MAG_FILTER, t.sampler.mag == smash::Filter::Linear ? GL_LINEAR : GL_NEAREST);
      glTexParameteri(target, GL_TEXTURE_WRAP_S, gl_wrap(t.sampler.wrap[0]));
      glTexParameteri(target, GL_TEXTURE_WRAP_T, gl_wrap(t.sampler.wrap[1]));
      glUniform1i(loc, unit);
      ++unit;
    }

    // Render state.
    if (s.depth_test == smash::DepthTest::Off) {
      glDisable(GL_DEPTH_TEST);
    } else {
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(s.depth_test == smash::DepthTest::Less        ? GL_LESS
                  : s.depth_test == smash::DepthTest::LessEqual ? GL_LEQUAL
                                                                 : GL_ALWAYS);
    }
    if (s.cull == smash::CullMode::None) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glFrontFace(GL_CCW);
      glCullFace(s.cull == smash::CullMode::Back ? GL_BACK : GL_FRONT);
    }
    glClearColor(s.clear[0], s.clear[1], s.clear[2], s.clear[3]);
    glClearDepth(1.0);
    if (GLenum e = glGetError(); e != GL_NO_ERROR) error = "GL error " + std::to_string(e) + " in setup";
  }

  void draw() {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
    glFinish();
  }

  // A warm-up frame (shader variants compiled, textures validated): full
  // size, or scissored to a corner for the slow interpreter.
  void warm_up(bool small) {
    if (small) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(0, 0, 8, 8);
    }
    draw();
    glDisable(GL_SCISSOR_TEST);
  }

  double frame() {
    auto t0 = Clock::now();
    draw();
    return ms_since(t0);
  }

  Image image() const {
    Image im{scene.width, scene.height, std::vector<uint8_t>(size_t(scene.width) * scene.height * 4)};
    std::vector<uint8_t> bottom_up(im.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, GLsizei(scene.width), GLsizei(scene.height), GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    const size_t row = size_t(scene.width) * 4;
    for (uint32_t y = 0; y < scene.height; ++y) {
      std::memcpy(&im.rgba[size_t(y) * row], &bottom_up[size_t(scene.height - 1 - y) * row], row);
    }
    return im;
  }
};

// One timed Mesa frame: open a context with `driver`, set the scene up, warm
// up, time one frame, read the image back when asked, close.
struct MesaResult {
  bool ok = false;
  double ms = 0;
  std::string renderer, error;
  int new_threads = 0;  // threads the context started
  std::optional<Image> image;
};

MesaResult mesa_frame(const std::string& driver, uint32_t threads, const smash::Scene& s, const char* vs,
                      const char* fs, bool want_image) {
  MesaResult r;
  Mesa mesa;
  if (!mesa.open(driver, threads, r.error)) return r;
  r.renderer = mesa.renderer();
  r.new_threads = mesa.new_threads();
  std::string lower = r.renderer;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (lower.find(driver) == std::string::npos) {
    r.error = "asked for " + driver + ", got GL_RENDERER \"" + r.renderer + "\"";
    return r;
  }
  {
    GlScene gl(s, vs, fs, r.error);
    if (!r.error.empty()) return r;
    gl.warm_up(driver == "softpipe");
    r.ms = gl.frame();
    if (want_image) r.image = gl.image();
  }
  r.ok = true;
  return r;
}

#endif  // SH_HAVE_MESA

// ------------------------------------------------------------------ the table

struct PeerScene {
  std::string name, file;
  const char* vs;
  const char* fs;
  bool full_screen;  // has a plain C++ loop
  // When set, the scene's first object is replaced by a sphere of this many
  // slices and slices / 2 stacks (smash::make_sphere), built here.
  uint32_t sphere_slices = 0;
};

struct Row {
  std::string scene;
  uint32_t size = 0, threads = 0;
  std::string renderer;
  double ms = 0;
  double ours_ms = 0;
  double psnr = std::nan("");  // against llvmpipe
  // The fastest frame of each: on a shared machine noise only adds time, so
  // the minima's ratio is the steadier one when the medians move between runs.
  double min_ms = 0, ours_min_ms = 0;
};

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_peers: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto numbers = [&](const std::string& v) {
      std::vector<uint32_t> out;
      for (const std::string& s : split(v)) out.push_back(uint32_t(std::stoul(s)));
      return out;
    };
    if (a == "--runs") {
      o.runs = std::max(1, std::stoi(value()));
    } else if (a == "--softpipe-runs") {
      o.softpipe_runs = std::max(1, std::stoi(value()));
    } else if (a == "--no-softpipe") {
      o.softpipe = false;
    } else if (a == "--sizes") {
      o.sizes = numbers(value());
    } else if (a == "--threads") {
      o.threads = numbers(value());
    } else if (a == "--scenes") {
      o.scenes = split(value());
    } else if (a == "--images") {
      o.images = value();
    } else if (a == "--renderers") {
      o.renderers = split(value());
      for (const std::string& r : o.renderers) {
        if (std::find(kRendererKeys.begin(), kRendererKeys.end(), r) == kRendererKeys.end()) {
          std::fprintf(stderr, "bench_peers: unknown renderer %s in --renderers (known: interpreter, native, "
                       "native-fast, interp-fast, softpipe, llvmpipe, loop)\n", r.c_str());
          return false;
        }
      }
    } else if (a == "-h" || a == "--help") {
      std::printf(
          "bench_peers [--runs N] [--sizes 512,1024] [--threads 1,2] [--scenes phong,julia,marble,phong1m]\n"
          "            [--softpipe-runs N] [--no-softpipe] [--images DIR]\n"
          "            [--renderers interpreter,native,native-fast,interp-fast,softpipe,llvmpipe,loop]\n"
          "Medians per frame of our pipeline, Mesa softpipe and llvmpipe (EGL surfaceless, GL 3.3 core)\n"
          "and a plain C++ loop (Julia), our time ratio to each, and PSNR against llvmpipe.\n");
      std::exit(0);
    } else {
      std::fprintf(stderr, "bench_peers: unknown argument %s (see --help)\n", a.c_str());
      return false;
    }
  }
  if (o.softpipe_runs < 0) o.softpipe_runs = o.runs;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse_args(argc, argv, opt)) return 2;
  const std::string src = SH_SOURCE_DIR;
  const std::vector<PeerScene> all = {
      {"phong", src + "/examples/scenes/figure1/phong.json", kPhongVs, kPhongFs, false},
      {"julia", src + "/examples/scenes/figure1/julia.json", kJuliaVs, kJuliaFs, true},
      {"marble", src + "/examples/scenes/figure1/marble_8.json", kMarbleVs, kMarbleFs, false},
      // Issue 18's 1M-triangle target: the Phong panel's shaders, textures
      // and view over a sphere of 1024 x 512 (1,046,528 triangles); run it
      // at --sizes 1024.
      {"phong1m", src + "/examples/scenes/figure1/phong.json", kPhongVs, kPhongFs, false, 1024},
  };
#if !SH_HAVE_MESA
  std::printf("bench_peers: built without Mesa (EGL/OpenGL not found at configure time): Mesa rows skipped\n");
#endif
  auto machine = [] {
    std::printf("machine: %u cores (%s), load average %s\n", std::thread::hardware_concurrency(),
                bench::cpu_model().c_str(), bench::load_average().c_str());
  };
  machine();
  std::vector<Row> rows;
  std::map<std::string, std::string> renderer_names;
  for (const PeerScene& ps : all) {
    if (std::find(opt.scenes.begin(), opt.scenes.end(), ps.name) == opt.scenes.end()) continue;
    smash::Scene base;
    try {
      base = smash::load_scene(ps.file);
      if (ps.sphere_slices) base.geometry.at(0).mesh = smash::make_sphere(ps.sphere_slices, ps.sphere_slices / 2);
    } catch (const std::exception& e) {
      std::printf("skipping %s: %s\n  (the scene's artifact is built by ./run.sh)\n", ps.name.c_str(), e.what());
      continue;
    }
    for (uint32_t size : opt.sizes) {
      smash::Scene s = base;
      s.width = s.height = size;
      for (uint32_t threads : opt.threads) {
        std::fprintf(stderr, "%s %ux%u, %u thread(s): ", ps.name.c_str(), size, size, threads);
        // Our variants: the interpreter and the native engine (when the
        // artifact's native code is in the cache), each in accurate and fast.
        struct Variant {
          std::string name;
          std::unique_ptr<Ours> ours;
          std::vector<double> t;
        };
        std::vector<Variant> variants;
        if (opt.wants("interpreter")) variants.push_back({"ours interpreter", std::make_unique<Ours>(s, threads), {}});
        try {
          if (opt.wants("native"))
            variants.push_back({"ours native", std::make_unique<Ours>(s, threads, smash::EngineKind::Native), {}});
          if (opt.wants("native-fast"))
            variants.push_back({"ours native fast",
                                std::make_unique<Ours>(s, threads, smash::EngineKind::Native, smash::Precision::Fast),
                                {}});
        } catch (const smash::EngineUnavailable& e) {
          std::printf("no native rows for %s: %s\n", ps.name.c_str(), e.what());
        }
        if (opt.wants("interp-fast"))
          variants.push_back({"ours interp fast",
                              std::make_unique<Ours>(s, threads, smash::EngineKind::Interpreter, smash::Precision::Fast),
                              {}});
        std::optional<JuliaLoop> loop;
        if (ps.full_screen && opt.wants("loop")) loop.emplace(s);
        std::vector<double> t_soft, t_llvm, t_loop;
        std::optional<Image> img_soft, img_llvm;
        [[maybe_unused]] bool do_soft = opt.softpipe && opt.wants("softpipe") && threads == opt.threads.front();
        [[maybe_unused]] const bool do_llvm = opt.wants("llvmpipe");
        std::string soft_error, llvm_error;
        for (int run = 0; run < opt.runs; ++run) {
          [[maybe_unused]] const bool last = run + 1 == opt.runs;
          for (Variant& v : variants) v.t.push_back(v.ours->frame());
#if SH_HAVE_MESA
          if (do_soft && soft_error.empty() && run < opt.softpipe_runs) {
            MesaResult r = mesa_frame("softpipe", 1, s, ps.vs, ps.fs, run + 1 == std::min(opt.runs, opt.softpipe_runs));
            if (r.ok) {
              t_soft.push_back(r.ms);
              renderer_names["softpipe"] = r.renderer;
              if (r.image) img_soft = std::move(r.image);
            } else {
              soft_error = r.error;
            }
          }
          if (do_llvm && llvm_error.empty()) {
            MesaResult r = mesa_frame("llvmpipe", threads, s, ps.vs, ps.fs, last);
            if (r.ok) {
              t_llvm.push_back(r.ms);
              renderer_names["llvmpipe"] = r.renderer;
              renderer_names["llvmpipe, LP_NUM_THREADS=" + std::to_string(threads)] =
                  "context started " + std::to_string(r.new_threads) + " thread(s)";
              if (r.image) img_llvm = std::move(r.image);
            } else {
              llvm_error = r.error;
            }
          }
#endif
          if (loop) t_loop.push_back(loop->frame(threads));
          std::fprintf(stderr, ".");
        }
        std::fprintf(stderr, "\n");
        if (!soft_error.empty()) std::printf("softpipe unavailable for %s: %s\n", ps.name.c_str(), soft_error.c_str());
        if (!llvm_error.empty()) std::printf("llvmpipe unavailable for %s: %s\n", ps.name.c_str(), llvm_error.c_str());
        // The ratio column compares our default path: native code where it
        // exists (accurate), else the interpreter.
        const Variant* main_variant = variants.empty() ? nullptr : &variants.front();
        for (const Variant& v : variants) {
          if (v.name == "ours native") main_variant = &v;
        }
        const double ours_ms = main_variant ? median(main_variant->t) : std::nan("");
        const double ours_min_ms =
            main_variant ? *std::min_element(main_variant->t.begin(), main_variant->t.end()) : std::nan("");
        std::optional<Image> img_ours;
        if (main_variant) img_ours = main_variant->ours->image();
        auto add = [&](const std::string& name, const std::vector<double>& t, const std::optional<Image>& im) {
          if (t.empty()) return;
          Row r{ps.name, size, threads, name, median(t), ours_ms, std::nan(""),
                *std::min_element(t.begin(), t.end()), ours_min_ms};
          if (im && img_llvm && name != "llvmpipe") r.psnr = psnr(*im, *img_llvm);
          rows.push_back(r);
        };
        for (const Variant& v : variants) add(v.name, v.t, v.ours->image());
        add("softpipe", t_soft, img_soft);
        add("llvmpipe", t_llvm, img_llvm);
        if (loop) add("C++ loop", t_loop, loop->out);
        if (!opt.images.empty()) {
          std::string stem = opt.images + "/" + ps.name + "_" + std::to_string(size) + "_t" + std::to_string(threads);
          if (img_ours) save_image(*img_ours, stem + "_ours.png");
          if (img_soft) save_image(*img_soft, stem + "_softpipe.png");
          if (img_llvm) save_image(*img_llvm, stem + "_llvmpipe.png");
          if (loop) save_image(loop->out, stem + "_loop.png");
        }
      }
    }
  }

  machine();
  for (const auto& [k, v] : renderer_names) {
    if (k.find(',') == std::string::npos)
      std::printf("%s: GL_RENDERER \"%s\"\n", k.c_str(), v.c_str());
    else
      std::printf("%s: %s\n", k.c_str(), v.c_str());
  }
  std::printf("medians per frame over %d runs (softpipe: %d); ours/it = our time (native code, accurate, where "
              "the artifact has it; else the interpreter) over its time; min ratio = the same of the fastest frames\n",
              opt.runs, std::min(opt.runs, opt.softpipe_runs));
  std::printf("%-7s %-9s %-7s %-16s %11s %9s %14s %9s %9s\n", "scene", "size", "threads", "renderer", "median ms",
              "ours/it", "PSNR vs llvm", "min ms", "min ratio");
  for (const Row& r : rows) {
    std::string sz = std::to_string(r.size) + "x" + std::to_string(r.size);
    char ps[32];
    if (std::isnan(r.psnr))
      std::snprintf(ps, sizeof ps, "-");
    else if (std::isinf(r.psnr))
      std::snprintf(ps, sizeof ps, "identical");
    else
      std::snprintf(ps, sizeof ps, "%.1f dB", r.psnr);
    std::printf("%-7s %-9s %-7u %-16s %11.2f %8.2fx %14s %9.2f %8.2fx\n", r.scene.c_str(), sz.c_str(), r.threads,
                r.renderer.c_str(), r.ms, r.ours_ms / r.ms, ps, r.min_ms, r.ours_min_ms / r.min_ms);
  }
  return 0;
}
