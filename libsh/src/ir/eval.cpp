// Host evaluation of SMASH ALU opcodes (sh/eval.h), IEEE binary32.
//
// Arithmetic (ADD MUL MAD DPn XPD LRP FRC NRM3 ...) is done in float, one
// rounding per operation, in the order SPEC.md 7.2 gives (MAD unfused, dot
// products left to right). Scalar functions (RCP RSQ SQRT EX2 LG2 POW SIN
// COS) are computed in double with <cmath> and rounded once to float, which
// gives SPEC 7.3's special values (C Annex F) and results within 1 ULP of
// the correctly rounded ones. NOISE replicates Ken Perlin's 2002 improved
// noise in float, as the machine does (same lattice rule: floor mod 256,
// NaN for a non-finite coordinate). Matrix functions compute in double (as
// the machine's host program does) and round each element to float.
#include "formats/noise_permutation.h"
#include <cmath>
#include <cstdint>
#include <limits>

#include "sh/error.h"
#include "sh/eval.h"

namespace sh {
namespace {

using formats::Opcode;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Vec4 splat(float x) { return {x, x, x, x}; }

// SPEC 7.2: if exactly one is NaN the other; min(-0, +0) = -0.
float fmin_spec(float a, float b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  if (a == b) return std::signbit(a) ? a : b;
  return a < b ? a : b;
}
float fmax_spec(float a, float b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  if (a == b) return std::signbit(a) ? b : a;
  return a < b ? b : a;
}

float dot(const Vec4& a, const Vec4& b, int n) {
  float d = a[0] * b[0];
  for (int i = 1; i < n; ++i) {
    const float p = a[size_t(i)] * b[size_t(i)];
    d = d + p;
  }
  return d;
}

// ---- Perlin's improved noise (2002), float -------------------------------
using formats::kNoisePermutation;

int perm(int i) { return kNoisePermutation[i & 255]; }

bool finite(float x) { return std::isfinite(x); }

// floor, exact for every finite float (at or above 2^23 every float is an
// integer already).
float floor_exact(float x) {
  const float ax = x < 0 ? -x : x;
  if (!(ax < 0x1p23f)) return x;
  const float t = static_cast<float>(static_cast<int32_t>(x));
  return t > x ? t - 1 : t;
}
int mod256(float fl) {  // fl integer-valued
  const float q = floor_exact(fl * (1.0f / 256));
  return static_cast<int>(fl - q * 256.0f);
}
float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
float lerp(float t, float a, float b) { return a + t * (b - a); }
float grad(int hash, float x, float y, float z) {
  const int h = hash & 15;
  const float u = h < 8 ? x : y;
  const float v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

float improved_noise(float x, float y, float z) {
  if (!finite(x) || !finite(y) || !finite(z)) return kNaN;
  const float fx = floor_exact(x), fy = floor_exact(y), fz = floor_exact(z);
  const int X = mod256(fx), Y = mod256(fy), Z = mod256(fz);
  x -= fx;
  y -= fy;
  z -= fz;
  const float u = fade(x), v = fade(y), w = fade(z);
  // P[256 + i] = P[i]: indices stay below 512, perm() wraps.
  const int A = perm(X) + Y, AA = perm(A) + Z, AB = perm(A + 1) + Z;
  const int B = perm(X + 1) + Y, BA = perm(B) + Z, BB = perm(B + 1) + Z;
  return lerp(w,
              lerp(v, lerp(u, grad(perm(AA), x, y, z), grad(perm(BA), x - 1, y, z)),
                   lerp(u, grad(perm(AB), x, y - 1, z), grad(perm(BB), x - 1, y - 1, z))),
              lerp(v, lerp(u, grad(perm(AA + 1), x, y, z - 1), grad(perm(BA + 1), x - 1, y, z - 1)),
                   lerp(u, grad(perm(AB + 1), x, y - 1, z - 1), grad(perm(BB + 1), x - 1, y - 1, z - 1))));
}

// ---- matrices (double, rounded per element) -------------------------------
using D4x4 = std::array<std::array<double, 4>, 4>;

D4x4 widen(const Mat4& a) {
  D4x4 m{};
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) m[r][c] = double(a[r * 4 + c]);
  return m;
}
double det3(const D4x4& m, int r0, int r1, int r2, int c0, int c1, int c2) {
  return m[size_t(r0)][size_t(c0)] * (m[size_t(r1)][size_t(c1)] * m[size_t(r2)][size_t(c2)] -
                                      m[size_t(r1)][size_t(c2)] * m[size_t(r2)][size_t(c1)]) -
         m[size_t(r0)][size_t(c1)] * (m[size_t(r1)][size_t(c0)] * m[size_t(r2)][size_t(c2)] -
                                      m[size_t(r1)][size_t(c2)] * m[size_t(r2)][size_t(c0)]) +
         m[size_t(r0)][size_t(c2)] * (m[size_t(r1)][size_t(c0)] * m[size_t(r2)][size_t(c1)] -
                                      m[size_t(r1)][size_t(c1)] * m[size_t(r2)][size_t(c0)]);
}
// adj[i][j] = (-1)^(i+j) minor(row j, column i)
D4x4 adjugate(const D4x4& m) {
  D4x4 a{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      int r[3], c[3], nr = 0, nc = 0;
      for (int k = 0; k < 4; ++k) {
        if (k != j) r[nr++] = k;
        if (k != i) c[nc++] = k;
      }
      const double minor = det3(m, r[0], r[1], r[2], c[0], c[1], c[2]);
      a[size_t(i)][size_t(j)] = ((i + j) % 2 == 0) ? minor : -minor;
    }
  return a;
}
double determinant(const D4x4& m) {
  double d = 0;
  for (int j = 0; j < 4; ++j) {
    int c[3], nc = 0;
    for (int k = 0; k < 4; ++k)
      if (k != j) c[nc++] = k;
    d += (j % 2 == 0 ? 1.0 : -1.0) * m[0][size_t(j)] * det3(m, 1, 2, 3, c[0], c[1], c[2]);
  }
  return d;
}
Mat4 narrow(const D4x4& m) {
  Mat4 a{};
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) a[r * 4 + c] = static_cast<float>(m[r][c]);
  return a;
}

}  // namespace

