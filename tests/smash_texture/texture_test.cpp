// Lookups against hand-computed values: every target, wrap mode, filter and
// texel format, special coordinates, cube faces, MIP chains, LOD, bindings.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Imath/half.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "formats/smb.h"
#include "smash/texture.h"
#include "texture/texture_data.h"
#include "texture_test_util.h"

namespace {

using namespace smash_texture_test;
using formats::TextureTarget;
using smash::Filter;
using smash::MipFilter;
using smash::TexelFormat;
using smash::TextureBindings;
using smash::TextureError;
using smash::Wrap;

// A 1D texture of 4 texels reading 0, 1, 2, 4 in red.
Texture ramp1d() {
  Texture t = Texture::create(TextureTarget::Tex1D, TexelFormat::F32, 1, 4);
  const float v[4] = {0, 1, 2, 4};
  for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, 0, 0, {v[x], 0, 0, 0});
  return t;
}

// A 2D texture of 4x2 texels reading x + 10 y in red.
Texture grid2d() {
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 4, 2);
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, y, 0, {static_cast<float>(x + 10 * y), 0, 0, 0});
  return t;
}

TEST(TextureCreate, SizesAndErrors) {
  Texture t = Texture::create(TextureTarget::Cube, TexelFormat::U8, 3, 4, 4);
  EXPECT_EQ(t.depth(), 6u);
  EXPECT_EQ(t.levels(), 1u);
  EXPECT_THROW(Texture::create(TextureTarget::Tex2D, TexelFormat::U8, 5, 4, 4), TextureError);
  EXPECT_THROW(Texture::create(TextureTarget::Tex2D, TexelFormat::U8, 1, 0, 4), TextureError);
  EXPECT_THROW(Texture::create(TextureTarget::Tex1D, TexelFormat::U8, 1, 4, 2), TextureError);
  EXPECT_THROW(Texture::create(TextureTarget::Cube, TexelFormat::U8, 1, 4, 2), TextureError);
  EXPECT_THROW(Texture::create(TextureTarget::Tex2D, TexelFormat::U8, 1, 16385, 1), TextureError);
  EXPECT_THROW(t.set_texel(4, 0, 0, {}), TextureError);
  EXPECT_THROW(t.texel(0, 0, 6), TextureError);
}

TEST(TextureNearest, OneDimensionEveryWrap) {
  const Texture t = ramp1d();
  struct Case {
    float s;
    float repeat, clamp, mirror;
  };
  // Texel i covers [i/4, (i+1)/4).
  const Case cases[] = {
      {0.125f, 0, 0, 0},   {0.375f, 1, 1, 1},  {0.99f, 4, 4, 4},   {1.125f, 0, 4, 4},
      {-0.125f, 4, 0, 0},  {-0.375f, 2, 0, 1}, {1.875f, 4, 4, 0},  {2.125f, 0, 4, 0},
      {-1.125f, 4, 0, 4},  {0.25f, 1, 1, 1},   {1.0f, 0, 4, 4},    {-2.0f, 0, 0, 0},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), c.s)[0], c.repeat) << "s=" << c.s;
    EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Clamp), c.s)[0], c.clamp) << "s=" << c.s;
    EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Mirror), c.s)[0], c.mirror) << "s=" << c.s;
  }
}

TEST(TextureLinear, OneDimensionEveryWrap) {
  const Texture t = ramp1d();  // 0 1 2 4, centres at 0.125 0.375 0.625 0.875
  struct Case {
    float s;
    float repeat, clamp, mirror;
  };
  const Case cases[] = {
      {0.125f, 0, 0, 0},            // centre of texel 0
      {0.25f, 0.5f, 0.5f, 0.5f},    // between 0 and 1
      {0.5f, 1.5f, 1.5f, 1.5f},     // between 1 and 2
      {0.8125f, 3.5f, 3.5f, 3.5f},  // 3/4 of the way from 2 to 4
      {0.0f, 2.0f, 0.0f, 0.0f},     // left edge: repeat blends texels 3 and 0
      {1.0f, 2.0f, 4.0f, 4.0f},     // right edge
      {-0.0625f, 3.0f, 0.0f, 0.0f},  // u = -0.25: repeat 3/4 of texel 3; mirror texel 0 twice
      {1.0625f, 1.0f, 4.0f, 4.0f},  // repeat: u = 0.25, 1/4 texel 3 + 3/4 texel 0
  };
  for (const Case& c : cases) {
    EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Repeat), c.s)[0], c.repeat) << "s=" << c.s;
    EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Clamp), c.s)[0], c.clamp) << "s=" << c.s;
    EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Mirror), c.s)[0], c.mirror) << "s=" << c.s;
  }
  // Mirror is symmetric about 0 and has period 2.
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Mirror), -1.0625f)[0],
                  lookup(t, sampler(Filter::Linear, Wrap::Mirror), 1.0625f)[0]);
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Mirror), 1.9375f)[0], 0.0f);
  // u = 5: texel indices 4 and 5 mirror to 3 and 2: 0.5 * (4 + 2).
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Mirror), 1.25f)[0], 3.0f);
}

