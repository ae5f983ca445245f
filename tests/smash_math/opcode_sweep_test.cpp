// Per-opcode error sweep through the shader unit, in every precision mode.
//
// For every row of kRows (an arithmetic or transcendental opcode, a mode, an
// input domain) the test runs the one-instruction program "OP o0, i0, i1,
// i2" over random inputs of the domain (fixed seeds) on a smash::ShaderUnit
// in that mode, computes the exact value of SPEC's formula on the inputs the
// machine saw (flushed in Fast) with MPFR at 256 bits, and measures the
// error of component x of the result: in ULP of the mode's result format
// (binary32; binary16 in Half, whose ULP is 2^(e-10), 2^-24 below 2^-14), or
// absolutely where ULP is meaningless (results near zero: FRC, XPD, NRM3,
// LG2 near 1, SIN/COS). The test fails when a measured error exceeds the
// row's bound. With SH_OPCODE_TABLE=path it writes the rows as
// tab-separated values (op, mode, domain, worst, input, bound, metric);
// scripts/gen-precision-doc.sh joins them with the Vulkan and OpenCL bounds
// into docs/precision.md. SH_LONG_SWEEP=1 samples 16x more densely. The opcodes whose results are
// exact (MOV, MIN, MAX, ABS, FLR, CMP, SLT, SGE, SEQ, SNE) are checked bit for
// bit against the formula (rounded to binary16 in Half) by OpcodeSweep.Exact.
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

enum class Metric { Ulp, Abs };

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

