// Homomorphic factorization of BRDFs (McCool, Ang and Ahmad, SIGGRAPH 2001):
// f(v, l) ~= p(v) q(h) p(l), solved in log space as a sparse linear
// least-squares problem over the texels of p and q. Used by the factor_brdf
// tool (examples/tools/factor_brdf.cpp); docs/brdf-factorization.md has the
// math and the conventions.
//
// Directions are in the local surface frame: x = primary tangent, y =
// secondary tangent, z = normal; z >= 0 is the upper hemisphere.
//
// Texel layouts (both match smash::Texture, libsmash/src/texture/):
//   Parabolic, N x N: texel (i, j) at index j * N + i, centre
//     ((i + 0.5) / N, (j + 0.5) / N); i runs along s, j along t, and image
//     row j = 0 is t near 0 (the top row of the file).
//   Cube, six N x N faces +x -x +y -y +z -z: texel (i, j) of face f at index
//     (f * N + j) * N + i, the face coordinates (s, t) of the OpenGL table,
//     written as a vertical strip (face 0 on top).
// Lookups are bilinear with clamp to edge, exactly as smash's Filter::Linear.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace smash {
class Texture;
}

namespace brdf_factor {

using Vec3 = std::array<double, 3>;
using Rgb = std::array<double, 3>;

Vec3 normalize(const Vec3& v);
double dot(const Vec3& a, const Vec3& b);
// The half vector normalize(v + l).
Vec3 half_vector(const Vec3& v, const Vec3& l);

// The paper's parabolic map (section 5.2.2): the projective lookup of
// u = ((7/8) v.x + v.z + 1, (7/8) v.y + v.z + 1, 2 (v.z + 1)), i.e.
// (s, t) = (u0 / u2, u1 / u2). v must be a unit vector with v.z > -1; the
// upper hemisphere lands in the disc of radius 7/16 around (0.5, 0.5).
std::array<double, 2> parabolic_coord(const Vec3& v);
// Its inverse: the unit direction whose coordinate is (s, t) (outside the
// disc of radius 7/16 it continues into the lower hemisphere, z < 0).
Vec3 parabolic_direction(double s, double t);

// Cube face selection (the OpenGL table smash uses): face 0..5 and its
// (s, t) in [0, 1]^2. d need not be normalized.
struct CubeCoord {
  int face = 0;
  double s = 0.5, t = 0.5;
};
CubeCoord cube_coord(const Vec3& d);
// The direction (not normalized) of face coordinate (s, t) on `face`; s, t
// may lie outside [0, 1] (the plane of the face continues).
Vec3 cube_direction(int face, double s, double t);

enum class MapKind { Parabolic, Cube };

struct Tap {
  int index = 0;
  double weight = 0.0;
};

// One table of texels (one channel) and how a direction reads it.
struct MapLayout {
  MapKind kind = MapKind::Parabolic;
  int size = 32;  // N