TEST(TextureNearest, TwoDimensionsEveryWrap) {
  const Texture t = grid2d();  // 4x2, red = x + 10 y; t = 0 is row 0 (top)
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), 0.1f, 0.1f)[0], 0.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), 0.9f, 0.9f)[0], 13.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), 0.6f, 0.4f)[0], 2.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), -0.1f, 1.6f)[0], 13.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Clamp), -0.1f, 1.6f)[0], 10.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Mirror), -0.1f, 1.6f)[0], 0.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Mirror), 1.3f, -0.3f)[0], 2.0f);
  // Wrap per axis: repeat in s, clamp in t.
  Sampler mixed = sampler(Filter::Nearest, Wrap::Repeat);
  mixed.wrap = {Wrap::Repeat, Wrap::Clamp, Wrap::Repeat};
  EXPECT_EQ(lookup(t, mixed, 1.1f, 1.7f)[0], 10.0f);
  EXPECT_EQ(lookup(t, mixed, -0.1f, -3.0f)[0], 3.0f);
}

TEST(TextureLinear, TwoDimensionsEveryWrap) {
  const Texture t = grid2d();  // centres: s = 0.125 + 0.25 i, t = 0.25 + 0.5 j
  for (Wrap w : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
    const Sampler s = sampler(Filter::Linear, w);
    EXPECT_FLOAT_EQ(lookup(t, s, 0.375f, 0.25f)[0], 1.0f);
    EXPECT_FLOAT_EQ(lookup(t, s, 0.5f, 0.5f)[0], 6.5f);     // mean of 1 2 11 12
    EXPECT_FLOAT_EQ(lookup(t, s, 0.4375f, 0.375f)[0], 3.75f);  // x 1.25, y 0.25: 1.25 + 10 * 0.25
  }
  // Corner (0, 0): u - 0.5 = -0.5 on x, v - 0.5 = -0.5 on y.
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Clamp), 0.0f, 0.0f)[0], 0.0f);
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Mirror), 0.0f, 0.0f)[0], 0.0f);
  // Repeat: texels (3, 1) (0, 1) (3, 0) (0, 0) equally: (13 + 10 + 3 + 0) / 4.
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Repeat), 0.0f, 0.0f)[0], 6.5f);
  // (1, 1) under clamp reads texel (3, 1).
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Clamp), 1.0f, 1.0f)[0], 13.0f);
}

TEST(TextureThreeD, NearestAndTrilinearEveryWrap) {
  // 2x2x2 texels reading x + 2 y + 4 z.
  Texture t = Texture::create(TextureTarget::Tex3D, TexelFormat::F32, 1, 2, 2, 2);
  for (uint32_t z = 0; z < 2; ++z)
    for (uint32_t y = 0; y < 2; ++y)
      for (uint32_t x = 0; x < 2; ++x) t.set_texel(x, y, z, {static_cast<float>(x + 2 * y + 4 * z), 0, 0, 0});
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Clamp), 0.75f, 0.25f, 0.75f)[0], 5.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), 0.75f, 0.25f, 1.25f)[0], 1.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Mirror), 0.75f, 0.25f, 1.25f)[0], 5.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Clamp), 0.75f, 0.25f, -3.0f)[0], 1.0f);
  for (Wrap w : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
    const Sampler s = sampler(Filter::Linear, w);
    EXPECT_FLOAT_EQ(lookup(t, s, 0.5f, 0.5f, 0.5f)[0], 3.5f);
    // Between the centres (0.25 .. 0.75) the value is linear in the texel coordinate.
    EXPECT_FLOAT_EQ(lookup(t, s, 0.375f, 0.625f, 0.25f)[0], 0.25f + 2 * 0.75f);
  }
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Clamp), 0.0f, 1.0f, 1.0f)[0], 6.0f);
  // Repeat at z = 0: slices 1 and 0 equally.
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Repeat), 0.25f, 0.25f, 0.0f)[0], 2.0f);
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Mirror), 0.25f, 0.25f, 0.0f)[0], 0.0f);
}

// A 2x2 cube map: red = face, green = x + 2 y within the face.
Texture cube2() {
  Texture t = Texture::create(TextureTarget::Cube, TexelFormat::F32, 2, 2, 2);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t y = 0; y < 2; ++y)
      for (uint32_t x = 0; x < 2; ++x)
        t.set_texel(x, y, f, {static_cast<float>(f), static_cast<float>(x + 2 * y), 0, 0});
  return t;
}

