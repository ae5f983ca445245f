// End-to-end renders through the pipeline and the sm* API: the hand-assembled
// Phong pair of examples/asm/phong.sasm draws a lit, textured sphere.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <set>
#include <thread>
#include <tuple>

#include "formats/smb.h"
#include "formats/text.h"
#include "phong_scene.h"

namespace {

std::string read_text(const std::string& path) {
  std::vector<uint8_t> b = formats::read_file_bytes(path, 1 << 20);
  return {b.begin(), b.end()};
}

formats::Module phong_module() {
  return formats::read_smb(
      formats::write_smb(formats::assemble(read_text(std::string(SH_SOURCE_DIR) + "/examples/asm/phong.sasm"))));
}

std::vector<uint8_t> render(smash::ContextOptions o, uint32_t size = 128) {
  smash::Context ctx(o);
  ctx.bind_program(phong_module(), "phong.smb");
  phong_scene::render(ctx, size, 48, 24);
  return ctx.framebuffer().rgba8();
}

bool is_background(const uint8_t* p) { return p[0] == 26 && p[1] == 26 && p[2] == 38; }  // 0.1 0.1 0.15

}  // namespace

TEST(Render, PhongSphereCoversItsSilhouette) {
  const uint32_t size = 128;
  std::vector<uint8_t> img = render({}, size);
  // The silhouette of a unit sphere at distance 3 under a 45 degree field of
  // view is a circle of radius tan(asin(1/3)) / tan(22.5 deg) half-widths.
  double r = std::tan(std::asin(1.0 / 3.0)) / std::tan(std::numbers::pi / 8) * size / 2;
  uint64_t covered = 0, outside_circle = 0;
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      bool bg = is_background(&img[(size_t(y) * size + x) * 4]);
      double dx = x + 0.5 - size / 2.0, dy = y + 0.5 - size / 2.0;
      covered += !bg;
      if (!bg && std::hypot(dx, dy) > r + 1) ++outside_circle;
    }
  double area = std::numbers::pi * r * r;
  // A 48-gon silhouette loses about (1 - sin(2pi/48)/(2pi/48)) ~ 0.3% of the area.
  EXPECT_NEAR(double(covered), area, 0.02 * area);
  EXPECT_EQ(outside_circle, 0u);
}

TEST(Render, PhongSphereIsLitAndTextured) {
  const uint32_t size = 128;
  std::vector<uint8_t> img = render({}, size);
  auto at = [&](uint32_t x, uint32_t y) { return &img[(size_t(y) * size + x) * 4]; };
  // The light is up and to the right: the upper-right of the disc is brighter
  // than the lower-left.
  auto lum = [&](uint32_t x, uint32_t y) { return at(x, y)[0] + at(x, y)[1] + at(x, y)[2]; };
  EXPECT_GT(lum(84, 44), lum(44, 84) + 60);
  // The checkerboard shows: along a row through the centre the red/green
  // ratio switches between the two texture colors several times.
  int switches = 0;
  bool last_red = false;
  for (uint32_t x = 14; x < 114; ++x) {
    const uint8_t* p = at(x, 64);
    bool red = p[0] > 2 * p[1];
    if (x > 14 && red != last_red) ++switches;
    last_red = red;
  }
  EXPECT_GE(switches, 4);
}

// With several threads the triangles are binned into 64x64 tiles and the
// threads take tiles; 200 pixels is 3 whole tiles and a part one on a side.
TEST(Render, ImageIsBitIdenticalForEveryThreadCount) {
  for (uint32_t size : {128u, 200u}) {
    smash::ContextOptions o;
    o.threads = 1;
    std::vector<uint8_t> one = render(o, size);
    for (uint32_t t : {2u, 3u, 8u}) {
      o.threads = t;
      EXPECT_TRUE(render(o, size) == one) << t << " threads, " << size << " pixels";
    }
  }
}

// Statistics do not depend on the thread count either (with several
// threads each renders tiles, a triangle in as many as it touches, while
// one item counts the triangles; see Context's draw).
TEST(Render, StatisticsAreTheSameForEveryThreadCount) {
  auto stats = [](uint32_t threads) {
    smash::ContextOptions o;
    o.threads = threads;
    o.stats = true;
    smash::Context ctx(o);
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::render(ctx, 96, 24, 12);
    return ctx.stats();
  };
  const smash::RenderStats one = stats(1);
  ASSERT_GT(one.fragments_written, 1000u);
  for (uint32_t t : {2u, 3u}) {
    SCOPED_TRACE(std::to_string(t) + " threads");
    const smash::RenderStats s = stats(t);
    EXPECT_EQ(s.vertices, one.vertices);
    EXPECT_EQ(s.indices_referenced, one.indices_referenced);
    ASSERT_EQ(s.levels.size(), one.levels.size());
    for (size_t l = 0; l < s.levels.size(); ++l) {
      EXPECT_EQ(s.levels[l].invocations, one.levels[l].invocations) << "level " << l;
      EXPECT_EQ(s.levels[l].instructions, one.levels[l].instructions) << "level " << l;
      EXPECT_EQ(s.levels[l].texture_lookups, one.levels[l].texture_lookups) << "level " << l;
    }
    EXPECT_EQ(s.triangles, one.triangles);
    EXPECT_EQ(s.instructions[0], one.instructions[0]);
    EXPECT_EQ(s.instructions[1], one.instructions[1]);
    EXPECT_EQ(s.fragments_shaded, one.fragments_shaded);
    EXPECT_EQ(s.fragments_written, one.fragments_written);
    EXPECT_EQ(s.fragments_killed, one.fragments_killed);
    EXPECT_EQ(s.texture_lookups, one.texture_lookups);
    EXPECT_EQ(s.raster.quads, one.raster.quads);
    EXPECT_EQ(s.raster.fragments_live, one.raster.fragments_live);
    EXPECT_EQ(s.raster.triangles_drawn, one.raster.triangles_drawn);
    EXPECT_EQ(s.raster_to_fragment.words, one.raster_to_fragment.words);
    EXPECT_EQ(s.fragment_to_compositor.words, one.fragment_to_compositor.words);
  }
}