  int texels() const { return kind == MapKind::Cube ? 6 * size * size : size * size; }
  // Bilinear taps (clamp to edge) of direction d; returns how many (<= 4),
  // zero-weight taps left out. Parabolic: d must be unit.
  int taps(const Vec3& d, Tap out[4]) const;
  // The smoothness term: triples (previous, centre, next) of texels along s
  // and along t, penalized as (x_prev - 2 x_centre + x_next)^2 (a discrete
  // Laplacian per axis, which leaves linear functions of (s, t) alone).
  // Parabolic: interior texels only; cube: faces joined across their edges.
  std::vector<std::array<int, 3>> smoothness_stencils() const;
};

// An analytic BRDF: f(v, l) per RGB channel, v and l unit, z >= 0.
using Brdf = std::function<Rgb(const Vec3& v, const Vec3& l)>;

struct BrdfParams {
  std::string model = "ashikhmin-shirley";  // ashikhmin-shirley | ward | separable
  double nu = 10.0, nv = 200.0;             // Ashikhmin-Shirley exponents (x, y)
  double alpha_x = 0.3, alpha_y = 0.05;     // Ward roughness (x, y)
  Rgb rs = {0.05, 0.05, 0.05};              // specular: AS Fresnel at normal incidence, Ward rho_s
  Rgb rd = {0.0, 0.0, 0.0};                 // diffuse albedo (0: specular lobe only)
};
// Throws std::invalid_argument for an unknown model or a bad parameter.
Brdf make_brdf(const BrdfParams& params);
std::vector<std::string> brdf_models();

// The exactly separable test BRDF a(v) b(h) a(l) that model "separable"
// names (smooth, positive a and b).
double separable_a(const Vec3& d);
double separable_b(const Vec3& h);

struct DirectionPair {
  Vec3 v, l;
};
// Uniformly distributed over the upper hemisphere, both directions
// independent, z > 0 (deterministic for a seed).
std::vector<DirectionPair> sample_pairs(int count, uint64_t seed);

// Cosine: cos(theta_v) cos(theta_l); Uniform: 1; Radiance: cos(theta_v)
// cos(theta_l) (y cos(theta_l) / mean)^radiance_power, y the mean of f's
// channels (the reflected radiance's share: the highlight counts most).
enum class Weighting { Cosine, Uniform, Radiance };

struct FactorOptions {
  int samples = 20000;
  uint64_t seed = 1;
  Weighting weighting = Weighting::Cosine;  // row weight cos(theta_v) cos(theta_l), 1, or radiance-weighted
  double radiance_power = 1.0;              // the exponent of Weighting::Radiance
  double smoothness = 1e-3;                 // lambda of the Laplacian term (relative, see factorization.cpp)
  double ridge = 1e-7;                      // epsilon of sum x^2: fixes the log-space gauge
  double floor = 1e-4;                      // f is clamped to >= floor * mean f before the log (cosine-weighted mean)
  int refine = 0;                           // Gauss-Newton steps on the shader's model (0: the log-linear fit only)
  int max_iterations = 4000;
  double tolerance = 1e-10;
};

// One factorization: f ~= alpha * p(v) q(h) p(l), p and q each scaled to a
// maximum of 1 per channel. p and q hold layout.texels() * channels floats,
// texel-major, channels interleaved.
struct Factor {
  MapLayout layout;
  int channels = 3;
  std::vector<float> p, q;
  Rgb alpha = {1.0, 1.0, 1.0};
  int iterations = 0;        // of the last channel's solve
  double solver_error = 0;   // LSCG's relative residual estimate (worst channel)
  double seconds = 0;        // building and solving
  int refine_steps = 0;          // Gauss-Newton steps taken (last distinct channel)
  double objective_linear = 0;   // the objective after the log-linear fit ...
  double objective = 0;          // ... and after the refinement
  int sampled_texels_p = 0;  // texels touched by a sample (weight > 0)
  int sampled_texels_q = 0;
};

Factor factor(const Brdf& brdf, const MapLayout& layout, const std::vector<DirectionPair>& pairs,
              const FactorOptions& options);

// The factored value, with the same bilinear taps as the solve (double).
Rgb evaluate(const Factor& f, const Vec3& v, const Vec3& l);

// smash textures of the factors: Tex2D N x N (parabolic) or Cube (six
// faces), F32, 3 channels. `which` is 'p' or 'q'.
smash::Texture to_texture(const Factor& f, char which);

// How a renderer reads the maps through smash::Texture::sample: bilinear,
// clamp. Parabolic: p at parabolic_coord(v), q at parabolic_coord(h),
// p at parabolic_coord(l) (coordinates rounded to float as TXP gives them);
// cube: p at v, q at v + l (unnormalized), p at l.
std::vector<Rgb> shade(const smash::Texture& p, const smash::Texture& q, MapKind kind, const Rgb& alpha,
                       const std::vector<DirectionPair>& pairs);

struct ErrorStats {
  // sqrt(sum w^2 |f~ - f|^2 / sum w^2 |f|^2) over the pairs and channels,
  // w = cos(theta_v) cos(theta_l): the relative RMS error of the cosine-
  // weighted BRDF f cos(theta_v) cos(theta_l). (With w instead of w^2 the sum
  // would be dominated by the 1 / max(n.v, n.l) growth of Ashikhmin-Shirley at
  // grazing mirror directions, and diverge as the samples grow.)
  double relative_rms = 0;
  // Weighted RMS (same w) of log(max(f~, e)) - log(max(f, e)) (natural log),
  // e = 1e-4 times the weighted mean of f per channel.
  double log_rms = 0;
};
ErrorStats compare(const Brdf& brdf, const std::vector<DirectionPair>& pairs, const std::vector<Rgb>& approx);

}  // namespace brdf_factor