TEST(TextureCube, FaceSelectionAndOrientation) {
  const Texture t = cube2();
  struct Case {
    float x, y, z;
    float face, texel;
  };
  // GL table: +x sc=-z tc=-y; -x sc=z tc=-y; +y sc=x tc=z; -y sc=x tc=-z;
  // +z sc=x tc=-y; -z sc=-x tc=-y; s = (sc/|ma|+1)/2 (texel 1 when > 0.5).
  const Case cases[] = {
      {1, 0.5f, 0.5f, 0, 0},    {1, -0.5f, -0.5f, 0, 3}, {1, 0.5f, -0.5f, 0, 1},  {-1, 0.5f, 0.5f, 1, 1},
      {-1, -0.5f, -0.5f, 1, 2}, {0.5f, 1, 0.5f, 2, 3},   {-0.5f, 1, -0.5f, 2, 0}, {0.5f, -1, 0.5f, 3, 1},
      {-0.5f, -1, -0.5f, 3, 2}, {0.5f, 0.5f, 1, 4, 1},   {-0.5f, -0.5f, 1, 4, 2}, {0.5f, 0.5f, -1, 5, 0},
      {-0.5f, -0.5f, -1, 5, 3}, {3, 1, 2, 0, 0},         {-0.2f, 0.1f, -7, 5, 1},
  };
  const Sampler s = sampler(Filter::Nearest, Wrap::Repeat);  // wrap is ignored: faces clamp
  for (const Case& c : cases) {
    const auto r = lookup(t, s, c.x, c.y, c.z);
    EXPECT_EQ(r[0], c.face) << c.x << " " << c.y << " " << c.z;
    EXPECT_EQ(r[1], c.texel) << c.x << " " << c.y << " " << c.z;
  }
  // The six axes.
  const float axes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(lookup(t, s, axes[f][0], axes[f][1], axes[f][2])[0], static_cast<float>(f));
    // Linear at the centre of a face: the mean of its four texels.
    EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Clamp), axes[f][0], axes[f][1], axes[f][2])[1], 1.5f);
  }
  // Ties go to x, then y: the diagonals.
  EXPECT_EQ(lookup(t, s, 1, 1, 1)[0], 0.0f);
  EXPECT_EQ(lookup(t, s, -1, -1, -1)[0], 1.0f);
  EXPECT_EQ(lookup(t, s, 0, 1, 1)[0], 2.0f);
  EXPECT_EQ(lookup(t, s, 0, -1, 1)[0], 3.0f);
  // Diagonal (1, 1, 1) on +x: s = (-1 + 1) / 2 = 0, t = 0: the corner texel 0.
  EXPECT_EQ(lookup(t, s, 1, 1, 1)[1], 0.0f);
  // Linear at a face edge clamps within the face (no bleeding across faces).
  EXPECT_FLOAT_EQ(lookup(t, sampler(Filter::Linear, Wrap::Repeat), 1, 1, 1)[1], 0.0f);
  // Degenerate directions: zero reads the centre of +x; NaN does not crash.
  EXPECT_EQ(lookup(t, s, 0, 0, 0)[0], 0.0f);
  EXPECT_EQ(lookup(t, s, 0, 0, 0)[1], 3.0f);
  for (float v : {kNaN, kInf, -kInf}) {
    const auto r = lookup(t, sampler(Filter::Linear, Wrap::Clamp), v, 0.5f, v);
    EXPECT_TRUE(r[0] >= 0.0f && r[0] <= 5.0f);
  }
}

TEST(TextureFormats, StorageAndNormalization) {
  for (TexelFormat f : {TexelFormat::U8, TexelFormat::U16, TexelFormat::F16, TexelFormat::F32}) {
    Texture t = Texture::create(TextureTarget::Tex2D, f, 4, 2, 1);
    t.set_texel(0, 0, 0, {0.0f, 1.0f, 0.5f, 0.25f});
    t.set_texel(1, 0, 0, {1.0f, 0.0f, 0.5f, 0.75f});
    const auto a = t.texel(0, 0, 0);
    EXPECT_EQ(a[0], 0.0f);
    EXPECT_EQ(a[1], 1.0f);
    // Nearest lookups read the stored texel exactly, linear lookups blend.
    const auto n = lookup(t, sampler(Filter::Nearest, Wrap::Clamp), 0.25f, 0.5f);
    EXPECT_EQ(n, a);
    const auto l = lookup(t, sampler(Filter::Linear, Wrap::Clamp), 0.5f, 0.5f);
    EXPECT_FLOAT_EQ(l[0], 0.5f);
    EXPECT_FLOAT_EQ(l[3], 0.5f * (a[3] + t.texel(1, 0, 0)[3]));
  }
  Texture u8 = Texture::create(TextureTarget::Tex1D, TexelFormat::U8, 4, 1);
  u8.set_texel(0, 0, 0, {0.5f, 1.5f, -1.0f, kNaN});
  EXPECT_EQ(u8.texel(0, 0, 0), (std::array<float, 4>{128 / 255.0f, 1.0f, 0.0f, 0.0f}));
  u8.set_texel(0, 0, 0, {200 / 255.0f, 0, 0, 0});
  EXPECT_EQ(u8.texel(0, 0, 0)[0], 200 / 255.0f);
  Texture u16 = Texture::create(TextureTarget::Tex1D, TexelFormat::U16, 2, 1);
  u16.set_texel(0, 0, 0, {1000 / 65535.0f, 0.5f, 0, 0});
  EXPECT_EQ(u16.texel(0, 0, 0)[0], 1000 / 65535.0f);
  EXPECT_EQ(u16.texel(0, 0, 0)[1], 32768 / 65535.0f);
  Texture f32 = Texture::create(TextureTarget::Tex1D, TexelFormat::F32, 1, 1);
  f32.set_texel(0, 0, 0, {1e30f, 0, 0, 0});
  EXPECT_EQ(f32.texel(0, 0, 0)[0], 1e30f);
  Texture f16 = Texture::create(TextureTarget::Tex1D, TexelFormat::F16, 3, 1);
  f16.set_texel(0, 0, 0, {1.0f / 3.0f, 1e6f, 1e-8f});
  EXPECT_EQ(f16.texel(0, 0, 0)[0], 0.333251953125f);  // 0x3555
  EXPECT_EQ(f16.texel(0, 0, 0)[1], kInf);              // overflow
  EXPECT_EQ(f16.texel(0, 0, 0)[2], 0.0f);              // below half the smallest subnormal
}

