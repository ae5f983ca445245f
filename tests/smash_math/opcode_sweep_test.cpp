// Per-opcode error sweep through the shader unit, in every precision mode.
//
// For every row of kRows (an arithmetic or transcendental opcode, a mode, an
// input domain) the test runs the one-instruction program "OP o0, i0, i1,
// i2" on a smash::ShaderUnit in that mode over two sets of lanes:
//
// - random inputs of both signs over the domain (fixed seeds): the exact
//   value of SPEC's formula on the inputs the machine saw (rounded to
//   binary16 in Half) is computed with MPFR at 256 bits, and the
//   error of every result component is measured: in ULP of the mode's
//   result format (binary32; binary16 in Half, whose ULP is 2^(e-10), 2^-24
//   below 2^-14); for MAD, LRP, XPD and the dot products in ULP of the sum of
//   the magnitudes of the terms (|a b| + |c| ...: with both signs the result
//   may cancel to anything, and this is the bound such a sum can promise);
//   absolutely where results cross zero (NRM3, LG2 near 1, SIN/COS);
// - the fixed special inputs (as dEQP sweeps them): +-0, the smallest
//   subnormal and normal, the largest subnormal, +-1, +-2, the edges of the
//   binades around 1 and 2, the largest finite, +-inf, NaN and binary16's
//   own edges, in every combination of operand x and mixed into the other
//   components. They must give the class SPEC 7.2/7.3 gives (NaN, +-inf, a
//   zero of the right sign) and stay within the row's bound.
//
// The opcodes whose result SPEC defines operation by operation (ADD, MUL,
// MAD, DP*, XPD, LRP, FRC) are in addition checked bit for bit, on every
// lane and component, against that formula evaluated here in the mode's
// arithmetic (binary64 rounded once in reference, binary32 in accurate,
// binary32 with MAD fused in fast, binary32 between binary16 loads and
// stores in half, where MAD's product is rounded to binary16 too). Scalar and dot results must be the same bits in every
// component. The test fails when a measured error exceeds the row's bound.
// With SH_OPCODE_TABLE=path it writes the rows as tab-separated values (op,
// mode, domain, worst, input, bound, samples); scripts/gen-precision-doc.sh
// joins them with the Vulkan and OpenCL bounds into docs/precision.md.
// SH_LONG_SWEEP=1 (what the doc's numbers come from) samples 16x more
// densely. The opcodes whose results are exact (MOV, MIN, MAX, ABS, FLR,
// CMP, SLT, SGE, SEQ, SNE) are checked bit for bit against the formula
// (rounded to binary16 in Half) by OpcodeSweep.Exact, on random inputs and
// the special inputs.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../smash/unit_test_util.h"
#include "formats/semantics/math.h"

namespace {

using smash::Precision;
using Vec4 = formats::Vec4;

// Ulp: ULP of the result; UlpSum: ULP of the sum of the terms' magnitudes
// (MAD, LRP, XPD, DP*); Abs: absolute error.
enum class Metric { Ulp, UlpSum, Abs };

struct Sample {
  Vec4 a, b, c;
};
using Gen = std::function<Sample(std::mt19937_64&)>;

struct Row {
  const char* op;  // mnemonic
  Precision mode;
  const char* domain;
  Metric metric;
  double bound;
  Gen gen;
  // Which special inputs (by a.x as the mode loads it) the row's bound
  // applies to; the others are checked for their class only. Null: all.
  bool (*special_in_domain)(float) = nullptr;
};

// ------------------------------------------------------------------ generators
float uni(std::mt19937_64& r, double lo, double hi) {
  return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(r));
}
// A random float with |x| in [2^lo, 2^hi) (log-uniform: random bit patterns),
// random sign when `sign`.
float logu(std::mt19937_64& r, int lo, int hi, bool sign) {
  const uint32_t a = std::bit_cast<uint32_t>(std::ldexp(1.0f, lo));
  const uint32_t b = std::bit_cast<uint32_t>(std::ldexp(1.0f, hi));
  float x = std::bit_cast<float>(std::uniform_int_distribution<uint32_t>(a, b - 1)(r));
  if (sign && (r() & 1)) x = -x;
  return x;
}
Vec4 v4(const std::function<float()>& f) { return Vec4{f(), f(), f(), f()}; }

// ------------------------------------------------------------------ the opcodes' shapes
enum class Shape { PerComponent, Dot, Vec3, Scalar };
Shape shape_of(const std::string& op) {
  if (op == "DP2" || op == "DP3" || op == "DP4" || op == "DPH") return Shape::Dot;
  if (op == "XPD" || op == "NRM3") return Shape::Vec3;
  if (op == "ADD" || op == "MUL" || op == "MAD" || op == "LRP" || op == "FRC") return Shape::PerComponent;
  return Shape::Scalar;
}
int arity_of(const std::string& op) {
  if (op == "MAD" || op == "LRP") return 3;
  if (op == "ADD" || op == "MUL" || op == "DP2" || op == "DP3" || op == "DP4" || op == "DPH" || op == "XPD" ||
      op == "POW")
    return 2;
  return 1;
}
// SPEC defines these operation by operation (7.2): checked bit for bit.
// NRM3 too: a / sqrt(squared length), in fast a * rsqrt with fast's rsqrt
// (1 / sqrt in float).
bool defined_by_formula(const std::string& op) { return shape_of(op) != Shape::Scalar; }