// A fragment program that moves its fragments (here: writes its position
// transposed, so a fragment lands in another row) cannot be split into
// tiles (it keeps one rasterizer); it still renders the same image with any
// number of threads.
TEST(Render, MovedFragmentsAreTheSameForEveryThreadCount) {
  std::string text = read_text(std::string(SH_SOURCE_DIR) + "/examples/asm/phong.sasm");
  const std::string mov = "MOV o2.xy, i5";
  ASSERT_NE(text.find(mov), std::string::npos);
  text.replace(text.find(mov), mov.size(), "MOV o2.xy, i5.yx");
  const formats::Module moved = formats::read_smb(formats::write_smb(formats::assemble(text)));
  auto draw = [&](const formats::Module& m, uint32_t threads) {
    smash::ContextOptions o;
    o.threads = threads;
    smash::Context ctx(o);
    ctx.bind_program(m, "phong.smb");
    phong_scene::render(ctx, 96, 24, 12);
    return ctx.framebuffer().rgba8();
  };
  const std::vector<uint8_t> one = draw(moved, 1);
  EXPECT_FALSE(one == draw(phong_module(), 1));  // the transposition shows
  for (uint32_t t : {2u, 3u}) EXPECT_TRUE(draw(moved, t) == one) << t << " threads";
}

// draw_elements packs its vertices in parallel chunks (1024 vertices a
// chunk) and the tiled draw bins its triangles in parallel ranges (1024 or
// more a range); a sphere of 4096 triangles spans several of each.
namespace {

const uint32_t kSlices = 64, kStacks = 33;  // 2 * 64 * 32 = 4096 triangles, 2208 vertices referenced

// The scene's arrays in the order the program declares its inputs (ui, nm,
// pm); `indexed` false: one vertex per index, as immediate mode sends them.
struct SphereArrays {
  std::vector<float> uvs, normals, positions;
  smash::Context::VertexArrays arrays() const { return {{uvs, normals, positions}, {2, 3, 3}}; }
};
SphereArrays sphere_arrays(const smash::Mesh& m, bool indexed) {
  if (indexed) return {m.uvs, m.normals, m.positions};
  SphereArrays a;
  for (uint32_t i : m.indices) {
    a.uvs.insert(a.uvs.end(), &m.uvs[2 * i], &m.uvs[2 * i + 2]);
    a.normals.insert(a.normals.end(), &m.normals[3 * i], &m.normals[3 * i + 3]);
    a.positions.insert(a.positions.end(), &m.positions[3 * i], &m.positions[3 * i + 3]);
  }
  return a;
}

}  // namespace

// The packets draw_arrays packs in parallel are those immediate mode sends
// vertex by vertex (the host -> vertex trace shows every word decoded):
// with f32 inputs, with the position an f32x4 the arrays give 3 of (w reads
// 1), and with the texture coordinates stored as u16 (pack_packet's path).
TEST(Render, DrawArraysSendsTheImmediateModeStream) {
  const smash::Mesh sphere = smash::make_sphere(kSlices, kStacks);
  const SphereArrays a = sphere_arrays(sphere, false);
  const std::string phong = read_text(std::string(SH_SOURCE_DIR) + "/examples/asm/phong.sasm");
  auto with_input = [&](const std::string& from, const std::string& to) {
    std::string text = phong;
    EXPECT_NE(text.find(from), std::string::npos) << from;
    if (text.find(from) != std::string::npos) text.replace(text.find(from), from.size(), to);
    return formats::read_smb(formats::write_smb(formats::assemble(text)));
  };
  const std::pair<const char*, formats::Module> modules[] = {
      {"f32", phong_module()},
      {"pm f32x4", with_input(".input \"pm\" point f32x3", ".input \"pm\" point f32x4")},
      {"ui u16x2", with_input(".input \"ui\" texcoord f32x2", ".input \"ui\" texcoord u16x2")}};
  for (const auto& [what, m] : modules) {
    SCOPED_TRACE(what);
    smash::ContextOptions o;
    o.threads = 2;
    o.trace = smash::ContextOptions::TraceStream::HostToVertex;
    o.trace_limit = 20000;  // all 12288 vertices and the two primitive packets
    smash::Context immediate(o), arrays(o);
    immediate.bind_program(m, "phong.smb");
    phong_scene::render(immediate, 64, kSlices, kStacks);
    arrays.bind_program(m, "phong.smb");
    phong_scene::setup(arrays, 64);
    arrays.draw_arrays(formats::PrimitiveMode::Triangles, a.arrays(), 0, uint32_t(sphere.indices.size()));
    ASSERT_GT(immediate.trace().size(), 12288u * 20);
    EXPECT_TRUE(arrays.trace() == immediate.trace());
    EXPECT_TRUE(arrays.framebuffer().rgba8() == immediate.framebuffer().rgba8());
  }
}