// Every half value survives a store and load; random floats round like
// Imath's half (round to nearest even).
TEST(TextureFormats, HalfConversionMatchesImath) {
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::F16, 1, 256, 256);
  for (uint32_t b = 0; b < 65536; ++b) {
    half h;
    h.setBits(static_cast<unsigned short>(b));
    t.set_texel(b % 256, b / 256, 0, {static_cast<float>(h), 0, 0, 0});
  }
  for (uint32_t b = 0; b < 65536; ++b) {
    half h;
    h.setBits(static_cast<unsigned short>(b));
    const float want = h, got = t.texel(b % 256, b / 256, 0)[0];
    if (std::isnan(want)) {
      ASSERT_TRUE(std::isnan(got)) << b;
    } else {
      uint32_t wb, gb;
      std::memcpy(&wb, &want, 4), std::memcpy(&gb, &got, 4);
      ASSERT_EQ(wb, gb) << "half bits " << b;
    }
  }
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> bits;
  Texture one = Texture::create(TextureTarget::Tex1D, TexelFormat::F16, 1, 1);
  for (int i = 0; i < 20000; ++i) {
    uint32_t u = bits(rng);
    float f;
    std::memcpy(&f, &u, 4);
    if (std::isnan(f)) continue;
    f = std::ldexp(f, -std::ilogb(f == 0 ? 1.0f : f) + static_cast<int>(u % 48) - 30);  // exponents near the half range
    one.set_texel(0, 0, 0, {f, 0, 0, 0});
    ASSERT_EQ(one.texel(0, 0, 0)[0], static_cast<float>(half(f))) << f;
  }
}

TEST(TextureFormats, MissingChannelsReadZeroZeroZeroOne) {
  for (uint32_t ch = 1; ch <= 4; ++ch) {
    Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::U8, ch, 1, 1);
    t.set_texel(0, 0, 0, {0.2f, 0.4f, 0.6f, 0.8f});
    for (Filter f : {Filter::Nearest, Filter::Linear}) {
      const auto r = lookup(t, sampler(f, Wrap::Repeat), 0.3f, 0.7f);
      EXPECT_FLOAT_EQ(r[0], 51 / 255.0f);
      EXPECT_FLOAT_EQ(r[1], ch > 1 ? 102 / 255.0f : 0.0f);
      EXPECT_FLOAT_EQ(r[2], ch > 2 ? 153 / 255.0f : 0.0f);
      EXPECT_FLOAT_EQ(r[3], ch > 3 ? 204 / 255.0f : 1.0f);
    }
  }
}

// NaN reads like 0 in every mode; +-inf read like 0 in repeat and mirror
// and clamp to the edges in clamp; 1e30 (an even integer) reads like 0 in
// repeat and mirror and like the right edge in clamp.
TEST(TextureSpecialCoordinates, NaNInfHuge) {
  const Texture t = ramp1d();  // 0 1 2 4
  struct Case {
    float s;
    float nearest[3], linear[3];  // repeat, clamp, mirror
  };
  const Case cases[] = {
      {kNaN, {0, 0, 0}, {2, 0, 0}},      {kInf, {0, 4, 0}, {2, 4, 0}},     {-kInf, {0, 0, 0}, {2, 0, 0}},
      {1e30f, {0, 4, 0}, {2, 4, 0}},     {-1e30f, {0, 0, 0}, {2, 0, 0}},
      {std::numeric_limits<float>::max(), {0, 4, 0}, {2, 4, 0}},
      {std::numeric_limits<float>::denorm_min(), {0, 0, 0}, {2, 0, 0}},
  };
  const Wrap wraps[3] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};
  for (const Case& c : cases) {
    for (int w = 0; w < 3; ++w) {
      EXPECT_EQ(lookup(t, sampler(Filter::Nearest, wraps[w]), c.s)[0], c.nearest[w]) << c.s << " wrap " << w;
      EXPECT_EQ(lookup(t, sampler(Filter::Linear, wraps[w]), c.s)[0], c.linear[w]) << c.s << " wrap " << w;
    }
  }
  // -tiny under repeat rounds to 0 (1 - 1e-30 is not a double): texel 0.
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), -1e-30f)[0], 0.0f);
  EXPECT_EQ(lookup(t, sampler(Filter::Nearest, Wrap::Repeat), -1e-5f)[0], 4.0f);

  // Every target, filter and wrap with special values everywhere: no crash,
  // results are texel values (here all finite and within 0..13).
  const float specials[] = {kNaN, kInf, -kInf, 1e30f, -1e30f, 0.0f, -0.0f, 1.0f, 3e38f, -3e38f, 1e-40f};
  Texture tex2 = grid2d();
  Texture tex3 = Texture::create(TextureTarget::Tex3D, TexelFormat::U16, 2, 3, 2, 5);
  Texture texc = Texture::create(TextureTarget::Cube, TexelFormat::F16, 4, 3, 3);
  for (const Texture* tex : {&t, static_cast<const Texture*>(&tex2), static_cast<const Texture*>(&tex3),
                             static_cast<const Texture*>(&texc)}) {
    for (MipFilter mip : {MipFilter::None, MipFilter::Linear}) {
      for (Filter f : {Filter::Nearest, Filter::Linear}) {
        for (Wrap w : wraps) {
          const Sampler s = sampler(f, w, mip);
          for (float a : specials) {
            for (float b : specials) {
              Derivs d;
              d.dx = {a, b, a};
              d.dy = {b, a, 1.0f};
              const float bias = b;
              const auto r = lookup(*tex, s, a, b, a, &d, &bias);
              for (float v : r) EXPECT_TRUE(v >= 0.0f && v <= 13.0f) << a << " " << b;
            }
          }
        }
      }
    }
  }
}

