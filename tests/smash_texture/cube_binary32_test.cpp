// The binary32 cube rule of accurate, fast and half (SPEC 7.6, "Cube
// maps"; texture/lod.h) against the exact rule stated again here in double:
// the face the selection picks (the same for every direction, ties, signed
// zeros, NaN and inf included), the face coordinates, their derivatives and
// lambda within the bounds of SPEC 7.6 over random directions of every face,
// next to the edges and corners; then through the samplers: on directions
// and derivatives where both rules are exact, the modes give the same bits.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>

#include "texture/lod.h"
#include "texture/texture_data.h"
#include "texture_test_util.h"

namespace {

using namespace smash_texture_test;
using formats::TextureTarget;
using smash::Filter;
using smash::MipFilter;
using smash::Precision;
using smash::TexelFormat;
using smash::Wrap;

// The exact rule as SPEC 7.6 and the OpenGL table state it: the major axis
// (ties to x, then y; a comparison with NaN false), sc, tc, ma, in double.
struct ExactFace {
  uint32_t face = 0;
  double sc = 0, tc = 0, ma = 0, sgn = 1;  // sgn: the sign of r[major] (d|ma| = sgn d ma)
  int major = 0, s_axis = 0, t_axis = 0;
  double s_sign = 1, t_sign = 1;
};

ExactFace exact_face(const float (&r)[3]) {
  const double x = r[0], y = r[1], z = r[2];
  ExactFace f;
  if (std::fabs(x) >= std::fabs(y) && std::fabs(x) >= std::fabs(z)) {
    f.major = 0;
    if (x < 0) f.face = 1, f.s_axis = 2, f.s_sign = +1, f.t_axis = 1, f.t_sign = -1;  // -x: +rz, -ry
    else f.face = 0, f.s_axis = 2, f.s_sign = -1, f.t_axis = 1, f.t_sign = -1;        // +x: -rz, -ry
  } else if (std::fabs(y) >= std::fabs(z)) {
    f.major = 1;
    if (y < 0) f.face = 3, f.s_axis = 0, f.s_sign = +1, f.t_axis = 2, f.t_sign = -1;  // -y: +rx, -rz
    else f.face = 2, f.s_axis = 0, f.s_sign = +1, f.t_axis = 2, f.t_sign = +1;        // +y: +rx, +rz
  } else {
    f.major = 2;
    if (z < 0) f.face = 5, f.s_axis = 0, f.s_sign = -1, f.t_axis = 1, f.t_sign = -1;  // -z: -rx, -ry
    else f.face = 4, f.s_axis = 0, f.s_sign = +1, f.t_axis = 1, f.t_sign = -1;        // +z: +rx, -ry
  }
  f.sgn = r[f.major] < 0 ? -1 : 1;
  f.ma = std::fabs(double(r[f.major]));
  f.sc = f.s_sign * r[f.s_axis], f.tc = f.t_sign * r[f.t_axis];
  return f;
}

// The exact rule's face derivatives (quotient rule, the products exact in
// double: 24-bit significands) of direction derivatives d[k].
void exact_derivatives(const ExactFace& f, const float (&d)[2][3], double (&ds)[2], double (&dt)[2]) {
  for (int k = 0; k < 2; ++k) {
    const double dsc = f.s_sign * d[k][f.s_axis], dtc = f.t_sign * d[k][f.t_axis], dma = f.sgn * d[k][f.major];
    ds[k] = 0.5 * (dsc * f.ma - f.sc * dma) / (f.ma * f.ma);
    dt[k] = 0.5 * (dtc * f.ma - f.tc * dma) / (f.ma * f.ma);
  }
}

smash::lod32::CubeLane lane32(const float (&r)[3], const float (&d)[2][3], float bias, const float (&size)[3]) {
  return smash::lod32::cube_lane<true>(r, d, bias, size);
}

// A direction component: the face's edges and corners (|r[i]| equal or an
// ulp or a few apart), the signed zeros, and magnitudes of every exponent a
// render meets.
float random_component(std::mt19937& rng, float near) {
  std::uniform_int_distribution<int> kind(0, 9);
  const float sign = kind(rng) < 5 ? 1.0f : -1.0f;
  switch (kind(rng)) {
    case 0: return sign * near;                                                   // a tie
    case 1: return sign * std::nextafter(near, kind(rng) < 5 ? 0.0f : kInf);      // an ulp off
    case 2: return sign * near * (1.0f + std::ldexp(float(kind(rng)), -20));        // a few ulps off
    case 3: return kind(rng) < 5 ? 0.0f : -0.0f;
    default:
      return sign * std::ldexp(std::uniform_real_distribution<float>(1.0f, 2.0f)(rng),
                               std::uniform_int_distribution<int>(-20, 20)(rng));
  }
}

// A direction derivative: zero, or of every exponent from 2^-30 to 2^4.
float random_direction_derivative(std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 9);
  if (kind(rng) == 0) return 0.0f;
  const float m = std::ldexp(std::uniform_real_distribution<float>(1.0f, 2.0f)(rng),
                             std::uniform_int_distribution<int>(-30, 4)(rng));
  return kind(rng) < 5 ? m : -m;
}