// ------------------------------------------------------------------ exact values (MPFR)
struct Mp {
  mpfr_t v;
  Mp() { mpfr_init2(v, 256); }
  ~Mp() { mpfr_clear(v); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
};

void setf(Mp& m, float x) { mpfr_set_flt(m.v, x, MPFR_RNDN); }

// The exact value of component k of OP's result for inputs a, b, c, with
// SPEC 7.3's special values where they differ from the real function
// (RSQ(-0) = -inf, EX2(x < -149) = +0); `mag` receives the sum of the
// magnitudes of the terms (Metric::UlpSum).
void exact(const std::string& op, const Sample& s, int k, Mp& r, Mp& mag) {
  Mp t, u, w;
  const Vec4 &a = s.a, &b = s.b, &c = s.c;
  const size_t K = size_t(k);
  auto add_term = [&](Mp& term) {  // r += term, mag += |term|
    mpfr_add(r.v, r.v, term.v, MPFR_RNDN);
    mpfr_abs(term.v, term.v, MPFR_RNDN);
    mpfr_add(mag.v, mag.v, term.v, MPFR_RNDN);
  };
  auto product = [&](float x, float y) {  // t = x * y
    setf(t, x);
    setf(u, y);
    mpfr_mul(t.v, t.v, u.v, MPFR_RNDN);
  };
  mpfr_set_zero(r.v, 1);
  mpfr_set_zero(mag.v, 1);
  const Shape sh = shape_of(op);
  if (op == "DP2" || op == "DP3" || op == "DP4" || op == "DPH") {
    const int n = op == "DP2" ? 2 : op == "DP4" ? 4 : 3;
    for (int i = 0; i < n; ++i) {
      product(a[size_t(i)], b[size_t(i)]);
      add_term(t);
    }
    if (op == "DPH") {
      setf(t, b[3]);
      add_term(t);
    }
  } else if (op == "XPD") {  // x = a.y b.z - a.z b.y, y = a.z b.x - a.x b.z, z = a.x b.y - a.y b.x
    if (k == 3) return;
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    product(a[size_t(i)], b[size_t(j)]);
    add_term(t);
    product(a[size_t(j)], b[size_t(i)]);
    mpfr_neg(t.v, t.v, MPFR_RNDN);
    add_term(t);
  } else if (op == "NRM3") {
    if (k == 3) return;
    for (int i = 0; i < 3; ++i) {
      setf(t, a[size_t(i)]);
      mpfr_sqr(t.v, t.v, MPFR_RNDN);
      mpfr_add(r.v, r.v, t.v, MPFR_RNDN);
    }
    mpfr_rec_sqrt(r.v, r.v, MPFR_RNDN);
    setf(t, a[K]);
    mpfr_mul(r.v, r.v, t.v, MPFR_RNDN);
  } else if (sh == Shape::PerComponent) {
    if (op == "ADD") {
      setf(t, a[K]);
      add_term(t);
      setf(t, b[K]);
      add_term(t);
    } else if (op == "MUL" || op == "MAD") {
      product(a[K], b[K]);
      add_term(t);
      if (op == "MAD") {
        setf(t, c[K]);
        add_term(t);
      }
    } else if (op == "LRP") {  // a b + (1 - a) c
      product(a[K], b[K]);
      add_term(t);
      setf(t, a[K]);
      mpfr_ui_sub(t.v, 1, t.v, MPFR_RNDN);
      setf(u, c[K]);
      mpfr_mul(t.v, t.v, u.v, MPFR_RNDN);
      add_term(t);
    } else if (op == "FRC") {
      setf(t, a[K]);
      mpfr_floor(u.v, t.v);
      mpfr_sub(r.v, t.v, u.v, MPFR_RNDN);
    }
  } else {
    const float x = a[0], y = b[0];
    setf(t, x);
    setf(u, y);
    if (op == "RCP") mpfr_ui_div(r.v, 1, t.v, MPFR_RNDN);
    else if (op == "RSQ") {
      mpfr_rec_sqrt(r.v, t.v, MPFR_RNDN);
      if (x == 0.0f && std::signbit(x)) mpfr_set_inf(r.v, -1);  // SPEC 7.3 (machine)
    } else if (op == "SQRT") mpfr_sqrt(r.v, t.v, MPFR_RNDN);
    else if (op == "EX2") {
      mpfr_exp2(r.v, t.v, MPFR_RNDN);
      if (x < -149.0f) mpfr_set_zero(r.v, 1);  // SPEC 7.3: normative
    } else if (op == "LG2") mpfr_log2(r.v, t.v, MPFR_RNDN);
    else if (op == "POW") mpfr_pow(r.v, t.v, u.v, MPFR_RNDN);  // MPFR follows C Annex F, as SPEC 7.3
    else if (op == "SIN") mpfr_sin(r.v, t.v, MPFR_RNDN);
    else if (op == "COS") mpfr_cos(r.v, t.v, MPFR_RNDN);
    else ADD_FAILURE() << "no exact value for " << op;
  }
}

constexpr double kHuge = std::numeric_limits<double>::infinity();

// |got - e| in ULP of the result format (binary32, or binary16 when `half`)
// at the magnitude of `scale` (e itself, or the sum of the terms'
// magnitudes); inf for a finite exact value counts as the format's overflow
// threshold 2^128 (2^16), as in sweep_test.cpp.
double ulp_error(float got, mpfr_srcptr e, mpfr_srcptr scale, bool half) {
  if (mpfr_nan_p(e) || std::isnan(got)) return (mpfr_nan_p(e) && std::isnan(got)) ? 0.0 : kHuge;
  if (mpfr_inf_p(e)) return (std::isinf(got) && (got > 0) == (mpfr_sgn(e) > 0)) ? 0.0 : kHuge;
  if (mpfr_inf_p(scale)) return std::isfinite(got) ? 0.0 : kHuge;  // an infinite term: no bound on a finite sum
  const int max_exp = half ? 16 : 128, min_exp = half ? -14 : -126, mant = half ? 10 : 23;
  Mp d;
  // At or above the overflow threshold (the midpoint between the largest
  // finite value and 2^max_exp) the correctly rounded result is inf.
  mpfr_set_d(d.v, half ? 65520.0 : 0x1.ffffffp127, MPFR_RNDN);
  if (std::isinf(got) && mpfr_cmpabs(e, d.v) >= 0 && (got > 0) == (mpfr_sgn(e) > 0)) return 0.0;
  if (std::isinf(got)) {
    mpfr_set_ui_2exp(d.v, 1, max_exp, MPFR_RNDN);
    if (got < 0) mpfr_neg(d.v, d.v, MPFR_RNDN);
  } else {
    mpfr_set_flt(d.v, got, MPFR_RNDN);
  }
  mpfr_sub(d.v, d.v, e, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  // exponent of |scale| as 2^E <= |scale| < 2^(E+1)
  const long E = mpfr_zero_p(scale) ? min_exp : std::max<long>(mpfr_get_exp(scale) - 1, min_exp);
  mpfr_mul_2si(d.v, d.v, -(E - mant), MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}

double abs_error(float got, mpfr_srcptr e) {
  if (mpfr_nan_p(e) || std::isnan(got)) return (mpfr_nan_p(e) && std::isnan(got)) ? 0.0 : kHuge;
  if (mpfr_inf_p(e)) return (std::isinf(got) && (got > 0) == (mpfr_sgn(e) > 0)) ? 0.0 : kHuge;
  Mp d;
  mpfr_set_flt(d.v, got, MPFR_RNDN);
  mpfr_sub(d.v, d.v, e, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}

// Half registers hold binary16 values (SPEC 7.1): inputs are rounded as they
// are loaded, so the sweep measures each opcode on the operands it really sees.
Vec4 half4(const Vec4& v) {
  using formats::math::round_to_half;
  return Vec4{round_to_half(v[0]), round_to_half(v[1]), round_to_half(v[2]), round_to_half(v[3])};
}
// The operands as `mode` loads them (SPEC 7.1).
Sample loaded(const Sample& s, Precision mode) {
  if (mode == Precision::Half) return {half4(s.a), half4(s.b), half4(s.c)};
  return s;
}

// Component k of OP's result by SPEC 7.2's formula, operation by operation in
// T (double in reference, float otherwise), on loaded operands; the caller
// applies the mode's store.
template <class T> T formula(const std::string& op, const Sample& s, int k) {
  auto A = [&](int i) { return T(s.a[size_t(i)]); };
  auto B = [&](int i) { return T(s.b[size_t(i)]); };
  auto C = [&](int i) { return T(s.c[size_t(i)]); };
  if (op == "ADD") return A(k) + B(k);
  if (op == "MUL") return A(k) * B(k);
  if (op == "MAD") {
    const T p = A(k) * B(k);
    return p + C(k);
  }
  if (op == "LRP") {
    const T p = A(k) * B(k), q = (T(1) - A(k)) * C(k);
    return p + q;
  }
  if (op == "FRC") return A(k) - std::floor(A(k));
  if (op == "NRM3") {  // the squared length left to right, then a.k / sqrt of it
    if (k == 3) return T(0);
    T d = A(0) * A(0);
    const T y = A(1) * A(1), z = A(2) * A(2);
    d = d + y;
    d = d + z;
    return A(k) / std::sqrt(d);
  }
  if (op == "XPD") {
    if (k == 3) return T(0);
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const T p = A(i) * B(j), q = A(j) * B(i);
    return p - q;
  }
  const int n = op == "DP2" ? 2 : op == "DP4" ? 4 : 3;  // DP2..DPH, left to right
  T r = A(0) * B(0);
  for (int i = 1; i < n; ++i) {
    const T p = A(i) * B(i);
    r = r + p;
  }
  if (op == "DPH") r = r + B(3);
  return r;
}
float formula_in_mode(const std::string& op, const Sample& in, int k, Precision mode) {
  if (mode == Precision::Reference) return float(formula<double>(op, in, k));
  if (op == "NRM3" && mode == Precision::Fast && k < 3) {  // fast: a.k * (1 / sqrt(d))
    float d = in.a[0] * in.a[0];
    const float y = in.a[1] * in.a[1], z = in.a[2] * in.a[2];
    d = d + y;
    d = d + z;
    return in.a[size_t(k)] * (1.0f / std::sqrt(d));
  }
  // fast: MAD fused, one rounding (SPEC 7.2).
  if (op == "MAD" && mode == Precision::Fast) return std::fma(in.a[size_t(k)], in.b[size_t(k)], in.c[size_t(k)]);
  // half: MAD's product rounded to binary16 as a MUL's result is stored (SPEC 7.2).
  if (op == "MAD" && mode == Precision::Half) {
    const float p = formats::math::round_to_half(in.a[size_t(k)] * in.b[size_t(k)]);
    return formats::math::round_to_half(p + in.c[size_t(k)]);
  }
  const float r = formula<float>(op, in, k);
  if (mode == Precision::Half) return formats::math::round_to_half(r);
  return r;
}

// ------------------------------------------------------------------ special inputs
// dEQP-style: zeros, the smallest subnormal, the largest subnormal, the
// smallest normal, +-1, +-2, the floats around 1 and 2 (binade edges), the
// largest finite, the infinities, NaN, and binary16's edges (its largest
// finite, its overflow threshold 65520, its smallest normal and subnormal).
std::vector<float> special_inputs() {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> pos = {0x1p-149f, 0x1p-126f - 0x1p-149f, 0x1p-126f, 0x1p-24f, 0x1p-14f,
                            1.0f - 0x1p-24f, 1.0f, 1.0f + 0x1p-23f, 2.0f - 0x1p-23f, 2.0f,
                            65504.0f, 65520.0f, FLT_MAX, inf};
  std::vector<float> v = {0.0f, -0.0f, std::numeric_limits<float>::quiet_NaN()};
  for (float x : pos) {
    v.push_back(x);
    v.push_back(-x);
  }
  return v;
}

// Lanes of special inputs for an opcode of `arity` operands: every
// combination of the specials in operand x (a.x, b.x, c.x), the other
// components specials drawn at random (fixed seed), so the per-component
// and dot opcodes meet them in every position too.
std::vector<Sample> special_samples(int arity) {
  const std::vector<float> sp = special_inputs();
  const size_t n = sp.size();
  size_t lanes = n;
  for (int i = 1; i < arity; ++i) lanes *= n;
  lanes = std::max<size_t>(lanes, 4 * n);
  std::mt19937_64 rng(0x5bec1a1ull);
  auto pick = [&] { return sp[rng() % n]; };
  std::vector<Sample> v(lanes);
  for (size_t l = 0; l < lanes; ++l) {
    v[l].a = v4(pick);
    v[l].b = v4(pick);
    v[l].c = v4(pick);
    v[l].a[0] = sp[l % n];
    if (arity >= 2) v[l].b[0] = sp[(l / n) % n];
    if (arity >= 3) v[l].c[0] = sp[(l / (n * n)) % n];
  }
  return v;
}

// ------------------------------------------------------------------ rows
constexpr double kPi = 3.14159265358979;
const Precision R = Precision::Reference, A = Precision::Accurate, F = Precision::Fast, H = Precision::Half;

// Domains, both signs. "any": |x| in [2^-60, 2^60) (no overflow of a sum or
// product). MAD, LRP, XPD and the dot products: |x| in [2^-20, 2^20), so
// terms of very different sizes and cancellation both occur.
Sample any2(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -60, 60, true); }), v4([&] { return logu(r, -60, 60, true); }), {}};
}
Sample any3(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -20, 20, true); }), v4([&] { return logu(r, -20, 20, true); }),
          v4([&] { return logu(r, -20, 20, true); })};
}
// Half: results must stay inside binary16's range: |operands| in [2^-6, 2^6).
Sample any3h(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -6, 6, true); }), v4([&] { return logu(r, -6, 6, true); }),
          v4([&] { return logu(r, -6, 6, true); })};
}
Sample any2h(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -6, 7, true); }), v4([&] { return logu(r, -6, 7, true); }), {}};
}
// LRP: t in [-2, 2] (inside and outside [0, 1]), x, y as any3.
Sample lrp(std::mt19937_64& r) {
  Sample s = any3(r);
  s.a = v4([&] { return uni(r, -2, 2); });
  return s;
}
Sample lrph(std::mt19937_64& r) {
  Sample s = any3h(r);
  s.a = v4([&] { return uni(r, -2, 2); });
  return s;
}
Sample frc(std::mt19937_64& r) { return {v4([&] { return logu(r, -30, 30, true); }), {}, {}}; }
Sample frch(std::mt19937_64& r) { return {v4([&] { return logu(r, -14, 15, true); }), {}, {}}; }
Sample nrm(std::mt19937_64& r) { return {v4([&] { return logu(r, -60, 60, true); }), {}, {}}; }
Sample nrmh(std::mt19937_64& r) { return {v4([&] { return logu(r, -6, 6, true); }), {}, {}}; }
Gen scalar(std::function<float(std::mt19937_64&)> f) {
  return [f](std::mt19937_64& r) {
    Sample s;
    s.a = Vec4{f(r), 0, 0, 0};
    return s;
  };
}
Sample pw(std::mt19937_64& r, double lmax) {
  // x in [2^-8, 2^8], y with |y log2 x| <= lmax (results within range)
  Sample s;
  const float x = logu(r, -8, 8, false);
  const double l = std::log2(double(x));
  const double ymax = std::min(64.0, lmax / std::max(std::fabs(l), 1e-3));
  s.a = Vec4{x, 0, 0, 0};
  s.b = Vec4{uni(r, -ymax, ymax), 0, 0, 0};
  return s;
}
bool inside_half_to_2(float x) { return x >= 0.5f && x <= 2.0f; }
bool outside_half_to_2(float x) { return !inside_half_to_2(x); }