TEST(Render, DrawElementsIsBitIdenticalForEveryThreadCount) {
  const smash::Mesh sphere = smash::make_sphere(kSlices, kStacks);
  const SphereArrays a = sphere_arrays(sphere, true);
  auto draw = [&](uint32_t threads, smash::RenderStats& stats) {
    smash::ContextOptions o;
    o.threads = threads;
    o.stats = true;
    smash::Context ctx(o);
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::setup(ctx, 96);  // 2 x 2 tiles
    ctx.draw_elements(formats::PrimitiveMode::Triangles, a.arrays(), sphere.indices);
    stats = ctx.stats();
    return ctx.framebuffer().rgba8();
  };
  smash::RenderStats one_stats, stats;
  const std::vector<uint8_t> one = draw(1, one_stats);
  EXPECT_EQ(one_stats.vertices, std::set<uint32_t>(sphere.indices.begin(), sphere.indices.end()).size());
  EXPECT_EQ(one_stats.triangles, 4096u);
  ASSERT_GT(one_stats.fragments_written, 1000u);
  for (uint32_t t : {2u, 3u, 4u}) {
    EXPECT_TRUE(draw(t, stats) == one) << t << " threads";
    EXPECT_EQ(stats.vertices, one_stats.vertices) << t << " threads";
    EXPECT_EQ(stats.raster.triangles_drawn, one_stats.raster.triangles_drawn) << t << " threads";
    EXPECT_EQ(stats.fragments_written, one_stats.fragments_written) << t << " threads";
  }
}

TEST(Render, PrecisionModesAgreeClosely) {
  smash::ContextOptions o;
  o.precision = smash::Precision::Reference;
  std::vector<uint8_t> ref = render(o);
  for (smash::Precision p : {smash::Precision::Accurate, smash::Precision::Fast, smash::Precision::Half}) {
    o.precision = p;
    std::vector<uint8_t> img = render(o);
    int worst = 0;
    size_t beyond = 0;  // channels off by more than 8/255
    for (size_t i = 0; i < img.size(); ++i) {
      int d = std::abs(int(img[i]) - int(ref[i]));
      worst = std::max(worst, d);
      beyond += d > 8;
    }
    SCOPED_TRACE(smash::precision_name(p));
    if (p == smash::Precision::Half) {
      // fp16 vertex outputs move positions by up to ~0.2 pixel here, so
      // silhouette pixels may flip between sphere and background; the
      // interior stays close.
      EXPECT_LT(double(beyond) / double(img.size()), 0.01);
    } else {
      EXPECT_LE(worst, 3);
    }
  }
}

TEST(Render, PngHoldsTheFramebufferBytes) {
  smash::Context ctx;
  ctx.bind_program(phong_module(), "phong.smb");
  phong_scene::render(ctx, 64, 24, 12);
  std::string path = (std::filesystem::temp_directory_path() / ("phong_" + std::to_string(::getpid()) + ".png")).string();
  ctx.framebuffer().write_image(path, 4);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  std::vector<uint8_t> pixels(64 * 64 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, pixels.data()));
  in->close();
  std::filesystem::remove(path);
  EXPECT_TRUE(pixels == ctx.framebuffer().rgba8());
}