TEST(TextureCubeBinary32, FaceSelectionIsTheExactRules) {
  // Ties, signed zeros, NaN and inf directions, and what the table picks.
  const float z = 0.0f, nz = -0.0f, inf = kInf, nan = kNaN;
  const float special[] = {z, nz, 1.0f, -1.0f, 2.0f, -0.5f, inf, -inf, nan, 1e-40f, -1e-40f, 3e38f};
  uint64_t compared = 0;
  uint32_t faces[6] = {};
  const float d[2][3] = {};
  for (float x : special)
    for (float y : special)
      for (float w : special) {
        const float r[3] = {x, y, w};
        const ExactFace e = exact_face(r);
        const smash::CubeProjection p = smash::cube_project<false>(r, d);
        ASSERT_EQ(p.face, e.face) << "direction (" << x << ", " << y << ", " << w << ")";
        // The face axes' components: the same values (NaN as NaN).
        const auto same = [](double a, float b) { return std::isnan(a) ? std::isnan(b) : a == double(b); };
        EXPECT_TRUE(same(e.sc, p.sc) && same(e.tc, p.tc) && same(e.ma, p.ma))
            << "direction (" << x << ", " << y << ", " << w << ")";
        ++faces[p.face], ++compared;
      }
  EXPECT_EQ(compared, 12u * 12 * 12);
  for (uint32_t f : faces) EXPECT_GT(f, 50u);
  // The ties by hand (x before y before z) and the signs of zero.
  const float ties[][3] = {{1, 1, 1}, {-1, 1, 1}, {0, 1, 1}, {0, -1, -1}, {1, 0, -1}, {nz, nz, -1},
                           {nz, 0, 0}, {0, nz, 0}, {nan, 0, 0}, {nan, nan, 1}, {inf, inf, -inf}, {0, -inf, inf}};
  const uint32_t tie_face[] = {0, 1, 2, 3, 0, 5, 0, 0, 2, 4, 0, 3};
  for (size_t i = 0; i < std::size(ties); ++i) EXPECT_EQ(smash::cube_project<false>(ties[i], d).face, tie_face[i]) << i;

  // Through both samplers in every mode (the exact rule's select_face in
  // reference, cube_project in the others): a texture whose faces are
  // constant reads the face the table picks for each of those directions.
  Texture constant = Texture::create(TextureTarget::Cube, TexelFormat::U8, 1, 4, 4, 6);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 4; ++x) constant.set_texel(x, y, f, {static_cast<float>(f) / 5.0f, 0, 0, 0});
  Batch want(12 * 12 * 12);
  uint32_t l = 0;
  for (float x : special)
    for (float y : special)
      for (float w : special) want.coord[0][l] = x, want.coord[1][l] = y, want.coord[2][l] = w, ++l;
  const Sampler s = sampler(Filter::Linear, Wrap::Repeat);
  const smash::SamplePlan plan = smash::plan_sampler(*constant.data, s);
  for (Precision mode : {Precision::Reference, Precision::Accurate, Precision::Fast, Precision::Half}) {
    Batch planned(want.lanes), reference(want.lanes);
    planned.coord = reference.coord = want.coord;
    smash::sample_planned(*constant.data, plan, planned.args(false, false, false, mode));
    smash::sample_reference(*constant.data, s, reference.args(false, false, false, mode));
    for (uint32_t k = 0; k < want.lanes; ++k) {
      const float r[3] = {want.coord[0][k], want.coord[1][k], want.coord[2][k]};
      const float face = static_cast<float>(exact_face(r).face) / 5.0f;
      ASSERT_EQ(planned.out[0][k], face) << "direction (" << r[0] << ", " << r[1] << ", " << r[2] << "), mode "
                                         << smash::precision_name(mode);
      ASSERT_EQ(reference.out[0][k], face) << "direction (" << r[0] << ", " << r[1] << ", " << r[2] << "), mode "
                                           << smash::precision_name(mode);
    }
  }
}

