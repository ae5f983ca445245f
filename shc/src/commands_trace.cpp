// shc trace: renders a scene file and prints what the programs computed for
// one pixel (every fragment rasterized there) or one vertex, instruction by
// instruction with the C++ lines they came from (docs/debugging.md).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "commands.h"
#include "smash/context.h"
#include "smash/scene.h"
#include "smash/shader_trace.h"

namespace shc {
namespace {

uint32_t parse_number(const std::string& text, const std::string& what) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error(what + ": '" + text + "' is not a number (expected digits, e.g. 12)");
  return uint32_t(std::stoul(text));
}

std::array<uint32_t, 2> parse_pixel(const std::string& text) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos)
    throw std::runtime_error("--pixel '" + text + "': expected X,Y (the column and row from the top-left, e.g. 32,20)");
  return {parse_number(text.substr(0, comma), "--pixel X"), parse_number(text.substr(comma + 1), "--pixel Y")};
}

}  // namespace

void add_trace_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "trace", "Render a scene and print what the programs computed for one pixel or vertex (docs/debugging.md)");
  struct Args {
    std::string scene, pixel, output, image, precision, size, engine = "auto";
    std::vector<std::string> source_dirs;
    int vertex = -1, threads = -1;
    uint64_t budget = uint64_t(1) << 20;
    bool json = false, source = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "Scene file (JSON) to render")->required();
  cmd->add_option("--pixel", a->pixel, "Trace every fragment rasterized at pixel X,Y (from the top-left)");
  cmd->add_option("--vertex", a->vertex, "Trace vertex N of the first draw (its index in the mesh arrays)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", a->json, "Write the trace as JSON (docs/debugging.md describes the keys)");
  cmd->add_flag("--source", a->source, "Group the trace by C++ line, with the source text beside the values");
  cmd->add_option("--source-dir", a->source_dirs,
                  "Where --source looks for a source file the debug section names by a relative path (the folder "
                  "shc build ran in), after the working folder; may be repeated");
  cmd->add_option("-o,--output", a->output, "Write the trace to this file instead of standard output");
  cmd->add_option("--image", a->image, "Also write the traced render's image here (the same bits as shc render's)");
  cmd->add_option("--precision", a->precision, "Precision mode: reference, accurate, fast or half (overrides the scene)");
  cmd->add_option("--engine", a->engine,
                  "Engine of the render: auto, interpreter or native (the trace itself always runs the interpreter, "
                  "whose bits every engine equals)")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads to shade with, 0 = the cores available (overrides the scene)")
      ->check(CLI::Range(0, 64));
  cmd->add_option("--size", a->size, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_option("--instruction-budget", a->budget, "Instructions one lane may run per program (a fault names its C++ line)")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40))
      ->capture_default_str();
  add_limit_option(cmd);
  cmd->callback([a] {
    if (a->pixel.empty() && a->vertex < 0)
      throw std::runtime_error("shc trace: give --pixel X,Y or --vertex N (or both): what to trace");
    if (a->json && a->source) throw std::runtime_error("shc trace: --json and --source are two forms; choose one");
    std::optional<smash::EngineKind> engine = smash::engine_kind_from_name(a->engine);
    if (!engine)
      throw std::runtime_error("--engine '" + a->engine + "' is not an engine; use auto, interpreter or native");
    smash::Scene scene = smash::load_scene(a->scene, reader_limits());
    if (!a->precision.empty()) {
      scene.precision = smash::precision_from_name(a->precision);
      if (!scene.precision)
        throw std::runtime_error("--precision '" + a->precision +
                                 "' is not a precision mode; use reference, accurate, fast or half");
    }
    if (a->threads >= 0) scene.threads = uint32_t(a->threads);
    if (!a->size.empty()) parse_size(a->size, scene.width, scene.height);
    smash::TraceRequest request;
    if (!a->pixel.empty()) {
      request.pixel = parse_pixel(a->pixel);
      if ((*request.pixel)[0] >= scene.width || (*request.pixel)[1] >= scene.height)
        throw std::runtime_error("--pixel " + a->pixel + " lies outside the " + std::to_string(scene.width) + "x" +
                                 std::to_string(scene.height) + " render (columns 0.." +
                                 std::to_string(scene.width - 1) + ", rows 0.." + std::to_string(scene.height - 1) + ")");
    }
    if (a->vertex >= 0) {
      if (scene.geometry.empty()) throw std::runtime_error(a->scene + ": the scene draws nothing: no vertex to trace");
      const size_t count = scene.geometry.front().mesh.vertex_count();
      if (size_t(a->vertex) >= count)
        throw std::runtime_error("--vertex " + std::to_string(a->vertex) + ": the first object has " +
                                 std::to_string(count) + " vertices (0.." + std::to_string(count - 1) + ")");
      request.vertex = uint32_t(a->vertex);
    }

    smash::ContextOptions options;
    options.precision = scene.precision.value_or(smash::Precision::Accurate);
    options.threads = scene.threads.value_or(0);
    options.engine = *engine;
    options.instruction_budget = a->budget;
    smash::Context ctx(options);
    ctx.set_trace(request);
    smash::render_scene(scene, ctx);
    const smash::ShaderTrace trace = ctx.take_trace();
    if (!a->image.empty()) ctx.framebuffer().write_image(a->image);
    const std::string text = a->json     ? smash::format_trace_json(trace, scene.module)
                             : a->source ? smash::format_trace_source(trace, scene.module, a->source_dirs)
                                         : smash::format_trace_text(trace, scene.module);
    if (a->output.empty()) {
      std::cout << text;
      return;
    }
    std::ofstream out(a->output, std::ios::binary);
    if (!out || !(out << text) || !(out.flush()))
      throw std::runtime_error(a->output + ": cannot write the trace (does its folder exist, may it be written?)");
  });
}

}  // namespace shc
