// bench_scaling [--runs N] [--series pixels,triangles,length,loop] [--threads N]
//               [--size N] [--csv FILE] [--plot FILE.png] [--images DIR]
//
// How the frame time of the pipeline grows with the size of the work, one
// series per kind of work, every other thing held fixed:
//
//   pixels     a full-screen quad (2 triangles) at 256, 512, 1024, 2048
//              square, shaded by the 16-instruction program of `length`;
//   triangles  a sphere of about 1k, 4k, 16k, 64k, 256k and 1M triangles
//              (make_sphere, back faces culled, depth test) at --size,
//              diffuse shading from the interpolated normal;
//   length     a full-screen quad at --size whose fragment program is a
//              dependent chain of 8, 16, 32, 64, 128 arithmetic
//              instructions (MAD and MUL in turn on all four components);
//   loop       a full-screen quad at --size whose fragment program runs a
//              LOOP 1, 4, 16, 64, 256 times, the trip count an attribute
//              (uniform: every lane leaves at the same iteration).
//
// The programs are SMASH assembly generated here and assembled with
// formats::assemble; each point has its own smash::Context (accurate
// precision, --threads). A timed frame is the clear plus the draw. Within
// a series the points run alternately (run 1 of every point, then run 2
// ...), so a change of load on a shared machine spreads over all points.
// After the timed runs one more frame is rendered with statistics on, for
// the lane counts of the table. A benchmark, not a test: it asserts nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "machine_info.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "smash/context.h"
#include "smash/geometry.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int runs = 5;
  uint32_t threads = 1;
  uint32_t size = 512;  // the fixed size of the triangles, length and loop series
  std::vector<std::string> series = {"pixels", "triangles", "length", "loop"};
  std::string csv, plot, images;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void usage(FILE* f) {
  std::fprintf(f,
               "usage: bench_scaling [--runs N] [--series pixels,triangles,length,loop] [--threads N]\n"
               "                     [--size N] [--csv FILE] [--plot FILE.png] [--images DIR]\n"
               "  --runs N      timed frames per point, the median is reported (default 5)\n"
               "  --series S    the series to measure, comma-separated (default all four)\n"
               "  --threads N   ContextOptions::threads (default 1; 0 = the cores available)\n"
               "  --size N      square size of the triangles, length and loop series (default 512)\n"
               "  --csv FILE    write every point as CSV\n"
               "  --plot FILE   write a log-log plot of normalized time against normalized size (PNG)\n"
               "  --images DIR  write each point's last frame as PNG (to check what is drawn)\n");
}

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_scaling: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    auto number = [&](const char* name, long lo, long hi, long& out) {
      const char* v = value(name);
      if (!v) return false;
      char* end = nullptr;
      out = std::strtol(v, &end, 10);
      if (*v == '\0' || *end != '\0' || out < lo || out > hi) {
        std::fprintf(stderr, "bench_scaling: %s '%s': expected an integer from %ld to %ld\n", name, v, lo, hi);
        return false;
      }
      return true;
    };
    long n = 0;
    if (a == "--help" || a == "-h") {
      usage(stdout);
      std::exit(0);
    } else if (a == "--runs") {
      if (!number("--runs", 1, 1000, n)) return false;
      o.runs = int(n);
    } else if (a == "--threads") {
      if (!number("--threads", 0, 64, n)) return false;
      o.threads = uint32_t(n);
    } else if (a == "--size") {
      if (!number("--size", 16, 8192, n)) return false;
      o.size = uint32_t(n);
    } else if (a == "--series") {
      const char* v = value("--series");
      if (!v) return false;
      o.series = split(v);
      for (const std::string& s : o.series) {
        if (s != "pixels" && s != "triangles" && s != "length" && s != "loop") {
          std::fprintf(stderr, "bench_scaling: --series: '%s' is not a series; use pixels, triangles, length, loop\n",
                       s.c_str());
          return false;
        }
      }
      if (o.series.empty()) {
        std::fprintf(stderr, "bench_scaling: --series: no series given\n");
        return false;
      }
    } else if (a == "--csv" || a == "--plot" || a == "--images") {
      const char* v = value(a.c_str());
      if (!v) return false;
      (a == "--csv" ? o.csv : a == "--plot" ? o.plot : o.images) = v;
    } else {
      std::fprintf(stderr, "bench_scaling: unknown argument '%s'\n", a.c_str());
      usage(stderr);
      return false;
    }
  }
  return true;
}

