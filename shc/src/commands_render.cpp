// shc render: renders a scene file (docs/scene.md) with the SMASH machine
// and writes the image.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.h"
#include "variant.h"
#include "formats/packet.h"
#include "smash/context.h"
#include "smash/scene.h"

namespace shc {
namespace {

namespace fs = std::filesystem;

// Prints "rendering ..." on a terminal when a render outlives one second,
// and the elapsed time when it ends; silent otherwise.
class Progress {
 public:
  Progress(bool enabled, std::string what) {
    if (!enabled) return;
    thread_ = std::thread([this, what = std::move(what)] {
      std::unique_lock lock(mutex_);
      if (cv_.wait_for(lock, std::chrono::seconds(1), [this] { return done_; })) return;
      std::cerr << "rendering " << what << "..." << std::flush;
      shown_ = true;
    });
  }
  ~Progress() { finish(); }
  // Stops the indicator; prints the elapsed time if it was shown.
  void finish() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
    if (shown_) {
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::cerr << " " << std::fixed << std::setprecision(1) << s << " s\n";
    }
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false, shown_ = false;
};

void parse_size(const std::string& text, uint32_t& w, uint32_t& h) {
  auto bad = [&] {
    return std::runtime_error("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 512x512, each 1 to 16384");
  };
  size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size()) throw bad();
  auto number = [&](const std::string& s) {
    if (s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) throw bad();
    unsigned long v = std::stoul(s);
    if (v < 1 || v > 16384) throw bad();
    return uint32_t(v);
  };
  w = number(text.substr(0, x));
  h = number(text.substr(x + 1));
}

uint32_t packet_bytes(const formats::PacketLayout& layout) { return 4 * (1 + formats::plan_layout(layout).words); }

void print_stats(const smash::Context& ctx, const smash::Scene& scene, std::ostream& out) {
  const smash::RenderStats& s = ctx.stats();
  auto row = [&](const std::string& name, uint64_t v, const std::string& note = "") {
    out << "  " << std::left << std::setw(30) << name << std::right << std::setw(14) << v << (note.empty() ? "" : "  " + note)
        << "\n";
  };
  auto per = [](uint64_t a, uint64_t b) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << (b ? double(a) / double(b) : 0.0);
    return o.str();
  };
  const auto& levels = scene.module.levels;
  out << "render statistics\n";
  for (uint32_t level : {0u, 1u}) {
    std::optional<smash::EngineKind> e = ctx.last_engine(level);
    out << "  " << std::left << std::setw(30) << ("engine, level " + std::to_string(level)) << std::right
        << std::setw(14) << (e ? smash::engine_kind_name(*e) : "none") << "\n";
  }
  row("vertices shaded", s.vertices);
  row("indices referenced", s.indices_referenced, per(s.indices_referenced, s.vertices) + " per vertex shaded");
  row("triangles", s.raster.triangles_in);
  row("  culled", s.raster.triangles_culled);
  row("  clipped", s.raster.triangles_clipped);
  row("  drawn", s.raster.triangles_drawn);
  row("quads rasterized", s.raster.quads);
  for (size_t level = 0; level < s.levels.size(); ++level) {
    const smash::LevelStats& l = s.levels[level];
    row("instructions, level " + std::to_string(level), l.instructions,
        per(l.instructions, l.invocations) + (level == 0 ? " per vertex" : " per lane"));
  }
  row("fragments shaded", s.fragments_shaded);
  row("  killed", s.fragments_killed);
  row("  written", s.fragments_written);
  row("helper lanes", s.helper_lanes);
  row("texture lookups", s.texture_lookups);
  out << "\n  " << std::left << std::setw(30) << "stream" << std::right << std::setw(14) << "packets" << std::setw(14)
      << "words" << std::setw(16) << "bytes/packet" << "\n";
  auto stream = [&](const char* name, const smash::StreamStats& st, uint32_t bytes) {
    out << "  " << std::left << std::setw(30) << name << std::right << std::setw(14) << st.packets << std::setw(14)
        << st.words << std::setw(16) << bytes << "\n";
  };
  stream("host -> vertex", s.host_to_vertex, packet_bytes(levels[0].inputs));
  stream("vertex -> rasterizer", s.vertex_to_raster, packet_bytes(levels[0].outputs));
  stream("rasterizer -> fragment", s.raster_to_fragment, packet_bytes(levels[1].inputs));
  stream("fragment -> compositor", s.fragment_to_compositor, packet_bytes(levels[1].outputs));
  out << "  (bytes/packet: the header word and the payload of one vertex or fragment packet;\n"
      << "   host -> vertex also counts the begin/end packets of each primitive)\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render a scene file (docs/scene.md) and write the image");
  struct Args {
    std::string scene, output, precision, size, engine = "auto", native_object;
    int threads = -1;
    bool stats = false, quiet = false, allow_outside = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "Scene file (JSON) to render")->required();
  cmd->add_option("-o,--output", a->output, "Image to write (default: the scene's \"output\", else the scene with .png)");
  cmd->add_option("--precision", a->precision,
                  "Precision mode: reference, accurate, fast or half (overrides the scene), or auto: the variant "
                  "shc bench --pick chose for the scene's tolerance");
  cmd->add_option("--engine", a->engine,
                  "Engine to run the programs with: auto (native code where the program has trusted native code, "
                  "else the interpreter), interpreter, or native (fails where there is no trusted native code)")
      ->capture_default_str();
  cmd->add_option("--native-object", a->native_object,
                  "Take the native code from this object (made by shc native -o) instead of the per-user cache "
                  "(docs/native.md)");
  cmd->add_option("--threads", a->threads, "Threads to shade with, 0 = the cores available (overrides the scene)")
      ->check(CLI::Range(0, 64));
  cmd->add_option("--size", a->size, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_flag("--stats", a->stats, "Print what the machine modeled and measured");
  cmd->add_flag("--quiet", a->quiet, "Print nothing but errors");
  cmd->add_flag("--allow-output-outside", a->allow_outside,
                "Let the scene's \"output\" lie outside the scene's folder (docs/scene.md)");
  add_limit_option(cmd);
  cmd->callback([a] {
    std::optional<smash::EngineKind> engine = smash::engine_kind_from_name(a->engine);
    if (!engine)
      throw std::runtime_error("--engine '" + a->engine + "' is not an engine; use auto, interpreter or native");
    smash::Scene scene = smash::load_scene(a->scene, reader_limits());
    if (!a->precision.empty() && a->precision != "auto") {
      scene.precision = smash::precision_from_name(a->precision);
      if (!scene.precision)
        throw std::runtime_error("--precision '" + a->precision +
                                 "' is not a precision mode; use reference, accurate, fast, half or auto");
    }
    if (a->threads >= 0) scene.threads = uint32_t(a->threads);
    if (!a->size.empty()) parse_size(a->size, scene.width, scene.height);
    // --precision auto: the variant shc bench --pick cached for this scene,
    // artifact and resolution (variant.h), its storage applied here.
    std::optional<Pick> pick;
    if (a->precision == "auto") {
      pick = load_pick(a->scene, scene);
      scene = apply_variant(scene, pick->variant);
      scene.precision = pick->variant.precision;
      if (*engine == smash::EngineKind::Auto) engine = pick->engine;
    }
    std::string out = !a->output.empty()   ? a->output
                      : !scene.output.empty() ? scene.output
                                              : fs::path(a->scene).replace_extension(".png").string();
    // Where the image may go (docs/scene.md): the scene's own "output" only
    // inside its folder, and never into a folder that does not exist.
    if (a->output.empty() && !a->allow_outside) smash::check_output_inside_scene_folder(scene);
    fs::path parent = fs::path(out).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec))
      throw std::runtime_error(out + ": the folder '" + parent.string() +
                               "' does not exist; create it first (shc render does not create folders)");

    smash::ContextOptions options;
    options.precision = scene.precision.value_or(smash::Precision::Accurate);
    options.threads = scene.threads.value_or(0);
    options.stats = a->stats;
    options.engine = *engine;
    options.native_object = a->native_object;
    smash::Context ctx(options);
    auto start = std::chrono::steady_clock::now();
    {
      Progress progress(!a->quiet && isatty(STDERR_FILENO), a->scene);
      smash::render_scene(scene, ctx);
    }
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ctx.framebuffer().write_image(out);
    if (!a->quiet) {
      std::cout << "wrote " << out << " (" << scene.width << "x" << scene.height << ", "
                << (pick ? "picked: " + pick->variant.name : std::string(smash::precision_name(ctx.options().precision)))
                << ", " << std::fixed << std::setprecision(2)
                << seconds << " s)\n";
    }
    if (a->stats) print_stats(ctx, scene, std::cout);
  });
}

}  // namespace shc