// ------------------------------------------------------------------ exact values (MPFR)
struct Mp {
  mpfr_t v;
  Mp() { mpfr_init2(v, 256); }
  ~Mp() { mpfr_clear(v); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
};

void setf(Mp& m, float x) { mpfr_set_flt(m.v, x, MPFR_RNDN); }

// The exact value of component x of OP's result for inputs a, b, c.
void exact(const std::string& op, const Sample& s, Mp& r) {
  Mp t, u, w;
  const Vec4 &a = s.a, &b = s.b, &c = s.c;
  auto dot = [&](int n, bool h) {
    mpfr_set_zero(r.v, 1);
    for (int k = 0; k < n; ++k) {
      setf(t, a[size_t(k)]);
      setf(u, b[size_t(k)]);
      mpfr_mul(t.v, t.v, u.v, MPFR_RNDN);
      mpfr_add(r.v, r.v, t.v, MPFR_RNDN);
    }
    if (h) {
      setf(t, b[3]);
      mpfr_add(r.v, r.v, t.v, MPFR_RNDN);
    }
  };
  if (op == "ADD" || op == "MUL" || op == "MAD") {
    setf(t, a[0]);
    setf(u, b[0]);
    if (op == "ADD") mpfr_add(r.v, t.v, u.v, MPFR_RNDN);
    else mpfr_mul(r.v, t.v, u.v, MPFR_RNDN);
    if (op == "MAD") {
      setf(w, c[0]);
      mpfr_add(r.v, r.v, w.v, MPFR_RNDN);
    }
  } else if (op == "DP2") dot(2, false);
  else if (op == "DP3") dot(3, false);
  else if (op == "DP4") dot(4, false);
  else if (op == "DPH") dot(3, true);
  else if (op == "XPD") {  // x = a.y b.z - a.z b.y
    setf(t, a[1]);
    setf(u, b[2]);
    mpfr_mul(r.v, t.v, u.v, MPFR_RNDN);
    setf(t, a[2]);
    setf(u, b[1]);
    mpfr_mul(t.v, t.v, u.v, MPFR_RNDN);
    mpfr_sub(r.v, r.v, t.v, MPFR_RNDN);
  } else if (op == "LRP") {  // a b + (1 - a) c
    setf(t, a[0]);
    setf(u, b[0]);
    mpfr_mul(r.v, t.v, u.v, MPFR_RNDN);
    mpfr_ui_sub(t.v, 1, t.v, MPFR_RNDN);
    setf(w, c[0]);
    mpfr_mul(t.v, t.v, w.v, MPFR_RNDN);
    mpfr_add(r.v, r.v, t.v, MPFR_RNDN);
  } else if (op == "FRC") {
    setf(t, a[0]);
    mpfr_floor(u.v, t.v);
    mpfr_sub(r.v, t.v, u.v, MPFR_RNDN);
  } else if (op == "NRM3") {
    mpfr_set_zero(r.v, 1);
    for (int k = 0; k < 3; ++k) {
      setf(t, a[size_t(k)]);
      mpfr_sqr(t.v, t.v, MPFR_RNDN);
      mpfr_add(r.v, r.v, t.v, MPFR_RNDN);
    }
    mpfr_rec_sqrt(r.v, r.v, MPFR_RNDN);
    setf(t, a[0]);
    mpfr_mul(r.v, r.v, t.v, MPFR_RNDN);
  } else {
    setf(t, a[0]);
    setf(u, b[0]);
    if (op == "RCP") mpfr_ui_div(r.v, 1, t.v, MPFR_RNDN);
    else if (op == "RSQ") mpfr_rec_sqrt(r.v, t.v, MPFR_RNDN);
    else if (op == "SQRT") mpfr_sqrt(r.v, t.v, MPFR_RNDN);
    else if (op == "EX2") mpfr_exp2(r.v, t.v, MPFR_RNDN);
    else if (op == "LG2") mpfr_log2(r.v, t.v, MPFR_RNDN);
    else if (op == "POW") mpfr_pow(r.v, t.v, u.v, MPFR_RNDN);
    else if (op == "SIN") mpfr_sin(r.v, t.v, MPFR_RNDN);
    else if (op == "COS") mpfr_cos(r.v, t.v, MPFR_RNDN);
    else ADD_FAILURE() << "no exact value for " << op;
  }
}

constexpr double kHuge = std::numeric_limits<double>::infinity();

// |got - exact| in ULP of the result format (binary32, or binary16 when
// `half`); inf for a finite exact value counts as the format's overflow
// threshold 2^128 (2^16), as in sweep_test.cpp.
double ulp_error(float got, mpfr_srcptr e, bool half) {
  if (mpfr_nan_p(e) || std::isnan(got)) return (mpfr_nan_p(e) && std::isnan(got)) ? 0.0 : kHuge;
  if (mpfr_inf_p(e)) return (std::isinf(got) && (got > 0) == (mpfr_sgn(e) > 0)) ? 0.0 : kHuge;
  const int max_exp = half ? 16 : 128, min_exp = half ? -14 : -126, mant = half ? 10 : 23;
  Mp d;
  if (std::isinf(got)) {
    mpfr_set_ui_2exp(d.v, 1, max_exp, MPFR_RNDN);
    if (got < 0) mpfr_neg(d.v, d.v, MPFR_RNDN);
  } else {
    mpfr_set_flt(d.v, got, MPFR_RNDN);
  }
  mpfr_sub(d.v, d.v, e, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  // exponent of |e| as 2^E <= |e| < 2^(E+1)
  const long E = mpfr_zero_p(e) ? min_exp : std::max<long>(mpfr_get_exp(e) - 1, min_exp);
  mpfr_mul_2si(d.v, d.v, -(E - mant), MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}

double abs_error(float got, mpfr_srcptr e) {
  if (mpfr_nan_p(e) || std::isnan(got)) return (mpfr_nan_p(e) && std::isnan(got)) ? 0.0 : kHuge;
  Mp d;
  mpfr_set_flt(d.v, got, MPFR_RNDN);
  mpfr_sub(d.v, d.v, e, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}

float ftz(float x) { return std::fabs(x) < FLT_MIN ? std::copysign(0.0f, x) : x; }
Vec4 ftz4(const Vec4& v) { return Vec4{ftz(v[0]), ftz(v[1]), ftz(v[2]), ftz(v[3])}; }
// Half registers hold binary16 values (SPEC 7.1): inputs are rounded as they
// are loaded, so the sweep measures each opcode on the operands it really sees.
Vec4 half4(const Vec4& v) {
  using formats::math::round_to_half;
  return Vec4{round_to_half(v[0]), round_to_half(v[1]), round_to_half(v[2]), round_to_half(v[3])};
}

// ------------------------------------------------------------------ rows
constexpr double kPi = 3.14159265358979;
const Precision R = Precision::Reference, A = Precision::Accurate, F = Precision::Fast, H = Precision::Half;

// Domains. "any": |x| in [2^-60, 2^60) with random signs (no overflow of the
// sum or product). Positive domains keep DP/MAD/LRP free of cancellation, so
// ULP of the result is meaningful.
Sample any2(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -60, 60, true); }), v4([&] { return logu(r, -60, 60, true); }), {}};
}
Sample pos3(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -20, 20, false); }), v4([&] { return logu(r, -20, 20, false); }),
          v4([&] { return logu(r, -20, 20, false); })};
}
// Half: results must stay inside binary16's range: operands in [2^-6, 2^6).
Sample pos3h(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -6, 6, false); }), v4([&] { return logu(r, -6, 6, false); }),
          v4([&] { return logu(r, -6, 6, false); })};
}
Sample any2h(std::mt19937_64& r) {
  return {v4([&] { return logu(r, -6, 7, true); }), v4([&] { return logu(r, -6, 7, true); }), {}};
}
Sample unit3(std::mt19937_64& r) {
  return {v4([&] { return uni(r, -1, 1); }), v4([&] { return uni(r, -1, 1); }), {}};
}
Sample lrp(std::mt19937_64& r) {
  return {v4([&] { return uni(r, 0, 1); }), v4([&] { return uni(r, 0.5, 2); }), v4([&] { return uni(r, 0.5, 2); })};
}
Sample frc(std::mt19937_64& r) { return {v4([&] { return uni(r, -1e4, 1e4); }), {}, {}}; }
Sample nrm(std::mt19937_64& r) {
  Sample s;
  do s.a = v4([&] { return uni(r, -1, 1); });
  while (std::fabs(s.a[0]) + std::fabs(s.a[1]) + std::fabs(s.a[2]) < 1e-3f);
  return s;
}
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

