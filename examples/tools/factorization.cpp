// Homomorphic factorization of BRDFs: parameterizations, analytic BRDFs, the
// sparse least-squares solve (Eigen's LeastSquaresConjugateGradient) and the
// evaluation through smash textures. See factorization.h and
// docs/brdf-factorization.md.
//
// The system solved, for unknowns x = (log p texels, log q texels) of one
// channel, is min over x of
//   sum_k (w_k / W) (P(v_k) + Q(h_k) + P(l_k) - log max(f_k, floor * f_max))^2
//   + (lambda / S) sum_stencils (x_prev - 2 x_centre + x_next)^2
//   + (epsilon / n) sum_i x_i^2
// where P(d) = sum of the bilinear taps of d, w_k = cos(theta_v) cos(theta_l)
// (or 1), W = sum_k w_k, S the number of stencils and n the number of unknowns.
// The data term is the paper's log-space fit; the Laplacian gives texels no
// sample reaches a smooth value; the tiny ridge picks one of the equivalent
// solutions (log p + c, log q - 2c give the same product).
//
// That fit models a lookup as the bilinear interpolation of log texels, while
// the shader interpolates the texels themselves. FactorOptions::refine > 0
// then takes Gauss-Newton steps on the shader's model (residual log of the
// bilinear lookups of exp(x)), each one LSCG solve of the Jacobian system.
//
// Rescaling: per channel, the largest texel of p that a sample reads becomes
// 1, likewise q, and alpha = s_p^2 s_q carries the scales; texels no sample
// reads (outside the hemisphere's disc, the cube's lower half) are clamped to
// at most 1.
#include "factorization.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "smash/texture.h"

namespace brdf_factor {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kLogErrorFloor = 1e-4;  // of compare()'s log error, times the mean of f

struct AxisTaps {
  int i0 = 0, i1 = 0;
  double a = 0.0;  // weight of i1
};

// smash's Filter::Linear with Wrap::Clamp on one axis of n texels.
AxisTaps axis_taps(double coord, int n) {
  const double s = std::clamp(coord, 0.0, 1.0);
  const double u = s * n - 0.5;
  const double fl = std::floor(u);
  const int i = static_cast<int>(fl);
  AxisTaps ax;
  ax.i0 = std::clamp(i, 0, n - 1);
  ax.i1 = std::clamp(i + 1, 0, n - 1);
  ax.a = u - fl;
  return ax;
}

int bilinear(double s, double t, int n, int base, Tap out[4]) {
  const AxisTaps x = axis_taps(s, n), y = axis_taps(t, n);
  const double wx[2] = {1.0 - x.a, x.a}, wy[2] = {1.0 - y.a, y.a};
  const int xs[2] = {x.i0, x.i1}, ys[2] = {y.i0, y.i1};
  int count = 0;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const double w = wy[j] * wx[i];
      if (w == 0.0) continue;
      out[count++] = Tap{base + ys[j] * n + xs[i], w};
    }
  }
  return count;
}

double clamp_pos(double x) { return x > 0.0 ? x : 0.0; }

Rgb ashikhmin_shirley(const BrdfParams& p, const Vec3& v, const Vec3& l) {
  const Vec3 h = half_vector(v, l);
  const double hk = std::max(dot(h, v), 1e-12);
  const double sin2 = h[0] * h[0] + h[1] * h[1];  // 1 - (n.h)^2, without the cancellation
  // (n.h)^((nu hx^2 + nv hy^2) / (1 - (n.h)^2)), with log(n.h) = log1p(-sin2) / 2.
  double lobe = 1.0;
  if (sin2 > 0.0) {
    lobe = sin2 >= 1.0 ? 0.0 : std::exp((p.nu * h[0] * h[0] + p.nv * h[1] * h[1]) / sin2 * 0.5 * std::log1p(-sin2));
  }
  const double norm = std::sqrt((p.nu + 1.0) * (p.nv + 1.0)) / (8.0 * kPi);
  const double denom = hk * std::max(std::max(v[2], l[2]), 1e-12);
  const double schlick = std::pow(1.0 - hk, 5.0);
  const double dv = 1.0 - std::pow(1.0 - clamp_pos(v[2]) / 2.0, 5.0);
  const double dl = 1.0 - std::pow(1.0 - clamp_pos(l[2]) / 2.0, 5.0);
  Rgb f{};
  for (int c = 0; c < 3; ++c) {
    const double fresnel = p.rs[c] + (1.0 - p.rs[c]) * schlick;
    const double diffuse = 28.0 * p.rd[c] / (23.0 * kPi) * (1.0 - p.rs[c]) * dv * dl;
    f[c] = norm * lobe / denom * fresnel + diffuse;
  }
  return f;
}

