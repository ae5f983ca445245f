// factor_brdf: factors an analytic BRDF into p(v) q(h) p(l) (homomorphic
// factorization, McCool, Ang and Ahmad 2001) and writes the factors as
// parabolic maps and cube maps (float EXR) with a JSON description. See
// docs/brdf-factorization.md.
//
//   factor_brdf --brdf ashikhmin-shirley --nu 10 --nv 200 --size 32 --samples 20000 -o DIR
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "factorization.h"
#include "formats/smb.h"
#include "smash/texture.h"

namespace fs = std::filesystem;
using namespace brdf_factor;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "factor_brdf: error: " << what << "\n";
  std::exit(1);
}

Rgb channels_of(const std::vector<double>& v, const char* name) {
  if (v.size() == 1) return {v[0], v[0], v[0]};
  if (v.size() == 3) return {v[0], v[1], v[2]};
  fail(std::string(name) + " takes one value (grey) or three (R G B), not " + std::to_string(v.size()));
}

// Refuses an output folder that cannot be created or written before any work.
void prepare_output(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    fail("output '" + dir.string() + "' exists and is not a folder; name a folder with -o");
  }
  fs::create_directories(dir, ec);
  if (ec) fail("cannot create the output folder '" + dir.string() + "': " + ec.message());
  std::random_device rd;
  const fs::path probe = dir / (".factor_brdf.probe" + std::to_string(rd()));
  {
    std::ofstream f(probe);
    if (!f) fail("the output folder '" + dir.string() + "' is not writable; check its permissions or choose another");
  }
  fs::remove(probe, ec);
}