TEST(TextureMips, ChainValues) {
  // 4x4 2D: level 1 averages 2x2 blocks, level 2 the whole image.
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 4, 4);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, y, 0, {static_cast<float>(x + 4 * y), 0, 0, 0});
  EXPECT_EQ(t.levels(), 1u);
  t.build_mips();
  ASSERT_EQ(t.levels(), 3u);
  EXPECT_EQ(t.texel(0, 0, 0, 1)[0], 2.5f);  // (0 + 1 + 4 + 5) / 4
  EXPECT_EQ(t.texel(1, 0, 0, 1)[0], 4.5f);
  EXPECT_EQ(t.texel(0, 1, 0, 1)[0], 10.5f);
  EXPECT_EQ(t.texel(1, 1, 0, 1)[0], 12.5f);
  EXPECT_EQ(t.texel(0, 0, 0, 2)[0], 7.5f);
  EXPECT_THROW(t.texel(2, 0, 0, 1), TextureError);
  EXPECT_THROW(t.texel(0, 0, 0, 3), TextureError);
  // Changing a texel drops the chain; it is rebuilt when needed.
  t.set_texel(0, 0, 0, {4, 0, 0, 0});
  EXPECT_EQ(t.levels(), 1u);
  EXPECT_EQ(t.texel(0, 0, 0, 1)[0], 3.5f);

  // Non-square 8x2: y stops at 1 while x goes on.
  Texture r = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 8, 2);
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 8; ++x) r.set_texel(x, y, 0, {static_cast<float>(x + 8 * y), 0, 0, 0});
  r.build_mips();
  ASSERT_EQ(r.levels(), 4u);
  EXPECT_EQ(r.texel(3, 0, 0, 1)[0], 10.5f);  // (6 + 7 + 14 + 15) / 4
  EXPECT_EQ(r.texel(1, 0, 0, 2)[0], 9.5f);   // (10.5 + 8.5) / 2
  EXPECT_EQ(r.texel(0, 0, 0, 3)[0], 7.5f);

  // Odd size: 1D 5 -> 2 -> 1, area-weighted box over 2.5 texels.
  Texture o = Texture::create(TextureTarget::Tex1D, TexelFormat::F32, 1, 5);
  for (uint32_t x = 0; x < 5; ++x) o.set_texel(x, 0, 0, {static_cast<float>(x), 0, 0, 0});
  o.build_mips();
  ASSERT_EQ(o.levels(), 3u);
  EXPECT_FLOAT_EQ(o.texel(0, 0, 0, 1)[0], 0.8f);  // (0 + 1 + 0.5 * 2) / 2.5
  EXPECT_FLOAT_EQ(o.texel(1, 0, 0, 1)[0], 3.2f);  // (0.5 * 2 + 3 + 4) / 2.5
  EXPECT_FLOAT_EQ(o.texel(0, 0, 0, 2)[0], 2.0f);

  // 3D 2x2x2 -> 1 texel: the mean; cube faces filter separately.
  Texture v = Texture::create(TextureTarget::Tex3D, TexelFormat::U8, 1, 2, 2, 2);
  for (uint32_t i = 0; i < 8; ++i)
    v.set_texel(i & 1, (i >> 1) & 1, i >> 2, {static_cast<float>(i * 10) / 255.0f, 0, 0, 0});
  v.build_mips();
  ASSERT_EQ(v.levels(), 2u);
  EXPECT_EQ(v.texel(0, 0, 0, 1)[0], 35 / 255.0f);
  Texture c = cube2();
  c.build_mips();
  ASSERT_EQ(c.levels(), 2u);
  for (uint32_t f = 0; f < 6; ++f) {
    EXPECT_EQ(c.texel(0, 0, f, 1)[0], static_cast<float>(f));
    EXPECT_EQ(c.texel(0, 0, f, 1)[1], 1.5f);
  }
}