// SPEC 7.6: |s_32 - s| <= 2^-24 (|q| / 2 + s_32), q = sc / ma, s the real
// value; the derivatives within 2^-23 (1 + 2^-20) (|ds| + |q dma| / (2 ma));
// lambda within 2^-20 (1 + |log2 rho|) + 2^-24 |lambda_32| + (1 + 2^-20)
// |log2(1 - delta)|, delta = 2^-23 (1 + 2^-20) (1 + kappa).
TEST(TextureCubeBinary32, WithinTheStatedBoundsOfTheExactRule) {
  std::mt19937 rng(1225);
  const float sizes[] = {1, 4, 16, 64, 256, 1000, 2048};
  std::uniform_int_distribution<size_t> size_of(0, std::size(sizes) - 1);
  std::uniform_int_distribution<int> axis_of(0, 2), kind(0, 7);
  double worst_s = 0, worst_d = 0, worst_lambda = 0;  // the largest error / bound
  long compared = 0, lambdas = 0;
  uint32_t faces[6] = {};
  for (int i = 0; i < 200000; ++i) {
    // A major component and two others, one often on or next to a tie.
    float r[3];
    const int major = axis_of(rng);
    const float m = std::ldexp(std::uniform_real_distribution<float>(1.0f, 2.0f)(rng),
                               std::uniform_int_distribution<int>(-20, 20)(rng));
    for (int c = 0; c < 3; ++c) r[c] = random_component(rng, m);
    r[major] = kind(rng) < 4 ? m : -m;
    float d[2][3];
    for (auto& row : d)
      for (float& v : row) v = random_direction_derivative(rng);
    if (kind(rng) == 0)  // a radial derivative (along r): the face coordinates barely move
      for (int c = 0; c < 3; ++c) d[0][c] = r[c] * 0x1p-6f;
    const float size = sizes[size_of(rng)], size3[3] = {size, size, 1.0f};
    const float bias = kind(rng) < 5 ? 0.0f : std::uniform_real_distribution<float>(-2.0f, 2.0f)(rng);

    const ExactFace e = exact_face(r);
    const smash::lod32::CubeLane lane = lane32(r, d, bias, size3);
    ASSERT_EQ(lane.face, e.face);
    ++faces[lane.face];
    // Face coordinates.
    const double q[2] = {e.sc / e.ma, e.tc / e.ma};
    const float st32[2] = {lane.s, lane.t};
    for (int a = 0; a < 2; ++a) {
      const double s = 0.5 * (q[a] + 1.0);
      const double bound = 0x1p-24 * (std::fabs(q[a]) / 2 + st32[a]) + 0x1p-50;
      const double err = std::fabs(double(st32[a]) - s);
      ASSERT_LE(err, bound) << "s/t " << a << " of (" << r[0] << ", " << r[1] << ", " << r[2] << ")";
      worst_s = std::max(worst_s, err / bound);
    }
    // Derivatives.
    float dd[2][3];
    smash::lod32::cube_derivatives(smash::cube_project<true>(r, d), dd);
    double ds[2], dt[2];
    exact_derivatives(e, d, ds, dt);
    double radial[2][2];  // [k][s, t]: |q dma| / (2 ma), in texels below
    for (int k = 0; k < 2; ++k) {
      const double dma = std::fabs(double(d[k][e.major]));
      const double exact[2] = {ds[k], dt[k]};
      for (int a = 0; a < 2; ++a) {
        radial[k][a] = std::fabs(q[a]) * dma / (2 * e.ma);
        const double bound = 0x1p-23 * (1 + 0x1p-20) * (std::fabs(exact[a]) + radial[k][a]) * (1 + 0x1p-48);
        const double err = std::fabs(double(dd[k][a]) - exact[a]);
        ASSERT_LE(err, bound) << "d" << (a ? "t" : "s") << "/d" << (k ? "y" : "x") << " of (" << r[0] << ", "
                              << r[1] << ", " << r[2] << ")";
        if (bound > 0) worst_d = std::max(worst_d, err / bound);
      }
    }
    ++compared;
    // lambda, where rho is in the LOD rule's range and kappa keeps delta < 1/2.
    double rho = 0, longest_radial = 0;
    for (int k = 0; k < 2; ++k) {
      rho = std::max(rho, std::hypot(ds[k] * size, dt[k] * size));
      longest_radial = std::max(longest_radial, std::hypot(radial[k][0] * size, radial[k][1] * size));
    }
    if (!(rho >= 0x1p-63 && rho < 0x1p63)) continue;
    const double delta = 0x1p-23 * (1 + 0x1p-20) * (1 + longest_radial / rho);
    if (!(delta < 0.5)) continue;
    const double lambda = double(bias) + std::log2(rho);
    const double bound = 0x1p-20 * (1 + std::fabs(std::log2(rho))) + 0x1p-24 * std::fabs(double(lane.lambda)) +
                         (1 + 0x1p-20) * std::fabs(std::log2(1 - delta)) + 0x1p-50 * (1 + std::fabs(lambda));
    const double err = std::fabs(double(lane.lambda) - lambda);
    ASSERT_LE(err, bound) << "lambda of (" << r[0] << ", " << r[1] << ", " << r[2] << "), size " << size << ": "
                          << lane.lambda << " against " << lambda;
    worst_lambda = std::max(worst_lambda, err / bound);
    ++lambdas;
  }
  EXPECT_GT(lambdas, 150000);
  for (uint32_t f : faces) EXPECT_GT(f, 20000u);
  std::printf("binary32 cube rule: largest error / stated bound: s, t %.3f, derivatives %.3f (%ld lanes), lambda "
              "%.3f (%ld lanes)\n",
              worst_s, worst_d, compared, worst_lambda, lambdas);
}