Rgb ward(const BrdfParams& p, const Vec3& v, const Vec3& l) {
  const Vec3 h = half_vector(v, l);
  const double cc = std::max(v[2] * l[2], 1e-12);
  const double hz = std::max(h[2], 1e-12);
  const double ex = h[0] / p.alpha_x, ey = h[1] / p.alpha_y;
  const double lobe = std::exp(-(ex * ex + ey * ey) / (hz * hz)) / (4.0 * kPi * p.alpha_x * p.alpha_y * std::sqrt(cc));
  Rgb f{};
  for (int c = 0; c < 3; ++c) f[c] = p.rs[c] * lobe + p.rd[c] / kPi;
  return f;
}

}  // namespace

Vec3 normalize(const Vec3& v) {
  const double len = std::sqrt(dot(v, v));
  if (!(len > 0.0)) return {0.0, 0.0, 1.0};
  return {v[0] / len, v[1] / len, v[2] / len};
}

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 half_vector(const Vec3& v, const Vec3& l) { return normalize({v[0] + l[0], v[1] + l[1], v[2] + l[2]}); }

std::array<double, 2> parabolic_coord(const Vec3& v) {
  const double u0 = 0.875 * v[0] + v[2] + 1.0;
  const double u1 = 0.875 * v[1] + v[2] + 1.0;
  const double u2 = 2.0 * (v[2] + 1.0);
  return {u0 / u2, u1 / u2};
}

Vec3 parabolic_direction(double s, double t) {
  // s = 1/2 + (7/16) x / (1 + z): a = x / (1 + z), b = y / (1 + z) on the paraboloid.
  const double a = (s - 0.5) * 16.0 / 7.0, b = (t - 0.5) * 16.0 / 7.0;
  const double r2 = a * a + b * b;
  return {2.0 * a / (1.0 + r2), 2.0 * b / (1.0 + r2), (1.0 - r2) / (1.0 + r2)};
}

CubeCoord cube_coord(const Vec3& r) {
  const double ax = std::fabs(r[0]), ay = std::fabs(r[1]), az = std::fabs(r[2]);
  CubeCoord c;
  double ma, sc, tc;
  if (ax >= ay && ax >= az) {
    const bool pos = !(r[0] < 0.0);
    c.face = pos ? 0 : 1, ma = ax, sc = pos ? -r[2] : r[2], tc = -r[1];
  } else if (ay >= az) {
    const bool pos = !(r[1] < 0.0);
    c.face = pos ? 2 : 3, ma = ay, sc = r[0], tc = pos ? r[2] : -r[2];
  } else {
    const bool pos = !(r[2] < 0.0);
    c.face = pos ? 4 : 5, ma = az, sc = pos ? r[0] : -r[0], tc = -r[1];
  }
  if (ma == 0.0) return c;
  c.s = 0.5 * (sc / ma + 1.0);
  c.t = 0.5 * (tc / ma + 1.0);
  return c;
}

Vec3 cube_direction(int face, double s, double t) {
  const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
  switch (face) {
    case 0: return {1.0, -tc, -sc};
    case 1: return {-1.0, -tc, sc};
    case 2: return {sc, 1.0, tc};
    case 3: return {sc, -1.0, -tc};
    case 4: return {sc, -tc, 1.0};
    default: return {-sc, -tc, -1.0};
  }
}

int MapLayout::taps(const Vec3& d, Tap out[4]) const {
  if (kind == MapKind::Parabolic) {
    const auto st = parabolic_coord(d);
    return bilinear(st[0], st[1], size, 0, out);
  }
  const CubeCoord c = cube_coord(d);
  return bilinear(c.s, c.t, size, c.face * size * size, out);
}

