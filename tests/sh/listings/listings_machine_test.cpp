// The paper's listings compiled by libsh and run on the SMASH simulator
// (Reference precision: every operation in fp64), against a direct C++
// evaluation in double of the formulas the paper gives, on random inputs.
//
// Tolerance: outputs are rounded to float once, so the machine and the C++
// formulas agree to a relative 2e-6 (plus 1e-6 absolute near zero) wherever
// the computation is well conditioned; the Julia iteration count is chaotic
// near the boundary of the set, so there it must agree on at least 97% of
// the lanes.
#include <gtest/gtest.h>

#include "formats/semantics/math.h"

#include <cmath>

#include "machine_runner.h"
#include "paper_listings.h"

namespace {

using V3 = std::array<double, 3>;
using V4 = std::array<double, 4>;
using M4 = std::array<double, 16>;  // row-major
using Lane = std::array<float, 4>;

double dot3(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 add(V3 a, V3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 scale(V3 a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
V3 normalize(V3 a) { return scale(a, 1.0 / std::sqrt(dot3(a, a))); }
V4 mul(const M4& m, V4 v) {
  V4 r{};
  for (int i = 0; i < 4; ++i) r[size_t(i)] = m[size_t(i * 4)] * v[0] + m[size_t(i * 4 + 1)] * v[1] + m[size_t(i * 4 + 2)] * v[2] + m[size_t(i * 4 + 3)] * v[3];
  return r;
}
M4 mmul(const M4& a, const M4& b) {
  M4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[size_t(i * 4 + j)] += a[size_t(i * 4 + k)] * b[size_t(k * 4 + j)];
  return r;
}
// The inverse of an affine matrix (linear part L, translation t): L^-1, -L^-1 t.
M4 affine_inverse(const M4& m) {
  double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
  double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  M4 r{};
  r[0] = (e * i - f * h) / det; r[1] = (c * h - b * i) / det; r[2] = (b * f - c * e) / det;
  r[4] = (f * g - d * i) / det; r[5] = (a * i - c * g) / det; r[6] = (c * d - a * f) / det;
  r[8] = (d * h - e * g) / det; r[9] = (b * g - a * h) / det; r[10] = (a * e - b * d) / det;
  for (int k = 0; k < 3; ++k)
    r[size_t(k * 4 + 3)] = -(r[size_t(k * 4)] * m[3] + r[size_t(k * 4 + 1)] * m[7] + r[size_t(k * 4 + 2)] * m[11]);
  r[15] = 1;
  return r;
}
std::vector<float> as_floats(const M4& m) { return std::vector<float>(m.begin(), m.end()); }

void expect_near(double got, double want, const char* what, int lane) {
  EXPECT_NEAR(got, want, 2e-6 * std::fabs(want) + 1e-6) << what << " lane " << lane;
}

struct Scene {
  M4 modelview{}, perspective{};
  V3 light_position{2, 3, 4}, light_color{0.9, 0.8, 0.7};
  std::mt19937 rng{1234};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

  Scene() {
    // A rotation about a random axis, a scale and a translation; a
    // perspective projection.
    double ang = 0.7, s = 1.3;
    V3 ax = normalize({0.3, 0.8, 0.5});
    double c = std::cos(ang), sn = std::sin(ang), t = 1 - c;
    double x = ax[0], y = ax[1], z = ax[2];
    modelview = {s * (t * x * x + c), s * (t * x * y - sn * z), s * (t * x * z + sn * y), 0.5,
                 s * (t * x * y + sn * z), s * (t * y * y + c), s * (t * y * z - sn * x), -0.25,
                 s * (t * x * z - sn * y), s * (t * y * z + sn * x), s * (t * z * z + c), -6.0,
                 0, 0, 0, 1};
    double n = 0.5, f = 20, fy = 1.5;
    perspective = {fy, 0, 0, 0, 0, fy, 0, 0, 0, 0, -(f + n) / (f - n), -2 * f * n / (f - n), 0, 0, -1, 0};
    for (auto& v : modelview) v = double(float(v));  // what the machine holds
    for (auto& v : perspective) v = double(float(v));
  }
  void set_common(shtest::MachineRun& r) {
    r.set("modelview", as_floats(modelview));
    r.set("perspective", as_floats(perspective));
    if (!r.attribute("light_position")) return;  // the Julia set has no lighting
    r.set("light_position", {float(light_position[0]), float(light_position[1]), float(light_position[2])});
    r.set("light_color", {float(light_color[0]), float(light_color[1]), float(light_color[2])});
  }
  Lane lane(double a, double b, int n, double w = 1) {
    Lane l{0, 0, 0, float(w)};
    for (int i = 0; i < n; ++i) l[size_t(i)] = float(uni(a, b));
    return l;
  }
};

V3 v3(const Lane& l) { return {l[0], l[1], l[2]}; }

constexpr uint32_t kLanes = 256;

// 5.1.1's vertex program: the half vector, irradiance and normal of the
// Blinn-Phong model.
struct PhongVertexExpect {
  V3 hv, nv, ec;
  V4 pd;
};
PhongVertexExpect phong_vertex(const Scene& s, V3 nm, V3 pm) {
  V4 pv4 = mul(s.modelview, {pm[0], pm[1], pm[2], 1});
  V3 pv{pv4[0], pv4[1], pv4[2]};
  PhongVertexExpect e;
  e.pd = mul(s.perspective, {pv[0], pv[1], pv[2], 1});
  M4 inv = affine_inverse(s.modelview);
  V3 n{nm[0] * inv[0] + nm[1] * inv[4] + nm[2] * inv[8], nm[0] * inv[1] + nm[1] * inv[5] + nm[2] * inv[9],
       nm[0] * inv[2] + nm[1] * inv[6] + nm[2] * inv[10]};
  e.nv = normalize(n);
  V3 lvv = sub(s.light_position, pv);
  double rsq = 1.0 / dot3(lvv, lvv);
  lvv = scale(lvv, std::sqrt(rsq));
  double ct = std::max(0.0, dot3(e.nv, lvv));
  e.ec = scale(s.light_color, rsq * ct);
  V3 vvv = scale(normalize(pv), -1);
  e.hv = normalize(add(lvv, vvv));
  return e;
}

TEST(ListingsMachine, PhongVertex) {
  listings::Globals g;
  auto shaders = listings::phong(g);
  sh::Artifact a = sh::compile("phong", {shaders.vertex, shaders.fragment});
  shtest::MachineRun r(a);
  Scene s;
  s.set_common(r);
  r.run_host();  // inverse(modelview)
  std::vector<std::vector<Lane>> in(3);
  for (uint32_t l = 0; l < kLanes; ++l) {
    in[0].push_back(s.lane(0, 1, 2));
    in[1].push_back(s.lane(-1, 1, 3));
    in[2].push_back(s.lane(-1, 1, 3));
  }
  smash::Batch b = r.run(0, in, kLanes);
  for (uint32_t l = 0; l < kLanes; ++l) {
    PhongVertexExpect e = phong_vertex(s, v3(in[1][l]), v3(in[2][l]));
    for (int c = 0; c < 3; ++c) {
      expect_near(b.out(0, uint32_t(c), l), e.hv[size_t(c)], "hv", int(l));
      expect_near(b.out(2, uint32_t(c), l), e.nv[size_t(c)], "nv", int(l));
      expect_near(b.out(3, uint32_t(c), l), e.ec[size_t(c)], "ec", int(l));
    }
    for (int c = 0; c < 2; ++c) EXPECT_EQ(b.out(1, uint32_t(c), l), in[0][l][size_t(c)]);
    for (int c = 0; c < 4; ++c) expect_near(b.out(4, uint32_t(c), l), e.pd[size_t(c)], "pd", int(l));
  }
}

// Inputs of a Blinn-Phong fragment: hv near nv so the specular base is
// positive (POW of a negative base is NaN on the machine).
void phong_fragment_inputs(Scene& s, std::vector<std::vector<Lane>>& in) {
  in.assign(6, {});
  for (uint32_t l = 0; l < kLanes; ++l) {
    Lane nv = s.lane(-1, 1, 3);
    Lane hv = nv;
    for (int c = 0; c < 3; ++c) hv[size_t(c)] += float(s.uni(-0.3, 0.3));
    in[0].push_back(hv);
    in[1].push_back(s.lane(0, 1, 2));
    in[2].push_back(nv);
    in[3].push_back(s.lane(0, 1, 3));
    in[4].push_back(s.lane(0, 1, 1));
    in[5].push_back({float(l % 512), float(l / 512), 0, 1});
  }
}

TEST(ListingsMachine, PhongFragment) {
  listings::Globals g;
  auto shaders = listings::phong(g);
  sh::Artifact a = sh::compile("phong", {shaders.vertex, shaders.fragment});
  shtest::MachineRun r(a);
  Scene s;
  r.set("phong_exp", {24.0f});
  r.bind("phong_kd", shtest::solid(formats::TextureTarget::Tex2D, {0.2f, 0.4f, 0.6f, 1}));
  r.bind("phong_ks", shtest::solid(formats::TextureTarget::Tex2D, {0.5f, 0.5f, 0.25f, 1}));
  std::vector<std::vector<Lane>> in;
  phong_fragment_inputs(s, in);
  smash::Batch b = r.run(1, in, kLanes);
  const double kd[3] = {0.2, 0.4, 0.6}, ks[3] = {0.5, 0.5, 0.25};
  for (uint32_t l = 0; l < kLanes; ++l) {
    double spec = std::pow(dot3(normalize(v3(in[0][l])), normalize(v3(in[2][l]))), 24.0);
    for (int c = 0; c < 3; ++c)
      expect_near(b.out(0, uint32_t(c), l), (kd[c] + ks[c] * spec) * in[3][l][size_t(c)], "fc", int(l));
    EXPECT_EQ(b.out(1, 0, l), in[4][l][0]);
    EXPECT_EQ(b.out(2, 0, l), in[5][l][0]);
    EXPECT_EQ(b.out(2, 1, l), in[5][l][1]);
  }
}

TEST(ListingsMachine, ModularPhongSpecializesPerInstance) {
  listings::Globals g;
  listings::Phong p8(g, 8.0, "kd", "ks"), p64(g, 64.0, "kd", "ks");
  sh::Artifact a8 = sh::compile("p8", {p8.shaders().vertex, p8.shaders().fragment});
  sh::Artifact a64 = sh::compile("p64", {p64.shaders().vertex, p64.shaders().fragment});
  EXPECT_NE(a8.smb, a64.smb);
  auto holds = [](const formats::Module& m, float x) {
    for (const auto& c : m.constants)
      for (float v : c)
        if (v == x) return true;
    return false;
  };
  EXPECT_TRUE(holds(a8.module, 8.0f) && !holds(a8.module, 64.0f));
  EXPECT_TRUE(holds(a64.module, 64.0f) && !holds(a64.module, 8.0f));
  // The exponent is compiled in: no attribute for it.
  for (const auto& b : a8.module.attributes) EXPECT_NE(b.name, "phong_exp");
  for (auto [art, exponent] : {std::pair{&a8, 8.0}, std::pair{&a64, 64.0}}) {
    shtest::MachineRun r(*art);
    Scene s;
    r.set("ks", {0.5f, 0.25f, 0.125f});
    r.bind("kd", shtest::solid(formats::TextureTarget::Tex2D, {0.1f, 0.2f, 0.3f, 1}));
    std::vector<std::vector<Lane>> in;
    phong_fragment_inputs(s, in);
    smash::Batch b = r.run(1, in, kLanes);
    const double kd[3] = {0.1, 0.2, 0.3}, ks[3] = {0.5, 0.25, 0.125};
    for (uint32_t l = 0; l < kLanes; ++l) {
      double spec = std::pow(dot3(normalize(v3(in[0][l])), normalize(v3(in[2][l]))), exponent);
      for (int c = 0; c < 3; ++c)
        expect_near(b.out(0, uint32_t(c), l), in[3][l][size_t(c)] * (kd[c] + ks[c] * spec), "fc", int(l));
    }
  }
}

TEST(ListingsMachine, JuliaVertexUsesTheHostProduct) {
  listings::Globals g;
  auto shaders = listings::julia(g);
  sh::Artifact a = sh::compile("julia", {shaders.vertex, shaders.fragment});
  shtest::MachineRun r(a);
  ASSERT_NE(r.attribute("perspective*modelview"), nullptr);
  EXPECT_TRUE(r.attribute("perspective*modelview")->hidden);
  Scene s;
  s.set_common(r);
  r.run_host();
  std::vector<std::vector<Lane>> in(2);
  for (uint32_t l = 0; l < kLanes; ++l) {
    in[0].push_back(s.lane(0, 1, 2));
    in[1].push_back(s.lane(-1, 1, 3));
  }
  smash::Batch b = r.run(0, in, kLanes);
  M4 pm = mmul(s.perspective, s.modelview);
  for (uint32_t l = 0; l < kLanes; ++l) {
    V4 want = mul(pm, {in[1][l][0], in[1][l][1], in[1][l][2], 1});
    for (int c = 0; c < 4; ++c) expect_near(b.out(1, uint32_t(c), l), want[size_t(c)], "pd", int(l));
    EXPECT_EQ(b.out(0, 0, l), in[0][l][0]);
  }
}

TEST(ListingsMachine, JuliaFragment) {
  listings::Globals g;
  auto shaders = listings::julia(g);
  sh::Artifact a = sh::compile("julia", {shaders.vertex, shaders.fragment});
  shtest::MachineRun r(a);
  const double cr = -0.8, ci = 0.156, max_iter = 50, js = 1.0 / 64;
  r.set("julia_c", {float(cr), float(ci)});
  r.set("julia_max_iter", {float(max_iter)});
  r.set("julia_scale", {float(js)});
  r.bind("julia_map", shtest::ramp(formats::TextureTarget::Tex1D, 256), shtest::clamped_linear());
  Scene s;
  std::vector<std::vector<Lane>> in(3);
  for (uint32_t l = 0; l < kLanes; ++l) {
    in[0].push_back(s.lane(-1.6, 1.6, 2));
    in[1].push_back(s.lane(0, 1, 1));
    in[2].push_back({float(l), 0, 0, 1});
  }
  smash::Batch b = r.run(1, in, kLanes);
  int agree = 0;
  for (uint32_t l = 0; l < kLanes; ++l) {
    double x = in[0][l][0], y = in[0][l][1];
    int i = 0;
    while (x * x + y * y < 4.0 && i < max_iter) {
      double re = x * x - y * y + double(float(cr));
      y = 2 * x * y + double(float(ci));
      x = re;
      ++i;
    }
    double want = std::clamp(js * i, 0.5 / 256, 1 - 0.5 / 256);
    agree += std::fabs(b.out(0, 0, l) - want) < 1e-5;
  }
  EXPECT_GE(agree, int(kLanes * 97 / 100)) << agree << " of " << kLanes << " lanes";
}

TEST(ListingsMachine, NoiseFragmentFourAndEightOctaves) {
  listings::Globals g;
  auto v = listings::noise_vertex(g);
  for (int octaves : {4, 8}) {
    auto f = listings::noise_fragment(g, octaves);
    sh::Artifact a = sh::compile("pnm", {v, f});
    shtest::MachineRun r(a);
    const float alpha[8] = {0.05f, 0.025f, 0.0125f, 0.00625f, 0.003f, 0.0015f, 0.0008f, 0.0004f};
    if (octaves == 4) {
      r.set("pnm_alpha", {alpha[0], alpha[1], alpha[2], alpha[3]});
    } else {
      r.set("pnm_alpha0", {alpha[0], alpha[1], alpha[2], alpha[3]});
      r.set("pnm_alpha1", {alpha[4], alpha[5], alpha[6], alpha[7]});
    }
    r.set("phong_exp", {16.0f});
    r.bind("pnm_cd", shtest::ramp(formats::TextureTarget::Tex1D, 256), shtest::clamped_linear());
    r.bind("pnm_cs", shtest::ramp(formats::TextureTarget::Tex1D, 256), shtest::clamped_linear());
    Scene s;
    std::vector<std::vector<Lane>> in(7);
    for (uint32_t l = 0; l < kLanes; ++l) {
      in[0].push_back(s.lane(0.1, 0.3, 4));  // ax
      in[1].push_back(s.lane(0.2, 1.0, 3));  // x, w = 1
      Lane nv = s.lane(-1, 1, 3), hv = nv;
      for (int c = 0; c < 3; ++c) hv[size_t(c)] += float(s.uni(-0.3, 0.3));
      in[2].push_back(hv);
      in[3].push_back(nv);
      in[4].push_back(s.lane(0, 1, 3));
      in[5].push_back(s.lane(0, 1, 1));
      in[6].push_back({float(l), 0, 0, 1});
    }
    smash::Batch b = r.run(1, in, kLanes);
    for (uint32_t l = 0; l < kLanes; ++l) {
      const Lane& x = in[1][l];
      const Lane& ax = in[0][l];
      double u = double(x[0]) * ax[0] + double(x[1]) * ax[1] + double(x[2]) * ax[2] + double(x[3]) * ax[3];
      for (int i = 0; i < octaves; ++i) {
        double k = std::ldexp(1.0, i);
        u += double(alpha[i]) * std::fabs(formats::math::perlin_noise(k * x[0], k * x[1], k * x[2]));
      }
      double t = std::clamp(u, 0.5 / 256, 1 - 0.5 / 256);
      double spec = std::pow(dot3(normalize(v3(in[2][l])), normalize(v3(in[3][l]))), 16.0);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(b.out(0, uint32_t(c), l), (t + t * spec) * in[4][l][size_t(c)], 2e-5)
            << octaves << " octaves, lane " << l;
    }
  }
}

// 5.2: the unrolled (5.2.2) and SH_IF (5.2.3) fragment shaders give the
// same colours, and the SH_IF version skips the lookups of a material that
// is absent.
TEST(ListingsMachine, BrdfUnrolledAndConditionalAgree) {
  listings::Globals g;
  listings::Brdf brdf;
  auto hf0 = listings::brdf_vertex(g);
  sh::Artifact unrolled = sh::compile("hf_u", {hf0, listings::brdf_fragment_unrolled(brdf)});
  sh::Artifact conditional = sh::compile("hf_c", {hf0, listings::brdf_fragment_conditional(brdf)});
  Scene s;
  std::vector<std::vector<Lane>> in(7);
  for (uint32_t l = 0; l < kLanes; ++l) {
    for (int k = 0; k < 3; ++k) {  // directions in the upper hemisphere
      Lane d = s.lane(-0.5, 0.5, 3);
      d[2] = float(s.uni(0.3, 1.0));
      in[size_t(k)].push_back(d);
    }
    in[3].push_back(s.lane(0, 1, 2));
    in[4].push_back(s.lane(0, 1, 3));
    in[5].push_back(s.lane(0, 1, 1));
    in[6].push_back({float(l), 0, 0, 1});
  }
  std::vector<std::vector<float>> colors;
  std::vector<uint64_t> lookups;
  for (const sh::Artifact* a : {&unrolled, &conditional}) {
    shtest::MachineRun r(*a);
    r.set("hf_alpha0", {2.0f, 2.0f, 2.0f});
    r.set("hf_alpha1", {3.0f, 3.0f, 3.0f});
    r.bind("hf_mat0", shtest::solid(formats::TextureTarget::Tex2D, {1, 0, 0, 1}, 1));
    r.bind("hf_mat1", shtest::solid(formats::TextureTarget::Tex2D, {0, 0, 0, 1}, 1));  // absent
    r.bind("hf_p0", shtest::ramp(formats::TextureTarget::Tex2D, 64), shtest::clamped_linear());
    r.bind("hf_q0", shtest::ramp(formats::TextureTarget::Tex2D, 64, true), shtest::clamped_linear());
    r.bind("hf_p1", shtest::solid(formats::TextureTarget::Cube, {0.5f, 0.5f, 0.5f, 1}));
    r.bind("hf_q1", shtest::solid(formats::TextureTarget::Cube, {0.5f, 0.5f, 0.5f, 1}));
    smash::Batch b = r.run(1, in, kLanes);
    std::vector<float> c;
    for (uint32_t l = 0; l < kLanes; ++l)
      for (uint32_t k = 0; k < 3; ++k) c.push_back(b.out(0, k, l));
    colors.push_back(c);
    lookups.push_back(r.stats.texture_lookups);
  }
  // Against the formula: material 0 only, p0 a ramp in s, q0 in t.
  auto parabolic = [](const Lane& v) {
    double w = 2.0 * (v[2] + 1.0);
    return std::array<double, 2>{((7.0 / 8.0) * v[0] + v[2] + 1) / w, ((7.0 / 8.0) * v[1] + v[2] + 1) / w};
  };
  auto clamp_ramp = [](double x) { return std::clamp(x, 0.5 / 64, 1 - 0.5 / 64); };
  for (uint32_t l = 0; l < kLanes; ++l) {
    double p = clamp_ramp(parabolic(in[0][l])[0]) * clamp_ramp(parabolic(in[2][l])[0]);
    double q = clamp_ramp(parabolic(in[1][l])[1]);
    for (int k = 0; k < 3; ++k) {
      double want = 2.0 * p * q * in[4][l][size_t(k)];
      EXPECT_NEAR(colors[0][l * 3 + size_t(k)], want, 1e-5) << "lane " << l;
      EXPECT_NEAR(colors[1][l * 3 + size_t(k)], colors[0][l * 3 + size_t(k)], 1e-6) << "lane " << l;
    }
  }
  EXPECT_LT(lookups[1], lookups[0]);
}

}  // namespace