Vec4 eval_alu(Opcode op, uint8_t control, const std::array<Vec4, 3>& src) {
  const Vec4& a = src[0];
  const Vec4& b = src[1];
  const Vec4& c = src[2];
  Vec4 d{};
  auto each = [&](auto f) {
    for (size_t k = 0; k < 4; ++k) d[k] = f(k);
    return d;
  };
  const double x = double(a[0]);
  switch (op) {
    case Opcode::Mov: return a;
    case Opcode::Add: return each([&](size_t k) { return a[k] + b[k]; });
    case Opcode::Mul: return each([&](size_t k) { return a[k] * b[k]; });
    case Opcode::Mad:
      return each([&](size_t k) {
        const float p = a[k] * b[k];
        return p + c[k];
      });
    case Opcode::Dp2: return splat(dot(a, b, 2));
    case Opcode::Dp3: return splat(dot(a, b, 3));
    case Opcode::Dp4: return splat(dot(a, b, 4));
    case Opcode::Dph: {
      const float s = dot(a, b, 3);
      return splat(s + b[3]);
    }
    case Opcode::Xpd: {
      const float p0 = a[1] * b[2], q0 = a[2] * b[1];
      const float p1 = a[2] * b[0], q1 = a[0] * b[2];
      const float p2 = a[0] * b[1], q2 = a[1] * b[0];
      return {p0 - q0, p1 - q1, p2 - q2, 0.0f};
    }
    case Opcode::Min: return each([&](size_t k) { return fmin_spec(a[k], b[k]); });
    case Opcode::Max: return each([&](size_t k) { return fmax_spec(a[k], b[k]); });
    case Opcode::Abs: return each([&](size_t k) { return std::fabs(a[k]); });
    case Opcode::Flr: return each([&](size_t k) { return std::floor(a[k]); });
    case Opcode::Frc: return each([&](size_t k) { return a[k] - std::floor(a[k]); });
    case Opcode::Slt: return each([&](size_t k) { return a[k] < b[k] ? 1.0f : 0.0f; });
    case Opcode::Sge: return each([&](size_t k) { return a[k] >= b[k] ? 1.0f : 0.0f; });
    case Opcode::Seq: return each([&](size_t k) { return a[k] == b[k] ? 1.0f : 0.0f; });
    case Opcode::Sne: return each([&](size_t k) { return a[k] != b[k] ? 1.0f : 0.0f; });
    case Opcode::Cmp: return each([&](size_t k) { return a[k] < 0.0f ? b[k] : c[k]; });
    case Opcode::Lrp:
      return each([&](size_t k) {
        const float p = a[k] * b[k];
        const float one_minus = 1.0f - a[k];
        const float q = one_minus * c[k];
        return p + q;
      });
    case Opcode::Rcp: return splat(1.0f / a[0]);  // IEEE division is correctly rounded
    case Opcode::Rsq: return splat(static_cast<float>(1.0 / std::sqrt(x)));
    case Opcode::Sqrt: return splat(std::sqrt(a[0]));
    case Opcode::Ex2: return splat(static_cast<float>(std::exp2(x)));
    case Opcode::Lg2: return splat(static_cast<float>(std::log2(x)));
    case Opcode::Pow: return splat(static_cast<float>(std::pow(x, double(b[0]))));
    case Opcode::Sin: return splat(static_cast<float>(std::sin(x)));
    case Opcode::Cos: return splat(static_cast<float>(std::cos(x)));
    case Opcode::Nrm3: {
      float dd = a[0] * a[0];
      const float yy = a[1] * a[1];
      dd = dd + yy;
      const float zz = a[2] * a[2];
      dd = dd + zz;
      const float len = std::sqrt(dd);
      return {a[0] / len, a[1] / len, a[2] / len, 0.0f};
    }
    case Opcode::Noise: {
      if (control < 1 || control > 3)
        throw InternalError("eval_alu: NOISE dimension " + std::to_string(control) + " (must be 1..3)");
      for (size_t k = 0; k < 4; ++k) {
        const float s = float(1u << k);
        const float px = s * a[0];
        const float py = control >= 2 ? s * a[1] : 0.0f;
        const float pz = control >= 3 ? s * a[2] : 0.0f;
        d[k] = improved_noise(px, py, pz);
      }
      return d;
    }
    default: break;
  }
  throw InternalError("eval_alu: opcode " + std::string(formats::op_info(op).mnemonic) +
                      " is not an ALU opcode");
}

Mat4 mat_mul(const Mat4& a, const Mat4& b) {
  const D4x4 x = widen(a), y = widen(b);
  D4x4 p{};
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) {
      double s = 0;
      for (size_t k = 0; k < 4; ++k) s += x[r][k] * y[k][c];
      p[r][c] = s;
    }
  return narrow(p);
}

Mat4 mat_transpose(const Mat4& a) {
  Mat4 t{};
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) t[r * 4 + c] = a[c * 4 + r];
  return t;
}

Mat4 mat_adjoint(const Mat4& a) { return narrow(adjugate(widen(a))); }

float mat_det(const Mat4& a) { return static_cast<float>(determinant(widen(a))); }

// SPEC 7.8: INV = ADJ / DET; a singular matrix (det 0) gives +-inf where the
// adjugate element is non-zero and NaN where it is zero (IEEE x / 0).
Mat4 mat_inverse(const Mat4& a) {
  const D4x4 m = widen(a);
  D4x4 adj = adjugate(m);
  const double det = determinant(m);
  for (auto& r : adj)
    for (double& v : r) v = v / det;
  return narrow(adj);
}

}  // namespace sh