// An 8x8 texture whose levels differ: red = x + 8 y (level 0); level 1 and
// level 2 are its box averages.
Texture lod_texture() {
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 1, 8, 8);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x) t.set_texel(x, y, 0, {static_cast<float>(x * x + 8 * y), 0, 0, 0});
  return t;
}

Derivs scale(float k, uint32_t w = 8, uint32_t h = 8) {  // k texels of level 0 per pixel
  Derivs d;
  d.dx = {k / static_cast<float>(w), 0, 0};
  d.dy = {0, k / static_cast<float>(h), 0};
  return d;
}

TEST(TextureLod, MagnifyMinifyBias) {
  Texture t = lod_texture();
  Sampler s;
  s.mag = Filter::Nearest;
  s.min = Filter::Nearest;
  s.mip = MipFilter::Nearest;
  s.wrap = {Wrap::Clamp, Wrap::Clamp, Wrap::Clamp};
  // Magnification (and lambda 0) never builds the chain.
  const Derivs half_texel = scale(0.5f), one = scale(1.0f);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &half_texel)[0], t.texel(2, 2, 0)[0]);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &one)[0], t.texel(2, 2, 0)[0]);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f)[0], t.texel(2, 2, 0)[0]);  // vertex level: level 0
  EXPECT_EQ(t.levels(), 1u);
  // Mag filter vs min filter: linear minification, nearest magnification.
  Sampler ml = s;
  ml.min = Filter::Linear;
  ml.mip = MipFilter::None;
  const Derivs two = scale(2.0f), four = scale(4.0f);
  EXPECT_EQ(lookup(t, ml, 0.25f, 0.0625f, 0, &half_texel)[0], t.texel(2, 0, 0)[0]);  // nearest
  EXPECT_FLOAT_EQ(lookup(t, ml, 0.25f, 0.0625f, 0, &two)[0],
                  0.5f * (t.texel(1, 0, 0)[0] + t.texel(2, 0, 0)[0]));  // linear, level 0 (mip None)
  EXPECT_EQ(t.levels(), 1u);
  // Minify by 2 and 4: levels 1 and 2.
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &two)[0], t.texel(1, 1, 0, 1)[0]);
  EXPECT_EQ(t.levels(), 4u);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &four)[0], t.texel(0, 0, 0, 2)[0]);
  EXPECT_EQ(lookup(t, s, 0.8f, 0.3f, 0, &four)[0], t.texel(1, 0, 0, 2)[0]);
  const Derivs huge = scale(1e6f);
  EXPECT_EQ(lookup(t, s, 0.8f, 0.3f, 0, &huge)[0], t.texel(0, 0, 0, 3)[0]);
  // rho is the longer of the two derivative vectors (GL), each a Euclidean length.
  Derivs aniso;
  aniso.dx = {1.0f / 8, 0, 0};
  aniso.dy = {0, 4.0f / 8, 0};
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &aniso)[0], t.texel(0, 0, 0, 2)[0]);
  Derivs diag;  // (3, 4) texels: rho 5, lambda 2.32: nearest level 2
  diag.dx = {3.0f / 8, 4.0f / 8, 0};
  diag.dy = {0, 0, 0};
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &diag)[0], t.texel(0, 0, 0, 2)[0]);
  // Nearest mip rounding: lambda <= 0.5 is level 0, above is level 1.
  const Derivs l045 = scale(std::exp2(0.45f)), l055 = scale(std::exp2(0.55f));
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &l045)[0], t.texel(2, 2, 0)[0]);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &l055)[0], t.texel(1, 1, 0, 1)[0]);
  // Bias (TXB): added to lambda; without derivatives (vertex level) lambda = bias.
  const float b1 = 1.0f, b2 = 2.0f, bm = -3.0f;
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &one, &b1)[0], t.texel(1, 1, 0, 1)[0]);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, &four, &bm)[0], t.texel(2, 2, 0)[0]);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, nullptr, &b2)[0], t.texel(0, 0, 0, 2)[0]);
  EXPECT_EQ(lookup(t, s, 0.3f, 0.3f, 0, nullptr, &bm)[0], t.texel(2, 2, 0)[0]);
}

