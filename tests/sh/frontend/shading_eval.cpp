// The shading functions of sh/shading.h (and mix), compiled by libsh and
// run on the SMASH simulator, for shading_numpy_test.py, which computes the
// expected values with numpy and compares. Prints JSON: per case, its
// name, the inputs of every lane (three 4-tuples, as float) and the output
// of every lane in reference and accurate precision.
//
// The inputs are random (a fixed seed) with the edge cases each function
// has: zeros of both signs and x == edge (sign, step), total internal
// reflection and its absence (refract), both sides of faceforward's test.
#include <formats/smb.h>
#include <sh/sh.h>
#include <smash/host_program.h>
#include <smash/shader_unit.h>

#include <array>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace sh;
using Lane = std::array<float, 4>;
using F = std::function<ShGeneric<4, Semantic::Param>(const ShParam4f&, const ShParam4f&, const ShParam4f&)>;

constexpr uint32_t kLanes = 64;

struct Case {
  const char* name;
  F f;
  // Makes lane l's three inputs.
  std::function<std::array<Lane, 3>(std::mt19937&, uint32_t)> inputs;
};

float uni(std::mt19937& g, float a, float b) { return std::uniform_real_distribution<float>(a, b)(g); }
Lane uni4(std::mt19937& g, float a, float b) { return {uni(g, a, b), uni(g, a, b), uni(g, a, b), uni(g, a, b)}; }
Lane unit3(std::mt19937& g) {
  Lane v = uni4(g, -1, 1);
  const float n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n, 0};
}

// Widens a 3-tuple result to the 4-tuple output (w = 0).
ShGeneric<4, Semantic::Param> wide(const ShGeneric<3, Semantic::Param>& v) {
  return ShParam4f(v(0), v(1), v(2), ShParam1f(0.0));
}

std::vector<Case> cases() {
  auto any = [](std::mt19937& g, uint32_t l) {
    std::array<Lane, 3> in = {uni4(g, -2, 2), uni4(g, -2, 2), uni4(g, 0, 1)};
    if (l % 8 == 0) in[0] = {0.0f, -0.0f, 1e-30f, -1e-30f};
    if (l % 8 == 1) in[0] = in[1];  // x == edge
    return in;
  };
  auto edges = [](std::mt19937& g, uint32_t) {
    Lane e0 = uni4(g, -1, 0.5f), w = uni4(g, 0.1f, 1.5f), x = uni4(g, -1.5f, 2.5f);
    Lane e1{e0[0] + w[0], e0[1] + w[1], e0[2] + w[2], e0[3] + w[3]};
    return std::array<Lane, 3>{e0, e1, x};
  };
  auto optics = [](std::mt19937& g, uint32_t l) {
    Lane i = unit3(g), n = unit3(g);
    Lane eta{uni(g, 0.4f, 2.0f), 0, 0, 0};
    if (l % 4 == 0) eta[0] = 1.0f;
    return std::array<Lane, 3>{i, n, eta};
  };
  auto vectors = [](std::mt19937& g, uint32_t) { return std::array<Lane, 3>{unit3(g), unit3(g), unit3(g)}; };
  using P = const ShParam4f&;
  return {
      {"sign", [](P x, P, P) { return sign(x); }, any},
      {"step", [](P e, P x, P) { return step(e, x); }, any},
      {"step_scalar_edge", [](P e, P x, P) { return step(e(0), x); }, any},
      {"step_number_edge", [](P, P x, P) { return step(0.25, x); }, any},
      {"smoothstep", [](P e0, P e1, P x) { return smoothstep(e0, e1, x); }, edges},
      {"smoothstep_number_edges", [](P, P, P x) { return smoothstep(-0.5, 1.25, x); }, edges},
      {"reflect", [](P i, P n, P) { return wide(reflect(i(0, 1, 2), n(0, 1, 2))); }, optics},
      {"refract", [](P i, P n, P eta) { return wide(refract(i(0, 1, 2), n(0, 1, 2), eta(0))); }, optics},
      {"refract_number_eta", [](P i, P n, P) { return wide(refract(i(0, 1, 2), n(0, 1, 2), 1.5)); }, optics},
      {"faceforward", [](P n, P i, P r) { return wide(faceforward(n(0, 1, 2), i(0, 1, 2), r(0, 1, 2))); }, vectors},
      {"lerp", [](P a, P b, P t) { return lerp(a, b, t); }, any},
      {"lerp_scalar_t", [](P a, P b, P t) { return lerp(a, b, t(0)); }, any},
      {"lerp_number_t", [](P a, P b, P) { return lerp(a, b, 0.3); }, any},
      {"mix", [](P a, P b, P t) { return mix(a, b, t); }, any},
  };
}

void print_lane(const float* v, uint32_t n) {
  std::printf("[");
  for (uint32_t k = 0; k < n; ++k) std::printf("%s%.9g", k ? ", " : "", double(v[k]));
  std::printf("]");
}

}  // namespace

int main() {
  std::mt19937 rng(20261224);
  const std::vector<Case> all = cases();
  std::printf("{\"lanes\": %u, \"cases\": [\n", kLanes);
  for (size_t ci = 0; ci < all.size(); ++ci) {
    const Case& c = all[ci];
    ShShader s = SH_BEGIN_SHADER(0) {
      ShInputParam4f a("a"), b("b"), t("t");
      ShOutputParam4f r("r");
      ShOutputPoint4f pd;
      r = c.f(a, b, t);
      pd = ShPoint4f(0.0, 0.0, 0.0, 1.0);
    } SH_END_SHADER;
    const formats::Module m = formats::read_smb(sh::compile(std::string("shading_") + c.name, {s}).smb);
    std::vector<std::array<Lane, 3>> in;
    for (uint32_t l = 0; l < kLanes; ++l) in.push_back(c.inputs(rng, l));
    std::printf("{\"name\": \"%s\", \"inputs\": [", c.name);
    for (uint32_t l = 0; l < kLanes; ++l) {
      std::printf("%s[", l ? ", " : "");
      for (uint32_t p = 0; p < 3; ++p) {
        if (p) std::printf(", ");
        print_lane(in[l][p].data(), 4);
      }
      std::printf("]");
    }
    std::printf("],\n \"outputs\": {");
    const std::pair<const char*, smash::Precision> modes[] = {{"reference", smash::Precision::Reference},
                                                              {"accurate", smash::Precision::Accurate}};
    for (size_t mi = 0; mi < 2; ++mi) {
      std::vector<formats::Vec4> constants = m.constants;
      smash::run_host_program(m, constants, modes[mi].second);
      smash::ShaderUnit unit(m, 0, "shading", modes[mi].second);
      smash::Batch batch(kLanes, unit.input_count(), unit.output_count());
      for (uint32_t l = 0; l < kLanes; ++l)
        for (uint32_t p = 0; p < 3; ++p)
          for (uint32_t k = 0; k < 4; ++k) batch.in(p, k, l) = in[l][p][k];
      unit.run(batch, constants);
      std::printf("%s\"%s\": [", mi ? ", " : "", modes[mi].first);
      for (uint32_t l = 0; l < kLanes; ++l) {
        float v[4];
        for (uint32_t k = 0; k < 4; ++k) v[k] = batch.out(0, k, l);
        std::printf("%s", l ? ", " : "");
        print_lane(v, 4);
      }
      std::printf("]");
    }
    std::printf("}}%s\n", ci + 1 < all.size() ? "," : "");
  }
  std::printf("]}\n");
  return 0;
}
