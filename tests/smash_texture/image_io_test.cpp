// Texture files: round trips through PNG (u8), TIFF (u16), EXR (half, float)
// and HDR (float), cube maps as strips and subimages, 1D files, and the
// errors for missing, corrupt and misshapen files.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include "smash/texture.h"

namespace {

namespace fs = std::filesystem;
using formats::TextureTarget;
using smash::TexelFormat;
using smash::Texture;
using smash::TextureError;

class TextureFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("smash_texture_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Only the files the test wrote: no temporary left behind by save().
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

// Fills with random values exactly representable in the format.
Texture random_texture(TextureTarget target, TexelFormat f, uint32_t ch, uint32_t w, uint32_t h, uint32_t d,
                       uint32_t seed) {
  Texture t = Texture::create(target, f, ch, w, h, d);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (uint32_t z = 0; z < t.depth(); ++z)
    for (uint32_t y = 0; y < t.height(); ++y)
      for (uint32_t x = 0; x < t.width(); ++x) {
        std::array<float, 4> v{};
        for (auto& c : v) c = f == TexelFormat::F32 || f == TexelFormat::F16 ? u(rng) * 8.0f - 2.0f : u(rng);
        t.set_texel(x, y, z, v);
      }
  return t;
}

void expect_same(const Texture& a, const Texture& b, float tol = 0.0f) {
  ASSERT_EQ(a.target(), b.target());
  ASSERT_EQ(a.format(), b.format());
  ASSERT_EQ(a.channels(), b.channels());
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  ASSERT_EQ(a.depth(), b.depth());
  for (uint32_t z = 0; z < a.depth(); ++z)
    for (uint32_t y = 0; y < a.height(); ++y)
      for (uint32_t x = 0; x < a.width(); ++x) {
        const auto ta = a.texel(x, y, z), tb = b.texel(x, y, z);
        for (int c = 0; c < 4; ++c) {
          if (tol == 0.0f) {
            ASSERT_EQ(ta[c], tb[c]) << x << "," << y << "," << z << " channel " << c;
          } else {
            ASSERT_NEAR(ta[c], tb[c], tol * std::max(1.0f, std::fabs(ta[c]))) << x << "," << y << "," << z;
          }
        }
      }
}

TEST_F(TextureFiles, PngU8RoundTrip) {
  for (uint32_t ch = 1; ch <= 4; ++ch) {
    const Texture t = random_texture(TextureTarget::Tex2D, TexelFormat::U8, ch, 7, 5, 1, ch);
    const std::string p = path("u8_" + std::to_string(ch) + ".png");
    t.save(p);
    expect_same(t, Texture::load(p));
  }
  EXPECT_EQ(listing(), (std::vector<std::string>{"u8_1.png", "u8_2.png", "u8_3.png", "u8_4.png"}));
}

TEST_F(TextureFiles, TiffU16RoundTrip) {
  const Texture t = random_texture(TextureTarget::Tex2D, TexelFormat::U16, 3, 9, 4, 1, 11);
  t.save(path("u16.tif"));
  const Texture l = Texture::load(path("u16.tif"));
  EXPECT_EQ(l.format(), TexelFormat::U16);
  expect_same(t, l);
  // Saving again replaces the file atomically.
  const Texture t2 = random_texture(TextureTarget::Tex2D, TexelFormat::U16, 3, 9, 4, 1, 12);
  t2.save(path("u16.tif"));
  expect_same(t2, Texture::load(path("u16.tif")));
  EXPECT_EQ(listing(), (std::vector<std::string>{"u16.tif"}));
}

TEST_F(TextureFiles, ExrHalfAndFloatRoundTrip) {
  const Texture h = random_texture(TextureTarget::Tex2D, TexelFormat::F16, 4, 6, 6, 1, 21);
  h.save(path("half.exr"));
  const Texture lh = Texture::load(path("half.exr"));
  EXPECT_EQ(lh.format(), TexelFormat::F16);
  expect_same(h, lh);
  const Texture f = random_texture(TextureTarget::Tex2D, TexelFormat::F32, 2, 5, 3, 1, 22);
  f.save(path("float.exr"));
  const Texture lf = Texture::load(path("float.exr"));
  EXPECT_EQ(lf.format(), TexelFormat::F32);
  expect_same(f, lf);
}

// Radiance HDR stores RGBE: 8 bits of mantissa shared by the three channels,
// so values come back within 2^-7 of the largest channel of their texel.
TEST_F(TextureFiles, HdrFloatRoundTrip) {
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 3, 4, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.1f, 50.0f);
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, y, 0, {u(rng), u(rng), u(rng), 0});
  t.save(path("float.hdr"));
  const Texture l = Texture::load(path("float.hdr"));
  EXPECT_EQ(l.format(), TexelFormat::F32);
  ASSERT_EQ(l.channels(), 3u);
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < 4; ++x) {
      const auto a = t.texel(x, y, 0), b = l.texel(x, y, 0);
      const float m = std::max({a[0], a[1], a[2]});
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], m / 128.0f) << x << "," << y;
    }
}

