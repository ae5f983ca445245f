// Bilinear and trilinear lookups against OpenImageIO's own TextureSystem at
// many random coordinates.
//
// Conventions line up: OIIO also puts texel centres at (i + 0.5) / n, t = 0
// at the top row, and its periodic / clamp / mirror wraps are our repeat /
// clamp-to-edge / mirrored repeat. OIIO computes texel-space coordinates in
// float where we use double, so weights differ by float rounding: bilinear
// agrees to kBilinearTol.
//
// Trilinear differs from GL in how the level blend follows the filter
// width. GL (us): lambda = log2(k) for a footprint of k texels, blend
// frac(lambda) between levels floor(lambda) and floor(lambda) + 1. OIIO
// (texture_lookup_trilinear_mipmap): first level m with k / 2^m <= 1, blend
// 2 k / 2^m - 1 between m - 1 and m, which is linear in k, not in log2(k).
// Both agree at powers of two, so the comparison hands OIIO the footprint
// k' = 2^floor(lambda) (1 + frac(lambda)) that gives its blend the value
// frac(lambda): the same two levels with the same weights. (OIIO takes the
// footprint as max(|ds/dx|, |ds/dy|, |dt/dx|, |dt/dy|) in normalized units
// times the level-0 width, hence a square texture and isotropic derivatives.)
//
// MIP levels: the trilinear comparison runs against an OIIO texture built
// from our own levels (a tiled MIP-mapped OpenEXR file written level by level), so it
// checks level selection, blending and per-level filtering. A second check
// runs against make_texture() with its box filter: for a power-of-two image
// its levels are the same 2x2 averages as ours (to float rounding), which the
// test states as kMakeTextureLevelTol.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include "smash/texture.h"
#include "texture_test_util.h"

namespace {

namespace fs = std::filesystem;
using namespace smash_texture_test;
using formats::TextureTarget;
using smash::Filter;
using smash::MipFilter;
using smash::TexelFormat;
using smash::Wrap;

constexpr float kBilinearTol = 2e-6f;      // values in [0, 1]
constexpr float kTrilinearTol = 2e-6f;      // against our own levels
constexpr float kMakeTextureLevelTol = 1e-6f;  // make_texture's box levels vs ours
constexpr uint32_t kLookups = 1500;

class OiioCompare : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("smash_texture_oiio_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ts_ = texture_system();
  }
  void TearDown() override { fs::remove_all(dir_); }
  // One shared TextureSystem for the whole run, never destroyed: OIIO 2.4's
  // TextureSystem::destroy deletes through a pointer of the wrong type, which
  // AddressSanitizer reports (new-delete-type-mismatch). File names differ per
  // test and per process, so its cache never serves a stale image.
  static OIIO::TextureSystem* texture_system() {
    static OIIO::TextureSystem* ts = [] {
      OIIO::TextureSystem* t = OIIO::TextureSystem::create(true);
      t->attribute("automip", 0);
      t->attribute("unassociatedalpha", 1);  // texels as stored, like Texture::load
      return t;
    }();
    return ts;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
  OIIO::TextureSystem* ts_ = nullptr;
};

Texture random_rgba(uint32_t w, uint32_t h, uint32_t seed) {
  Texture t = Texture::create(TextureTarget::Tex2D, TexelFormat::F32, 4, w, h);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) t.set_texel(x, y, 0, {u(rng), u(rng), u(rng), u(rng)});
  return t;
}

std::vector<float> level_pixels(const Texture& t, uint32_t level, uint32_t w, uint32_t h) {
  std::vector<float> px;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x)
      for (float v : t.texel(x, y, 0, level)) px.push_back(v);
  return px;
}