TEST(TextureLod, TrilinearBlend) {
  Texture t = lod_texture();
  Sampler tri;
  tri.mag = tri.min = Filter::Linear;
  tri.mip = MipFilter::Linear;
  tri.wrap = {Wrap::Repeat, Wrap::Repeat, Wrap::Repeat};
  Sampler bil = tri;
  bil.mip = MipFilter::None;
  const Derivs two = scale(2.0f), four = scale(4.0f);
  // Exact levels: lambda 1 and 2 read levels 1 and 2 bilinearly. Check level 1
  // by hand at (0.3, 0.3): level 1 is 4x4, u - 0.5 = 0.7: texels 0, 1 at 0.3/0.7.
  const float x0 = 0.3f * t.texel(0, 0, 0, 1)[0] + 0.7f * t.texel(1, 0, 0, 1)[0];
  const float x1 = 0.3f * t.texel(0, 1, 0, 1)[0] + 0.7f * t.texel(1, 1, 0, 1)[0];
  const float l1 = lookup(t, tri, 0.3f, 0.3f, 0, &two)[0];
  EXPECT_NEAR(l1, 0.3f * x0 + 0.7f * x1, 1e-5f);
  const float l2 = lookup(t, tri, 0.3f, 0.3f, 0, &four)[0];
  // lambda 1.25 (bias 0.25): 3/4 level 1 + 1/4 level 2.
  const float b = 0.25f;
  EXPECT_FLOAT_EQ(lookup(t, tri, 0.3f, 0.3f, 0, &two, &b)[0], 0.75f * l1 + 0.25f * l2);
  const Derivs l15 = scale(std::sqrt(8.0f));  // lambda 1.5 (log2 within an ulp)
  EXPECT_NEAR(lookup(t, tri, 0.3f, 0.3f, 0, &l15)[0], 0.5f * (l1 + l2), 1e-5f);
  // Past the last level: the last level.
  const Derivs far = scale(64.0f);
  EXPECT_FLOAT_EQ(lookup(t, tri, 0.3f, 0.3f, 0, &far)[0], t.texel(0, 0, 0, 3)[0]);
  // Magnification ignores the chain.
  const Derivs mag = scale(0.25f);
  EXPECT_EQ(lookup(t, tri, 0.3f, 0.3f, 0, &mag)[0], lookup(t, bil, 0.3f, 0.3f)[0]);
  // 1D and 3D chains minify too.
  Texture t1 = ramp1d();
  Derivs d1;
  d1.dx = {0.5f, 0, 0};  // two texels
  EXPECT_FLOAT_EQ(lookup(t1, tri, 0.25f, 0, 0, &d1)[0], 0.5f);  // level 1 = (0.5, 3), centre of texel 0
  Texture t3 = Texture::create(TextureTarget::Tex3D, TexelFormat::F32, 1, 2, 2, 2);
  for (uint32_t i = 0; i < 8; ++i) t3.set_texel(i & 1, (i >> 1) & 1, i >> 2, {static_cast<float>(i), 0, 0, 0});
  Derivs d3;
  d3.dx = {0, 0, 1.0f};  // two texels along z
  EXPECT_FLOAT_EQ(lookup(t3, tri, 0.1f, 0.9f, 0.3f, &d3)[0], 3.5f);
}

TEST(TextureLod, CubeDerivatives) {
  Texture t = Texture::create(TextureTarget::Cube, TexelFormat::F32, 1, 4, 4);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 4; ++x) t.set_texel(x, y, f, {static_cast<float>(x + 4 * y + 16 * f), 0, 0, 0});
  const Sampler s = sampler(Filter::Nearest, Wrap::Clamp, MipFilter::Nearest);
  // At +z, s = (x + 1) / 2: ds/dx = dx / 2; 4-texel face: d(x) = 1 is 2 texels.
  Derivs d;
  d.dx = {1.0f, 0, 0};
  d.dy = {0, 1.0f, 0};
  EXPECT_EQ(lookup(t, s, 0.1f, 0.1f, 1.0f, &d)[0], t.texel(1, 0, 4, 1)[0]);
  d.dx = {0.25f, 0, 0};  // half a texel: magnification
  d.dy = {0, 0.25f, 0};
  EXPECT_EQ(lookup(t, s, 0.1f, 0.1f, 1.0f, &d)[0], t.texel(2, 1, 4)[0]);
}

TEST(TextureSample, ActiveLanesOnly) {
  const Texture t = ramp1d();
  Batch b(4);
  for (uint32_t l = 0; l < 4; ++l) b.coord[0][l] = 0.125f + 0.25f * static_cast<float>(l);
  b.active = {1, 0, 1, 0};
  t.sample(sampler(Filter::Nearest, Wrap::Repeat), b.args(false, false, true));
  EXPECT_EQ(b.result(0), (std::array<float, 4>{0, 0, 0, 1}));
  EXPECT_EQ(b.result(1), (std::array<float, 4>{-7, -7, -7, -7}));
  EXPECT_EQ(b.result(2), (std::array<float, 4>{2, 0, 0, 1}));
  EXPECT_EQ(b.out[0][3], -7.0f);
}

TEST(TextureBindingsTest, ErrorsAndDispatch) {
  TextureBindings tb;
  Batch b(1);
  b.coord[0][0] = 0.875f;
  try {
    tb.sample(3, TextureTarget::Tex2D, b.args(false, false));
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    EXPECT_STREQ(e.what(), "texture unit 3 has no texture bound; bind one before drawing");
  }
  tb.bind(3, ramp1d(), sampler(Filter::Nearest, Wrap::Clamp));
  EXPECT_TRUE(tb.bound(3));
  EXPECT_FALSE(tb.bound(2));
  EXPECT_FALSE(tb.bound(100));
  try {
    tb.sample(3, TextureTarget::Cube, b.args(false, false));
    FAIL() << "no throw";
  } catch (const TextureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("1D"), std::string::npos) << m;
    EXPECT_NE(m.find("CUBE"), std::string::npos) << m;
    EXPECT_NE(m.find("unit 3"), std::string::npos) << m;
  }
  tb.sample(3, TextureTarget::Tex1D, b.args(false, false));
  EXPECT_EQ(b.out[0][0], 4.0f);
  // Rebinding replaces the unit.
  tb.bind(3, grid2d(), sampler(Filter::Nearest, Wrap::Clamp));
  b.coord[1][0] = 0.9f;
  tb.sample(3, TextureTarget::Tex2D, b.args(false, false));
  EXPECT_EQ(b.out[0][0], 13.0f);
}