TEST(Render, StatisticsCountWhatHappened) {
  smash::ContextOptions o;
  o.stats = true;
  smash::Context ctx(o);
  ctx.bind_program(phong_module(), "phong.smb");
  phong_scene::render(ctx, 64, 24, 12);
  const smash::RenderStats& s = ctx.stats();
  smash::Mesh m = smash::make_sphere(24, 12);
  EXPECT_EQ(s.vertices, m.indices.size());
  EXPECT_EQ(s.triangles, m.triangle_count());
  EXPECT_GT(s.raster.triangles_culled, 0u);  // back faces
  EXPECT_GT(s.fragments_written, 0u);
  EXPECT_LE(s.fragments_written, s.fragments_shaded);
  // kd and ks per shaded fragment (helper lanes, where a draw has them,
  // make none: no lane reads those results; SPEC 7.4).
  EXPECT_EQ(s.texture_lookups, 2 * s.fragments_shaded);
  EXPECT_EQ(s.instructions[0], uint64_t(26) * s.vertices);
  // Per vertex a header and 8 payload words (ui f32x2, nm f32x3, pm f32x3);
  // BeginPrimitive is 2 words, EndPrimitive 1.
  EXPECT_EQ(s.host_to_vertex.words, s.vertices * 9 + 3);
  // Immediate mode sends, and shades, every vertex it references.
  EXPECT_EQ(s.indices_referenced, s.vertices);
  // Per level: the vertex and fragment levels' invocations and
  // instructions; the fields of the two-level days agree with them.
  ASSERT_EQ(s.levels.size(), 2u);
  EXPECT_EQ(s.levels[0].invocations, s.vertices);
  EXPECT_EQ(s.levels[1].invocations, s.fragments_shaded + s.helper_lanes);
  EXPECT_EQ(s.levels[0].instructions, s.instructions[0]);
  EXPECT_EQ(s.levels[1].instructions, s.instructions[1]);
  EXPECT_EQ(s.levels[0].texture_lookups, 0u);
  EXPECT_EQ(s.levels[1].texture_lookups, s.texture_lookups);
}

// draw_elements shades each distinct index once per draw, as GPUs do: the
// sphere's triangles reference each inner vertex six times but it is sent
// down the host stream and shaded once. The image is immediate mode's.
TEST(Render, DrawElementsShadesEachDistinctIndexOnce) {
  smash::ContextOptions o;
  o.stats = true;
  smash::Context immediate(o), arrays(o);
  immediate.bind_program(phong_module(), "phong.smb");
  arrays.bind_program(phong_module(), "phong.smb");
  phong_scene::render(immediate, 64, 24, 12);
  phong_scene::setup(arrays, 64);
  smash::Mesh m = smash::make_sphere(24, 12);
  smash::Context::VertexArrays va{{m.uvs, m.normals, m.positions}, {2, 3, 3}};
  arrays.draw_elements(formats::PrimitiveMode::Triangles, va, m.indices);
  EXPECT_TRUE(arrays.framebuffer().rgba8() == immediate.framebuffer().rgba8());
  const smash::RenderStats& s = arrays.stats();
  // 25 x 13 vertices, of which the first of the top row and the last of
  // the bottom row are referenced by no triangle.
  const uint64_t distinct = 25 * 13 - 2;
  EXPECT_EQ(s.vertices, distinct);
  EXPECT_EQ(s.indices_referenced, m.indices.size());
  EXPECT_EQ(s.triangles, m.triangle_count());
  EXPECT_EQ(s.instructions[0], uint64_t(26) * distinct);
  EXPECT_EQ(s.host_to_vertex.packets, distinct + 2);
  EXPECT_EQ(s.host_to_vertex.words, distinct * 9 + 3);
  EXPECT_EQ(s.vertex_to_raster.packets, distinct);
  // Everything after assembly is as immediate mode's, which sent a vertex
  // per reference.
  const smash::RenderStats& i = immediate.stats();
  EXPECT_EQ(i.vertices, m.indices.size());
  EXPECT_EQ(s.instructions[1], i.instructions[1]);
  EXPECT_EQ(s.fragments_written, i.fragments_written);
  EXPECT_EQ(s.raster.quads, i.raster.quads);
  // Reuse is per draw: a second draw shades its vertices again.
  arrays.draw_elements(formats::PrimitiveMode::Triangles, va, m.indices);
  EXPECT_EQ(arrays.stats().vertices, 2 * distinct);
}

// Repeated indices within a strip: each distinct one is shaded once, and
// the strip is assembled over the indices as given.
TEST(Render, DrawElementsAssemblesTheIndicesAsGiven) {
  smash::ContextOptions o;
  o.stats = true;
  auto draw = [&](const std::vector<uint32_t>& indices, smash::RenderStats* stats) {
    smash::Context ctx(o);
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::setup(ctx, 32);
    ctx.set_attribute("modelview", phong_scene::rows(glm::mat4(1)));
    ctx.set_attribute("perspective", phong_scene::rows(glm::mat4(1)));
    ctx.set_cull(smash::CullMode::None);
    ctx.clear({0, 0, 0, 1});
    std::vector<float> uv = {0, 0, 1, 0, 0, 1, 1, 1}, n = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1},
                       p = {-0.5f, 0.5f, 0, 0.5f, 0.5f, 0, -0.5f, -0.5f, 0, 0.5f, -0.5f, 0};
    ctx.draw_elements(formats::PrimitiveMode::TriangleStrip, {{uv, n, p}, {2, 3, 3}}, indices);
    if (stats) *stats = ctx.stats();
    return ctx.framebuffer().rgba8();
  };
  smash::RenderStats reused;
  // The strip's triangles (3 2 1) (1 2 0), the quad, then (1 0 1) (1 0 0)
  // of zero area, over 4 distinct vertices.
  const std::vector<uint8_t> image = draw({3, 2, 1, 0, 1, 0}, &reused);
  EXPECT_EQ(reused.vertices, 4u);
  EXPECT_EQ(reused.indices_referenced, 6u);
  EXPECT_EQ(reused.triangles, 4u);
  EXPECT_EQ(reused.raster.triangles_culled, 2u);  // the degenerate pair
  EXPECT_TRUE(image == draw({3, 2, 1, 0}, nullptr));
}

