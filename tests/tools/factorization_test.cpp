// Tests of examples/tools/factorization.{h,cpp}: the paper's parabolic
// parameterization, the cube face convention, the agreement of the solver's
// bilinear taps with smash's texture sampling, and the recovery of an exactly
// separable BRDF.
#include "factorization.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "smash/texture.h"

namespace bf = brdf_factor;

namespace {

bf::Vec3 unit(double x, double y, double z) { return bf::normalize({x, y, z}); }

double angle(const bf::Vec3& a, const bf::Vec3& b) {
  return std::acos(std::clamp(bf::dot(bf::normalize(a), bf::normalize(b)), -1.0, 1.0));
}

}  // namespace

TEST(Parabolic, MatchesThePapersFormula) {
  auto st = bf::parabolic_coord({0, 0, 1});
  EXPECT_DOUBLE_EQ(st[0], 0.5);
  EXPECT_DOUBLE_EQ(st[1], 0.5);
  st = bf::parabolic_coord({1, 0, 0});  // ((7/8) + 1) / 2, 1 / 2
  EXPECT_DOUBLE_EQ(st[0], 0.9375);
  EXPECT_DOUBLE_EQ(st[1], 0.5);
  st = bf::parabolic_coord({0, -1, 0});
  EXPECT_DOUBLE_EQ(st[0], 0.5);
  EXPECT_DOUBLE_EQ(st[1], 0.0625);
  const bf::Vec3 v = unit(1, 2, 3);
  st = bf::parabolic_coord(v);
  EXPECT_NEAR(st[0], (0.875 * v[0] + v[2] + 1) / (2 * (v[2] + 1)), 1e-15);
  EXPECT_NEAR(st[1], (0.875 * v[1] + v[2] + 1) / (2 * (v[2] + 1)), 1e-15);
}