// ------------------------------------------------------------------ programs

formats::Module assemble(const std::string& text, const std::string& name) {
  // Through the binary and back, as a program read from a file would be.
  return formats::read_smb(formats::write_smb(formats::assemble(text, name)));
}

// The end of every fragment program: depth and x,y through to the
// compositor (formats/SPEC.md, section 12, rule 5).
const char* kFragmentTail =
    "  MOV o1.x, i1\n"
    "  MOV o2.xy, i2\n";

// The full-screen series' level 0 (uv through, the position as given: the
// f32x3 input unpacks with w = 1) and the declarations of their level 1
// (uv interpolated, then the rasterizer's depth and x,y).
const char* kQuadLevels =
    ".level 0 temps 0\n"
    ".input \"ui\" texcoord f32x2\n"
    ".input \"pm\" point f32x3\n"
    ".output \"uo\" texcoord f32x2\n"
    ".output \"pd\" point f32x4\n"
    "  MOV o0.xy, i0\n"
    "  MOV o1, i1\n"
    "\n"
    ".level 1 temps 3\n"
    ".input \"u\" texcoord f32x2\n"
    ".input \"pdz\" param f32x1\n"
    ".input \"pdxy\" param u16x2 int\n"
    ".output \"fc\" color f32x3\n"
    ".output \"fpdz\" param f32x1\n"
    ".output \"fpdxy\" param u16x2 int\n";

// One step of the arithmetic chain: MAD and MUL in turn, each reading the
// previous result, x -> 0.5 x + 0.25 then x -> 1.5 x. The pair maps x to
// 0.75 x + 0.375, which converges to 1.5: no overflow, no denormals.
std::string chain_step(uint32_t k) {
  return k % 2 == 0 ? "  MAD r0, r0, c0.x, c0.y\n" : "  MUL r0, r0, c0.z\n";
}

// A fragment program of `n` dependent arithmetic instructions (plus the
// MOV that loads uv and the three MOVs of the outputs).
std::string length_program(uint32_t n) {
  std::string s = ".smash 1.0\n.producer \"bench_scaling\" \"1\"\n.const c0 0.5 0.25 1.5 1\n\n.host temps 0\n\n";
  s += kQuadLevels;
  s += "  MOV r0, i0\n";
  for (uint32_t k = 0; k < n; ++k) s += chain_step(k);
  s += "  MOV o0.xyz, r0\n";
  s += kFragmentTail;
  return s;
}

// A fragment LOOP whose trip count is the attribute "trip_count" (c1.x):
// per iteration SGE + BRK (the exit test), a MAD and a MUL of the chain,
// the counter's ADD and the ENDLOOP; after the last iteration one more
// SGE + BRK leaves.
std::string loop_program() {
  std::string s =
      ".smash 1.0\n.producer \"bench_scaling\" \"1\"\n"
      ".const c0 0.5 0.25 1.5 1\n"
      ".const c1 1 0 0 0\n"
      ".const c2 0 1 0 0\n"
      ".attribute \"trip_count\" tuple param 1 c1\n\n.host temps 0\n\n";
  s += kQuadLevels;
  s +=
      "  MOV r0, i0\n"
      "  MOV r1.x, c2.x\n"
      "  LOOP\n"
      "    SGE r2.x, r1.x, c1.x\n"
      "    BRK r2.x\n"
      "    MAD r0, r0, c0.x, c0.y\n"
      "    MUL r0, r0, c0.z\n"
      "    ADD r1.x, r1.x, c2.y\n"
      "  ENDLOOP\n"
      "  MOV o0.xyz, r0\n";
  s += kFragmentTail;
  return s;
}

