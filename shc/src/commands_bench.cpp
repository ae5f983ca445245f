// shc bench: the speed-against-accuracy trade of one scene, measured.
//
// Renders the scene in each precision mode and, in the default mode
// (accurate), in each storage variant that applies: textures stored as u8,
// f16 or f32, and the interpolated vertex parameters (level-0 outputs but
// the position, and the matching level-1 inputs) packed as u8, u16 or f32,
// the paper's bandwidth trade (section 3). Every variant is compared with
// the `reference` render (fp64 shading, the scene as written).
//
// --compare NAME=SCENE adds other shaders of the same picture (the analytic
// satin against its factored textures, issue 19): each is rendered in the
// default mode and with its textures stored as u8, f16 and f32, and compared
// with the first scene's reference render. Every row also gives the texture
// lookups and the level-1 instructions per fragment shaded, counted in one
// more render with statistics on (not timed).
//
// --pick (the scene declares a "tolerance"): every combination of texture
// and parameter storage is measured in every mode, a variant that ran native code also with the
// interpreter, and the fastest variant whose error meets the tolerance is
// reported and cached for `shc render --precision auto` (variant.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "variant.h"
#include "formats/packet.h"
#include "formats/smb.h"
#include "smash/context.h"
#include "smash/image_file.h"
#include "smash/scene.h"