std::vector<Row> rows() {
  std::vector<Row> v;
  auto both = [&](const char* op, const char* dom, Metric m, double bf, double bh, Gen g, const char* domh, Gen gh) {
    // Reference rounds an fp64 result to float: double rounding, <= 0.5 + 2^-29 ULP.
    for (Precision p : {R, A, F})
      v.push_back({op, p, dom, m, p == R && m == Metric::Ulp ? std::max(bf, 0.501) : bf, g});
    v.push_back({op, H, domh, m, bh, gh});
  };
  const Gen rcp_all = scalar([](std::mt19937_64& r) { return logu(r, -126, 126, true); });
  const Gen rcp_h = scalar([](std::mt19937_64& r) { return logu(r, -14, 14, true); });
  const Gen pos_all = scalar([](std::mt19937_64& r) { return logu(r, -126, 127, false); });
  const Gen pos_h = scalar([](std::mt19937_64& r) { return logu(r, -14, 15, false); });
  const char* any = "\\|x\\|,\\|y\\| in [2^-60, 2^60)";
  const char* anyh = "\\|x\\|,\\|y\\| in [2^-6, 2^7)";
  const char* any3d = "\\|x\\|,\\|y\\|,\\|z\\| in [2^-20, 2^20), ULP of the terms' sum";
  const char* any3dh = "\\|x\\|,\\|y\\|,\\|z\\| in [2^-6, 2^6), ULP of the terms' sum";
  both("ADD", any, Metric::Ulp, 0.5, 0.501, any2, anyh, any2h);
  both("MUL", any, Metric::Ulp, 0.5, 0.501, any2, anyh, any2h);
  // half: two binary16 roundings, the product's (as MUL stores it) and the sum's (SPEC 7.2).
  both("MAD", any3d, Metric::UlpSum, 1.01, 1.01, any3, any3dh, any3h);
  v[v.size() - 2].bound = 0.5;  // fast: fused, one correctly rounded operation (SPEC 7.2)
  both("DP2", any3d, Metric::UlpSum, 1.5, 0.51, any3, any3dh, any3h);
  both("DP3", any3d, Metric::UlpSum, 2.5, 0.51, any3, any3dh, any3h);
  both("DP4", any3d, Metric::UlpSum, 3.5, 0.51, any3, any3dh, any3h);
  both("DPH", any3d, Metric::UlpSum, 3.5, 0.51, any3, any3dh, any3h);
  both("XPD", any3d, Metric::UlpSum, 1.5, 0.51, any3, any3dh, any3h);
  both("LRP", "t in [-2, 2], \\|x\\|,\\|y\\| in [2^-20, 2^20), ULP of the terms' sum", Metric::UlpSum, 2.5, 0.51, lrp,
       "t in [-2, 2], \\|x\\|,\\|y\\| in [2^-6, 2^6), ULP of the terms' sum", lrph);
  // FRC is one correctly rounded subtraction of an exact floor: 0.5 ULP.
  both("FRC", "\\|x\\| in [2^-30, 2^30)", Metric::Ulp, 0.5, 0.5, frc, "\\|x\\| in [2^-14, 2^15)", frch);
  both("NRM3", "\\|x\\|,\\|y\\|,\\|z\\| in [2^-60, 2^60) absolute", Metric::Abs, 0x1p-22, 0x1p-11, nrm,
       "\\|x\\|,\\|y\\|,\\|z\\| in [2^-6, 2^6) absolute", nrmh);
  both("RCP", "\\|x\\| in [2^-126, 2^126)", Metric::Ulp, 0.5, 0.501, rcp_all, "\\|x\\| in [2^-14, 2^14)", rcp_h);
  // Reference rows of the transcendentals: the host's double libm, rounded
  // to float once (correctly rounded double results give <= 0.5 + 2^-29).
  for (Precision p : {R, A, F}) {
    v.push_back({"RSQ", p, "x in [2^-126, 2^127)", Metric::Ulp, p == F ? 1.5 : 0.501, pos_all});
    v.push_back({"SQRT", p, "x in [2^-126, 2^127)", Metric::Ulp, 0.501, pos_all});
    v.push_back({"EX2", p, "[-126, 127]", Metric::Ulp, p == F ? 1.25 : 0.501,
                 scalar([](std::mt19937_64& r) { return uni(r, -126, 127); })});
    v.push_back({"LG2", p, "x in [2^-126, 2^127)", Metric::Ulp, p == F ? 3.0 : 0.501, pos_all, outside_half_to_2});
    v.push_back({"LG2", p, "[0.5, 2] absolute", Metric::Abs, p == F ? 0x1p-22 : 3e-8,
                 scalar([](std::mt19937_64& r) { return uni(r, 0.5, 2); }), inside_half_to_2});
    v.push_back({"POW", p, "x in [2^-8, 2^8], \\|y log2 x\\| <= 120", Metric::Ulp, p == F ? 128.0 : 0.501,
                 [](std::mt19937_64& r) { return pw(r, 120); }});
    v.push_back({"SIN", p, "[-pi, pi] absolute", Metric::Abs, p == F ? 0x1p-22 : 3e-8,
                 scalar([](std::mt19937_64& r) { return uni(r, -kPi, kPi); })});
    v.push_back({"SIN", p, "[-1e5, 1e5] absolute", Metric::Abs, p == F ? 0x1p-22 : 3e-8,
                 scalar([](std::mt19937_64& r) { return uni(r, -1e5, 1e5); })});
    v.push_back({"COS", p, "[-pi, pi] absolute", Metric::Abs, p == F ? 0x1p-22 : 3e-8,
                 scalar([](std::mt19937_64& r) { return uni(r, -kPi, kPi); })});
    v.push_back({"COS", p, "[-1e5, 1e5] absolute", Metric::Abs, p == F ? 0x1p-22 : 3e-8,
                 scalar([](std::mt19937_64& r) { return uni(r, -1e5, 1e5); })});
  }
  v.push_back({"RSQ", H, "x in [2^-14, 2^15)", Metric::Ulp, 0.501, pos_h});
  v.push_back({"SQRT", H, "x in [2^-14, 2^15)", Metric::Ulp, 0.501, pos_h});
  v.push_back({"EX2", H, "[-14, 15]", Metric::Ulp, 0.501, scalar([](std::mt19937_64& r) { return uni(r, -14, 15); })});
  v.push_back({"LG2", H, "x in [2^-14, 2^15)", Metric::Ulp, 0.501, pos_h, outside_half_to_2});
  v.push_back({"LG2", H, "[0.5, 2] absolute", Metric::Abs, 0x1p-11,
               scalar([](std::mt19937_64& r) { return uni(r, 0.5, 2); }), inside_half_to_2});
  v.push_back({"POW", H, "x in [2^-8, 2^8], \\|y log2 x\\| <= 15", Metric::Ulp, 0.501,
               [](std::mt19937_64& r) { return pw(r, 15); }});
  v.push_back({"SIN", H, "[-pi, pi] absolute", Metric::Abs, 0x1p-11,
               scalar([](std::mt19937_64& r) { return uni(r, -kPi, kPi); })});
  v.push_back({"COS", H, "[-pi, pi] absolute", Metric::Abs, 0x1p-11,
               scalar([](std::mt19937_64& r) { return uni(r, -kPi, kPi); })});
  return v;
}