nlohmann::json rgb_json(const Rgb& c) { return nlohmann::json::array({c[0], c[1], c[2]}); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"factor_brdf: homomorphic factorization of an analytic BRDF into p(v) q(h) p(l)"};
  BrdfParams bp;
  FactorOptions opt;
  std::string out_dir;
  std::string weighting = "cosine";
  int size = 32, cube_size = 0, test_samples = 20000;
  std::vector<double> rs{0.05}, rd{0.0};
  app.add_option("--brdf", bp.model, "BRDF model")
      ->check(CLI::IsMember(brdf_models()))
      ->capture_default_str();
  app.add_option("--nu", bp.nu, "Ashikhmin-Shirley exponent along x (primary tangent)")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  app.add_option("--nv", bp.nv, "Ashikhmin-Shirley exponent along y (secondary tangent)")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  app.add_option("--alpha-x", bp.alpha_x, "Ward roughness along x")->check(CLI::Range(1e-4, 10.0))->capture_default_str();
  app.add_option("--alpha-y", bp.alpha_y, "Ward roughness along y")->check(CLI::Range(1e-4, 10.0))->capture_default_str();
  app.add_option("--rs", rs, "specular reflectance, one value or R G B (AS: Fresnel at normal incidence; Ward: rho_s)")
      ->expected(1, 3)
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--rd", rd, "diffuse albedo, one value or R G B (0: the specular lobe only)")
      ->expected(1, 3)
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--size", size, "parabolic map size N (N x N texels)")->check(CLI::Range(8, 512))->capture_default_str();
  app.add_option("--cube-size", cube_size, "cube map face size (default: --size / 2, which matches the parabolic map's resolution at the pole)")->check(CLI::Range(4, 256));
  app.add_option("--samples", opt.samples, "(v, l) sample pairs of the fit")
      ->check(CLI::Range(100, 2000000))
      ->capture_default_str();
  app.add_option("--test-samples", test_samples, "fresh (v, l) pairs for the error measurement")
      ->check(CLI::Range(100, 2000000))
      ->capture_default_str();
  app.add_option("--weighting", weighting,
                 "row weight: cosine (cos theta_v cos theta_l), uniform, or radiance (cosine times "
                 "(f cos theta_l / mean)^--radiance-power)")
      ->check(CLI::IsMember({"cosine", "uniform", "radiance"}))
      ->capture_default_str();
  app.add_option("--radiance-power", opt.radiance_power, "the exponent of --weighting radiance")
      ->check(CLI::Range(0.0, 4.0))
      ->capture_default_str();
  app.add_option("--smoothness", opt.smoothness, "weight lambda of the Laplacian term")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--floor", opt.floor, "f is clamped to >= floor * (cosine-weighted mean of f) before the logarithm")
      ->check(CLI::Range(1e-30, 1.0))
      ->capture_default_str();
  app.add_option("--refine", opt.refine, "Gauss-Newton steps on the bilinear-lookup model after the log-linear fit")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app.add_option("--iterations", opt.max_iterations, "maximum LSCG iterations per solve")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--seed", opt.seed, "random seed of the sample directions")->capture_default_str();
  app.add_option("-o,--output", out_dir, "output folder (created if missing)")->required();
  CLI11_PARSE(app, argc, argv);

  bp.rs = channels_of(rs, "--rs");
  bp.rd = channels_of(rd, "--rd");
  opt.weighting = weighting == "uniform"    ? Weighting::Uniform
                  : weighting == "radiance" ? Weighting::Radiance
                                            : Weighting::Cosine;
  if (cube_size == 0) cube_size = std::max(4, size / 2);

  Brdf brdf;
  try {
    brdf = make_brdf(bp);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  const fs::path dir(out_dir);
  prepare_output(dir);

  try {
    const auto pairs = sample_pairs(opt.samples, opt.seed);
    const auto test = sample_pairs(test_samples, opt.seed + 0x9e3779b97f4a7c15ull);
    struct Result {
      const char* name;
      Factor f;
      ErrorStats err;
    };
    std::vector<Result> results;
    for (const MapKind kind : {MapKind::Parabolic, MapKind::Cube}) {
      const MapLayout layout{kind, kind == MapKind::Parabolic ? size : cube_size};
      const char* name = kind == MapKind::Parabolic ? "parabolic" : "cube";
      Factor f = factor(brdf, layout, pairs, opt);
      const fs::path pp = dir / (std::string("p_") + name + ".exr");
      const fs::path qp = dir / (std::string("q_") + name + ".exr");
      to_texture(f, 'p').save(pp.string());
      to_texture(f, 'q').save(qp.string());
      // Measure on the files as a renderer loads and samples them.
      const auto target = kind == MapKind::Parabolic ? formats::TextureTarget::Tex2D : formats::TextureTarget::Cube;
      const smash::Texture pt = smash::Texture::load(pp.string(), target);
      const smash::Texture qt = smash::Texture::load(qp.string(), target);
      const ErrorStats err = compare(brdf, test, shade(pt, qt, kind, f.alpha, test));
      std::printf("%-9s  %dx%d%s  relative RMS error %.4f  log RMS error %.4f  (%d refinement steps, %.2f s)\n", name,
                  layout.size, layout.size, kind == MapKind::Cube ? " x 6" : "", err.relative_rms, err.log_rms,
                  f.refine_steps, f.seconds);
      results.push_back({name, std::move(f), err});
    }

    nlohmann::json j;
    j["tool"] = "factor_brdf";
    j["model"] = "f(v, l) = alpha * p(v) * q(h) * p(l), h = normalize(v + l), per RGB channel";
    nlohmann::json brdf_json = {{"name", bp.model}, {"rs", rgb_json(bp.rs)}, {"rd", rgb_json(bp.rd)}};
    if (bp.model == "ashikhmin-shirley") brdf_json["nu"] = bp.nu, brdf_json["nv"] = bp.nv;
    if (bp.model == "ward") brdf_json["alpha_x"] = bp.alpha_x, brdf_json["alpha_y"] = bp.alpha_y;
    j["brdf"] = brdf_json;
    j["parameters"] = {{"samples", opt.samples},
                       {"test_samples", test_samples},
                       {"seed", opt.seed},
                       {"weighting", weighting},
                       {"radiance_power", opt.radiance_power},
                       {"smoothness", opt.smoothness},
                       {"ridge", opt.ridge},
                       {"floor", opt.floor},
                       {"refine", opt.refine},
                       {"max_iterations", opt.max_iterations},
                       {"tolerance", opt.tolerance}};
    j["error_metric"] =
        "relative_rms = sqrt(sum w^2 |f~ - f|^2 / sum w^2 |f|^2), w = cos(theta_v) cos(theta_l) (the relative "
        "RMS error of f cos(theta_v) cos(theta_l)), over fresh uniform (v, l) pairs and the 3 channels, f~ from "
        "bilinear lookups of the written files; log_rms = sqrt(sum w (log max(f~, e) - log max(f, e))^2 / sum w), "
        "e = 1e-4 times the w-weighted mean of f";
    for (const auto& r : results) {
      const bool cube = r.f.layout.kind == MapKind::Cube;
      j[r.name] = {
          {"p", std::string("p_") + r.name + ".exr"},
          {"q", std::string("q_") + r.name + ".exr"},
          {"size", r.f.layout.size},
          {"layout", cube ? "vertical strip of six faces +x -x +y -y +z -z (face 0 on top), OpenGL face coordinates"
                          : "(s, t) = ((7/8 x + z + 1) / (2 (z + 1)), (7/8 y + z + 1) / (2 (z + 1))); image row 0 is t "
                            "near 0, column 0 is s near 0; texel (i, j) centre ((i + 0.5) / N, (j + 0.5) / N)"},
          {"lookup", cube ? "p: v, q: v + l (unnormalized), p: l" : "p: v, q: normalize(v + l), p: l (unit vectors)"},
          {"alpha", rgb_json(r.f.alpha)},
          {"relative_rms_error", r.err.relative_rms},
          {"log_rms_error", r.err.log_rms},
          {"lscg_iterations", r.f.iterations},
          {"lscg_residual", r.f.solver_error},
          {"refine_steps", r.f.refine_steps},
          {"objective", {{"log_linear_fit", r.f.objective_linear}, {"refined", r.f.objective}}},
          {"sampled_texels", {{"p", r.f.sampled_texels_p}, {"q", r.f.sampled_texels_q}}},
          {"seconds", r.f.seconds}};
    }
    const std::string text = j.dump(2) + "\n";
    formats::write_file_atomic((dir / "factorization.json").string(),
                               std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
    std::printf("wrote %s/{p,q}_{parabolic,cube}.exr and factorization.json\n", dir.string().c_str());
  } catch (const std::exception& e) {
    fail(e.what());
  }
  return 0;
}