TEST_F(TextureFiles, CubeStripAndSubimages) {
  const Texture c = random_texture(TextureTarget::Cube, TexelFormat::U8, 3, 4, 4, 6, 31);
  c.save(path("cube.png"));
  {
    auto in = OIIO::ImageInput::open(path("cube.png"));
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().width, 4);
    EXPECT_EQ(in->spec().height, 24);  // a vertical strip
  }
  expect_same(c, Texture::load(path("cube.png"), TextureTarget::Cube));
  // Six subimages (a multi-image TIFF), faces +x -x +y -y +z -z.
  const Texture f = random_texture(TextureTarget::Cube, TexelFormat::F32, 4, 3, 3, 6, 32);
  {
    auto out = OIIO::ImageOutput::create(path("faces.tif"));
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->supports("multiimage"));
    std::vector<OIIO::ImageSpec> specs(6, OIIO::ImageSpec(3, 3, 4, OIIO::TypeDesc::FLOAT));
    ASSERT_TRUE(out->open(path("faces.tif"), 6, specs.data()));
    for (uint32_t face = 0; face < 6; ++face) {
      if (face > 0) {
        ASSERT_TRUE(out->open(path("faces.tif"), specs[face], OIIO::ImageOutput::AppendSubimage));
      }
      std::vector<float> px;
      for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 3; ++x)
          for (float v : f.texel(x, y, face)) px.push_back(v);
      ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    }
    ASSERT_TRUE(out->close());
  }
  expect_same(f, Texture::load(path("faces.tif"), TextureTarget::Cube));
}

TEST_F(TextureFiles, OneDimensionalAndTargets) {
  const Texture t = random_texture(TextureTarget::Tex1D, TexelFormat::U8, 4, 16, 1, 1, 41);
  t.save(path("ramp.png"));
  expect_same(t, Texture::load(path("ramp.png"), TextureTarget::Tex1D));
  const Texture two = random_texture(TextureTarget::Tex2D, TexelFormat::U8, 1, 4, 3, 1, 42);
  two.save(path("two.png"));
  try {
    Texture::load(path("two.png"), TextureTarget::Tex1D);
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path("two.png")), std::string::npos) << m;
    EXPECT_NE(m.find("one-row"), std::string::npos) << m;
  }
  EXPECT_THROW(Texture::load(path("two.png"), TextureTarget::Tex3D), TextureError);
  try {
    Texture::load(path("two.png"), TextureTarget::Cube);
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path("two.png")), std::string::npos) << m;
    EXPECT_NE(m.find("vertical strip"), std::string::npos) << m;
  }
  // More than four channels: the first four are kept.
  {
    auto out = OIIO::ImageOutput::create(path("five.exr"));
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(2, 1, 5, OIIO::TypeDesc::FLOAT);
    ASSERT_TRUE(out->open(path("five.exr"), spec));
    const float px[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px));
    ASSERT_TRUE(out->close());
  }
  const Texture five = Texture::load(path("five.exr"));
  EXPECT_EQ(five.channels(), 4u);
  EXPECT_EQ(five.texel(1, 0, 0), (std::array<float, 4>{6, 7, 8, 9}));
}

TEST_F(TextureFiles, MissingAndCorruptFiles) {
  try {
    Texture::load(path("nothing.png"));
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path("nothing.png")), std::string::npos) << m;
    EXPECT_NE(m.find("no such file"), std::string::npos) << m;
  }
  {
    std::ofstream(path("garbage.png"), std::ios::binary) << "this is not a PNG file at all";
  }
  try {
    Texture::load(path("garbage.png"));
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path("garbage.png")), std::string::npos) << m;
    EXPECT_NE(m.find("corrupt"), std::string::npos) << m;
  }
  // A truncated file: the header reads, the texels do not.
  const Texture t = random_texture(TextureTarget::Tex2D, TexelFormat::U16, 4, 64, 64, 1, 51);
  t.save(path("whole.tif"));
  const auto size = fs::file_size(path("whole.tif"));
  fs::copy_file(path("whole.tif"), path("cut.tif"));
  fs::resize_file(path("cut.tif"), size / 3);
  try {
    Texture::load(path("cut.tif"));
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path("cut.tif")), std::string::npos) << m;
  }
  EXPECT_THROW(Texture::load(dir_.string()), TextureError);
}

TEST_F(TextureFiles, SaveErrorsLeaveNoFile) {
  const Texture t = random_texture(TextureTarget::Tex2D, TexelFormat::U8, 3, 2, 2, 1, 61);
  EXPECT_THROW(t.save(path("image.unknownformat")), TextureError);
  EXPECT_THROW(t.save(path("no/such/folder/x.png")), TextureError);
  // 3D textures need a format that holds volumes (this OpenImageIO build's
  // TIFF and OpenEXR writers do not).
  const Texture v = random_texture(TextureTarget::Tex3D, TexelFormat::U8, 1, 2, 2, 2, 62);
  try {
    v.save(path("volume.tif"));
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("3D"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listing().empty());
  EXPECT_THROW(Texture().save(path("empty.png")), TextureError);
}

}  // namespace