// Copies share the image; concurrent first minifying lookups build one chain.
TEST(TextureMips, ConcurrentLazyBuild) {
  Texture t = lod_texture();
  const Texture copy = t;
  const Sampler s = sampler(Filter::Linear, Wrap::Repeat, MipFilter::Linear);
  std::vector<std::thread> threads;
  std::vector<float> got(4);
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      const Derivs d = scale(3.0f);
      got[static_cast<size_t>(i)] = lookup(copy, s, 0.4f, 0.6f, 0, &d)[0];
    });
  }
  for (auto& th : threads) th.join();
  for (float g : got) EXPECT_EQ(g, got[0]);
  EXPECT_EQ(t.levels(), 4u);
}

}  // namespace

TEST(TextureLimits, AHugeImageIsRefusedNotAllocated) {
  EXPECT_THROW(smash::Texture::create(formats::TextureTarget::Tex3D, smash::TexelFormat::U8, 1, 16384, 16384, 16384),
               smash::TextureError);
  EXPECT_THROW(smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::F32, 4, 16384, 16384),
               smash::TextureError);  // 4 GiB
  EXPECT_NO_THROW(smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::U8, 1, 4096, 4096));
}

// The limit counts the MIP chain a sampler may build (issue 23), and is
// checked from a file's header before any texel is allocated.
TEST(TextureLimits, TheMipChainCountsAgainstTheLimit) {
  using formats::TextureTarget;
  using smash::TexelFormat;
  EXPECT_EQ(smash::texture_bytes_with_mips(TextureTarget::Tex2D, TexelFormat::U8, 1, 4, 4, 1), 16u + 4 + 1);
  EXPECT_EQ(smash::texture_bytes_with_mips(TextureTarget::Tex1D, TexelFormat::U8, 1, 8, 1, 1), 8u + 4 + 2 + 1);
  EXPECT_EQ(smash::texture_bytes_with_mips(TextureTarget::Cube, TexelFormat::F16, 1, 4, 4, 6), 2u * 6 * (16 + 4 + 1));
  EXPECT_EQ(smash::texture_bytes_with_mips(TextureTarget::Tex3D, TexelFormat::U8, 1, 4, 2, 1), 8u + 2 + 1);
  // 16384^2 RGBA u8 is exactly 1 GiB: with its chain it is over the limit.
  try {
    smash::Texture::create(TextureTarget::Tex2D, TexelFormat::U8, 4, 16384, 16384);
    ADD_FAILURE() << "no error";
  } catch (const smash::TextureError& e) {
    EXPECT_NE(std::string(e.what()).find("the image and its MIP chain would need 1431655764 bytes"), std::string::npos)
        << e.what();
  }
}

namespace {

// A PNG made of a signature, an IHDR chunk claiming w x h RGBA u8 and one
// tiny IDAT: a header that lies about the data behind it.
std::vector<uint8_t> lying_png(uint32_t w, uint32_t h) {
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto be32 = [&](std::vector<uint8_t>& v, uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) v.push_back(uint8_t(x >> s));
  };
  auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
    be32(out, uint32_t(data.size()));
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    be32(out, formats::crc32(body));
  };
  std::vector<uint8_t> ihdr;
  be32(ihdr, w);
  be32(ihdr, h);
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, no filter, no interlace
  chunk("IHDR", ihdr);
  chunk("IDAT", {0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
  chunk("IEND", {});
  return out;
}

}  // namespace

TEST(TextureLimits, AnImageHeaderThatLiesIsRefusedBeforeAllocation) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("texture_lies_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto load_error = [&](uint32_t w, uint32_t h) {
    std::string path = (dir / ("lie" + std::to_string(w) + ".png")).string();
    std::vector<uint8_t> png = lying_png(w, h);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    try {
      smash::Texture::load(path, formats::TextureTarget::Tex2D);
    } catch (const smash::TextureError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // 16384^2 RGBA (1 GiB, over the limit with its MIP chain): refused from
  // the header alone.
  std::string huge = load_error(16384, 16384);
  EXPECT_TRUE(huge.find("[image-truncated]") != std::string::npos || huge.find("MIP chain") != std::string::npos)
      << huge;
  // 8192^2 RGBA (256 MiB) in a file of about 70 bytes: more than it can hold.
  std::string e = load_error(8192, 8192);
  EXPECT_NE(e.find("[image-truncated]"), std::string::npos) << e;
  EXPECT_NE(e.find("8192x8192"), std::string::npos) << e;
  // A small lie is caught when the texels are read.
  EXPECT_NE(load_error(64, 64).find("cannot read the texels"), std::string::npos);
  fs::remove_all(dir);
}