TEST(Api, ErrorsLeaveTheContextUsable) {
  smash::Context ctx;
  EXPECT_THROW(ctx.begin(formats::PrimitiveMode::Triangles), smash::ApiError);  // no program
  ctx.bind_program(phong_module(), "phong.smb");
  EXPECT_THROW(ctx.set_attribute("no_such", std::vector<float>{1}), smash::ApiError);
  EXPECT_THROW(ctx.set_attribute("light_color", std::vector<float>{1, 2}), smash::ApiError);
  EXPECT_THROW(ctx.set_attribute("inverse(modelview)", std::vector<float>(16)), smash::ApiError);
  EXPECT_THROW(ctx.bind_texture("no_such", smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::U8, 3, 1, 1)),
               smash::ApiError);
  EXPECT_THROW(ctx.end(), smash::ApiError);
  ctx.set_framebuffer(16, 16);
  // Drawing with no texture bound to phong_kd is an error, and the context
  // still renders afterwards.
  auto draw_one_triangle = [&] {
    ctx.begin(formats::PrimitiveMode::Triangles);
    float uv[2] = {0, 0}, n[3] = {0, 0, 1}, p[3] = {0, 0, -1};
    for (int i = 0; i < 3; ++i) {
      ctx.param(uv);
      ctx.param(n);
      ctx.vertex(std::span<const float>(p, 3));
      p[i % 2] += 0.5f;
    }
    ctx.end();
  };
  try {
    draw_one_triangle();
    FAIL() << "expected a TextureError";
  } catch (const smash::TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("no texture bound"), std::string::npos) << e.what();
  }
  phong_scene::render(ctx, 32, 12, 6);
  EXPECT_FALSE(is_background(&ctx.framebuffer().rgba8()[(16 * 32 + 16) * 4]));
}

TEST(Api, DebugModeNamesAMismatchedParameter) {
  smash::ContextOptions o;
  o.debug = true;
  smash::Context ctx(o);
  ctx.bind_program(phong_module(), "phong.smb");
  ctx.set_framebuffer(8, 8);
  ctx.begin(formats::PrimitiveMode::Triangles);
  float v[3] = {0, 0, 1};
  ctx.param(std::span<const float>(v, 2), formats::Semantic::TexCoord);
  ctx.param(v, formats::Semantic::Vector);  // the program declares a normal here
  try {
    ctx.vertex(v);
    FAIL() << "expected an ApiError";
  } catch (const smash::ApiError& e) {
    EXPECT_NE(std::string(e.what()).find("'nm' as a normal"), std::string::npos) << e.what();
  }
  // Too few parameters.
  ctx.param(std::span<const float>(v, 2), formats::Semantic::TexCoord);
  EXPECT_THROW(ctx.vertex(v), smash::ApiError);
}

TEST(Api, VertexArraysDrawTheSameImageAsImmediateMode) {
  smash::Context immediate, arrays;
  immediate.bind_program(phong_module(), "phong.smb");
  arrays.bind_program(phong_module(), "phong.smb");
  phong_scene::render(immediate, 96, 32, 16);
  phong_scene::setup(arrays, 96);
  smash::Mesh m = smash::make_sphere(32, 16);
  smash::Context::VertexArrays va{{m.uvs, m.normals, m.positions}, {2, 3, 3}};
  arrays.draw_elements(formats::PrimitiveMode::Triangles, va, m.indices);
  EXPECT_TRUE(arrays.framebuffer().rgba8() == immediate.framebuffer().rgba8());
  // An out-of-range index is refused before anything is drawn.
  std::vector<uint32_t> bad = {0, 1, 100000};
  EXPECT_THROW(arrays.draw_elements(formats::PrimitiveMode::Triangles, va, bad), smash::ApiError);
}

TEST(Api, DrawArraysWithAStripCoversTheQuad) {
  smash::Context ctx;
  ctx.bind_program(phong_module(), "phong.smb");
  phong_scene::setup(ctx, 64);
  ctx.set_attribute("modelview", phong_scene::rows(glm::mat4(1)));
  ctx.set_attribute("perspective", phong_scene::rows(glm::mat4(1)));
  ctx.set_attribute("light_position", std::vector<float>{0, 0, 2});  // in front of the quad, which faces +z
  ctx.set_cull(smash::CullMode::None);
  ctx.clear({0, 0, 0, 1});
  // x in [-0.5, 0.5], y in [-0.25, 0.75] of NDC as a 4-vertex strip: 32 x 32 pixels.
  std::vector<float> uv = {0, 0, 1, 0, 0, 1, 1, 1}, n = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1},
                     p = {-0.5f, 0.75f, 0, 0.5f, 0.75f, 0, -0.5f, -0.25f, 0, 0.5f, -0.25f, 0};
  ctx.draw_arrays(formats::PrimitiveMode::TriangleStrip, {{uv, n, p}, {2, 3, 3}}, 0, 4);
  std::vector<uint8_t> img = ctx.framebuffer().rgba8();
  uint32_t covered = 0;
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const uint8_t* px = &img[(size_t(y) * 64 + x) * 4];
      bool lit = px[0] || px[1] || px[2];
      covered += lit;
      bool inside = x >= 16 && x < 48 && y >= 8 && y < 40;
      EXPECT_EQ(lit, inside) << x << "," << y;
    }
  EXPECT_EQ(covered, 32u * 32u);
}