// The triangles series: a 4x4 transform of the position, the normal
// through; per fragment NRM3, DP3 with a fixed light, MAX and MUL.
const char* kSphereProgram =
    ".smash 1.0\n.producer \"bench_scaling\" \"1\"\n"
    ".const c0 1 0 0 0\n"
    ".const c1 0 1 0 0\n"
    ".const c2 0 0 1 0\n"
    ".const c3 0 0 0 1\n"
    ".const c4 0.26726124 0.5345225 0.8017837 0\n"
    ".const c5 0 1 0 0\n"
    ".const c6 0.9 0.8 0.6 1\n"
    ".attribute \"transform\" matrix4x4 param 4 c0\n\n"
    ".host temps 0\n\n"
    ".level 0 temps 0\n"
    ".input \"nm\" normal f32x3\n"
    ".input \"pm\" point f32x3\n"
    ".output \"nv\" normal f32x3\n"
    ".output \"pd\" point f32x4\n"
    "  MOV o0.xyz, i0\n"
    "  DP4 o1.x, c0, i1\n"
    "  DP4 o1.y, c1, i1\n"
    "  DP4 o1.z, c2, i1\n"
    "  DP4 o1.w, c3, i1\n"
    "\n"
    ".level 1 temps 1\n"
    ".input \"n\" normal f32x3\n"
    ".input \"pdz\" param f32x1\n"
    ".input \"pdxy\" param u16x2 int\n"
    ".output \"fc\" color f32x3\n"
    ".output \"fpdz\" param f32x1\n"
    ".output \"fpdxy\" param u16x2 int\n"
    "  NRM3 r0.xyz, i0\n"
    "  DP3 r0.x, r0, c4\n"
    "  MAX r0.x, r0.x, c5.x\n"
    "  MUL o0.xyz, c6, r0.x\n"
    "  MOV o1.x, i1\n"
    "  MOV o2.xy, i2\n";

// ------------------------------------------------------------------ points

// One point of a series: a context set up to draw it, and the draw.
struct Point {
  double x = 0;  // the size of the work in the series' unit
  std::string label;
  std::unique_ptr<smash::Context> ctx;
  std::function<void(smash::Context&)> draw;  // clear + draws
  std::vector<double> ms;
  smash::RenderStats stats;  // of one frame rendered after the timed ones
  uint64_t fragment_lanes() const { return stats.fragments_shaded + stats.helper_lanes; }
};

struct Series {
  std::string name, unit, what;
  std::vector<Point> points;
};

std::unique_ptr<smash::Context> make_context(const Options& o, const formats::Module& m, uint32_t size) {
  smash::ContextOptions co;
  co.precision = smash::Precision::Accurate;
  co.threads = o.threads;
  auto ctx = std::make_unique<smash::Context>(co);
  ctx->bind_program(m, "bench");
  ctx->set_framebuffer(size, size);
  return ctx;
}

// The quad [-1, 1]^2 with uv [0, 1]^2, as a triangle strip.
struct Quad {
  std::vector<float> uv = {0, 0, 1, 0, 0, 1, 1, 1};
  std::vector<float> p = {-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0};
};
const Quad kQuad;

void quad_draw(smash::Context& ctx) {
  ctx.clear({0, 0, 0, 1});
  ctx.draw_arrays(formats::PrimitiveMode::TriangleStrip, {{kQuad.uv, kQuad.p}, {2, 3}}, 0, 4);
}

Series pixels_series(const Options& o) {
  Series s{"pixels", "pixel", "full-screen quad, 16-instruction chain (the length program), square sizes", {}};
  formats::Module m = assemble(length_program(16), "pixels");
  for (uint32_t size : {256u, 512u, 1024u, 2048u}) {
    Point p;
    p.x = double(size) * size;
    p.label = std::to_string(size) + "x" + std::to_string(size);
    p.ctx = make_context(o, m, size);
    p.ctx->set_depth_test(smash::DepthTest::Off);
    p.draw = quad_draw;
    s.points.push_back(std::move(p));
  }
  return s;
}