std::vector<std::array<int, 3>> MapLayout::smoothness_stencils() const {
  const int n = size;
  std::vector<std::array<int, 3>> out;
  if (kind == MapKind::Parabolic) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int c = j * n + i;
        if (i > 0 && i + 1 < n) out.push_back({c - 1, c, c + 1});
        if (j > 0 && j + 1 < n) out.push_back({c - n, c, c + n});
      }
    }
    return out;
  }
  // Cube: a neighbour one texel beyond a face edge is the texel of the next
  // face that the continued face plane's direction reads.
  auto neighbour = [&](int f, int i, int j, int di, int dj) {
    const int ni = i + di, nj = j + dj;
    if (ni >= 0 && ni < n && nj >= 0 && nj < n) return (f * n + nj) * n + ni;
    const Vec3 d = cube_direction(f, (ni + 0.5) / n, (nj + 0.5) / n);
    const CubeCoord c = cube_coord(d);
    const int ci = std::clamp(static_cast<int>(std::floor(c.s * n)), 0, n - 1);
    const int cj = std::clamp(static_cast<int>(std::floor(c.t * n)), 0, n - 1);
    return (c.face * n + cj) * n + ci;
  };
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int c = (f * n + j) * n + i;
        out.push_back({neighbour(f, i, j, -1, 0), c, neighbour(f, i, j, 1, 0)});
        out.push_back({neighbour(f, i, j, 0, -1), c, neighbour(f, i, j, 0, 1)});
      }
    }
  }
  return out;
}

double separable_a(const Vec3& d) { return std::exp(0.8 * d[0] / (1.0 + d[2]) + 0.4 * d[1] / (1.0 + d[2])); }

double separable_b(const Vec3& h) { return std::exp(1.5 * h[0] / (1.0 + h[2]) - 0.6 * h[1] / (1.0 + h[2])); }

std::vector<std::string> brdf_models() { return {"ashikhmin-shirley", "ward", "separable"}; }

Brdf make_brdf(const BrdfParams& params) {
  for (int c = 0; c < 3; ++c) {
    if (!(params.rs[c] >= 0.0 && params.rs[c] <= 1.0)) throw std::invalid_argument("specular reflectance must be in [0, 1]");
    if (!(params.rd[c] >= 0.0 && params.rd[c] <= 1.0)) throw std::invalid_argument("diffuse albedo must be in [0, 1]");
  }
  if (params.model == "ashikhmin-shirley") {
    if (!(params.nu > 0.0 && params.nv > 0.0 && params.nu <= 1e6 && params.nv <= 1e6)) {
      throw std::invalid_argument("Ashikhmin-Shirley exponents nu and nv must be in (0, 1e6]");
    }
    if (params.rs == Rgb{0.0, 0.0, 0.0} && params.rd == Rgb{0.0, 0.0, 0.0}) {
      throw std::invalid_argument("the BRDF is zero (rs = rd = 0); its logarithm has no factorization");
    }
    return [params](const Vec3& v, const Vec3& l) { return ashikhmin_shirley(params, v, l); };
  }
  if (params.model == "ward") {
    if (!(params.alpha_x > 0.0 && params.alpha_y > 0.0 && params.alpha_x <= 10.0 && params.alpha_y <= 10.0)) {
      throw std::invalid_argument("Ward roughness alpha_x and alpha_y must be in (0, 10]");
    }
    if (params.rs == Rgb{0.0, 0.0, 0.0} && params.rd == Rgb{0.0, 0.0, 0.0}) {
      throw std::invalid_argument("the BRDF is zero (rs = rd = 0); its logarithm has no factorization");
    }
    return [params](const Vec3& v, const Vec3& l) { return ward(params, v, l); };
  }
  if (params.model == "separable") {
    return [](const Vec3& v, const Vec3& l) {
      const double f = separable_a(v) * separable_b(half_vector(v, l)) * separable_a(l);
      return Rgb{f, f, f};
    };
  }
  throw std::invalid_argument("unknown BRDF model '" + params.model +
                              "' (choose ashikhmin-shirley, ward or separable)");
}

std::vector<DirectionPair> sample_pairs(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto hemi = [&]() {
    // Uniform in solid angle: z uniform in (0, 1], phi uniform.
    const double z = 1.0 - u01(rng);
    const double phi = 2.0 * kPi * u01(rng);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Vec3{r * std::cos(phi), r * std::sin(phi), z};
  };
  std::vector<DirectionPair> out(static_cast<size_t>(std::max(count, 0)));
  for (auto& pr : out) {
    pr.v = hemi();
    pr.l = hemi();
  }
  return out;
}

