// shc render: renders a scene file (docs/scene.md) with the SMASH machine
// and writes the image.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands.h"
#include "variant.h"
#include "formats/packet.h"
#include "smash/context.h"
#include "smash/scene.h"

namespace shc {
namespace {

namespace fs = std::filesystem;

// Ctrl-C during a render: the first SIGINT sets the flag, which the draw's
// progress callback turns into a cancel (and the render into exit status
// 130 without an image); a second one ends the process at once.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);
}

// Installs on_interrupt for the lifetime of the object.
class InterruptHandler {
 public:
  InterruptHandler() : previous_(std::signal(SIGINT, on_interrupt)) { g_interrupted.store(false); }
  ~InterruptHandler() { std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_); }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  void (*previous_)(int);
};

// The draws' progress callback: cancels on Ctrl-C, and on a terminal shows
// how far the current draw is once a render outlives one second, and the
// elapsed time when it ends; silent otherwise.
class Progress {
 public:
  Progress(bool show, std::string what) : show_(show), what_(std::move(what)) {}
  bool operator()(uint64_t done, uint64_t total) {
    if (g_interrupted.load()) return false;
    if (!show_ || std::chrono::steady_clock::now() - start_ < std::chrono::seconds(1)) return true;
    const int percent = total ? int(done * 100 / total) : 100;
    if (percent != shown_percent_) {
      std::cerr << "\rrendering " << what_ << ": " << percent << "%" << std::flush;
      shown_percent_ = percent;
    }
    return true;
  }
  // Ends the indicator line, with the elapsed time, if it was shown.
  void finish(bool completed) {
    if (shown_percent_ < 0) return;
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::cerr << "\rrendering " << what_ << ": " << (completed ? "done" : "stopped") << ", " << std::fixed
              << std::setprecision(1) << s << " s\n";
    shown_percent_ = -1;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bool show_;
  std::string what_;
  int shown_percent_ = -1;
};

// --budget NAME=VALUE into the context's and the scene's budgets (smash/budget.h).
void set_budget_option(const std::string& text, smash::ContextOptions& options, smash::SceneBudgets& scene) {
  const size_t eq = text.find('=');
  const std::string name = text.substr(0, eq), value = eq == std::string::npos ? "" : text.substr(eq + 1);
  if (eq == std::string::npos || value.empty() || value.size() > 19 ||
      value.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("--budget '" + text + "': expected NAME=VALUE with a whole number, e.g. --budget "
                             "memory_bytes=8589934592 (docs/limits.md)");
  try {
    smash::set_budget(&options, &scene, name, std::stoull(value));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("--budget '" + text + "': " + e.what());
  }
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

void add_render_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render a scene file (docs/scene.md) and write the image");
  struct Args {
    std::string scene, output, precision, size, engine = "auto", native_object;
    std::vector<std::string> budgets, sets;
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
  cmd->add_option("--budget", a->budgets,
                  "Raise or lower a budget, NAME=VALUE (repeatable): memory_bytes, draw_instructions, "
                  "scene_vertices, scene_texture_bytes, scene_pixels (docs/limits.md)");
  cmd->add_option("--set", a->sets,
                  "Set an attribute, NAME=VALUE (repeatable), VALUE as the scene's \"attributes\" would hold it "
                  "(0.5, [1,0,0], 1,0,0 or matrix helpers), checked like the scene's (docs/scene.md)");
  add_limit_option(cmd);
  cmd->callback([a] {
    std::optional<smash::EngineKind> engine = smash::engine_kind_from_name(a->engine);
    if (!engine)
      throw std::runtime_error("--engine '" + a->engine + "' is not an engine; use auto, interpreter or native");
    smash::ContextOptions options;
    smash::SceneBudgets scene_budgets;
    for (const std::string& b : a->budgets) set_budget_option(b, options, scene_budgets);
    InterruptHandler interrupt;
    smash::Scene scene = smash::load_scene(a->scene, reader_limits(), scene_budgets);
    for (const std::string& assignment : a->sets) smash::set_scene_attribute(scene, assignment);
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

    options.precision = scene.precision.value_or(smash::Precision::Accurate);
    options.threads = scene.threads.value_or(0);
    options.stats = a->stats;
    options.engine = *engine;
    options.native_object = a->native_object;
    Progress progress(!a->quiet && isatty(STDERR_FILENO), a->scene);
    options.progress = [&progress](uint64_t done, uint64_t total) { return progress(done, total); };
    smash::Context ctx(options);
    auto start = std::chrono::steady_clock::now();
    try {
      smash::render_scene(scene, ctx);
    } catch (const smash::DrawCancelled&) {
      if (!g_interrupted.load()) throw;  // only Ctrl-C cancels: reported below
    } catch (...) {
      progress.finish(false);
      throw;
    }
    progress.finish(!g_interrupted.load());
    if (g_interrupted.load()) {
      std::cerr << "shc render: interrupted (Ctrl-C); no image written\n";
      throw Exit{130};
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