// The sphere of make_sphere(2s, s) (4 s (s - 1) triangles) closest to `target`.
uint32_t sphere_stacks(uint64_t target) {
  uint32_t best = 2;
  for (uint32_t st = 2; st < 4096; ++st) {
    auto count = [](uint64_t k) { return 4 * k * (k - 1); };
    if (std::llabs(int64_t(count(st)) - int64_t(target)) < std::llabs(int64_t(count(best)) - int64_t(target))) best = st;
    if (count(st) > 2 * target) break;
  }
  return best;
}

Series triangles_series(const Options& o) {
  Series s{"triangles", "triangle",
           "sphere (make_sphere(2s, s)), " + std::to_string(o.size) + "x" + std::to_string(o.size) +
               ", radius 0.8 of the half-screen, back faces culled, depth test",
           {}};
  formats::Module m = assemble(kSphereProgram, "triangles");
  // Orthographic: x, y scaled by 0.8; depth -0.5 z (the +z hemisphere nearest).
  const std::vector<float> transform = {0.8f, 0, 0, 0, 0, 0.8f, 0, 0, 0, 0, -0.5f, 0, 0, 0, 0, 1};
  for (uint64_t target : {1024ull, 4096ull, 16384ull, 65536ull, 262144ull, 1048576ull}) {
    uint32_t st = sphere_stacks(target);
    auto mesh = std::make_shared<smash::Mesh>(smash::make_sphere(2 * st, st));
    Point p;
    p.x = double(mesh->triangle_count());
    p.label = std::to_string(mesh->triangle_count());
    p.ctx = make_context(o, m, o.size);
    p.ctx->set_attribute("transform", transform);
    p.ctx->set_depth_test(smash::DepthTest::Less);
    p.ctx->set_cull(smash::CullMode::Back);
    p.draw = [mesh](smash::Context& ctx) {
      ctx.clear({0.1f, 0.1f, 0.15f, 1});
      ctx.draw_elements(formats::PrimitiveMode::Triangles, {{mesh->normals, mesh->positions}, {3, 3}}, mesh->indices);
    };
    s.points.push_back(std::move(p));
  }
  return s;
}

Series length_series(const Options& o) {
  Series s{"length", "instruction",
           "full-screen quad " + std::to_string(o.size) + "x" + std::to_string(o.size) +
               ", fragment chain of x dependent MAD/MUL (+4 MOVs)",
           {}};
  for (uint32_t n : {8u, 16u, 32u, 64u, 128u}) {
    Point p;
    p.x = n;
    p.label = std::to_string(n);
    p.ctx = make_context(o, assemble(length_program(n), "length"), o.size);
    p.ctx->set_depth_test(smash::DepthTest::Off);
    p.draw = quad_draw;
    s.points.push_back(std::move(p));
  }
  return s;
}