struct Result {
  double worst = 0.0;
  Sample at{};
  float got = 0.0f;
  size_t samples = 0;       // random result components measured
  size_t specials = 0;      // special-input lanes run
  size_t bit_mismatches = 0;  // formula opcodes: lanes not bit for bit SPEC's formula
  size_t bad_specials = 0;  // special lanes of the wrong class or beyond the bound
  std::string first_bad;    // the first of either
};

bool long_sweep() {
  const char* e = std::getenv("SH_LONG_SWEEP");
  return e != nullptr && *e != '\0' && std::string(e) != "0";
}

std::string fmt_input(const std::string& op, const Sample& s);

// Runs the row's random and special lanes through a shader unit and
// measures them (header comment).
Result measure(const Row& row, uint64_t seed) {
  const std::string op = row.op;
  const Shape shape = shape_of(op);
  // Per-component opcodes measure 4 independent results per lane.
  const size_t n = (long_sweep() ? (size_t(1) << 19) : (size_t(1) << 15)) / (shape == Shape::PerComponent ? 4 : 1);
  std::mt19937_64 rng(seed);
  std::vector<Sample> s(n);
  for (auto& x : s) x = row.gen(rng);
  const std::vector<Sample> sp = special_samples(arity_of(op));
  s.insert(s.end(), sp.begin(), sp.end());
  const int arity = arity_of(op);
  const std::string srcs = arity == 3 ? ", i0, i1, i2" : arity == 2 ? ", i0, i1" : ", i0";
  formats::Module m = smash_test::load(smash_test::vertex_text("", "  " + op + " o0" + srcs));
  smash::ShaderUnit unit(m, 0, "sweep", row.mode);
  smash::Batch b(uint32_t(s.size()), unit.input_count(), unit.output_count());
  for (uint32_t l = 0; l < s.size(); ++l)
    for (uint32_t c = 0; c < 4; ++c) {
      b.in(0, c, l) = s[l].a[c];
      b.in(1, c, l) = s[l].b[c];
      b.in(2, c, l) = s[l].c[c];
    }
  unit.run(b, m.constants);
  const bool half = row.mode == Precision::Half;
  const bool by_formula = defined_by_formula(op);
  Result res;
  res.specials = sp.size();
  Mp e, mag;
  auto bad = [&](size_t& count, const Sample& in, int k, float got, const char* what) {
    if (count++ == 0 && res.first_bad.empty()) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " component %d: got %.9g (0x%08x) ", k, double(got), std::bit_cast<uint32_t>(got));
      res.first_bad = std::string(what) + " at " + fmt_input(op, in) + buf;
    }
  };
  for (uint32_t l = 0; l < s.size(); ++l) {
    const bool special = l >= n;
    const Sample in = loaded(s[l], row.mode);
    const int components = shape == Shape::Scalar || shape == Shape::Dot ? 1 : 4;
    // Replicated results are the same bits in every component.
    for (int k = components; k < 4; ++k)
      if (std::bit_cast<uint32_t>(b.out(0, uint32_t(k), l)) != std::bit_cast<uint32_t>(b.out(0, 0, l)))
        bad(special ? res.bad_specials : res.bit_mismatches, in, k, b.out(0, uint32_t(k), l), "not replicated");
    for (int k = 0; k < components; ++k) {
      const float got = b.out(0, uint32_t(k), l);
      if (by_formula) {
        const float want = formula_in_mode(op, in, k, row.mode);
        if (std::bit_cast<uint32_t>(got) != std::bit_cast<uint32_t>(want) && !(std::isnan(got) && std::isnan(want)))
          bad(special ? res.bad_specials : res.bit_mismatches, in, k, got, "not SPEC's formula");
        if (special) continue;  // the formula is the check; no error bound on special operands
      }
      if (shape == Shape::Vec3 && k == 3) {
        if (std::bit_cast<uint32_t>(got) != 0u) bad(special ? res.bad_specials : res.bit_mismatches, in, k, got, "w not +0");
        continue;
      }
      exact(op, in, k, e, mag);
      double err;
      if (row.metric == Metric::Abs) err = abs_error(got, e.v);
      else err = ulp_error(got, e.v, row.metric == Metric::UlpSum ? mag.v : e.v, half);
      if (special) {
        // The class: NaN, infinities (via the error), a zero's sign.
        const bool zero_sign_wrong = got == 0.0f && mpfr_number_p(e.v) && !mpfr_nan_p(e.v) &&
                                     mpfr_zero_p(e.v) && std::signbit(got) != (mpfr_signbit(e.v) != 0);
        const bool class_wrong = (std::isnan(got) != (mpfr_nan_p(e.v) != 0)) ||
                                 (mpfr_inf_p(e.v) && !(std::isinf(got) && std::signbit(got) == (mpfr_signbit(e.v) != 0)));
        const bool bounded = row.special_in_domain == nullptr || row.special_in_domain(in.a[0]);
        if (zero_sign_wrong || class_wrong || (bounded && err > row.bound))
          bad(res.bad_specials, in, k, got, class_wrong ? "wrong class" : zero_sign_wrong ? "wrong sign of zero" : "beyond the bound");
        continue;
      }
      ++res.samples;
      if (res.samples == 1 || err > res.worst) {
        res.worst = err;
        res.at = in;  // the operands as the mode loaded them
        res.got = got;
      }
    }
  }
  return res;
}