TEST(Api, TypedAndGenericCallsPackTheSameVertices) {
  auto draw = [](bool typed) {
    smash::Context ctx;
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::setup(ctx, 48);
    smash::Mesh m = smash::make_sphere(16, 8);
    smash::smMakeCurrent(&ctx);
    smash::smBegin(smash::SM_TRIANGLES);
    for (uint32_t i : m.indices) {
      const float* uv = &m.uvs[2 * i];
      const float* nm = &m.normals[3 * i];
      if (typed) {
        smash::smTexCoord2fv(uv);
        smash::smNormal3fv(nm);
      } else {
        smash::smParam2f(uv[0], uv[1]);
        smash::smParam3fv(nm);
      }
      float pm[4] = {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2], 1};
      if (typed)
        smash::smVertex3fv(pm);
      else
        smash::smVertex4fv(pm);
    }
    smash::smEnd();
    smash::smMakeCurrent(nullptr);
    return ctx.framebuffer().rgba8();
  };
  EXPECT_TRUE(draw(true) == draw(false));
  EXPECT_THROW(smash::smBegin(smash::SM_TRIANGLES), smash::ApiError);  // no current context
}

TEST(Api, TraceRecordsAStreamReadably) {
  smash::ContextOptions o;
  o.trace = smash::ContextOptions::TraceStream::HostToVertex;
  smash::Context ctx(o);
  ctx.bind_program(phong_module(), "phong.smb");
  phong_scene::render(ctx, 16, 6, 3);
  const std::string& t = ctx.trace();
  EXPECT_EQ(t.rfind("host -> vertex\nBEGIN-PRIMITIVE [1 words] mode=triangles\nVERTEX [8 words] ui=(", 0), 0u) << t.substr(0, 200);
  EXPECT_NE(t.find(" nm=("), std::string::npos);
  EXPECT_NE(t.find("END-PRIMITIVE [0 words]"), std::string::npos);
  size_t vertices = 0;
  for (size_t at = t.find("VERTEX ["); at != std::string::npos; at = t.find("VERTEX [", at + 1)) ++vertices;
  EXPECT_EQ(vertices, smash::make_sphere(6, 3).indices.size());  // immediate mode: one per reference

  o.trace = smash::ContextOptions::TraceStream::VertexToRaster;
  smash::Context ctx2(o);
  ctx2.bind_program(phong_module(), "phong.smb");
  phong_scene::render(ctx2, 16, 6, 3);
  EXPECT_NE(ctx2.trace().find("VERTEX [15 words] hv=("), std::string::npos) << ctx2.trace().substr(0, 200);
  EXPECT_NE(ctx2.trace().find(" pd=("), std::string::npos);
}

TEST(Render, HelperLanesAreModeledOnlyWhenLevelOfDetailNeedsThem) {
  auto helpers = [](smash::Sampler s) {
    smash::ContextOptions o;
    o.stats = true;
    smash::Context ctx(o);
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::render(ctx, 64, 24, 12, s);
    return std::tuple(ctx.stats().helper_lanes, ctx.stats().fragments_shaded, ctx.stats().texture_lookups);
  };
  auto [plain_helpers, plain_shaded, plain_lookups] = helpers({});  // bilinear, no MIP: no level of detail
  smash::Sampler trilinear;
  trilinear.mip = smash::MipFilter::Linear;
  auto [mip_helpers, mip_shaded, mip_lookups] = helpers(trilinear);
  EXPECT_EQ(plain_shaded, mip_shaded);
  EXPECT_LT(plain_helpers, 4u * 64u);  // only the padding of partly filled quads per batch
  EXPECT_GT(mip_helpers, plain_helpers + mip_shaded / 20);
  // The helper lanes shade, for their neighbours' derivatives of the
  // coordinate (an input), but no lane reads what their lookups would
  // return, so they make none (SPEC 7.4): kd and ks per shaded fragment.
  EXPECT_EQ(plain_lookups, 2 * plain_shaded);
  EXPECT_EQ(mip_lookups, 2 * mip_shaded);
}