Series loop_series(const Options& o) {
  Series s{"loop", "iteration",
           "full-screen quad " + std::to_string(o.size) + "x" + std::to_string(o.size) +
               ", uniform LOOP of x iterations (6 instructions each)",
           {}};
  formats::Module m = assemble(loop_program(), "loop");
  for (uint32_t n : {1u, 4u, 16u, 64u, 256u}) {
    Point p;
    p.x = n;
    p.label = std::to_string(n);
    p.ctx = make_context(o, m, o.size);
    const float trips[1] = {float(n)};
    p.ctx->set_attribute("trip_count", trips);
    p.ctx->set_depth_test(smash::DepthTest::Off);
    p.draw = quad_draw;
    s.points.push_back(std::move(p));
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void measure(Series& s, const Options& o) {
  for (Point& p : s.points) p.draw(*p.ctx);  // warm-up: pools, buffers
  for (int run = 0; run < o.runs; ++run) {
    for (Point& p : s.points) {
      auto t0 = Clock::now();
      p.draw(*p.ctx);
      p.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    std::fprintf(stderr, ".");
  }
  std::fprintf(stderr, "\n");
  for (Point& p : s.points) {
    p.ctx->options().stats = true;
    p.ctx->reset_stats();
    p.draw(*p.ctx);
    p.stats = p.ctx->stats();
    p.ctx->options().stats = false;
  }
}

// ------------------------------------------------------------------ output

struct Row {
  std::string series, unit, label;
  double x, median_ms, min_ms, max_ms, per_unit, ratio, marginal;
  uint64_t vertices, lanes, written, culled;
  double instr_per_lane;
};

std::vector<Row> rows_of(const Series& s) {
  std::vector<Row> rows;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Point& p = s.points[i];
    Row r;
    r.series = s.name;
    r.unit = s.unit;
    r.label = p.label;
    r.x = p.x;
    r.median_ms = median(p.ms);
    r.min_ms = *std::min_element(p.ms.begin(), p.ms.end());
    r.max_ms = *std::max_element(p.ms.begin(), p.ms.end());
    r.per_unit = r.median_ms / p.x;
    r.ratio = rows.empty() ? 1.0 : r.per_unit / rows.front().per_unit;
    r.marginal = rows.empty() ? std::nan("") : (r.median_ms - rows.back().median_ms) / (p.x - rows.back().x);
    r.vertices = p.stats.vertices;
    r.lanes = p.fragment_lanes();
    r.written = p.stats.fragments_written;
    r.culled = p.stats.raster.triangles_culled;
    r.instr_per_lane = r.lanes ? double(p.stats.instructions[1]) / double(r.lanes) : 0;
    rows.push_back(r);
  }
  return rows;
}

void print_table(const Series& s, const std::vector<Row>& rows) {
  std::printf("\n%s: %s\n", s.name.c_str(), s.what.c_str());
  std::printf("%12s %10s %9s %8s %12s %7s %12s %9s %10s %10s %9s\n", "x", "median ms", "min ms", "spread", ("ms/" + s.unit).c_str(),
              "ratio", "marginal", "vertices", "frag lanes", "px written", "instr/ln");
  for (const Row& r : rows) {
    char marginal[32] = "-";
    if (!std::isnan(r.marginal)) std::snprintf(marginal, sizeof marginal, "%.3e", r.marginal);
    std::printf("%12s %10.2f %9.2f %7.0f%% %12.3e %7.2f %12s %9llu %10llu %10llu %9.1f\n", r.label.c_str(), r.median_ms,
                r.min_ms, 100.0 * (r.max_ms - r.min_ms) / r.median_ms, r.per_unit, r.ratio, marginal,
                (unsigned long long)r.vertices, (unsigned long long)r.lanes, (unsigned long long)r.written, r.instr_per_lane);
  }
  // Least squares t = a + b x: the fixed part of a frame and the cost of one
  // more unit, which the per-unit column mixes. Over the minima too: on a
  // loaded machine other work only ever adds time.
  auto fit = [&](double Row::*ms, const char* what) {
    double n = double(rows.size()), sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const Row& r : rows) {
      sx += r.x;
      sy += r.*ms;
      sxx += r.x * r.x;
      sxy += r.x * r.*ms;
    }
    const double den = n * sxx - sx * sx;
    if (rows.size() < 2 || den <= 0) return;
    const double slope = (n * sxy - sx * sy) / den, fixed = (sy - slope * sx) / n;
    std::printf("fit over the %s: %.2f ms + %.3e ms per %s\n", what, fixed, slope, s.unit.c_str());
  };
  fit(&Row::median_ms, "medians");
  fit(&Row::min_ms, "minima ");
}

void write_csv(const std::string& path, const std::vector<Row>& rows, const Options& o) {
  std::ofstream f(path);
  f.precision(10);
  f << "series,x,unit,median_ms,min_ms,max_ms,ms_per_unit,ratio_to_first,marginal_ms_per_unit,runs,threads,"
       "vertices_shaded,fragment_lanes,pixels_written,triangles_culled,level1_instructions_per_lane\n";
  for (const Row& r : rows) {
    f << r.series << "," << r.x << "," << r.unit << "," << r.median_ms << "," << r.min_ms << "," << r.max_ms << ","
      << r.per_unit << "," << r.ratio << ",";
    if (!std::isnan(r.marginal)) f << r.marginal;
    f << "," << o.runs << "," << o.threads << "," << r.vertices << "," << r.lanes << "," << r.written << "," << r.culled << ","
      << r.instr_per_lane << "\n";
  }
  if (!f) std::fprintf(stderr, "bench_scaling: cannot write %s\n", path.c_str());
}

// Four curves, log-log: time / first point's time over size / first size,
// with the line of linear growth (y = x) dashed.
void write_plot(const std::string& path, const std::vector<std::vector<Row>>& all, const std::string& title) {
  const int W = 640, H = 400, L = 58, R = 128, T = 34, B = 46;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  const float bg[3] = {1, 1, 1}, ink[3] = {0.1f, 0.1f, 0.1f}, grid[3] = {0.88f, 0.88f, 0.88f},
              ref[3] = {0.45f, 0.45f, 0.45f};
  const float colors[4][3] = {{0.8f, 0.1f, 0.1f}, {0.1f, 0.4f, 0.8f}, {0.1f, 0.6f, 0.2f}, {0.6f, 0.3f, 0.7f}};
  OIIO::ImageBufAlgo::fill(img, bg);
  double xmax = 1, ymin = 1, ymax = 1;
  for (const auto& rows : all) {
    for (const Row& r : rows) {
      xmax = std::max(xmax, r.x / rows.front().x);
      ymin = std::min(ymin, r.median_ms / rows.front().median_ms);
      ymax = std::max(ymax, r.median_ms / rows.front().median_ms);
    }
  }
  // log10 ranges that hold every point and the reference line, a little padded.
  const double lx0 = -0.04, lx1 = std::log10(xmax) + 0.04;
  const double ly0 = std::log10(ymin) - 0.06, ly1 = std::log10(std::max(ymax, xmax)) + 0.06;
  auto X = [&](double v) { return L + int(std::lround((W - L - R) * (std::log10(v) - lx0) / (lx1 - lx0))); };
  auto Y = [&](double v) { return H - B - int(std::lround((H - T - B) * (std::log10(v) - ly0) / (ly1 - ly0))); };
  auto label = [](double decade) {
    std::ostringstream s;
    s << std::pow(10.0, decade);
    return s.str();
  };
  for (double d = std::ceil(lx0); d <= lx1; ++d) {
    OIIO::ImageBufAlgo::render_line(img, X(std::pow(10, d)), T, X(std::pow(10, d)), H - B, grid);
    OIIO::ImageBufAlgo::render_text(img, X(std::pow(10, d)) - 6, H - B + 18, label(d), 14, "DejaVuSans", ink);
  }
  for (double d = std::ceil(ly0); d <= ly1; ++d) {
    OIIO::ImageBufAlgo::render_line(img, L, Y(std::pow(10, d)), W - R, Y(std::pow(10, d)), grid);
    OIIO::ImageBufAlgo::render_text(img, 8, Y(std::pow(10, d)) + 5, label(d), 14, "DejaVuSans", ink);
  }
  OIIO::ImageBufAlgo::render_line(img, L, H - B, W - R, H - B, ink);
  OIIO::ImageBufAlgo::render_line(img, L, T, L, H - B, ink);
  // y = x, dashed: 7 pixels drawn, 5 skipped, along the segment.
  {
    const double x0 = X(1), y0 = Y(1), x1 = X(xmax), y1 = Y(xmax);
    const double len = std::hypot(x1 - x0, y1 - y0);
    for (double t = 0; t < len; t += 12) {
      double a = t / len, b = std::min(t + 7, len) / len;
      OIIO::ImageBufAlgo::render_line(img, int(x0 + a * (x1 - x0)), int(y0 + a * (y1 - y0)), int(x0 + b * (x1 - x0)),
                                      int(y0 + b * (y1 - y0)), ref);
    }
  }
  OIIO::ImageBufAlgo::render_text(img, L + 150, H - 10, "size / first size (log)", 14, "DejaVuSans", ink);
  OIIO::ImageBufAlgo::render_text(img, L, 22, title, 15, "DejaVuSans", ink);
  int legend = T + 14;
  for (size_t i = 0; i < all.size(); ++i) {
    const auto& rows = all[i];
    OIIO::cspan<float> c(colors[i % 4], 3);
    int px = 0, py = 0;
    for (size_t k = 0; k < rows.size(); ++k) {
      int x = X(rows[k].x / rows.front().x), y = Y(rows[k].median_ms / rows.front().median_ms);
      if (k > 0) {
        OIIO::ImageBufAlgo::render_line(img, px, py, x, y, c);
        OIIO::ImageBufAlgo::render_line(img, px, py + 1, x, y + 1, c);
      }
      OIIO::ImageBufAlgo::render_box(img, x - 3, y - 3, x + 3, y + 3, c, true);
      px = x;
      py = y;
    }
    OIIO::ImageBufAlgo::render_box(img, W - R + 14, legend - 8, W - R + 24, legend + 2, c, true);
    OIIO::ImageBufAlgo::render_text(img, W - R + 30, legend + 2, rows.front().series, 14, "DejaVuSans", c);
    legend += 20;
  }
  for (int dx = 0; dx < 12; dx += 8)
    OIIO::ImageBufAlgo::render_line(img, W - R + 12 + dx, legend - 3, W - R + 17 + dx, legend - 3, ref);
  OIIO::ImageBufAlgo::render_text(img, W - R + 30, legend + 2, "linear", 14, "DejaVuSans", ref);
  OIIO::ImageBufAlgo::render_text(img, W - R + 6, legend + 30, "y: time /", 13, "DejaVuSans", ink);
  OIIO::ImageBufAlgo::render_text(img, W - R + 6, legend + 46, "first time (log)", 13, "DejaVuSans", ink);
  if (!img.write(path)) std::fprintf(stderr, "bench_scaling: cannot write the plot %s: %s\n", path.c_str(),
                                     img.geterror().c_str());
}


}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_args(argc, argv, o)) return 2;
  char date[64] = "?";
  std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
  std::printf("bench_scaling: %s, %u cores (%s), load average %s\n", date, std::thread::hardware_concurrency(),
              bench::cpu_model().c_str(), bench::load_average().c_str());
  std::printf("accurate precision, %u thread(s), median of %d runs per point; frame = clear + draw\n", o.threads,
              o.runs);
  std::printf("columns: spread = (max - min) / median over the runs; ratio = ms/unit over the first point's\n"
              "(1.00 = linear); marginal = extra ms per extra unit from the previous point; vertices = level-0\n"
              "lanes shaded; frag lanes = level-1 lanes shaded (helpers included); instr/ln = level-1\n"
              "instructions executed per lane (the last three from one more frame with statistics on)\n");
  std::vector<std::vector<Row>> all;
  try {
    for (const std::string& name : o.series) {
      std::fprintf(stderr, "%s: setting up ", name.c_str());
      Series s = name == "pixels"      ? pixels_series(o)
                 : name == "triangles" ? triangles_series(o)
                 : name == "length"    ? length_series(o)
                                       : loop_series(o);
      measure(s, o);
      if (!o.images.empty()) {
        std::filesystem::create_directories(o.images);
        for (const Point& p : s.points) p.ctx->framebuffer().write_image(o.images + "/" + s.name + "_" + p.label + ".png");
      }
      all.push_back(rows_of(s));
      print_table(s, all.back());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scaling: %s\n", e.what());
    return 1;
  }
  std::printf("\nload average at the end: %s\n", bench::load_average().c_str());
  if (!o.csv.empty()) {
    std::vector<Row> flat;
    for (const auto& rows : all) flat.insert(flat.end(), rows.begin(), rows.end());
    write_csv(o.csv, flat, o);
  }
  if (!o.plot.empty()) {
    write_plot(o.plot, all,
               "frame time against work, " + std::to_string(o.threads) + " thread(s), log-log");
  }
  return 0;
}