std::string fmt_err(double v, Metric m) {
  char buf[64];
  if (m != Metric::Abs) std::snprintf(buf, sizeof buf, "%.4f", v);
  else if (v == 0.0) std::snprintf(buf, sizeof buf, "0");
  else std::snprintf(buf, sizeof buf, "%.3g (2^%.1f)", v, std::log2(v));
  return buf;
}

std::string fmt_input(const std::string& op, const Sample& s) {
  char buf[160];
  auto g = [](float x) { return static_cast<double>(x); };
  if (op == "ADD" || op == "MUL" || op == "POW")
    std::snprintf(buf, sizeof buf, "x=%.9g, y=%.9g", g(s.a[0]), g(s.b[0]));
  else if (op == "MAD" || op == "LRP")
    std::snprintf(buf, sizeof buf, "%.9g, %.9g, %.9g", g(s.a[0]), g(s.b[0]), g(s.c[0]));
  else if (op == "NRM3")
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", g(s.a[0]), g(s.a[1]), g(s.a[2]));
  else if (op == "DP2" || op == "DP3" || op == "DP4" || op == "DPH" || op == "XPD")
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g, %.6g).(%.6g, %.6g, %.6g, %.6g)", g(s.a[0]), g(s.a[1]),
                  g(s.a[2]), g(s.a[3]), g(s.b[0]), g(s.b[1]), g(s.b[2]), g(s.b[3]));
  else
    std::snprintf(buf, sizeof buf, "%.9g", g(s.a[0]));
  return buf;
}