Factor factor(const Brdf& brdf, const MapLayout& layout, const std::vector<DirectionPair>& pairs,
              const FactorOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (pairs.empty()) throw std::invalid_argument("no samples to factor");
  const int T = layout.texels();
  const int n = 2 * T;  // p texels, then q texels
  const auto K = static_cast<int>(pairs.size());

  std::vector<Rgb> values(pairs.size());
  std::vector<double> weight(pairs.size());
  Rgb fmax{0.0, 0.0, 0.0};
  double wsum = 0.0;
  for (int k = 0; k < K; ++k) {
    const auto& pr = pairs[static_cast<size_t>(k)];
    values[static_cast<size_t>(k)] = brdf(pr.v, pr.l);
    for (int c = 0; c < 3; ++c) {
      const double fc = values[static_cast<size_t>(k)][c];
      if (!std::isfinite(fc)) throw std::runtime_error("the BRDF is not finite at a sample direction");
      fmax[c] = std::max(fmax[c], fc);
    }
    weight[static_cast<size_t>(k)] = options.weighting == Weighting::Cosine ? pr.v[2] * pr.l[2] : 1.0;
    wsum += weight[static_cast<size_t>(k)];
  }
  // The floor's scale: the cosine-weighted mean of f (the maximum would not
  // do: Ashikhmin-Shirley's 1 / max(n.v, n.l) grows without bound at grazing
  // angles, so the maximum of a sample set is an accident of the sampling).
  Rgb fmean{0.0, 0.0, 0.0};
  double cw = 0.0;
  for (int k = 0; k < K; ++k) {
    const auto& pr = pairs[static_cast<size_t>(k)];
    const double w = pr.v[2] * pr.l[2];
    cw += w;
    for (int c = 0; c < 3; ++c) fmean[c] += w * values[static_cast<size_t>(k)][c];
  }
  for (int c = 0; c < 3; ++c) {
    if (!(fmax[c] > 0.0)) throw std::runtime_error("the BRDF is zero at every sample in channel " + std::to_string(c));
    fmean[c] /= cw;
  }
  if (options.weighting == Weighting::Radiance) {
    // cos(theta_v) cos(theta_l) (y cos(theta_l) / mean)^power, y the mean of
    // the channels: the log-space residual of a pair weighted by the radiance
    // it reflects (an absolute error in an image is about y cos(theta_l)
    // times the relative one), so the highlight counts more than the tails.
    double ymean = 0.0;
    for (int k = 0; k < K; ++k) {
      const auto& pr = pairs[static_cast<size_t>(k)];
      const Rgb& f = values[static_cast<size_t>(k)];
      ymean += pr.v[2] * pr.l[2] * (f[0] + f[1] + f[2]) / 3.0 * pr.l[2];
    }
    ymean /= cw;
    wsum = 0.0;
    for (int k = 0; k < K; ++k) {
      const auto& pr = pairs[static_cast<size_t>(k)];
      const Rgb& f = values[static_cast<size_t>(k)];
      const double y = (f[0] + f[1] + f[2]) / 3.0 * pr.l[2] / ymean;
      weight[static_cast<size_t>(k)] = pr.v[2] * pr.l[2] * std::pow(y, options.radiance_power);
      wsum += weight[static_cast<size_t>(k)];
    }
  }

  // The taps of every sample: p(v), q(h), p(l), indices into x.
  std::vector<Tap> taps(static_cast<size_t>(K) * 12);
  std::vector<int> ntaps(static_cast<size_t>(K) * 3);
  std::vector<double> sws(static_cast<size_t>(K));
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (int k = 0; k < K; ++k) {
    const auto& pr = pairs[static_cast<size_t>(k)];
    sws[static_cast<size_t>(k)] = std::sqrt(weight[static_cast<size_t>(k)] / wsum);
    const Vec3 h = half_vector(pr.v, pr.l);
    const Vec3* dirs[3] = {&pr.v, &h, &pr.l};
    for (int d = 0; d < 3; ++d) {
      Tap* t = &taps[static_cast<size_t>(k) * 12 + static_cast<size_t>(d) * 4];
      const int m = layout.taps(*dirs[d], t);
      ntaps[static_cast<size_t>(k) * 3 + static_cast<size_t>(d)] = m;
      for (int i = 0; i < m; ++i) {
        if (d == 1) t[i].index += T;
        if (sws[static_cast<size_t>(k)] > 0.0) used[static_cast<size_t>(t[i].index)] = 1;
      }
    }
  }

  // The regularization rows R: the Laplacian stencils of p and of q, then the ridge.
  const auto stencils = layout.smoothness_stencils();
  const int S = static_cast<int>(stencils.size());
  const int rrows = 2 * S + n;
  std::vector<Eigen::Triplet<double>> rtrip;
  rtrip.reserve(static_cast<size_t>(S) * 6 + static_cast<size_t>(n));
  const double sl = S > 0 ? std::sqrt(options.smoothness / S) : 0.0;
  int row = 0;
  for (int m = 0; m < 2; ++m) {
    const int base = m * T;
    for (const auto& st : stencils) {
      rtrip.emplace_back(row, base + st[0], sl);
      rtrip.emplace_back(row, base + st[1], -2.0 * sl);
      rtrip.emplace_back(row, base + st[2], sl);
      ++row;
    }
  }
  const double se = std::sqrt(options.ridge / n);
  for (int i = 0; i < n; ++i) rtrip.emplace_back(row++, i, se);
  Eigen::SparseMatrix<double> R(rrows, n);
  R.setFromTriplets(rtrip.begin(), rtrip.end());

  // [data rows; R] with data coefficients coef(k, tap) (linear: the bilinear
  // weight; refinement: the Jacobian of log of the bilinear sum).
  const int rows = K + rrows;
  auto assemble = [&](const Eigen::VectorXd* xv) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(static_cast<size_t>(K) * 12 + rtrip.size());
    for (int k = 0; k < K; ++k) {
      const double sw = sws[static_cast<size_t>(k)];
      for (int d = 0; d < 3; ++d) {
        const Tap* t = &taps[static_cast<size_t>(k) * 12 + static_cast<size_t>(d) * 4];
        const int m = ntaps[static_cast<size_t>(k) * 3 + static_cast<size_t>(d)];
        double sum = 1.0;
        if (xv) {
          sum = 0.0;
          for (int i = 0; i < m; ++i) sum += t[i].weight * std::exp((*xv)[t[i].index]);
        }
        for (int i = 0; i < m; ++i) {
          const double e = xv ? std::exp((*xv)[t[i].index]) / sum : 1.0;
          trip.emplace_back(k, t[i].index, sw * t[i].weight * e);
        }
      }
    }
    for (const auto& tr : rtrip) trip.emplace_back(K + tr.row(), tr.col(), tr.value());
    Eigen::SparseMatrix<double> A(rows, n);
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    return A;
  };
  // Residuals of the shader's model: log of the bilinear lookups of exp(x).
  auto residual = [&](const Eigen::VectorXd& xv, const Eigen::VectorXd& y) {
    Eigen::VectorXd r(rows);
    for (int k = 0; k < K; ++k) {
      double lg = 0.0;
      for (int d = 0; d < 3; ++d) {
        const Tap* t = &taps[static_cast<size_t>(k) * 12 + static_cast<size_t>(d) * 4];
        const int m = ntaps[static_cast<size_t>(k) * 3 + static_cast<size_t>(d)];
        double sum = 0.0;
        for (int i = 0; i < m; ++i) sum += t[i].weight * std::exp(xv[t[i].index]);
        lg += std::log(sum);
      }
      r[k] = sws[static_cast<size_t>(k)] * lg - y[k];
    }
    r.tail(rrows) = R * xv;
    return r;
  };

  Eigen::LeastSquaresConjugateGradient<Eigen::SparseMatrix<double>> solver;
  solver.setMaxIterations(options.max_iterations);
  solver.setTolerance(options.tolerance);
  const Eigen::SparseMatrix<double> A0 = assemble(nullptr);  // the solver keeps a reference
  solver.compute(A0);

  Factor out;
  out.layout = layout;
  out.channels = 3;
  out.p.assign(static_cast<size_t>(T) * 3, 0.0f);
  out.q.assign(static_cast<size_t>(T) * 3, 0.0f);
  for (int i = 0; i < T; ++i) {
    out.sampled_texels_p += used[static_cast<size_t>(i)];
    out.sampled_texels_q += used[static_cast<size_t>(T + i)];
  }

  Eigen::VectorXd x;
  Eigen::VectorXd prev_b;
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
    const double fl = options.floor * fmean[c];
    for (int k = 0; k < K; ++k) {
      b[k] = sws[static_cast<size_t>(k)] * std::log(std::max(values[static_cast<size_t>(k)][c], fl));
    }
    if (c == 0 || b != prev_b) {  // a grey BRDF solves once
      x = solver.solve(b);
      out.iterations = static_cast<int>(solver.iterations());
      out.solver_error = std::max(out.solver_error, solver.error());
      if (solver.info() == Eigen::NumericalIssue) throw std::runtime_error("the least-squares solve failed");
      // Gauss-Newton on the model the shader evaluates (bilinear lookups of
      // the exponentiated texels, not of their logarithms), with a halving
      // line search; stops early when a step does not reduce the objective.
      Eigen::VectorXd r = residual(x, b);
      double obj = r.squaredNorm();
      out.objective_linear = obj;
      for (int it = 0; it < options.refine; ++it) {
        Eigen::LeastSquaresConjugateGradient<Eigen::SparseMatrix<double>> gn;
        gn.setMaxIterations(options.max_iterations);
        gn.setTolerance(options.tolerance);
        const Eigen::SparseMatrix<double> J = assemble(&x);
        gn.compute(J);
        const Eigen::VectorXd delta = gn.solve(-r);
        bool accepted = false;
        for (double step = 1.0; step >= 0.125; step *= 0.5) {
          const Eigen::VectorXd xn = x + step * delta;
          const Eigen::VectorXd rn = residual(xn, b);
          const double on = rn.squaredNorm();
          if (on < obj) {
            x = xn, r = rn, obj = on, accepted = true;
            break;
          }
        }
        if (!accepted) break;
        ++out.refine_steps;
      }
      out.objective = obj;
    }
    prev_b = b;
    // Rescale: the maximum over the texels a sample reads becomes 1; texels
    // no sample reads are clamped to at most 1 (they only hold the smooth fill).
    for (int m = 0; m < 2; ++m) {
      double lmax = -1e300;
      for (int i = 0; i < T; ++i) {
        if (used[static_cast<size_t>(m * T + i)]) lmax = std::max(lmax, x[m * T + i]);
      }
      std::vector<float>& dst = m == 0 ? out.p : out.q;
      for (int i = 0; i < T; ++i) {
        dst[static_cast<size_t>(i) * 3 + static_cast<size_t>(c)] =
            static_cast<float>(std::exp(std::min(x[m * T + i] - lmax, 0.0)));
      }
      if (m == 0) out.alpha[c] = std::exp(2.0 * lmax);
      else out.alpha[c] *= std::exp(lmax);
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Rgb evaluate(const Factor& f, const Vec3& v, const Vec3& l) {
  auto read = [&](const std::vector<float>& map, const Vec3& d) {
    Tap taps[4];
    const int m = f.layout.taps(d, taps);
    Rgb r{0.0, 0.0, 0.0};
    for (int i = 0; i < m; ++i) {
      for (int c = 0; c < 3; ++c) r[c] += taps[i].weight * map[static_cast<size_t>(taps[i].index) * 3 + static_cast<size_t>(c)];
    }
    return r;
  };
  const Rgb pv = read(f.p, v), q = read(f.q, half_vector(v, l)), pl = read(f.p, l);
  return {f.alpha[0] * pv[0] * q[0] * pl[0], f.alpha[1] * pv[1] * q[1] * pl[1], f.alpha[2] * pv[2] * q[2] * pl[2]};
}

smash::Texture to_texture(const Factor& f, char which) {
  const std::vector<float>& map = which == 'q' ? f.q : f.p;
  const auto n = static_cast<uint32_t>(f.layout.size);
  const bool cube = f.layout.kind == MapKind::Cube;
  smash::Texture t = smash::Texture::create(cube ? formats::TextureTarget::Cube : formats::TextureTarget::Tex2D,
                                            smash::TexelFormat::F32, 3, n, n, cube ? 6 : 1);
  const uint32_t faces = cube ? 6 : 1;
  for (uint32_t z = 0; z < faces; ++z) {
    for (uint32_t j = 0; j < n; ++j) {
      for (uint32_t i = 0; i < n; ++i) {
        const size_t o = ((static_cast<size_t>(z) * n + j) * n + i) * 3;
        t.set_texel(i, j, z, {map[o], map[o + 1], map[o + 2], 1.0f});
      }
    }
  }
  return t;
}

std::vector<Rgb> shade(const smash::Texture& p, const smash::Texture& q, MapKind kind, const Rgb& alpha,
                       const std::vector<DirectionPair>& pairs) {
  smash::Sampler smp;
  smp.mag = smp.min = smash::Filter::Linear;
  smp.mip = smash::MipFilter::None;
  smp.wrap = {smash::Wrap::Clamp, smash::Wrap::Clamp, smash::Wrap::Clamp};
  constexpr size_t kLanes = 256;
  std::vector<Rgb> out(pairs.size());
  std::vector<float> coord[3][4], res[3][4];
  for (auto& per : coord) for (auto& a : per) a.assign(kLanes, 0.0f);
  for (auto& per : res) for (auto& a : per) a.assign(kLanes, 0.0f);
  for (size_t start = 0; start < pairs.size(); start += kLanes) {
    const size_t lanes = std::min(kLanes, pairs.size() - start);
    for (size_t l = 0; l < lanes; ++l) {
      const auto& pr = pairs[start + l];
      const float v[3] = {static_cast<float>(pr.v[0]), static_cast<float>(pr.v[1]), static_cast<float>(pr.v[2])};
      const float li[3] = {static_cast<float>(pr.l[0]), static_cast<float>(pr.l[1]), static_cast<float>(pr.l[2])};
      float h[3] = {v[0] + li[0], v[1] + li[1], v[2] + li[2]};
      const float* dirs[3] = {v, h, li};
      if (kind == MapKind::Parabolic) {
        const float len = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        for (float& c : h) c /= len;
        for (int d = 0; d < 3; ++d) {
          const float* r = dirs[d];
          const float u2 = 2.0f * (r[2] + 1.0f);
          coord[d][0][l] = (0.875f * r[0] + r[2] + 1.0f) / u2;
          coord[d][1][l] = (0.875f * r[1] + r[2] + 1.0f) / u2;
        }
      } else {
        for (int d = 0; d < 3; ++d) {
          for (int c = 0; c < 3; ++c) coord[d][c][l] = dirs[d][c];
        }
      }
    }
    for (int d = 0; d < 3; ++d) {
      smash::LookupArgs args;
      args.lanes = static_cast<uint32_t>(lanes);
      for (int c = 0; c < 4; ++c) {
        args.coord[c] = coord[d][c].data();
        args.out[c] = res[d][c].data();
      }
      (d == 1 ? q : p).sample(smp, args);
    }
    for (size_t l = 0; l < lanes; ++l) {
      for (int c = 0; c < 3; ++c) {
        out[start + l][c] = alpha[c] * static_cast<double>(res[0][c][l]) * static_cast<double>(res[1][c][l]) *
                            static_cast<double>(res[2][c][l]);
      }
    }
  }
  return out;
}

ErrorStats compare(const Brdf& brdf, const std::vector<DirectionPair>& pairs, const std::vector<Rgb>& approx) {
  std::vector<Rgb> exact(pairs.size());
  Rgb mean{0.0, 0.0, 0.0};
  double wsum = 0.0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    exact[k] = brdf(pairs[k].v, pairs[k].l);
    const double w = pairs[k].v[2] * pairs[k].l[2];
    wsum += w;
    for (int c = 0; c < 3; ++c) mean[c] += w * exact[k][c];
  }
  double num = 0.0, den = 0.0, lnum = 0.0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double w = pairs[k].v[2] * pairs[k].l[2];
    for (int c = 0; c < 3; ++c) {
      const double f = exact[k][c];
      const double e = approx[k][c] - f;
      num += w * w * e * e;  // the error of f cos(theta_v) cos(theta_l)
      den += w * w * f * f;
      const double fl = kLogErrorFloor * mean[c] / wsum;
      const double le = std::log(std::max(approx[k][c], fl)) - std::log(std::max(f, fl));
      lnum += w * le * le;
    }
  }
  ErrorStats s;
  s.relative_rms = den > 0.0 ? std::sqrt(num / den) : 0.0;
  s.log_rms = wsum > 0.0 ? std::sqrt(lnum / (3.0 * wsum)) : 0.0;
  return s;
}

}  // namespace brdf_factor