TEST(Api, NarrowFormsConvertToTheSameFloats) {
  auto draw = [](bool narrow) {
    smash::ContextOptions o;
    o.trace = smash::ContextOptions::TraceStream::HostToVertex;
    smash::Context ctx(o);
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::setup(ctx, 8);
    smash::smMakeCurrent(&ctx);
    smash::smBegin(smash::SM_TRIANGLES);
    uint16_t uv16[2] = {65535, 32768};
    float uvf[2] = {1.0f, 32768.0f / 65535.0f}, n[3] = {0, 0, 1}, p[3] = {0, 0, -1};
    for (int i = 0; i < 3; ++i) {
      if (narrow)
        smash::smTexCoord2usv(uv16);
      else
        smash::smTexCoord2fv(uvf);
      smash::smNormal3fv(n);
      smash::smVertex3fv(p);
    }
    smash::smEnd();
    smash::smMakeCurrent(nullptr);
    return ctx.trace();
  };
  EXPECT_EQ(draw(true), draw(false));
  EXPECT_NE(draw(true).find("ui=(1, 0.5000076)"), std::string::npos) << draw(true);
}

// ---- budgets, progress and cancelling (docs/limits.md, "Budgets") ----------------

namespace {

// The Phong sphere's state with `o`, drawn with vertex arrays (one draw).
struct PhongDraw {
  smash::Context ctx;
  smash::Mesh sphere = smash::make_sphere(48, 24);
  explicit PhongDraw(smash::ContextOptions o, uint32_t size = 128) : ctx(o) {
    ctx.bind_program(phong_module(), "phong.smb");
    phong_scene::setup(ctx, size);
  }
  void draw() {
    smash::Context::VertexArrays a;
    a.params = {sphere.uvs, sphere.normals, sphere.positions};
    a.components = {2, 3, 3};
    ctx.draw_elements(formats::PrimitiveMode::Triangles, a, sphere.indices);
  }
};

std::string budget_error(const std::function<void()>& f, const std::string& budget) {
  try {
    f();
  } catch (const smash::BudgetExceeded& e) {
    EXPECT_EQ(e.budget(), budget);
    return e.what();
  }
  ADD_FAILURE() << "no BudgetExceeded";
  return "";
}

}  // namespace

// Issue 23's 16384 x 16384 render (7.2 GB before budgets) is refused by the
// default budget before anything is allocated, with the budget and by how much.
TEST(Budget, HugeFramebufferIsRefusedByTheDefaultMemoryBudget) {
  smash::Context ctx;
  ctx.set_depth_test(smash::DepthTest::Less);
  const std::string e = budget_error([&] { ctx.set_framebuffer(16384, 16384); }, "memory_bytes");
  EXPECT_NE(e.find("5.0 GiB (5368709120 bytes)"), std::string::npos) << e;
  EXPECT_NE(e.find("1.0 GiB (1073741824 bytes) over the memory budget of 4.0 GiB"), std::string::npos) << e;
  EXPECT_NE(e.find("smash_set_budget"), std::string::npos) << e;
  EXPECT_EQ(ctx.framebuffer().width(), 0u);  // nothing was made
  ctx.set_framebuffer(64, 64);               // the context stays usable
  EXPECT_EQ(ctx.framebuffer().width(), 64u);
}

// Framebuffer, depth and textures count together; a texture bound to two
// units counts once; the exact budget passes, a byte less does not.
TEST(Budget, MemoryBudgetCountsFramebufferDepthAndTextures) {
  const uint64_t fb = 128 * 128 * 16;  // no depth yet: setup makes it before it turns the depth test on
  const uint64_t kd = 3 * (65536 + 16384 + 4096 + 1024 + 256 + 64 + 16 + 4 + 1);  // 256x256 u8 RGB and its MIPs
  smash::ContextOptions o;
  o.memory_budget = fb + kd + 3;  // + the 1x1 RGB u8 phong_ks
  PhongDraw d(o);                 // fits exactly
  std::string e = budget_error([&] { d.ctx.set_framebuffer(128, 128); }, "memory_bytes");  // with depth now
  EXPECT_NE(e.find("set_framebuffer: 128x128 (16 bytes a pixel, 4 more for depth) needs 327680 bytes"),
            std::string::npos) << e;
  d.ctx.options().memory_budget = fb + kd + 2;
  e = budget_error([&] { d.ctx.bind_texture("phong_kd", phong_scene::checkerboard(256, 16)); }, "memory_bytes");
  EXPECT_NE(e.find(", 1 bytes over the memory budget of " + std::to_string(fb + kd + 2) + " bytes"),
            std::string::npos) << e;

  smash::ContextOptions once;
  once.memory_budget = fb + kd;
  smash::Context ctx(once);
  ctx.bind_program(phong_module(), "phong.smb");
  ctx.set_framebuffer(128, 128);
  const smash::Texture shared = phong_scene::checkerboard(256, 16);
  ctx.bind_texture("phong_kd", shared);
  ctx.bind_texture("phong_ks", shared);  // the same image: no more bytes
  e = budget_error([&] { ctx.bind_texture("phong_ks", phong_scene::checkerboard(256, 16)); }, "memory_bytes");
  EXPECT_NE(e.find(std::to_string(kd) + " bytes over"), std::string::npos) << e;
}