std::vector<std::string>& table_lines() {
  static std::vector<std::string> t;
  return t;
}

class OpcodeTableWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("SH_OPCODE_TABLE");
    if (path == nullptr || *path == '\0') return;
    std::ofstream out(path);
    for (const auto& l : table_lines()) out << l << "\n";
  }
};
const auto* const g_opcode_env = ::testing::AddGlobalTestEnvironment(new OpcodeTableWriter);

void sweep_op(const char* op) {
  const std::vector<Row> all = rows();
  int n = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    const Row& row = all[i];
    if (std::string(row.op) != op) continue;
    ++n;
    const Result r = measure(row, 0x0dc0de00ull + i);
    const std::string mode(smash::precision_name(row.mode));
    const char* unit = row.metric == Metric::Abs ? "abs" : (row.mode == Precision::Half ? "half ULP" : "ULP");
    std::printf("%-5s %-9s %-40s worst %s %s at %s (got %.9g, %zu samples, %zu special lanes)\n", op, mode.c_str(),
                row.domain, fmt_err(r.worst, row.metric).c_str(), unit, fmt_input(op, r.at).c_str(), double(r.got),
                r.samples, r.specials);
    EXPECT_LE(r.worst, row.bound) << op << " " << mode << " " << row.domain << " at " << fmt_input(op, r.at);
    EXPECT_EQ(r.bit_mismatches, 0u) << op << " " << mode << " " << row.domain << ": first " << r.first_bad;
    EXPECT_EQ(r.bad_specials, 0u) << op << " " << mode << " " << row.domain << " special inputs: first " << r.first_bad;
    table_lines().push_back(std::string(op) + "\t" + mode + "\t" + row.domain + "\t" + fmt_err(r.worst, row.metric) +
                            " " + unit + "\t" + fmt_input(op, r.at) + "\t" + fmt_err(row.bound, row.metric) + " " +
                            unit + "\t" + std::to_string(r.samples));
  }
  EXPECT_GT(n, 0) << "no rows for " << op;
}

}  // namespace