// A zero direction reads the centre with zero derivatives (lambda -inf:
// magnification), as in the exact rule; an infinite major component reads
// the centre of its face (the exact rule's derivatives are NaN there, the
// binary32 rule's 0 or NaN: both magnify).
TEST(TextureCubeBinary32, ZeroAndInfiniteDirections) {
  const float size[3] = {16, 16, 1};
  const float d[2][3] = {{1, 2, 3}, {-1, 0.5f, 0}};
  const float zero[3] = {0, -0.0f, 0};
  const smash::lod32::CubeLane z = lane32(zero, d, 3.0f, size);
  EXPECT_EQ(z.face, 0u);
  EXPECT_EQ(z.s, 0.5f);
  EXPECT_EQ(z.t, 0.5f);
  EXPECT_EQ(z.lambda, -kInf);
  const float far[3] = {1, -kInf, 2};
  const smash::lod32::CubeLane f = lane32(far, d, 3.0f, size);
  EXPECT_EQ(f.face, 3u);
  EXPECT_EQ(f.s, 0.5f);
  EXPECT_EQ(f.t, 0.5f);
  EXPECT_LE(f.lambda, 0.0f);
}

// Through the samplers: directions whose components are 0, +-1/2, +-1, +-2,
// +-inf or NaN, and derivatives 0, -1/4, 1, 4, +-inf or NaN, where both rules
// compute their face coordinates and derivatives exactly; a sampler whose
// min and mag filters differ (no MIP filter), so that lambda chooses the
// filter: the reference mode's and the binary32 modes' lookups give the same
// bits, on the specialized and the reference sampler.
TEST(TextureCubeBinary32, SpecialDirectionsSampleAsTheExactRule) {
  std::mt19937 rng(77);
  Texture t = Texture::create(TextureTarget::Cube, TexelFormat::F32, 2, 8, 8, 6);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t y = 0; y < 8; ++y)
      for (uint32_t x = 0; x < 8; ++x)
        t.set_texel(x, y, f, {std::uniform_real_distribution<float>(0, 1)(rng), float(f), 0, 0});
  const float values[] = {0.0f, -0.0f, 0.5f, -0.5f, 1.0f, -1.0f, 2.0f, -2.0f, kInf, -kInf, kNaN};
  const float derivs[] = {0.0f, -0.25f, 1.0f, 4.0f, kInf, -kInf, kNaN, 0.0f, 1.0f, -0.25f};
  std::uniform_int_distribution<size_t> value_of(0, std::size(values) - 1), deriv_of(0, std::size(derivs) - 1);
  for (Filter mag : {Filter::Nearest, Filter::Linear}) {
    Sampler s = sampler(mag, Wrap::Repeat);
    s.min = mag == Filter::Nearest ? Filter::Linear : Filter::Nearest;
    const smash::SamplePlan plan = smash::plan_sampler(*t.data, s);
    Batch exact(200);
    for (uint32_t l = 0; l < exact.lanes; ++l) {
      for (int c = 0; c < 3; ++c) {
        exact.coord[c][l] = values[value_of(rng)];
        exact.ddx[c][l] = derivs[deriv_of(rng)] / 8.0f, exact.ddy[c][l] = derivs[deriv_of(rng)] / 8.0f;
      }
    }
    smash::sample_reference(*t.data, s, exact.args(true, false, false, Precision::Reference));
    for (Precision mode : {Precision::Accurate, Precision::Fast, Precision::Half}) {
      Batch planned(exact.lanes), reference(exact.lanes);
      planned.coord = reference.coord = exact.coord;
      planned.ddx = reference.ddx = exact.ddx;
      planned.ddy = reference.ddy = exact.ddy;
      smash::sample_planned(*t.data, plan, planned.args(true, false, false, mode));
      smash::sample_reference(*t.data, s, reference.args(true, false, false, mode));
      for (uint32_t l = 0; l < exact.lanes; ++l)
        for (int c = 0; c < 4; ++c) {
          const uint32_t want = std::bit_cast<uint32_t>(exact.out[c][l]);
          ASSERT_EQ(std::bit_cast<uint32_t>(reference.out[c][l]), want)
              << "lane " << l << " channel " << c << ": direction (" << exact.coord[0][l] << ", "
              << exact.coord[1][l] << ", " << exact.coord[2][l] << "), mode " << smash::precision_name(mode);
          ASSERT_EQ(std::bit_cast<uint32_t>(planned.out[c][l]), want) << "lane " << l << " channel " << c;
        }
    }
  }
}

}  // namespace