std::vector<Row> rows() {
  std::vector<Row> v;
  auto both = [&](const char* op, const char* dom, Metric m, double bf, double bh, Gen g, const char* domh, Gen gh) {
    // Reference rounds an fp64 result to float: double rounding, <= 0.5 + 2^-29 ULP.
    for (Precision p : {R, A, F}) v.push_back({op, p, dom, m, p == R && m == Metric::Ulp ? std::max(bf, 0.501) : bf, g});
    v.push_back({op, H, domh, m, bh, gh});
  };
  const Gen rcp_all = scalar([](std::mt19937_64& r) { return logu(r, -126, 126, true); });
  const Gen rcp_h = scalar([](std::mt19937_64& r) { return logu(r, -14, 14, true); });
  const Gen pos_all = scalar([](std::mt19937_64& r) { return logu(r, -126, 127, false); });
  const Gen pos_h = scalar([](std::mt19937_64& r) { return logu(r, -14, 15, false); });
  both("ADD", "\\|x\\|,\\|y\\| in [2^-60, 2^60)", Metric::Ulp, 0.5, 0.501, any2, "\\|x\\|,\\|y\\| in [2^-6, 2^7)", any2h);
  both("MUL", "\\|x\\|,\\|y\\| in [2^-60, 2^60)", Metric::Ulp, 0.5, 0.501, any2, "\\|x\\|,\\|y\\| in [2^-6, 2^7)", any2h);
  both("MAD", "x, y, z in [2^-20, 2^20)", Metric::Ulp, 1.01, 0.51, pos3, "x, y, z in [2^-6, 2^6)", pos3h);
  both("DP2", "x, y in [2^-20, 2^20)", Metric::Ulp, 1.5, 0.51, pos3, "x, y in [2^-6, 2^6)", pos3h);
  both("DP3", "x, y in [2^-20, 2^20)", Metric::Ulp, 2.5, 0.51, pos3, "x, y in [2^-6, 2^6)", pos3h);
  both("DP4", "x, y in [2^-20, 2^20)", Metric::Ulp, 3.0, 0.51, pos3, "x, y in [2^-6, 2^6)", pos3h);
  both("DPH", "x, y in [2^-20, 2^20)", Metric::Ulp, 3.0, 0.51, pos3, "x, y in [2^-6, 2^6)", pos3h);
  both("XPD", "[-1, 1] absolute", Metric::Abs, 0x1p-22, 0x1p-10, unit3, "[-1, 1] absolute", unit3);
  both("LRP", "t in [0, 1], x, y in [0.5, 2]", Metric::Ulp, 2.5, 0.51, lrp, "t in [0, 1], x, y in [0.5, 2]", lrp);
  both("FRC", "[-1e4, 1e4] absolute", Metric::Abs, 0x1p-10, 0x1p-10, frc, "[-1e4, 1e4] absolute", frc);
  both("NRM3", "[-1, 1]^3 absolute", Metric::Abs, 0x1p-22, 0x1p-11, nrm, "[-1, 1]^3 absolute", nrm);
  both("RCP", "\\|x\\| in [2^-126, 2^126)", Metric::Ulp, 0.5, 0.501, rcp_all, "\\|x\\| in [2^-14, 2^14)", rcp_h);
  // Reference rows of the transcendentals: the host's double libm, rounded
  // to float once (correctly rounded double results give <= 0.5 + 2^-29).
  for (Precision p : {R, A, F}) {
    v.push_back({"RSQ", p, "x in [2^-126, 2^127)", Metric::Ulp, p == F ? 1.5 : 0.501, pos_all});
    v.push_back({"SQRT", p, "x in [2^-126, 2^127)", Metric::Ulp, 0.501, pos_all});
    v.push_back({"EX2", p, "[-126, 127]", Metric::Ulp, p == F ? 2.0 : 0.501,
                 scalar([](std::mt19937_64& r) { return uni(r, -126, 127); })});
    v.push_back({"LG2", p, "x in [2^-126, 2^127)", Metric::Ulp, p == F ? 3.0 : 0.501, pos_all});
    v.push_back({"LG2", p, "[0.5, 2] absolute", Metric::Abs, p == F ? 0x1p-22 : 3e-8,
                 scalar([](std::mt19937_64& r) { return uni(r, 0.5, 2); })});
    v.push_back({"POW", p, "x in [2^-8, 2^8], \\|y log2 x\\| <= 120", Metric::Ulp, p == F ? 256.0 : 0.501,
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
  v.push_back({"LG2", H, "x in [2^-14, 2^15)", Metric::Ulp, 0.501, pos_h});
  v.push_back({"LG2", H, "[0.5, 2] absolute", Metric::Abs, 0x1p-11,
               scalar([](std::mt19937_64& r) { return uni(r, 0.5, 2); })});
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
  size_t samples = 0;
};

bool long_sweep() {
  const char* e = std::getenv("SH_LONG_SWEEP");
  return e != nullptr && *e != '\0' && std::string(e) != "0";
}

Result measure(const Row& row, uint64_t seed) {
  const size_t n = long_sweep() ? (size_t(1) << 19) : (size_t(1) << 15);
  std::mt19937_64 rng(seed);
  std::vector<Sample> s(n);
  for (auto& x : s) x = row.gen(rng);
  const std::string op = row.op;
  const std::string srcs = (op == "ADD" || op == "MUL" || op == "DP2" || op == "DP3" || op == "DP4" ||
                            op == "DPH" || op == "XPD" || op == "POW")
                               ? ", i0, i1"
                               : (op == "MAD" || op == "LRP") ? ", i0, i1, i2" : ", i0";
  formats::Module m = smash_test::load(smash_test::vertex_text("", "  " + op + " o0" + srcs));
  smash::ShaderUnit unit(m, 0, "sweep", row.mode);
  smash::Batch b(uint32_t(n), unit.input_count(), unit.output_count());
  for (uint32_t l = 0; l < n; ++l)
    for (uint32_t c = 0; c < 4; ++c) {
      b.in(0, c, l) = s[l].a[c];
      b.in(1, c, l) = s[l].b[c];
      b.in(2, c, l) = s[l].c[c];
    }
  unit.run(b, m.constants);
  const bool half = row.mode == Precision::Half, fast = row.mode == Precision::Fast;
  Result res;
  Mp e;
  for (uint32_t l = 0; l < n; ++l) {
    Sample in = s[l];
    if (fast) in = {ftz4(in.a), ftz4(in.b), ftz4(in.c)};  // Fast sees flushed inputs
    if (half) in = {half4(in.a), half4(in.b), half4(in.c)};
    exact(op, in, e);
    const float got = b.out(0, 0, l);
    double err = row.metric == Metric::Abs ? abs_error(got, e.v) : ulp_error(got, e.v, half);
    if (fast && got == 0.0f && mpfr_number_p(e.v) &&
        (mpfr_zero_p(e.v) || mpfr_get_exp(e.v) <= -126))  // flushed below FLT_MIN: exact
      err = 0.0;
    ++res.samples;
    if (res.samples == 1 || err > res.worst) {
      res.worst = err;
      res.at = in;  // the operands as the mode loaded them
      res.got = got;
    }
  }
  return res;
}

std::string fmt_err(double v, Metric m) {
  char buf[64];
  if (m == Metric::Ulp) std::snprintf(buf, sizeof buf, "%.4f", v);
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
    std::printf("%-5s %-9s %-40s worst %s %s at %s (got %.9g, %zu samples)\n", op, mode.c_str(), row.domain,
                fmt_err(r.worst, row.metric).c_str(), unit, fmt_input(op, r.at).c_str(), double(r.got), r.samples);
    EXPECT_LE(r.worst, row.bound) << op << " " << mode << " " << row.domain << " at " << fmt_input(op, r.at);
    table_lines().push_back(std::string(op) + "\t" + mode + "\t" + row.domain + "\t" + fmt_err(r.worst, row.metric) +
                            " " + unit + "\t" + fmt_input(op, r.at) + "\t" + fmt_err(row.bound, row.metric) + " " +
                            unit + "\t" + std::to_string(r.samples));
  }
  EXPECT_GT(n, 0) << "no rows for " << op;
}

}  // namespace

// The exact opcodes: the machine's result is the formula's, bit for bit
// (binary16-rounded in Half; NaN matches any NaN), on random inputs with
// |x| in [2^-60, 2^60), random signs, and a share of +-0 and equal operands.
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
      const std::string srcs = op == "CMP" ? ", i0, i1, i2" : (op == "MOV" || op == "ABS" || op == "FLR") ? ", i0" : ", i0, i1";
      formats::Module m = smash_test::load(smash_test::vertex_text("", "  " + op + " o0" + srcs));
      smash::ShaderUnit unit(m, 0, "exact", p);
      smash::Batch b(uint32_t(n), unit.input_count(), unit.output_count());
      for (uint32_t l = 0; l < n; ++l)
        for (uint32_t c = 0; c < 4; ++c) {
          b.in(0, c, l) = s[l].a[c];
          b.in(1, c, l) = s[l].b[c];
          b.in(2, c, l) = s[l].c[c];
        }
      unit.run(b, m.constants);
      size_t bad = 0;
      Sample first_bad{};
      for (uint32_t l = 0; l < n; ++l) {
        Sample in = s[l];
        if (p == H) in = {half4(in.a), half4(in.b), half4(in.c)};
        const float x = in.a[0], y = in.b[0], z = in.c[0];
        float want = 0;
        if (op == "MOV") want = x;
        else if (op == "MIN") want = x == y ? (std::signbit(x) ? x : y) : (y < x ? y : x);
        else if (op == "MAX") want = x == y ? (std::signbit(x) ? y : x) : (x < y ? y : x);
        else if (op == "ABS") want = std::fabs(x);
        else if (op == "FLR") want = std::floor(x);
        else if (op == "CMP") want = x < 0 ? y : z;
        else if (op == "SLT") want = x < y ? 1.0f : 0.0f;
        else if (op == "SGE") want = x >= y ? 1.0f : 0.0f;
        else if (op == "SEQ") want = x == y ? 1.0f : 0.0f;
        else if (op == "SNE") want = x != y ? 1.0f : 0.0f;
        if (p == H) want = formats::math::round_to_half(want);
        const float got = b.out(0, 0, l);
        if (std::bit_cast<uint32_t>(got) != std::bit_cast<uint32_t>(want) && !(std::isnan(got) && std::isnan(want))) {
          if (bad++ == 0) first_bad = s[l];
        }
      }
      const std::string mode(smash::precision_name(p));
      EXPECT_EQ(bad, 0u) << op << " " << mode << " first at " << fmt_input("MAD", first_bad);
      table_lines().push_back(op + "\t" + mode + "\t" + "\\|x\\| in [2^-60, 2^60), +-0" + "\t" +
                              (bad == 0 ? "0 (bit-exact)" : std::to_string(bad) + " mismatches") + "\t-\t" +
                              "0 (bit-exact)\t" + std::to_string(n));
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