namespace shc {
namespace {

namespace fs = std::filesystem;

struct Result {
  Variant variant;
  double median_ms = 0;
  uint32_t vertex_bytes = 0, fragment_bytes = 0;
  ImageError error;
  double bad_share = 0;
  smash::EngineKind engine = smash::EngineKind::Auto;  // as asked
  std::string engines[2];  // what ran levels 0 and 1 (Auto resolved)
  double lookups_per_fragment = 0, instructions_per_fragment = 0;
};

uint32_t packet_bytes(const formats::PacketLayout& l) { return 4 * (1 + formats::plan_layout(l).words); }

struct Image {
  uint32_t width = 0, height = 0;
  std::vector<float> rgba;
};

Image render(const smash::Scene& s, smash::Precision p, smash::EngineKind engine, uint32_t threads, int runs,
             Result& r) {
  smash::ContextOptions o;
  o.precision = p;
  o.engine = engine;
  o.threads = threads;
  smash::Context ctx(o);
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    auto a = std::chrono::steady_clock::now();
    smash::render_scene(s, ctx);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(ms.begin(), ms.end());
  r.median_ms = ms[ms.size() / 2];
  for (uint32_t level : {0u, 1u}) {
    std::optional<smash::EngineKind> e = ctx.last_engine(level);
    r.engines[level] = e ? std::string(smash::engine_kind_name(*e)) : "none";
  }
  {  // The counts, from one render with statistics on (outside the timing).
    o.stats = true;
    smash::Context counted(o);
    smash::render_scene(s, counted);
    const smash::RenderStats& st = counted.stats();
    const double frags = double(st.fragments_shaded);
    r.lookups_per_fragment = frags > 0 ? double(st.texture_lookups) / frags : 0.0;
    r.instructions_per_fragment = frags > 0 && st.levels.size() > 1 ? double(st.levels[1].instructions) / frags : 0.0;
  }
  return {ctx.framebuffer().width(), ctx.framebuffer().height(), ctx.framebuffer().color()};
}

float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // as images store it; NaN -> 0

void compare(const Image& ref, const Image& img, Result& r) {
  double sum = 0, max_abs = 0;
  size_t bad = 0, pixels = size_t(ref.width) * ref.height;
  for (size_t p = 0; p < pixels; ++p) {
    bool differs = false;
    for (size_t c = 0; c < 3; ++c) {
      double d = std::fabs(double(clamp01(ref.rgba[p * 4 + c])) - double(clamp01(img.rgba[p * 4 + c])));
      sum += d * d;
      max_abs = std::max(max_abs, d);
      differs |= d > 1.0 / 255.0;
    }
    bad += differs;
  }
  r.error.max_abs = max_abs;
  r.error.rmse = std::sqrt(sum / double(pixels * 3));
  r.error.psnr = r.error.rmse > 0 ? 20.0 * std::log10(1.0 / r.error.rmse) : std::numeric_limits<double>::infinity();
  r.error.bad_pixels = bad;
  r.bad_share = double(bad) / double(pixels);
}

std::string fixed(double v, int digits) {
  if (std::isinf(v)) return "inf";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

void write_text(const std::string& path, const std::string& text) {
  formats::write_file_atomic(path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

// Error against time: one point per variant, PSNR (dB, up) over median ms
// (right), drawn with OpenImageIO.
void plot(const std::string& path, const std::vector<Result>& rs, const std::string& title) {
  const int W = 900, H = 560, L = 90, R = 260, T = 50, B = 70;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  const float bg[3] = {1, 1, 1}, ink[3] = {0.1f, 0.1f, 0.1f}, grid[3] = {0.85f, 0.85f, 0.85f};
  OIIO::ImageBufAlgo::fill(img, bg);
  double tmax = 0, pmin = 1e9, pmax = 0;
  const double kCap = 100;  // identical images: plotted at the cap
  for (const auto& r : rs) {
    tmax = std::max(tmax, r.median_ms);
    double p = std::min(r.error.psnr, kCap);
    pmin = std::min(pmin, p);
    pmax = std::max(pmax, p);
  }
  tmax *= 1.1;
  pmin = std::floor(pmin / 10) * 10 - 5;
  pmax = std::ceil(pmax / 10) * 10 + 5;
  auto X = [&](double ms) { return L + int((W - L - R) * ms / tmax); };
  auto Y = [&](double db) { return H - B - int((H - T - B) * (std::min(db, kCap) - pmin) / (pmax - pmin)); };
  for (double db = pmin + 5; db < pmax; db += 10) {
    OIIO::ImageBufAlgo::render_line(img, L, Y(db), W - R, Y(db), grid);
    OIIO::ImageBufAlgo::render_text(img, 8, Y(db) + 6, fixed(db, 0) + " dB", 16, "DejaVuSans", ink);
  }
  OIIO::ImageBufAlgo::render_line(img, L, H - B, W - R, H - B, ink);
  OIIO::ImageBufAlgo::render_line(img, L, T, L, H - B, ink);
  for (int k = 0; k <= 4; ++k) {
    double ms = tmax * k / 4;
    OIIO::ImageBufAlgo::render_text(img, X(ms) - 10, H - B + 24, fixed(ms, 0), 16, "DejaVuSans", ink);
  }
  OIIO::ImageBufAlgo::render_text(img, L + 120, H - 18, "median ms per frame (PSNR of identical images drawn at 100 dB)", 16,
                                  "DejaVuSans", ink);
  OIIO::ImageBufAlgo::render_text(img, L, 32, title, 20, "DejaVuSans", ink);
  const float colors[4][3] = {{0.8f, 0.1f, 0.1f}, {0.1f, 0.4f, 0.8f}, {0.1f, 0.6f, 0.2f}, {0.6f, 0.3f, 0.7f}};
  int legend = T + 10;
  for (size_t i = 0; i < rs.size(); ++i) {
    const float* c = colors[i % 4];
    int x = X(rs[i].median_ms), y = Y(rs[i].error.psnr);
    OIIO::ImageBufAlgo::render_box(img, x - 5, y - 5, x + 5, y + 5, OIIO::cspan<float>(c, 3), true);
    OIIO::ImageBufAlgo::render_text(img, x + 8, y - 6, std::to_string(i + 1), 14, "DejaVuSans", OIIO::cspan<float>(c, 3));
    OIIO::ImageBufAlgo::render_text(img, W - R + 20, legend, std::to_string(i + 1) + " " + rs[i].variant.name, 15, "DejaVuSans",
                                    OIIO::cspan<float>(c, 3));
    legend += 22;
  }
  // Through smash::write_image_file: encoded in memory, then an atomic write
  // (an unpredictable temporary, O_EXCL | O_NOFOLLOW).
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error(path + ": cannot write the plot: no image format for this file name");
  std::vector<float> pixels(size_t(W) * size_t(H) * size_t(img.nchannels()));
  if (!img.get_pixels(img.roi(), OIIO::TypeDesc::FLOAT, pixels.data()))
    throw std::runtime_error(path + ": cannot write the plot: " + img.geterror());
  OIIO::ImageSpec spec(W, H, img.nchannels(), OIIO::TypeDesc::UINT8);
  std::string e = smash::write_image_file(path, *out, spec, OIIO::TypeDesc::FLOAT, pixels.data());
  if (!e.empty()) throw std::runtime_error(path + ": cannot write the plot: " + e);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Measure speed against accuracy for a scene: every precision mode and storage variant");
  struct Args {
    std::string scene, modes = "reference,accurate,fast,half", csv, json, plot, size, engine = "auto";
    std::vector<std::string> compare;
    int runs = 3, threads = 1;
    bool no_storage = false, pick = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "Scene file (JSON)")->required();
  cmd->add_option("--modes", a->modes, "Precision modes to measure, comma-separated")->capture_default_str();
  cmd->add_option("--runs", a->runs, "Renders per variant (the median is reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads to shade with (0 = the cores available)")->check(CLI::Range(0, 64))->capture_default_str();
  cmd->add_option("--size", a->size, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_option("--engine", a->engine,
                  "Engine of every variant: auto (native code where the program has trusted native code, else the "
                  "interpreter), interpreter, or native (fails where there is no trusted native code)")
      ->capture_default_str();
  cmd->add_option("--csv", a->csv, "Write the table as CSV");
  cmd->add_option("--json", a->json, "Write the table as JSON");
  cmd->add_option("--plot", a->plot, "Write a plot of error against time (PNG)");
  cmd->add_flag("--no-storage", a->no_storage, "Measure only the precision modes");
  cmd->add_option("--compare", a->compare,
                  "Another shader of the same picture, NAME=SCENE or SCENE (repeatable): rendered in accurate mode "
                  "and with its textures as u8, f16 and f32, compared with this scene's reference render");
  cmd->add_flag("--pick", a->pick,
                "Report the fastest variant (mode, texture and parameter storage, engine) whose error meets the "
                "scene's \"tolerance\", and cache it for shc render --precision auto (docs/precision.md)");
  add_limit_option(cmd);
  cmd->callback([a] {
    std::optional<smash::EngineKind> engine = smash::engine_kind_from_name(a->engine);
    if (!engine)
      throw std::runtime_error("--engine '" + a->engine + "' is not an engine; use auto, interpreter or native");
    auto load = [&](const std::string& path) {
      smash::Scene sc = smash::load_scene(path, reader_limits());
      if (!a->size.empty()) {
        size_t x = a->size.find('x');
        try {
          if (x == std::string::npos) throw std::invalid_argument("x");
          sc.width = uint32_t(std::stoul(a->size.substr(0, x)));
          sc.height = uint32_t(std::stoul(a->size.substr(x + 1)));
        } catch (const std::exception&) {
          throw std::runtime_error("--size '" + a->size + "': expected WIDTHxHEIGHT, e.g. 256x256");
        }
        if (sc.width < 1 || sc.height < 1 || sc.width > 16384 || sc.height > 16384)
          throw std::runtime_error("--size '" + a->size + "': each size must be 1 to 16384");
      }
      return sc;
    };
    smash::Scene base = load(a->scene);
    if (a->pick && !base.tolerance)
      throw std::runtime_error(a->scene + ": --pick needs the scene's \"tolerance\", the error it accepts against the "
                               "reference render (e.g. \"tolerance\": {\"psnr\": 45}; docs/scene.md)");
    if (a->pick && !a->compare.empty()) throw std::runtime_error("--pick and --compare: use one at a time");
    std::vector<Variant> variants{{"reference", smash::Precision::Reference, {}, {}}};
    std::stringstream ms(a->modes);
    for (std::string m; std::getline(ms, m, ',');) {
      auto p = smash::precision_from_name(m);
      if (!p) throw std::runtime_error("--modes: '" + m + "' is not a precision mode; use reference, accurate, fast or half");
      if (*p != smash::Precision::Reference) variants.push_back({m, *p, {}, {}});
    }
    if (!a->no_storage) {
      // The storage variants: in accurate mode one storage change at a time;
      // with --pick every combination of texture and parameter storage in
      // every mode measured, since the choice is all of them together.
      std::vector<Variant> modes;
      for (const Variant& v : variants)
        if (v.precision == smash::Precision::Accurate || (a->pick && v.precision != smash::Precision::Reference))
          modes.push_back(v);
      if (modes.empty() && !a->pick) modes.push_back({"accurate", smash::Precision::Accurate, {}, {}});
      using TextureChoice = std::pair<const char*, std::optional<smash::TexelFormat>>;
      using ParameterChoice = std::pair<const char*, std::optional<formats::Storage>>;
      std::vector<TextureChoice> textures{{"", std::nullopt}};  // "": as the scene has them
      std::vector<ParameterChoice> parameters{{"", std::nullopt}};
      if (!base.textures.empty())
        textures.insert(textures.end(), {{"u8", smash::TexelFormat::U8}, {"f16", smash::TexelFormat::F16},
                                         {"f32", smash::TexelFormat::F32}});
      if (base.module.levels.size() == 2 && base.module.levels[0].outputs.params.size() > 1)
        parameters.insert(parameters.end(), {{"u8", formats::Storage::U8}, {"u16", formats::Storage::U16},
                                             {"f32", formats::Storage::F32}});
      for (const Variant& m : modes) {
        const std::string mode(smash::precision_name(m.precision));
        for (const auto& [tname, tformat] : textures)
          for (const auto& [pname, pstorage] : parameters) {
            if (!tformat && !pstorage) continue;  // the mode itself, measured already
            if (!a->pick && tformat && pstorage) continue;
            std::string name = mode;
            if (tformat) name += std::string(", textures ") + tname;
            if (pstorage) name += std::string(", parameters ") + pname;
            variants.push_back({name, m.precision, tformat, pstorage});
          }
      }
    }
    // The scenes to compare, loaded (and refused) before anything renders.
    std::vector<std::pair<std::string, smash::Scene>> compared;
    for (const std::string& c : a->compare) {
      size_t eq = c.find('=');
      std::string name = eq == std::string::npos ? fs::path(c).stem().string() : c.substr(0, eq);
      smash::Scene other = load(eq == std::string::npos ? c : c.substr(eq + 1));
      if (other.width != base.width || other.height != base.height)
        throw std::runtime_error("--compare '" + c + "': " + std::to_string(other.width) + "x" +
                                 std::to_string(other.height) + ", not the " + std::to_string(base.width) + "x" +
                                 std::to_string(base.height) + " of " + a->scene);
      compared.emplace_back(name, std::move(other));
    }
    std::vector<Result> results;
    Image reference;
    auto measure = [&](const Variant& v, smash::EngineKind e) {
      smash::Scene s = apply_variant(base, v);
      Result r;
      r.variant = v;
      r.engine = e;
      Image img = render(s, v.precision, e, uint32_t(a->threads), a->runs, r);
      if (results.empty()) reference = img;
      compare(reference, img, r);
      r.vertex_bytes = packet_bytes(s.module.levels[0].outputs);
      r.fragment_bytes = s.module.levels.size() > 1 ? packet_bytes(s.module.levels[1].inputs) : 0;
      results.push_back(r);
      return r;
    };
    for (const Variant& v : variants) {
      const Result r = measure(v, *engine);
      // --pick: the engine is part of the choice; both give the same bits.
      if (a->pick && *engine == smash::EngineKind::Auto && (r.engines[0] == "native" || r.engines[1] == "native")) {
        Variant twin = v;
        twin.name += ", interpreter";
        measure(twin, smash::EngineKind::Interpreter);
      }
    }
    for (auto& [name, other] : compared) {
      std::vector<Variant> vs{{name, smash::Precision::Accurate, {}, {}}};
      if (!a->no_storage && !other.textures.empty())
        for (auto [tn, f] : {std::pair{"u8", smash::TexelFormat::U8}, std::pair{"f16", smash::TexelFormat::F16},
                             std::pair{"f32", smash::TexelFormat::F32}})
          vs.push_back({name + ", textures " + tn, smash::Precision::Accurate, f, {}});
      for (const Variant& v : vs) {
        smash::Scene s = apply_variant(other, v);
        Result r;
        r.variant = v;
        Image img = render(s, v.precision, *engine, uint32_t(a->threads), a->runs, r);
        compare(reference, img, r);
        r.vertex_bytes = packet_bytes(s.module.levels[0].outputs);
        r.fragment_bytes = s.module.levels.size() > 1 ? packet_bytes(s.module.levels[1].inputs) : 0;
        results.push_back(r);
      }
    }
    const double base_ms = results.front().median_ms;
    const double mpix = double(base.width) * base.height / 1e6;
    std::cout << a->scene << ": " << base.width << "x" << base.height << ", " << a->runs << " runs per variant, "
              << a->threads << " thread(s), engine " << a->engine << " (ran: level 0 " << results.front().engines[0]
              << ", level 1 " << results.front().engines[1] << "); errors against the reference render\n";
    std::cout << std::left << std::setw(30) << "variant" << std::right << std::setw(10) << "ms" << std::setw(10)
              << "Mpix/s" << std::setw(9) << "speedup" << std::setw(8) << "B/vtx" << std::setw(8) << "B/frag"
              << std::setw(10) << "max abs" << std::setw(11) << "RMSE" << std::setw(9) << "PSNR" << std::setw(9)
              << ">1/255" << std::setw(10) << "look/frag" << std::setw(11) << "instr/frag" << "\n";
    std::ostringstream csv;
    csv << "variant,median_ms,mpixels_per_s,speedup,bytes_per_vertex_packet,bytes_per_fragment_packet,max_abs,rmse,psnr_db,"
           "share_over_1_255,lookups_per_fragment,instructions_per_fragment\n";
    nlohmann::json js = nlohmann::json::array();
    for (const Result& r : results) {
      double speedup = base_ms / r.median_ms;
      std::cout << std::left << std::setw(30) << r.variant.name << std::right << std::setw(10) << fixed(r.median_ms, 1)
                << std::setw(10) << fixed(mpix / (r.median_ms / 1e3), 2) << std::setw(8) << fixed(speedup, 2) << "x"
                << std::setw(8) << r.vertex_bytes << std::setw(8) << r.fragment_bytes << std::setw(10)
                << fixed(r.error.max_abs, 4) << std::setw(11) << fixed(r.error.rmse, 6) << std::setw(9) << fixed(r.error.psnr, 1)
                << std::setw(8) << fixed(100 * r.bad_share, 2) << "%" << std::setw(10) << fixed(r.lookups_per_fragment, 2)
                << std::setw(11) << fixed(r.instructions_per_fragment, 1) << "\n";
      csv << '"' << r.variant.name << "\"," << r.median_ms << "," << mpix / (r.median_ms / 1e3) << "," << speedup << ","
          << r.vertex_bytes << "," << r.fragment_bytes << "," << r.error.max_abs << "," << r.error.rmse << ","
          << (std::isinf(r.error.psnr) ? std::string("inf") : std::to_string(r.error.psnr)) << "," << r.bad_share << ","
          << r.lookups_per_fragment << "," << r.instructions_per_fragment << "\n";
      js.push_back({{"variant", r.variant.name}, {"median_ms", r.median_ms}, {"speedup", speedup},
                    {"bytes_per_vertex_packet", r.vertex_bytes}, {"bytes_per_fragment_packet", r.fragment_bytes},
                    {"max_abs", r.error.max_abs}, {"rmse", r.error.rmse}, {"psnr_db", std::isinf(r.error.psnr) ? nlohmann::json(nullptr) : nlohmann::json(r.error.psnr)},
                    {"share_over_1_255", r.bad_share}, {"lookups_per_fragment", r.lookups_per_fragment},
                    {"instructions_per_fragment", r.instructions_per_fragment}, {"engines", nlohmann::json::array({r.engines[0], r.engines[1]})}});
    }
    if (a->pick) {  // the fastest within the tolerance (the reference render always is)
      const Result* best = nullptr;
      for (const Result& r : results)
        if (meets(*base.tolerance, r.error) && (!best || r.median_ms < best->median_ms)) best = &r;
      Pick p{best->variant, best->engines[0] == "native" || best->engines[1] == "native"
                                ? smash::EngineKind::Auto
                                : smash::EngineKind::Interpreter};
      const fs::path where = store_pick(a->scene, base, p, best->error, best->median_ms);
      std::cout << "pick: " << best->variant.name << " (engine " << smash::engine_kind_name(p.engine) << "), "
                << fixed(best->median_ms, 1) << " ms, max abs " << fixed(best->error.max_abs, 4) << ", RMSE "
                << fixed(best->error.rmse, 6) << ", PSNR " << fixed(best->error.psnr, 1) << " dB, "
                << best->error.bad_pixels << " pixels over 1/255: the fastest within the tolerance "
                << describe(*base.tolerance) << "; cached in " << where.string()
                << " for shc render --precision auto\n";
      js = nlohmann::json{{"variants", js},
                          {"pick", {{"variant", best->variant.name},
                                    {"precision", std::string(smash::precision_name(best->variant.precision))},
                                    {"textures", best->variant.textures
                                                     ? nlohmann::json(texel_format_name(*best->variant.textures))
                                                     : nlohmann::json(nullptr)},
                                    {"parameters", best->variant.packets
                                                       ? nlohmann::json(std::string(formats::storage_name(*best->variant.packets)))
                                                       : nlohmann::json(nullptr)},
                                    {"engine", std::string(smash::engine_kind_name(p.engine))},
                                    {"cache", where.string()}}}};
    }
    if (!a->csv.empty()) write_text(a->csv, csv.str());
    if (!a->json.empty()) write_text(a->json, js.dump(2) + "\n");
    if (!a->plot.empty()) plot(a->plot, results, fs::path(a->scene).filename().string() + ": error against time");
  });
}

}  // namespace shc