// The exact opcodes: the machine's result is the formula's, bit for bit
// (binary16-rounded in Half; NaN matches any NaN), in every
// component, on random inputs with |x| in [2^-60, 2^60), random signs, a
// share of +-0 and equal operands, and the special inputs.
TEST(OpcodeSweep, Exact) {
  const char* ops[] = {"MOV", "MIN", "MAX", "ABS", "FLR", "CMP", "SLT", "SGE", "SEQ", "SNE"};
  const size_t n = size_t(1) << 14;
  for (const char* opc : ops) {
    const std::string op = opc;
    for (Precision p : {R, A, F, H}) {
      std::mt19937_64 rng(0xe4ac7ull);
      std::vector<Sample> s(n);
      for (auto& x : s) {
        x = any2(rng);
        x.c = v4([&] { return logu(rng, -60, 60, true); });
        if (rng() % 8 == 0) x.b = x.a;
        if (rng() % 8 == 0) x.a[0] = (rng() & 1) ? 0.0f : -0.0f;
      }
      const std::vector<Sample> sp = special_samples(op == "CMP" ? 3 : 2);
      s.insert(s.end(), sp.begin(), sp.end());
      const std::string srcs = op == "CMP" ? ", i0, i1, i2" : (op == "MOV" || op == "ABS" || op == "FLR") ? ", i0" : ", i0, i1";
      formats::Module m = smash_test::load(smash_test::vertex_text("", "  " + op + " o0" + srcs));
      smash::ShaderUnit unit(m, 0, "exact", p);
      smash::Batch b(uint32_t(s.size()), unit.input_count(), unit.output_count());
      for (uint32_t l = 0; l < s.size(); ++l)
        for (uint32_t c = 0; c < 4; ++c) {
          b.in(0, c, l) = s[l].a[c];
          b.in(1, c, l) = s[l].b[c];
          b.in(2, c, l) = s[l].c[c];
        }
      unit.run(b, m.constants);
      size_t bad = 0;
      Sample first_bad{};
      for (uint32_t l = 0; l < s.size(); ++l) {
        const Sample in = loaded(s[l], p);
        for (uint32_t k = 0; k < 4; ++k) {  // every component
          const float x = in.a[k], y = in.b[k], z = in.c[k];
          float want = 0;
          if (op == "MOV") want = x;
          else if (op == "MIN") want = std::isnan(x) ? y : std::isnan(y) ? x : x == y ? (std::signbit(x) ? x : y) : (y < x ? y : x);
          else if (op == "MAX") want = std::isnan(x) ? y : std::isnan(y) ? x : x == y ? (std::signbit(x) ? y : x) : (x < y ? y : x);
          else if (op == "ABS") want = std::fabs(x);
          else if (op == "FLR") want = std::floor(x);
          else if (op == "CMP") want = x < 0 ? y : z;
          else if (op == "SLT") want = x < y ? 1.0f : 0.0f;
          else if (op == "SGE") want = x >= y ? 1.0f : 0.0f;
          else if (op == "SEQ") want = x == y ? 1.0f : 0.0f;
          else if (op == "SNE") want = x != y ? 1.0f : 0.0f;
          if (p == H) want = formats::math::round_to_half(want);
          const float got = b.out(0, k, l);
          if (std::bit_cast<uint32_t>(got) != std::bit_cast<uint32_t>(want) && !(std::isnan(got) && std::isnan(want))) {
            if (bad++ == 0) first_bad = s[l];
          }
        }
      }
      const std::string mode(smash::precision_name(p));
      EXPECT_EQ(bad, 0u) << op << " " << mode << " first at " << fmt_input("MAD", first_bad);
      table_lines().push_back(op + "\t" + mode + "\t" + "\\|x\\| in [2^-60, 2^60), +-0, special inputs" + "\t" +
                              (bad == 0 ? "0 (bit-exact)" : std::to_string(bad) + " mismatches") + "\t-\t" +
                              "0 (bit-exact)\t" + std::to_string(4 * s.size()));
    }
  }
}