// Writes our MIP chain as a tiled, MIP-mapped float OpenEXR file (OIIO's
// TIFF writer keeps levels as subimages, not MIP levels).
void write_mip_exr(const Texture& t, const std::string& file) {
  auto out = OIIO::ImageOutput::create(file);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->supports("mipmap"));
  uint32_t w = t.width(), h = t.height();
  for (uint32_t l = 0; l < t.levels(); ++l) {
    OIIO::ImageSpec spec(static_cast<int>(w), static_cast<int>(h), 4, OIIO::TypeDesc::FLOAT);
    spec.tile_width = spec.tile_height = 8;
    spec.attribute("textureformat", "Plain Texture");
    ASSERT_TRUE(out->open(file, spec, l == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendMIPLevel))
        << out->geterror();
    const auto px = level_pixels(t, l, w, h);
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data())) << out->geterror();
    w = std::max(1u, w / 2), h = std::max(1u, h / 2);
  }
  ASSERT_TRUE(out->close());
}

OIIO::TextureOpt::Wrap oiio_wrap(Wrap w) {
  switch (w) {
    case Wrap::Repeat: return OIIO::TextureOpt::WrapPeriodic;
    case Wrap::Clamp: return OIIO::TextureOpt::WrapClamp;
    case Wrap::Mirror: return OIIO::TextureOpt::WrapMirror;
  }
  return OIIO::TextureOpt::WrapPeriodic;
}

TEST_F(OiioCompare, BilinearEveryWrap) {
  const Texture t = random_rgba(16, 8, 1);  // non-square: both axes checked
  t.save(path("plain.tif"));                // plain scanline float TIFF
  const OIIO::ustring file(path("plain.tif"));
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.5f, 2.5f);
  for (Wrap w : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
    Batch b(kLookups);
    for (uint32_t l = 0; l < kLookups; ++l) b.coord[0][l] = u(rng), b.coord[1][l] = u(rng);
    t.sample(sampler(Filter::Linear, w), b.args(false, false));
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = oiio_wrap(w);
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
    float worst = 0;
    for (uint32_t l = 0; l < kLookups; ++l) {
      float r[4];
      ASSERT_TRUE(ts_->texture(file, opt, b.coord[0][l], b.coord[1][l], 0, 0, 0, 0, 4, r)) << ts_->geterror();
      for (int c = 0; c < 4; ++c) {
        worst = std::max(worst, std::fabs(r[c] - b.out[c][l]));
        ASSERT_NEAR(r[c], b.out[c][l], kBilinearTol)
            << "wrap " << static_cast<int>(w) << " at " << b.coord[0][l] << ", " << b.coord[1][l];
      }
    }
    std::printf("bilinear wrap %d: worst difference from OIIO %g\n", static_cast<int>(w), static_cast<double>(worst));
  }
}

// Compares trilinear lookups with OIIO's on `file` (a MIP-mapped version of
// `t`); returns the worst difference.
float compare_trilinear(OIIO::TextureSystem* ts, const Texture& t, const std::string& file, Wrap w, float tol) {
  const float n = static_cast<float>(t.width());
  std::mt19937 rng(3 + static_cast<unsigned>(w));
  std::uniform_real_distribution<float> u(-1.5f, 2.5f);
  std::uniform_real_distribution<float> lam(0.0f, 4.0f);  // 16x16: levels 0..4
  Batch b(kLookups);
  std::vector<float> k_oiio(kLookups);
  for (uint32_t l = 0; l < kLookups; ++l) {
    b.coord[0][l] = u(rng), b.coord[1][l] = u(rng);
    const float lambda = lam(rng);
    const float k = std::exp2(lambda);  // footprint in level-0 texels
    b.ddx[0][l] = k / n, b.ddy[1][l] = k / n;
    // The footprint OIIO needs for the same levels and blend (see the top):
    // from the lambda we will compute, so both sides agree on frac.
    const double lg = std::log2(static_cast<double>(b.ddx[0][l]) * n);
    const double fl = std::floor(lg);
    k_oiio[l] = static_cast<float>(std::exp2(fl) * (1.0 + (lg - fl)));
  }
  Sampler s = sampler(Filter::Linear, w, MipFilter::Linear);
  t.sample(s, b.args(true, false));
  OIIO::TextureOpt opt;
  opt.swrap = opt.twrap = oiio_wrap(w);
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;
  opt.mipmode = OIIO::TextureOpt::MipModeTrilinear;
  const OIIO::ustring name(file);
  float worst = 0;
  for (uint32_t l = 0; l < kLookups; ++l) {
    float r[4];
    const float d = k_oiio[l] / n;
    EXPECT_TRUE(ts->texture(name, opt, b.coord[0][l], b.coord[1][l], d, 0, 0, d, 4, r)) << ts->geterror();
    for (int c = 0; c < 4; ++c) {
      worst = std::max(worst, std::fabs(r[c] - b.out[c][l]));
      EXPECT_NEAR(r[c], b.out[c][l], tol) << "wrap " << static_cast<int>(w) << " at " << b.coord[0][l] << ", "
                                          << b.coord[1][l] << " footprint " << b.ddx[0][l] * n;
      if (std::fabs(r[c] - b.out[c][l]) > tol) return worst;
    }
  }
  return worst;
}

