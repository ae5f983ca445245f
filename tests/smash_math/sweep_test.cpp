// Sweeps of the machine's transcendentals against MPFR (128 bits).
//
// For every row of kBounds (one per function, mode and domain) the test
// evaluates the function on dense samples of the domain (evenly spaced float
// bit patterns, random bit patterns and random values with a fixed seed, and
// the extremes), measures the error against MPFR (in ULP of the exact result,
// or absolutely), and fails when the enforced bound is exceeded. The worst
// error and its input are printed; with SH_PRECISION_TABLE=path they are
// written as a markdown table (scripts/gen-precision-doc.sh makes
// docs/precision.md from it). SH_LONG_SWEEP=1 samples ~30x more densely.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "formats/semantics/math.h"

namespace sm = formats::math;

namespace {

enum class Fn { Rcp, Rsqrt, Sqrt, Exp2, Log2, Pow, Sin, Cos };
enum class Mode { Accurate, Fast };
enum class Metric { Ulp, Abs };

constexpr float kPi = 3.14159265f;
constexpr float kInfF = std::numeric_limits<float>::infinity();

// The enforced bounds, with the Vulkan (spirvenv.adoc, single precision
// column) and OpenCL C (table "ULP values for single precision built-in math
// functions", full profile) bounds of the same operation beside them, as
// docs/precision.md names the sources.
struct Bound {
  Fn fn;
  Mode mode;
  Metric metric;
  float lo, hi;  // domain of x (pow: see pow_samples)
  const char* domain;
  double bound;
  const char* vulkan;
  const char* opencl;
};

constexpr Bound kBounds[] = {
    {Fn::Rcp, Mode::Accurate, Metric::Ulp, -kInfF, kInfF, "all floats", 0.5, "OpFDiv: 2.5 ULP for \\|y\\| in [2^-126, 2^126]", "1.0 / x: <= 2.5 ulp"},
    {Fn::Rcp, Mode::Fast, Metric::Ulp, -kInfF, kInfF, "all floats", 0.5, "OpFDiv: 2.5 ULP for \\|y\\| in [2^-126, 2^126]", "1.0 / x: <= 2.5 ulp"},
    {Fn::Rsqrt, Mode::Accurate, Metric::Ulp, 0.0f, kInfF, "x >= 0", 0.501, "inversesqrt: 2 ULP", "rsqrt: <= 2 ulp"},
    {Fn::Rsqrt, Mode::Fast, Metric::Ulp, 0.0f, kInfF, "x >= 0", 1.5, "inversesqrt: 2 ULP", "rsqrt: <= 2 ulp"},
    {Fn::Sqrt, Mode::Accurate, Metric::Ulp, 0.0f, kInfF, "x >= 0", 0.5, "inherited from 1.0 / inversesqrt()", "sqrt: <= 3 ulp"},
    {Fn::Sqrt, Mode::Fast, Metric::Ulp, 0.0f, kInfF, "x >= 0", 0.5, "inherited from 1.0 / inversesqrt()", "sqrt: <= 3 ulp"},
    {Fn::Exp2, Mode::Accurate, Metric::Ulp, -160.0f, 130.0f, "[-160, 130]", 1.0, "exp2: 3 + 2 \\|x\\| ULP", "exp2: <= 3 ulp"},
    {Fn::Exp2, Mode::Fast, Metric::Ulp, -160.0f, 130.0f, "[-160, 130]", 1.25, "exp2: 3 + 2 \\|x\\| ULP", "exp2: <= 3 ulp"},
    {Fn::Log2, Mode::Accurate, Metric::Ulp, 0.0f, kInfF, "x > 0", 0.501, "log2: 3 ULP outside [0.5, 2.0]", "log2: <= 3 ulp"},
    {Fn::Log2, Mode::Fast, Metric::Ulp, 0.0f, kInfF, "x > 0", 3.0, "log2: 3 ULP outside [0.5, 2.0]", "log2: <= 3 ulp"},
    {Fn::Log2, Mode::Accurate, Metric::Abs, 0.5f, 2.0f, "[0.5, 2] absolute", 3.0e-8, "log2: absolute error < 2^-21 inside [0.5, 2.0]", "log2: <= 3 ulp"},
    {Fn::Log2, Mode::Fast, Metric::Abs, 0.5f, 2.0f, "[0.5, 2] absolute", 0x1p-22, "log2: absolute error < 2^-21 inside [0.5, 2.0]", "log2: <= 3 ulp"},
    {Fn::Pow, Mode::Accurate, Metric::Ulp, 0, 0, "x, y floats", 0.501, "pow: inherited from exp2(y * log2(x))", "pow: <= 16 ulp"},
    {Fn::Pow, Mode::Fast, Metric::Ulp, 0, 0, "x, y floats", 256.0, "pow: inherited from exp2(y * log2(x))", "pow: <= 16 ulp"},
    {Fn::Sin, Mode::Accurate, Metric::Ulp, -FLT_MAX, FLT_MAX, "all finite floats", 0.501, "none stated outside [-pi, pi]", "<= 4 ulp"},
    {Fn::Sin, Mode::Accurate, Metric::Abs, -kPi, kPi, "[-pi, pi] absolute", 3.0e-8, "absolute error <= 2^-11 inside [-pi, pi]", "<= 4 ulp"},
    {Fn::Sin, Mode::Fast, Metric::Abs, -kPi, kPi, "[-pi, pi] absolute", 0x1p-22, "absolute error <= 2^-11 inside [-pi, pi]", "<= 4 ulp"},
    {Fn::Sin, Mode::Fast, Metric::Abs, -1e5f, 1e5f, "[-1e5, 1e5] absolute", 0x1p-22, "none stated outside [-pi, pi]", "<= 4 ulp"},
    {Fn::Sin, Mode::Fast, Metric::Abs, -FLT_MAX, FLT_MAX, "all finite floats absolute", 0x1p-22, "none stated outside [-pi, pi]", "<= 4 ulp"},
    {Fn::Cos, Mode::Accurate, Metric::Ulp, -FLT_MAX, FLT_MAX, "all finite floats", 0.501, "none stated outside [-pi, pi]", "<= 4 ulp"},
    {Fn::Cos, Mode::Accurate, Metric::Abs, -kPi, kPi, "[-pi, pi] absolute", 3.0e-8, "absolute error <= 2^-11 inside [-pi, pi]", "<= 4 ulp"},
    {Fn::Cos, Mode::Fast, Metric::Abs, -kPi, kPi, "[-pi, pi] absolute", 0x1p-22, "absolute error <= 2^-11 inside [-pi, pi]", "<= 4 ulp"},
    {Fn::Cos, Mode::Fast, Metric::Abs, -1e5f, 1e5f, "[-1e5, 1e5] absolute", 0x1p-22, "none stated outside [-pi, pi]", "<= 4 ulp"},
    {Fn::Cos, Mode::Fast, Metric::Abs, -FLT_MAX, FLT_MAX, "all finite floats absolute", 0x1p-22, "none stated outside [-pi, pi]", "<= 4 ulp"},
};
constexpr std::size_t kRows = sizeof(kBounds) / sizeof(kBounds[0]);

const char* fn_name(Fn f) {
  switch (f) {
    case Fn::Rcp: return "rcp";
    case Fn::Rsqrt: return "rsqrt";
    case Fn::Sqrt: return "sqrt";
    case Fn::Exp2: return "exp2";
    case Fn::Log2: return "log2";
    case Fn::Pow: return "pow";
    case Fn::Sin: return "sin";
    case Fn::Cos: return "cos";
  }
  return "?";
}
const char* mode_name(Mode m) { return m == Mode::Accurate ? "accurate" : "fast"; }

struct Measured {
  bool run = false;
  double worst = 0.0;
  float x = 0.0f, y = 0.0f;
  float got = 0.0f;
  double exact = 0.0;
  std::size_t samples = 0;
};
Measured g_measured[kRows];

bool long_sweep() {
  const char* e = std::getenv("SH_LONG_SWEEP");
  return e != nullptr && *e != '\0' && std::string(e) != "0";
}

// ------------------------------------------------------------------ MPFR
struct Mp {
  mpfr_t v;
  explicit Mp(mpfr_prec_t prec = 128) { mpfr_init2(v, prec); }
  ~Mp() { mpfr_clear(v); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
};

void reference(Fn f, float x, float y, mpfr_ptr r) {
  Mp a, b;
  mpfr_set_flt(a.v, x, MPFR_RNDN);
  mpfr_set_flt(b.v, y, MPFR_RNDN);
  switch (f) {
    case Fn::Rcp: mpfr_ui_div(r, 1, a.v, MPFR_RNDN); break;
    case Fn::Rsqrt: mpfr_rec_sqrt(r, a.v, MPFR_RNDN); break;
    case Fn::Sqrt: mpfr_sqrt(r, a.v, MPFR_RNDN); break;
    case Fn::Exp2: mpfr_exp2(r, a.v, MPFR_RNDN); break;
    case Fn::Log2: mpfr_log2(r, a.v, MPFR_RNDN); break;
    case Fn::Pow: mpfr_pow(r, a.v, b.v, MPFR_RNDN); break;
    case Fn::Sin: mpfr_sin(r, a.v, MPFR_RNDN); break;
    case Fn::Cos: mpfr_cos(r, a.v, MPFR_RNDN); break;
  }
}

float evaluate(Fn f, Mode m, float x, float y) {
  const bool acc = m == Mode::Accurate;
  switch (f) {
    case Fn::Rcp: return acc ? sm::rcp_accurate(x) : sm::rcp_fast(x);
    case Fn::Rsqrt: return acc ? sm::rsqrt_accurate(x) : sm::rsqrt_fast(x);
    case Fn::Sqrt: return acc ? sm::sqrt_accurate(x) : sm::sqrt_fast(x);
    case Fn::Exp2: return acc ? sm::exp2_accurate(x) : sm::exp2_fast(x);
    case Fn::Log2: return acc ? sm::log2_accurate(x) : sm::log2_fast(x);
    case Fn::Pow: return acc ? sm::pow_accurate(x, y) : sm::pow_fast(x, y);
    case Fn::Sin: return acc ? sm::sin_accurate(x) : sm::sin_fast(x);
    case Fn::Cos: return acc ? sm::cos_accurate(x) : sm::cos_fast(x);
  }
  return 0.0f;
}

constexpr double kHuge = std::numeric_limits<double>::infinity();

// |got - exact| in units of the float ULP of exact (2^-149 below FLT_MIN).
// A result of +-inf for a finite exact value counts as +-2^128 (where IEEE
// rounding starts to give inf), so an approximation that overflows just
// below the threshold is charged its real distance, not an infinite one.
double ulp_error(float got, mpfr_srcptr e) {
  const bool en = mpfr_nan_p(e) != 0;
  if (en || std::isnan(got)) return (en && std::isnan(got)) ? 0.0 : kHuge;
  if (mpfr_inf_p(e)) return (std::isinf(got) && (got > 0) == (mpfr_sgn(e) > 0)) ? 0.0 : kHuge;
  const float cr = mpfr_get_flt(e, MPFR_RNDN);
  if (std::isinf(cr) && got == cr) return 0.0;  // correctly rounded overflow
  Mp d(320);
  if (std::isinf(got)) {
    mpfr_set_ui_2exp(d.v, 1, 128, MPFR_RNDN);
    if (got < 0) mpfr_neg(d.v, d.v, MPFR_RNDN);
  } else {
    mpfr_set_flt(d.v, got, MPFR_RNDN);
  }
  mpfr_sub(d.v, d.v, e, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  const long ue = mpfr_zero_p(e) ? -149 : std::max<long>(mpfr_get_exp(e) - 24, -149);
  mpfr_mul_2si(d.v, d.v, -ue, MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}

double abs_error(float got, mpfr_srcptr e) {
  const bool en = mpfr_nan_p(e) != 0;
  if (en || std::isnan(got)) return (en && std::isnan(got)) ? 0.0 : kHuge;
  Mp d(320);
  mpfr_set_flt(d.v, got, MPFR_RNDN);
  mpfr_sub(d.v, d.v, e, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}


// ------------------------------------------------------------------ samples
std::int64_t ord(float x) {
  const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
  return (b >> 31) ? -static_cast<std::int64_t>(b & 0x7fffffffu) : static_cast<std::int64_t>(b);
}
float unord(std::int64_t o) {
  return o < 0 ? std::bit_cast<float>(static_cast<std::uint32_t>(-o) | 0x80000000u)
               : std::bit_cast<float>(static_cast<std::uint32_t>(o));
}

std::vector<float> extremes() {
  const float d = std::numeric_limits<float>::denorm_min();
  const float maxden = std::bit_cast<float>(0x007fffffu);
  std::vector<float> v = {0.0f, d, maxden, FLT_MIN, FLT_MAX, kInfF, 1.0f, 0.5f, 2.0f, 3.0f, 10.0f, kPi,
                          kPi / 2, 1e-10f, 1e10f, 1e5f, 1e20f, 1e38f, 8388608.0f, 16777216.0f,
                          127.99f, 128.0f, 128.0001f, std::nextafter(128.0f, 0.0f), 127.5f,
                          149.0f, 149.5f, 150.0f, 126.0f, 125.99f, 1.0f + 0x1p-23f, 1.0f - 0x1p-24f};
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) v.push_back(-v[i]);
  v.push_back(std::numeric_limits<float>::quiet_NaN());
  return v;
}

std::vector<float> domain_samples(float lo, float hi, std::size_t n_stride, std::size_t n_random,
                                  std::uint64_t seed) {
  std::vector<float> v;
  const std::int64_t a = ord(lo), b = ord(hi);
  const std::int64_t step = std::max<std::int64_t>(1, (b - a) / static_cast<std::int64_t>(n_stride));
  for (std::int64_t o = a; o <= b; o += step) v.push_back(unord(o));
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::int64_t> bits(a, b);
  for (std::size_t i = 0; i < n_random / 2; ++i) v.push_back(unord(bits(rng)));
  const double dlo = std::max<double>(lo, -FLT_MAX), dhi = std::min<double>(hi, FLT_MAX);
  std::uniform_real_distribution<double> val(dlo, dhi);
  for (std::size_t i = 0; i < n_random / 2; ++i) v.push_back(static_cast<float>(val(rng)));
  for (float x : extremes())  // NaN is in every domain (the comparisons would drop it)
    if (std::isnan(x) || (x >= lo && x <= hi)) v.push_back(x);
  return v;
}

struct Pair {
  float x, y;
};

// pow: random x with y chosen so that y log2 x covers [-155, 130] (results
// from underflow to overflow), x near 1 with large y, negative x with
// integer y, raw random bit patterns, and the overflow/underflow edges.
std::vector<Pair> pow_samples(std::size_t n) {
  std::vector<Pair> v;
  std::mt19937_64 rng(0x5eed0f0);
  std::uniform_int_distribution<std::uint32_t> pos(0x00000001u, 0x7f7fffffu);
  std::uniform_real_distribution<double> t(-155.0, 130.0);
  for (std::size_t i = 0; i < n / 2; ++i) {
    const float x = std::bit_cast<float>(pos(rng));
    if (x == 1.0f) continue;
    v.push_back({x, static_cast<float>(t(rng) / std::log2(static_cast<double>(x)))});
  }
  std::uniform_int_distribution<int> k(-64, 64);
  std::uniform_real_distribution<double> big(-3e8, 3e8);
  for (std::size_t i = 0; i < n / 8; ++i) {
    const float x = 1.0f + static_cast<float>(k(rng)) * 0x1p-23f;
    v.push_back({x, static_cast<float>(big(rng))});
  }
  std::uniform_real_distribution<double> nx(-12.0, -0.05);
  std::uniform_int_distribution<int> iy(-45, 45);
  for (std::size_t i = 0; i < n / 8; ++i)
    v.push_back({static_cast<float>(nx(rng)), static_cast<float>(iy(rng))});
  std::uniform_int_distribution<std::uint32_t> any(0u, 0xffffffffu);
  for (std::size_t i = 0; i < n / 4; ++i) {
    const float x = std::bit_cast<float>(any(rng));
    const float y = std::bit_cast<float>((any(rng) & 0x83ffffffu) | 0x38000000u);  // |y| in [2^-15, 2^17)
    v.push_back({x, y});
  }
  const float edges_y[] = {127.99f, 128.0f, 128.0001f, std::nextafter(128.0f, 0.0f), -126.0f, -149.0f,
                           -149.5f, -150.0f, -150.5f, 0.5f, -0.5f, 1.0f, -1.0f, 2.0f, 3.0f, -3.0f};
  for (float y : edges_y) {
    v.push_back({2.0f, y});
    v.push_back({0.5f, -y});
    v.push_back({-2.0f, y});
  }
  v.push_back({10.0f, 38.5318f});
  v.push_back({10.0f, 38.53184f});
  v.push_back({FLT_MAX, 1.0f});
  v.push_back({FLT_MAX, 0.5f});
  v.push_back({std::numeric_limits<float>::denorm_min(), 0.5f});
  v.push_back({std::numeric_limits<float>::denorm_min(), -0.5f});
  v.push_back({FLT_MIN, 1.0f});
  return v;
}

// ------------------------------------------------------------------ measure
void record(std::size_t row, double err, float x, float y, float got, mpfr_srcptr e) {
  Measured& m = g_measured[row];
  ++m.samples;
  if (m.samples == 1 || err > m.worst) {
    m.worst = err;
    m.x = x;
    m.y = y;
    m.got = got;
    m.exact = mpfr_get_d(e, MPFR_RNDN);
  }
}

void measure_row(std::size_t row, float x, float y, mpfr_srcptr exact_at_x) {
  const Bound& b = kBounds[row];
  const float got = evaluate(b.fn, b.mode, x, y);
  if (b.fn == Fn::Rsqrt && x == 0.0f && std::signbit(x)) return;  // normative -inf (MPFR: +inf)
  mpfr_srcptr e = exact_at_x;
  const double err = b.metric == Metric::Abs ? abs_error(got, e) : ulp_error(got, e);
  record(row, err, x, y, got, e);
}

void sweep(Fn f) {
  const bool lng = long_sweep();
  const std::size_t n_stride = lng ? 1u << 21 : 1u << 16;
  const std::size_t n_random = lng ? 1u << 20 : 1u << 15;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < kRows; ++i)
    if (kBounds[i].fn == f) rows.push_back(i);
  Mp e;
  if (f == Fn::Pow) {
    for (const Pair& p : pow_samples(n_stride + n_random)) {
      reference(f, p.x, p.y, e.v);
      for (std::size_t r : rows) measure_row(r, p.x, p.y, e.v);
    }
  } else {
    // Group the rows by domain so the reference is computed once per sample.
    std::vector<bool> done(kRows, false);
    for (std::size_t r0 : rows) {
      if (done[r0]) continue;
      std::vector<std::size_t> group;
      for (std::size_t r : rows)
        if (!done[r] && kBounds[r].lo == kBounds[r0].lo && kBounds[r].hi == kBounds[r0].hi) {
          group.push_back(r);
          done[r] = true;
        }
      const std::uint64_t seed = 0x9e3779b97f4a7c15ull * (static_cast<std::uint64_t>(f) + 1) + r0;
      for (float x : domain_samples(kBounds[r0].lo, kBounds[r0].hi, n_stride, n_random, seed)) {
        reference(f, x, 0.0f, e.v);
        for (std::size_t r : group)
          if (kBounds[r].metric == Metric::Ulp || std::isfinite(x)) measure_row(r, x, 0.0f, e.v);
      }
    }
  }
  for (std::size_t r : rows) {
    Measured& m = g_measured[r];
    m.run = true;
    const Bound& b = kBounds[r];
    std::printf("%-6s %-9s %-28s worst %.6g %s at x=%.9g (0x%08" PRIx32 ")%s got %.9g exact %.17g (%zu samples)\n",
                fn_name(b.fn), mode_name(b.mode), b.domain, m.worst, b.metric == Metric::Ulp ? "ULP" : "abs",
                static_cast<double>(m.x), std::bit_cast<std::uint32_t>(m.x),
                f == Fn::Pow ? (" y=" + std::to_string(m.y)).c_str() : "", static_cast<double>(m.got), m.exact,
                m.samples);
    EXPECT_LE(m.worst, b.bound) << fn_name(b.fn) << " " << mode_name(b.mode) << " " << b.domain
                                << ": worst error at x=" << m.x << " y=" << m.y << " got " << m.got
                                << " exact " << m.exact;
  }
}

std::string fmt_error(double v, Metric m) {
  char buf[64];
  if (m == Metric::Ulp) std::snprintf(buf, sizeof buf, "%.5f ULP", v);
  else if (v == 0.0) std::snprintf(buf, sizeof buf, "0");
  else std::snprintf(buf, sizeof buf, "%.3g (2^%.1f)", v, std::log2(v));
  return buf;
}

// Writes the markdown table at the end of the run when SH_PRECISION_TABLE is set.
class TableWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("SH_PRECISION_TABLE");
    if (path == nullptr || *path == '\0') return;
    std::ofstream out(path);
    out << "| function | mode | domain | measured worst | at input | enforced bound | Vulkan | OpenCL C |\n"
        << "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < kRows; ++i) {
      const Bound& b = kBounds[i];
      const Measured& m = g_measured[i];
      char at[96];
      if (b.fn == Fn::Pow)
        std::snprintf(at, sizeof at, "x=%.9g, y=%.9g", static_cast<double>(m.x), static_cast<double>(m.y));
      else
        std::snprintf(at, sizeof at, "%.9g", static_cast<double>(m.x));
      out << "| " << fn_name(b.fn) << " | " << mode_name(b.mode) << " | " << b.domain << " | "
          << (m.run ? fmt_error(m.worst, b.metric) : std::string("not run")) << " | " << (m.run ? at : "") << " | "
          << fmt_error(b.bound, b.metric) << " | " << b.vulkan << " | " << b.opencl << " |\n";
    }
  }
};
const auto* const g_table_env = ::testing::AddGlobalTestEnvironment(new TableWriter);

}  // namespace

TEST(Sweep, Rcp) { sweep(Fn::Rcp); }
TEST(Sweep, Rsqrt) { sweep(Fn::Rsqrt); }
TEST(Sweep, Sqrt) { sweep(Fn::Sqrt); }
TEST(Sweep, Exp2) { sweep(Fn::Exp2); }
TEST(Sweep, Log2) { sweep(Fn::Log2); }
TEST(Sweep, Pow) { sweep(Fn::Pow); }
TEST(Sweep, Sin) { sweep(Fn::Sin); }
TEST(Sweep, Cos) { sweep(Fn::Cos); }