TEST(Parabolic, InverseRoundTripsOverTheHemisphere) {
  for (const auto& pr : bf::sample_pairs(200, 3)) {
    const auto st = bf::parabolic_coord(pr.v);
    const bf::Vec3 d = bf::parabolic_direction(st[0], st[1]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(d[c], pr.v[c], 1e-12);
    // The upper hemisphere stays inside the disc of radius 7/16.
    EXPECT_LE(std::hypot(st[0] - 0.5, st[1] - 0.5), 7.0 / 16.0 + 1e-12);
  }
}

TEST(Parabolic, TexelCentreReadsOneTexel) {
  const bf::MapLayout layout{bf::MapKind::Parabolic, 16};
  for (int j = 3; j < 13; j += 3) {
    for (int i = 2; i < 14; i += 4) {
      const bf::Vec3 d = bf::parabolic_direction((i + 0.5) / 16, (j + 0.5) / 16);
      bf::Tap taps[4];
      const int n = layout.taps(d, taps);
      ASSERT_GE(n, 1);
      int best = 0;
      for (int k = 1; k < n; ++k) {
        if (taps[k].weight > taps[best].weight) best = k;
      }
      EXPECT_EQ(taps[best].index, j * 16 + i);  // row j is t
      EXPECT_NEAR(taps[best].weight, 1.0, 1e-9);
    }
  }
}

TEST(Cube, FacesFollowTheOpenGLTable) {
  EXPECT_EQ(bf::cube_coord({1, 0, 0}).face, 0);
  EXPECT_EQ(bf::cube_coord({-1, 0, 0}).face, 1);
  EXPECT_EQ(bf::cube_coord({0, 1, 0}).face, 2);
  EXPECT_EQ(bf::cube_coord({0, -1, 0}).face, 3);
  EXPECT_EQ(bf::cube_coord({0, 0, 1}).face, 4);
  EXPECT_EQ(bf::cube_coord({0, 0, -1}).face, 5);
  // +z: s grows with x, t grows with -y.
  const auto c = bf::cube_coord({0.5, 0.25, 1});
  EXPECT_EQ(c.face, 4);
  EXPECT_DOUBLE_EQ(c.s, 0.75);
  EXPECT_DOUBLE_EQ(c.t, 0.375);
  for (int f = 0; f < 6; ++f) {
    const auto back = bf::cube_coord(bf::cube_direction(f, 0.2, 0.7));
    EXPECT_EQ(back.face, f);
    EXPECT_NEAR(back.s, 0.2, 1e-12);
    EXPECT_NEAR(back.t, 0.7, 1e-12);
  }
}

TEST(Cube, SmoothnessStencilsJoinNeighbouringTexels) {
  const int n = 8;
  const bf::MapLayout layout{bf::MapKind::Cube, n};
  auto centre = [&](int index) {
    const int f = index / (n * n), j = (index / n) % n, i = index % n;
    return bf::cube_direction(f, (i + 0.5) / n, (j + 0.5) / n);
  };
  const auto st = layout.smoothness_stencils();
  EXPECT_EQ(st.size(), static_cast<size_t>(2 * 6 * n * n));
  for (const auto& s : st) {
    // Neighbours are about one texel (at most ~2 / n radians) away.
    EXPECT_LT(angle(centre(s[0]), centre(s[1])), 2.5 / n);
    EXPECT_LT(angle(centre(s[2]), centre(s[1])), 2.5 / n);
    EXPECT_NE(s[0], s[1]);
    EXPECT_NE(s[2], s[1]);
  }
}

// The solver's taps, the written image and smash's sampler agree: the
// factored value computed from the taps equals the one a renderer reads from
// the texture (parabolic and cube, so orientation and face order match). The
// tolerance covers the shader's float coordinates (the taps use double).
TEST(Factor, TapsAgreeWithSmashSampling) {
  bf::BrdfParams bp;
  const bf::Brdf brdf = bf::make_brdf(bp);
  bf::FactorOptions opt;
  opt.samples = 3000;
  const auto pairs = bf::sample_pairs(opt.samples, 5);
  const auto test = bf::sample_pairs(2000, 6);
  for (const auto kind : {bf::MapKind::Parabolic, bf::MapKind::Cube}) {
    const bf::Factor f = bf::factor(brdf, {kind, kind == bf::MapKind::Parabolic ? 16 : 8}, pairs, opt);
    const auto shaded = bf::shade(bf::to_texture(f, 'p'), bf::to_texture(f, 'q'), kind, f.alpha, test);
    for (size_t k = 0; k < test.size(); ++k) {
      const bf::Rgb e = bf::evaluate(f, test[k].v, test[k].l);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(shaded[k][c], e[c], 2e-3 * e[c] + 1e-9) << "pair " << k;
    }
  }
}

TEST(Factor, SavedFilesLoadWithTheSameLayout) {
  bf::FactorOptions opt;
  opt.samples = 2000;
  const auto pairs = bf::sample_pairs(opt.samples, 8);
  const bf::Brdf brdf = bf::make_brdf(bf::BrdfParams{});
  const auto dir = std::filesystem::temp_directory_path() / ("factorization_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const auto kind : {bf::MapKind::Parabolic, bf::MapKind::Cube}) {
    const bf::Factor f = bf::factor(brdf, {kind, 8}, pairs, opt);
    const std::string path = (dir / (kind == bf::MapKind::Cube ? "q_cube.exr" : "q_parabolic.exr")).string();
    bf::to_texture(f, 'q').save(path);
    const auto target = kind == bf::MapKind::Cube ? formats::TextureTarget::Cube : formats::TextureTarget::Tex2D;
    const smash::Texture t = smash::Texture::load(path, target);
    ASSERT_EQ(t.width(), 8u);
    const uint32_t faces = kind == bf::MapKind::Cube ? 6 : 1;
    ASSERT_EQ(t.depth(), faces);
    for (uint32_t z = 0; z < faces; ++z) {
      for (uint32_t j = 0; j < 8; ++j) {
        for (uint32_t i = 0; i < 8; ++i) {
          const size_t o = ((z * 8 + j) * 8 + i) * 3;
          EXPECT_EQ(t.texel(i, j, z)[1], f.q[o + 1]);
        }
      }
    }
  }
  std::filesystem::remove_all(dir);
}

// f = a(v) b(h) a(l) is exactly of the factored form: the fit recovers it.
// a and b are exponentials of linear functions of the parabolic coordinates,
// which bilinear interpolation of the log texels reproduces exactly.
TEST(Factor, RecoversAnExactlySeparableBrdf) {
  bf::BrdfParams bp;
  bp.model = "separable";
  const bf::Brdf brdf = bf::make_brdf(bp);
  bf::FactorOptions opt;
  opt.samples = 4000;
  const auto pairs = bf::sample_pairs(opt.samples, 11);
  const auto test = bf::sample_pairs(4000, 12);
  for (const int refine : {0, 2}) {
    opt.refine = refine;
    const bf::Factor par = bf::factor(brdf, {bf::MapKind::Parabolic, 16}, pairs, opt);
    const auto ep = bf::compare(brdf, test, bf::shade(bf::to_texture(par, 'p'), bf::to_texture(par, 'q'),
                                                      bf::MapKind::Parabolic, par.alpha, test));
    // Measured: 0.0074 (refine 0) and 0.0020 (refine 2): what is left is the
    // difference between interpolating log texels (the linear fit's model)
    // and interpolating texels (the lookup), plus the smoothness term's pull.
    EXPECT_LT(ep.relative_rms, 0.015) << "refine " << refine;
    EXPECT_LT(ep.log_rms, 0.015) << "refine " << refine;
    const bf::Factor cube = bf::factor(brdf, {bf::MapKind::Cube, 8}, pairs, opt);
    const auto ec = bf::compare(brdf, test, bf::shade(bf::to_texture(cube, 'p'), bf::to_texture(cube, 'q'),
                                                      bf::MapKind::Cube, cube.alpha, test));
    EXPECT_LT(ec.relative_rms, 0.025) << "refine " << refine;  // measured 0.012
    // The factors are normalized: the largest sampled texel is 1.
    float pmax = 0, qmax = 0;
    for (float x : par.p) pmax = std::max(pmax, x);
    for (float x : par.q) qmax = std::max(qmax, x);
    EXPECT_FLOAT_EQ(pmax, 1.0f);
    EXPECT_FLOAT_EQ(qmax, 1.0f);
    std::printf("separable, refine %d: parabolic 16x16 relative RMS %.5f (log %.5f), cube 8x8x6 %.5f\n", refine,
                ep.relative_rms, ep.log_rms, ec.relative_rms);
  }
}

TEST(Brdf, RejectsBadParameters) {
  bf::BrdfParams bp;
  bp.model = "phong";
  EXPECT_THROW(bf::make_brdf(bp), std::invalid_argument);
  bp.model = "ashikhmin-shirley";
  bp.nu = -1;
  EXPECT_THROW(bf::make_brdf(bp), std::invalid_argument);
  bp.nu = 10;
  bp.rs = {0, 0, 0};
  EXPECT_THROW(bf::make_brdf(bp), std::invalid_argument);
}

TEST(Brdf, AshikhminShirleyIsReciprocalAndPeaksAtTheMirror) {
  bf::BrdfParams bp;
  const bf::Brdf f = bf::make_brdf(bp);
  const bf::Vec3 v = unit(0.3, 0.2, 0.9), l = unit(-0.1, 0.4, 0.8);
  EXPECT_NEAR(f(v, l)[0], f(l, v)[0], 1e-12 * f(v, l)[0]);
  const bf::Vec3 mirror = {-v[0], -v[1], v[2]};
  EXPECT_GT(f(v, mirror)[0], f(v, unit(-v[0], -v[1] + 0.1, v[2]))[0]);
  // Anisotropy: with nv > nu the lobe is narrower along y.
  EXPECT_GT(f(v, unit(-v[0] + 0.1, -v[1], v[2]))[0], f(v, unit(-v[0], -v[1] + 0.1, v[2]))[0]);
}