TEST(OpcodeSweep, Add) { sweep_op("ADD"); }
TEST(OpcodeSweep, Mul) { sweep_op("MUL"); }
TEST(OpcodeSweep, Mad) { sweep_op("MAD"); }
TEST(OpcodeSweep, Dp2) { sweep_op("DP2"); }
TEST(OpcodeSweep, Dp3) { sweep_op("DP3"); }
TEST(OpcodeSweep, Dp4) { sweep_op("DP4"); }
TEST(OpcodeSweep, Dph) { sweep_op("DPH"); }
TEST(OpcodeSweep, Xpd) { sweep_op("XPD"); }
TEST(OpcodeSweep, Lrp) { sweep_op("LRP"); }
TEST(OpcodeSweep, Frc) { sweep_op("FRC"); }
TEST(OpcodeSweep, Nrm3) { sweep_op("NRM3"); }
TEST(OpcodeSweep, Rcp) { sweep_op("RCP"); }
TEST(OpcodeSweep, Rsq) { sweep_op("RSQ"); }
TEST(OpcodeSweep, Sqrt) { sweep_op("SQRT"); }
TEST(OpcodeSweep, Ex2) { sweep_op("EX2"); }
TEST(OpcodeSweep, Lg2) { sweep_op("LG2"); }
TEST(OpcodeSweep, Pow) { sweep_op("POW"); }
TEST(OpcodeSweep, Sin) { sweep_op("SIN"); }
TEST(OpcodeSweep, Cos) { sweep_op("COS"); }
