// End-to-end renders through the pipeline and the sm* API: the hand-assembled
// Phong pair of examples/asm/phong.sasm draws a lit, textured sphere.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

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

TEST(Render, ImageIsBitIdenticalForEveryThreadCount) {
  smash::ContextOptions o;
  o.threads = 1;
  std::vector<uint8_t> one = render(o);
  for (uint32_t t : {2u, 3u, 8u}) {
    o.threads = t;
    EXPECT_TRUE(render(o) == one) << t << " threads";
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
  EXPECT_EQ(s.texture_lookups, 2 * (s.fragments_shaded + s.helper_lanes));  // kd and ks per lane
  EXPECT_EQ(s.instructions[0], uint64_t(26) * s.vertices);
  // Per vertex a header and 8 payload words (ui f32x2, nm f32x3, pm f32x3);
  // BeginPrimitive is 2 words, EndPrimitive 1.
  EXPECT_EQ(s.host_to_vertex.words, s.vertices * 9 + 3);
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