TEST_F(OiioCompare, TrilinearAgainstOurLevels) {
  Texture t = random_rgba(16, 16, 4);
  t.build_mips();
  ASSERT_EQ(t.levels(), 5u);
  write_mip_exr(t, path("ours.exr"));
  for (Wrap w : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
    const float worst = compare_trilinear(ts_, t, path("ours.exr"), w, kTrilinearTol);
    std::printf("trilinear (our levels) wrap %d: worst difference from OIIO %g\n", static_cast<int>(w),
                static_cast<double>(worst));
  }
}

TEST_F(OiioCompare, MakeTextureBoxLevels) {
  Texture t = random_rgba(16, 16, 5);
  t.build_mips();
  const auto px = level_pixels(t, 0, 16, 16);
  OIIO::ImageBuf src(OIIO::ImageSpec(16, 16, 4, OIIO::TypeDesc::FLOAT), const_cast<float*>(px.data()));
  OIIO::ImageSpec config;
  config.attribute("maketx:filtername", "box");
  config.attribute("maketx:constant_color_detect", 0);
  config.attribute("maketx:opaque_detect", 0);
  config.attribute("maketx:monochrome_detect", 0);
  config.attribute("maketx:fileformatname", "tiff");
  const std::string file = path("made.tx");
  ASSERT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, src, file, config))
      << OIIO::geterror();
  // Its levels against ours.
  auto in = OIIO::ImageInput::open(file);
  ASSERT_TRUE(in) << OIIO::geterror();
  float worst = 0;
  uint32_t levels = 0;
  for (int m = 0; in->seek_subimage(0, m); ++m, ++levels) {
    const OIIO::ImageSpec spec = in->spec();
    std::vector<float> theirs(static_cast<size_t>(spec.width) * spec.height * 4);
    ASSERT_TRUE(in->read_image(0, m, 0, 4, OIIO::TypeDesc::FLOAT, theirs.data()));
    ASSERT_LT(static_cast<uint32_t>(m), t.levels());
    const auto ours = level_pixels(t, static_cast<uint32_t>(m), static_cast<uint32_t>(spec.width),
                                   static_cast<uint32_t>(spec.height));
    for (size_t i = 0; i < ours.size(); ++i) worst = std::max(worst, std::fabs(ours[i] - theirs[i]));
  }
  EXPECT_EQ(levels, t.levels());
  std::printf("make_texture box levels: worst difference from ours %g\n", static_cast<double>(worst));
  EXPECT_LE(worst, kMakeTextureLevelTol);
  const float tw = compare_trilinear(ts_, t, file, Wrap::Repeat, kTrilinearTol + kMakeTextureLevelTol);
  std::printf("trilinear (make_texture) worst difference from OIIO %g\n", static_cast<double>(tw));
}

}  // namespace