// Issue 23's spheres of 4095 x 1023 segments: the host stream of a draw,
// and then its shaded vertices and triangles, are checked before they are
// made (a lowered budget stands for the GiBs).
TEST(Budget, DrawVerticesCountAgainstTheMemoryBudget) {
  const uint64_t state = 128 * 128 * 16 + 262143 + 3;  // the depth buffer comes with the draw
  smash::ContextOptions o;
  o.memory_budget = state + 50000;  // under the host stream's 70524 bytes
  PhongDraw d(o);
  std::string e = budget_error([&] { d.draw(); }, "memory_bytes");
  EXPECT_NE(e.find("draw_elements: the host stream of 1223 vertices needs"), std::string::npos) << e;
  d.ctx.options().memory_budget = state + 200000;  // the host stream and depth fit, not the 248024 bytes after
  e = budget_error([&] { d.draw(); }, "memory_bytes");
  EXPECT_NE(e.find("draw: its vertices and triangles needs"), std::string::npos) << e;
  d.sphere = smash::make_sphere(8, 4);
  d.draw();  // a smaller one fits
}

// The work budget of a draw counts lane-instructions of both levels: the
// exact count of a draw passes and one less stops it, for every thread
// count (the count does not depend on the threads), and the context stays
// usable.
TEST(BudgetThread, DrawInstructionBudgetIsExactForEveryThreadCount) {
  smash::ContextOptions counting;
  counting.stats = true;
  PhongDraw measured(counting);
  measured.draw();
  const uint64_t work = measured.ctx.stats().levels[0].instructions + measured.ctx.stats().levels[1].instructions;
  const std::vector<uint8_t> image = measured.ctx.framebuffer().rgba8();
  for (uint32_t threads : {1u, 3u}) {
    smash::ContextOptions o;
    o.threads = threads;
    o.draw_instruction_budget = work;
    PhongDraw exact(o);
    exact.draw();
    EXPECT_EQ(exact.ctx.framebuffer().rgba8(), image) << threads;
    o.draw_instruction_budget = work - 1;
    PhongDraw over(o);
    const std::string e = budget_error([&] { over.draw(); }, "draw_instructions");
    EXPECT_NE(e.find("budget of " + std::to_string(work - 1)), std::string::npos) << e;
    over.ctx.options().draw_instruction_budget = work;
    over.ctx.clear({0.1f, 0.1f, 0.15f, 1.0f});
    over.draw();
    EXPECT_EQ(over.ctx.framebuffer().rgba8(), image) << threads;
  }
}

// The progress callback runs on the drawing thread with done <= total, and
// last with done == total; returning false cancels the draw, which throws
// DrawCancelled and leaves the context usable.
TEST(BudgetThread, ProgressRunsOnTheDrawingThreadAndCancels) {
  for (uint32_t threads : {1u, 4u}) {
    smash::ContextOptions o;
    o.threads = threads;
    std::vector<std::pair<uint64_t, uint64_t>> calls;
    bool other_thread = false;
    const std::thread::id drawing = std::this_thread::get_id();
    o.progress = [&](uint64_t done, uint64_t total) {
      other_thread = other_thread || std::this_thread::get_id() != drawing;
      calls.push_back({done, total});
      return true;
    };
    PhongDraw d(o);
    d.draw();
    EXPECT_FALSE(other_thread);
    ASSERT_GE(calls.size(), 2u);  // the start and the end
    EXPECT_EQ(calls.front().first, 0u);
    for (auto [done, total] : calls) EXPECT_LE(done, total);
    EXPECT_EQ(calls.back().first, calls.back().second);
    EXPECT_GT(calls.back().second, 0u);

    d.ctx.options().progress = [](uint64_t done, uint64_t) { return done > 0; };  // the first call is done = 0
    EXPECT_THROW(d.draw(), smash::DrawCancelled);
    d.ctx.options().progress = [](uint64_t, uint64_t) -> bool { throw std::runtime_error("host says stop"); };
    EXPECT_THROW(d.draw(), std::runtime_error);
    d.ctx.options().progress = nullptr;
    d.ctx.clear({0.1f, 0.1f, 0.15f, 1.0f});
    d.draw();
    PhongDraw fresh({});
    fresh.draw();
    EXPECT_EQ(d.ctx.framebuffer().rgba8(), fresh.ctx.framebuffer().rgba8()) << threads;
  }
}

// The names front ends use, with their ranges.
TEST(Budget, BudgetsAreSetByName) {
  smash::ContextOptions o;
  smash::SceneBudgets s;
  smash::set_budget(&o, &s, "memory_bytes", 1 << 20);
  smash::set_budget(&o, &s, "scene_pixels", 4096);
  EXPECT_EQ(o.memory_budget, 1u << 20);
  EXPECT_EQ(s.pixels, 4096u);
  EXPECT_EQ(smash::get_budget(&o, nullptr, "draw_instructions"), smash::kDefaultDrawInstructionBudget);
  EXPECT_THROW(smash::set_budget(&o, &s, "memory_bytes", 0), std::invalid_argument);
  EXPECT_THROW(smash::set_budget(&o, nullptr, "scene_pixels", 5), std::invalid_argument);  // not a context budget
  try {
    smash::set_budget(&o, &s, "memory", 5);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("memory_bytes, draw_instructions, scene_vertices"), std::string::npos);
  }
}
