// The Context: state of one SMASH machine, and the pipeline a draw runs,
// composed of the stage modules (each with its own test):
//
//   host stream        PacketStream of Vertex packets (and program downloads: program_download.h)
//   vertex stage       Vertex packets -> level-0 engine (unit/engine.h) -> shaded vertices (vertex_stage.h)
//   primitive assembly primitives of the stream over the shaded vertices -> triangles (primitive_assembly.h)
//   rasterizer         triangles -> clipping -> FragmentBatch (SoA quads) out (smash/raster.h)
//   fragment stage     FragmentBatch -> level-1 engine -> shaded lanes (fragment_stage.h)
//   compositor         depth test and framebuffer write, in primitive order (compositor.h)
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <exception>
#include <bit>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "formats/smb.h"
#include "pipeline/binning.h"
#include "pipeline/compositor.h"
#include "pipeline/fragment_stage.h"
#include "pipeline/packet_trace.h"
#include "pipeline/primitive_assembly.h"
#include "pipeline/program_download.h"
#include "pipeline/stage.h"
#include "pipeline/thread_pool.h"
#include "pipeline/vertex_stage.h"
#include "smash/context.h"
#include "smash/host_program.h"
#include "smash/shader_unit.h"
#include "texture/texture_data.h"
#include "unit/engine.h"
#include "unit/lane_trace.h"

namespace smash {

using formats::LayoutPlan;
using formats::PacketLayout;
using formats::PacketType;
using formats::Vec4;

void RenderStats::add_level(uint32_t level, const LevelStats& s) {
  if (levels.size() <= level) levels.resize(size_t(level) + 1);
  levels[level] += s;
  texture_lookups += s.texture_lookups;
  if (level < 2) instructions[level] = levels[level].instructions;
}

namespace {

constexpr uint32_t kFragmentLanes = 256;  // lanes per fragment batch
constexpr uint32_t kWindowBatches = 64;   // fragment batches shaded in parallel, then composited
constexpr uint32_t kTileSize = 64;        // pixels on a side of a tile (as llvmpipe's)
constexpr uint32_t kPackChunk = 1024;     // draw_elements: vertices packed per work item
constexpr uint32_t kMinBinRange = 1024;   // fewest triangles binned per work item

// Bytes of a framebuffer: RGBA float, and a float depth.
uint64_t framebuffer_bytes(uint32_t width, uint32_t height, bool depth) {
  return uint64_t(width) * height * (16 + (depth ? 4 : 0));
}

// Thrown by a worker that finds its draw stopped; the draw then rethrows
// the reason DrawControl recorded.
struct Stopped {};

// What may stop a draw part way: its work budget (draw_instruction_budget)
// and its progress callback. The first reason to stop is recorded; every
// worker then stops at its next batch (check), and once all have, the draw
// throws that reason (rethrow_if_stopped). Whether the budget stops a draw
// does not depend on the threads: the lane-instructions of a whole draw are
// the same for every thread count and engine, and the running sum exceeds
// the budget at some point exactly when the whole would.
class DrawControl {
 public:
  DrawControl(const ContextOptions& o, const std::string& program)
      : budget_(o.draw_instruction_budget), progress_(o.progress), program_(program) {}

  void check() const {
    if (stopped_.load(std::memory_order_acquire)) throw Stopped{};
  }
  void stop(std::exception_ptr reason) {
    {
      std::lock_guard lock(mutex_);
      if (!reason_) reason_ = std::move(reason);
    }
    stopped_.store(true, std::memory_order_release);
  }
  // Counts a batch's lane-instructions; over the budget, stops the draw.
  void charge(uint64_t lane_instructions) {
    const uint64_t total = work_.fetch_add(lane_instructions, std::memory_order_relaxed) + lane_instructions;
    if (total <= budget_) return;
    stop(std::make_exception_ptr(BudgetExceeded(
        "draw_instructions",
        "draw: the program '" + program_ + "' ran more lane-instructions than the draw's budget of " +
            std::to_string(budget_) +
            " (draw_instructions, docs/limits.md: vertex and fragment lanes of one draw together); the draw was "
            "stopped and the framebuffer holds a partial image: raise the budget "
            "(ContextOptions::draw_instruction_budget, smash_set_budget(ctx, \"draw_instructions\", N), "
            "shc render --budget draw_instructions=N), or render fewer pixels or a cheaper program")));
    throw Stopped{};
  }
  void set_total(uint64_t total) { total_ = total; }
  void item_done() { done_.fetch_add(1, std::memory_order_relaxed); }
  // On the thread that called the draw (pool worker 0) only: calls the
  // progress callback, at most every 50 ms; cancels the draw when it says so.
  void report(uint32_t worker) {
    if (worker != 0 || !progress_) return;
    const auto now = std::chrono::steady_clock::now();
    if (reported_ && now - last_report_ < std::chrono::milliseconds(50)) return;
    reported_ = true;
    last_report_ = now;
    bool go_on = false;
    try {
      go_on = progress_(done_.load(std::memory_order_relaxed), total_);
    } catch (...) {
      stop(std::current_exception());
      throw Stopped{};
    }
    if (!go_on) {
      stop(std::make_exception_ptr(DrawCancelled(
          "draw: cancelled by the progress callback; the framebuffer holds a partial image (clear it or draw "
          "again)")));
      throw Stopped{};
    }
  }
  // For ThreadPool::parallel_for: report() while the calling thread waits,
  // its Stopped left to the workers, which find the draw stopped.
  const std::function<void()>& poll() {
    if (!poll_ && progress_) poll_ = [this] {
      try {
        report(0);
      } catch (const Stopped&) {
      }
    };
    return poll_;
  }
  // The last call, once the draw's work is done; its answer is ignored.
  void report_done() {
    if (!progress_) return;
    try {
      (void)progress_(total_, total_);
    } catch (...) {
    }
  }
  [[noreturn]] void rethrow() {
    std::lock_guard lock(mutex_);
    std::rethrow_exception(reason_);
  }
  bool stopped() const { return stopped_.load(std::memory_order_acquire); }

 private:
  const uint64_t budget_;
  const std::function<bool(uint64_t, uint64_t)>& progress_;
  const std::string& program_;
  std::atomic<uint64_t> work_{0}, done_{0};
  uint64_t total_ = 0;
  bool reported_ = false;  // the first report is at the first batch
  std::chrono::steady_clock::time_point last_report_;
  std::function<void()> poll_;
  std::atomic<bool> stopped_{false};
  std::mutex mutex_;
  std::exception_ptr reason_;
};

}  // namespace

class Context::Impl {
 public:
  explicit Impl(ContextOptions o) : options(o) {}

  ContextOptions options;
  formats::Module module;
  std::string name;
  bool bound = false;
  std::vector<Vec4> constants;
  std::map<std::string, size_t> attribute_index;
  std::map<std::string, uint32_t> texture_units;
  TextureBindings textures;
  Framebuffer fb;
  DepthTest depth_test = DepthTest::Off;
  CullMode cull = CullMode::None;
  RenderStats stats;
  detail::PacketTrace trace;
  // The image and its bytes (texture_bytes_with_mips) of each bound texture
  // unit, for the memory budget: a texture bound to several units counts once.
  std::map<uint32_t, std::pair<const Texture::Data*, uint64_t>> bound_texture_bytes;
  uint64_t primitive_held = 0;  // held_bytes() at begin(), for send_vertex's check

  // A shader trace under way (set_trace .. take_trace).
  struct ShaderTracing {
    ShaderTrace result;
    std::mutex mutex;  // the tile workers of a draw may record at once
    // The interpreter's tracers of the program drawn (made per draw: the
    // precision and budget are the draw's).
    std::unique_ptr<interpreter::LaneTracer> vertex, fragment;
    bool whole_quads = true;  // the draw's RasterConfig::whole_quads
    // draw_elements / draw_arrays: the number the traced vertex was sent as
    // in the draw under way (kNotSent: it is not in this draw).
    std::optional<uint32_t> vertex_sent;
  };
  static constexpr uint32_t kNotSent = ~0u;
  std::unique_ptr<ShaderTracing> tracing;

  // The stages of the bound program (made at bind; the fragment stage and
  // compositor only for a program with a fragment level).
  std::optional<detail::VertexStage> vertex_stage;
  std::optional<detail::FragmentStage> fragment_stage;
  std::optional<detail::Compositor> compositor;
  // The fragment batches of draw_fragments (a window of them, or one per
  // worker), kept from draw to draw so their arrays are not allocated,
  // zeroed and faulted in again for every draw.
  std::vector<detail::ShadedFragments> fragment_batches;
  bool fragment_position_passes = false;  // detail::position_passes_through(level 1)
  // The engine of each level, bound from the downloaded program, and one
  // worker of it per thread.
  detail::LevelUnits vertex_units, fragment_units;
  // Kept from draw to draw so their memory is reused.
  detail::ShadedVertices shaded_vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // of the tiled draw
  std::vector<detail::Bins> bin_parts;             // the tiled draw's, a range of its triangles each
  std::unique_ptr<detail::ThreadPool> pool;
  uint32_t pool_threads = 0;
  uint32_t units_threads = 0;  // workers per level of the units
  Precision units_precision = Precision::Accurate;
  uint64_t units_budget = 0;
  EngineKind units_engine = EngineKind::Auto;
  std::string units_native_object;
  // The programs as the units received them, kept for make_units.
  std::optional<formats::Module> vertex_module, fragment_module;
  std::array<std::optional<EngineKind>, 2> last_engine;  // of the last completed draw

  // Immediate mode.
  bool in_primitive = false;
  formats::PrimitiveMode mode = formats::PrimitiveMode::Triangles;
  std::vector<Vec4> current;  // params of the vertex being specified
  std::vector<formats::Semantic> current_semantics;
  PacketStream host;
  // draw_elements' element list of the primitive under way (primitive_assembly.h); empty in immediate mode.
  std::vector<uint32_t> host_elements;
  uint64_t vertices_in_primitive = 0;
  LayoutPlan vertex_in_plan;          // of level 0's inputs, made at bind
  std::vector<uint32_t> vertex_words;  // send_vertex's packet payload

  uint32_t thread_count() const {
    uint32_t t = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    return std::min(t, 64u);
  }

  // ---------------------------------------------------------- memory budget

  // Bytes of the bound textures, each image once, leaving out unit `except`.
  uint64_t texture_bytes(std::optional<uint32_t> except = {}) const {
    std::map<const Texture::Data*, uint64_t> images;
    for (const auto& [unit, image] : bound_texture_bytes)
      if (unit != except) images[image.first] = image.second;
    uint64_t sum = 0;
    for (const auto& [data, bytes] : images) sum += bytes;
    return sum;
  }
  // What the context holds from call to call: framebuffer, depth, textures.
  uint64_t framebuffer_bytes_held() const { return framebuffer_bytes(fb.width(), fb.height(), fb.has_depth()); }
  uint64_t held_bytes() const { return framebuffer_bytes_held() + texture_bytes(); }

  // Throws BudgetExceeded (memory_bytes) when `what`, needing `bytes` more
  // than the `held` bytes, would take the context over its memory budget.
  void require_memory(const std::string& what, uint64_t bytes, uint64_t held) const {
    const uint64_t total = held + bytes, budget = options.memory_budget;
    if (total <= budget) return;
    throw BudgetExceeded("memory_bytes",
                         what + " needs " + format_bytes(bytes) + "; with the " + format_bytes(held) +
                             " the context holds (framebuffer, depth, bound textures) that is " + format_bytes(total) +
                             ", " + format_bytes(total - budget) + " over the memory budget of " + format_bytes(budget) +
                             " (memory_bytes, docs/limits.md): raise it (ContextOptions::memory_budget, "
                             "smash_set_budget(ctx, \"memory_bytes\", N), shc render --budget memory_bytes=N) or "
                             "use less");
  }

  void require_program(const char* what) const {
    if (!bound) throw ApiError(std::string(what) + ": no program is bound; call bind_program (smBindProgram) first");
  }

  const formats::Level& level(uint32_t l) const { return module.levels[l]; }

  // Downloads the module to the units through the stream, as packets, and
  // makes the stages for its levels.
  void download(const formats::Module& m) {
    // The vertex unit absorbs depth 0; the rasterizer forwards everything;
    // the fragment unit absorbs what reaches it with depth 0.
    std::vector<std::vector<uint8_t>> held =
        detail::deliver_programs(detail::program_download_packets(m), uint32_t(m.levels.size()));
    formats::ReadOptions ro;
    ro.source_name = name;
    drop_units();
    vertex_module = formats::read_smb(held[0], ro);
    vertex_stage.emplace(m.levels[0]);
    fragment_module.reset();
    fragment_stage.reset();
    compositor.reset();
    if (m.levels.size() > 1) {
      fragment_module = formats::read_smb(held[1], ro);
      fragment_position_passes = detail::position_passes_through(m.levels[1]);
      fragment_stage.emplace(m.levels[1]);
      compositor.emplace(m.levels[1].outputs);
    }
  }

  void drop_units() {
    vertex_units = {};
    fragment_units = {};
  }

  // Makes the engines of the downloaded program for the current options.
  // Deferred from the download to the first draw that needs them, because
  // the chosen engine may not exist for this program (EngineUnavailable)
  // and that is the draw's failure, not the bind's; made before the draw
  // touches anything, so a failure leaves the framebuffer as it was.
  void make_units() {
    drop_units();
    uint32_t n = thread_count();
    UnitOptions uo;
    uo.instruction_budget = options.instruction_budget;
    std::unique_ptr<LevelEngine> v = make_level_engine(options.engine, *vertex_module, 0, name, options.precision, uo,
                                                       options.native_object);
    std::unique_ptr<LevelEngine> f;
    if (fragment_module)
      f = make_level_engine(options.engine, *fragment_module, 1, name, options.precision, uo, options.native_object);
    ensure_pool();
    for (uint32_t t = 0; t < n; ++t) vertex_units.workers.push_back(v->make_worker());
    if (f)
      for (uint32_t t = 0; t < n; ++t) fragment_units.workers.push_back(f->make_worker());
    vertex_units.engine = std::move(v);
    fragment_units.engine = std::move(f);
    units_precision = options.precision;
    units_budget = options.instruction_budget;
    units_engine = options.engine;
    units_native_object = options.native_object;
    units_threads = n;
  }

  // The pool of thread_count() threads (draw_elements packs its vertices
  // on it before the draw makes the units).
  void ensure_pool() {
    const uint32_t n = thread_count();
    if (!pool || pool_threads != n) {
      pool = std::make_unique<detail::ThreadPool>(n);
      pool_threads = n;
    }
  }

  // ------------------------------------------------------------ vertices

  // Checks (debug mode) and packs the current vertex into the host stream.
  void send_vertex() {
    const PacketLayout& in = level(0).inputs;
    if (options.debug) {
      if (current.size() != in.params.size())
        throw ApiError("vertex " + std::to_string(vertices_in_primitive) + ": " + std::to_string(current.size()) +
                       " parameters given, but the program '" + name + "' declares " +
                       std::to_string(in.params.size()) + " inputs at level 0");
      for (size_t i = 0; i < current.size(); ++i) {
        formats::Semantic s = current_semantics[i];
        const formats::ParamDecl& d = in.params[i];
        if (s != formats::Semantic::Param && s != d.semantic)
          throw ApiError("vertex " + std::to_string(vertices_in_primitive) + ": parameter " + std::to_string(i) +
                         " is given as a " + std::string(formats::semantic_name(s)) + ", but the program declares '" +
                         d.name + "' as a " + std::string(formats::semantic_name(d.semantic)));
      }
    }
    current.resize(in.params.size(), Vec4{0, 0, 0, 1});  // trusted mode: missing values read as (0,0,0,1)
    require_host_stream(host.words() + 1 + vertex_in_plan.words);
    vertex_words.resize(vertex_in_plan.words);
    formats::pack_packet(in, vertex_in_plan, current, vertex_words);
    host.push({PacketType::Vertex, uint8_t(vertex_words.size()), false, 0}, vertex_words);
    current.clear();
    current_semantics.clear();
    ++vertices_in_primitive;
  }

  // Throws BudgetExceeded (memory_bytes) when a host stream of `words`, the
  // vertex under way (vertices_in_primitive) its last, does not fit.
  void require_host_stream(uint64_t words) const {
    if (primitive_held + words * 4 > options.memory_budget)
      require_memory("vertex " + std::to_string(vertices_in_primitive) + ": the host stream of this primitive",
                     words * 4, primitive_held);
  }

  // draw_elements: the vertices `sent` (indices into `arrays`) after the
  // first, which went through send_vertex and its checks (the same for every
  // vertex of the arrays). Packed in parallel chunks straight into the host
  // stream, into the packets send_vertex makes: each parameter's values, the
  // missing components and parameters (0, 0, 0, 1), the arrays past level
  // 0's inputs left out.
  void send_vertices(const Context::VertexArrays& arrays, std::span<const uint32_t> sent) {
    const uint64_t n = sent.size(), block = 1 + vertex_in_plan.words;
    if (primitive_held + (host.words() + n * block) * 4 > options.memory_budget) {
      // The first vertex that does not fit, as send_vertex would find it.
      const uint64_t used = primitive_held + host.words() * 4, budget = options.memory_budget;
      const uint64_t fit = (budget > used ? budget - used : 0) / (block * 4);  // fewer than n
      vertices_in_primitive += fit;
      require_host_stream(host.words() + (fit + 1) * block);  // throws
    }
    const PacketLayout& in = level(0).inputs;
    const size_t nin = in.params.size(), given = std::min(nin, arrays.params.size());
    const std::span<uint32_t> words =
        host.append_packets({PacketType::Vertex, uint8_t(vertex_in_plan.words), false, 0}, n);
    // All-f32 inputs (the common case) are the values' bit patterns, which
    // is what pack_packet makes of them, copied by a table made here; others
    // go through pack_packet.
    struct F32Copy {
      const float* array;          // the parameter's array; null: none given
      uint32_t stride, given, at;  // array components; components from it; first payload word
      bool w_one;                  // the parameter has a w that the array does not give: 1
    };
    std::vector<F32Copy> copies;
    const bool f32 = detail::all_f32(in, 0, nin);
    for (size_t p = 0; f32 && p < nin; ++p) {
      const uint32_t components = std::min<uint32_t>(in.params[p].components, 4);
      const uint32_t from_array = p < given ? std::min(arrays.components[p], components) : 0;
      copies.push_back({p < given ? arrays.params[p].data() : nullptr, p < given ? arrays.components[p] : 0,
                        from_array, vertex_in_plan.params[p].byte_offset / 4, components == 4 && from_array < 4});
    }
    ensure_pool();
    pool->parallel_for(uint32_t((n + kPackChunk - 1) / kPackChunk), [&](uint32_t chunk, uint32_t) {
      std::vector<Vec4> values(nin, Vec4{0, 0, 0, 1});
      const size_t first = size_t(chunk) * kPackChunk, last = std::min<size_t>(n, first + kPackChunk);
      for (size_t v = first; v < last; ++v) {
        if (f32) {
          uint32_t* out = &words[v * block + 1];  // zero: the missing x, y, z and the padding
          for (const F32Copy& c : copies) {
            const float* from = c.array + size_t(sent[v]) * c.stride;
            for (uint32_t k = 0; k < c.given; ++k) out[c.at + k] = std::bit_cast<uint32_t>(from[k]);
            if (c.w_one) out[c.at + 3] = std::bit_cast<uint32_t>(1.0f);
          }
          continue;
        }
        for (size_t p = 0; p < given; ++p) {
          const uint32_t c = arrays.components[p];
          values[p] = Vec4{0, 0, 0, 1};
          std::copy_n(arrays.params[p].data() + size_t(sent[v]) * c, std::min(c, 4u), values[p].begin());
        }
        formats::pack_packet(in, vertex_in_plan, values, words.subspan(v * block + 1, vertex_in_plan.words));
      }
    });
    vertices_in_primitive += n;
  }

  // ----------------------------------------------------------- fragments

  // Shades one batch on pool worker `worker`, unless the draw is stopped;
  // counts its work against the draw's budget and reports progress.
  void shade(detail::ShadedFragments& s, uint32_t worker, DrawControl& control) {
    control.check();
    fragment_stage->shade(s, *fragment_units.workers[worker], {constants, &textures}, fb.width(), fb.height(),
                          options.stats);
    control.charge(s.lane_instructions);
    control.report(worker);
  }

  // Composites one shaded batch and adds its counters to `counted`.
  // `triangle_ids`: the draw's triangle number of each triangle the batch's
  // rasterizer was given (empty: they are the draw's own numbers).
  void composite(detail::ShadedFragments& s, detail::FragmentCounters& counted,
                 std::span<const uint32_t> triangle_ids = {}) {
    if (tracing && tracing->result.request.pixel)
      composite_traced(s, triangle_ids);
    else
      s.counters.written = compositor->composite(s.batch, fb, depth_test);
    counted += s.counters;
  }

  // composite() for a traced draw: the lanes rasterized at the traced pixel
  // are composited as any other, with their outcome recorded, and each is
  // then traced through the interpreter with its quad.
  void composite_traced(detail::ShadedFragments& s, std::span<const uint32_t> triangle_ids) {
    const auto [px, py] = *tracing->result.request.pixel;
    const FragmentBatch& f = s.frags;
    std::vector<uint32_t> lanes;
    for (uint32_t l = 0; l < f.count; ++l)
      if (f.live[l] && f.x[l] == px && f.y[l] == py) lanes.push_back(l);
    if (lanes.empty()) {
      s.counters.written = compositor->composite(s.batch, fb, depth_test);
      return;
    }
    std::map<uint32_t, detail::Compositor::LaneOutcome> outcomes;
    s.counters.written = compositor->composite(s.batch, fb, depth_test,
                                               [&](uint32_t lane, const detail::Compositor::LaneOutcome& o) {
                                                 if (std::binary_search(lanes.begin(), lanes.end(), lane))
                                                   outcomes[lane] = o;
                                               });
    std::lock_guard lock(tracing->mutex);
    for (uint32_t lane : lanes) tracing->result.fragments.push_back(trace_fragment(s, lane, outcomes[lane], triangle_ids));
  }

  FragmentTrace trace_fragment(const detail::ShadedFragments& s, uint32_t lane,
                               const detail::Compositor::LaneOutcome& outcome, std::span<const uint32_t> triangle_ids) {
    const FragmentBatch& f = s.frags;
    const Batch& b = s.batch;
    FragmentTrace t;
    t.draw = tracing->result.draws;
    auto start = std::upper_bound(f.starts.begin(), f.starts.end(), lane,
                                  [](uint32_t l, const FragmentBatch::TriangleStart& st) { return l < st.lane; });
    const uint32_t triangle = start == f.starts.begin() ? 0 : std::prev(start)->triangle;
    t.primitive = triangle < triangle_ids.size() ? triangle_ids[triangle] : triangle;
    t.quads = tracing->whole_quads;
    // The quad's lanes (or the lane alone, for a program that needs no quad),
    // as the fragment stage gave them to the program.
    const uint32_t first = t.quads ? lane & ~3u : lane, n = t.quads ? 4u : 1u;
    t.quad_lane = lane - first;
    Batch q(n, b.input_regs, b.output_regs);
    q.live.resize(n);
    for (uint32_t k = 0; k < n; ++k) {
      q.live[k] = b.live.empty() ? 1 : b.live[first + k];
      for (uint32_t r = 0; r < b.input_regs; ++r)
        for (uint32_t c = 0; c < 4; ++c) q.in(r, c, k) = b.inputs[(size_t(r) * 4 + c) * b.count + first + k];
    }
    t.program = tracing->fragment->trace(q, constants, &textures, t.quad_lane);
    t.fate = outcome.fate;
    t.depth = outcome.depth;
    t.depth_before = outcome.depth_before;
    t.color = outcome.color;
    // The trace is the render's own computation: the same kill and the same
    // output bits.
    t.outputs_match = t.program.killed == (b.killed[lane] != 0);
    if (!t.program.killed)
      for (uint32_t r = 0; r < b.output_regs; ++r)
        for (uint32_t c = 0; c < 4; ++c)
          t.outputs_match = t.outputs_match && std::bit_cast<uint32_t>(float(t.program.outputs[r].value[c])) ==
                                                   std::bit_cast<uint32_t>(b.out(r, c, lane));
    return t;
  }

  // Before a traced draw: the tracers of the program drawn.
  void prepare_trace() {
    UnitOptions uo;
    uo.instruction_budget = options.instruction_budget;
    tracing->result.program = name;
    tracing->vertex = interpreter::make_lane_tracer(*vertex_module, 0, name, options.precision, uo);
    tracing->fragment = interpreter::make_lane_tracer(*fragment_module, 1, name, options.precision, uo);
  }

  // After the vertex stage of a traced draw: the traced vertex, once, from
  // its packet in the host stream.
  void trace_vertex() {
    ShaderTracing& t = *tracing;
    const std::optional<uint32_t> sent = std::exchange(t.vertex_sent, std::nullopt);
    if (!t.result.request.vertex || t.result.vertex) return;
    const uint32_t number = sent.value_or(*t.result.request.vertex);
    std::optional<std::span<const uint32_t>> packet;
    uint32_t seen = 0;
    host.for_each([&](const formats::PacketHeader& h, std::span<const uint32_t> p) {
      if (h.type == PacketType::Vertex && seen++ == number) packet = p;
    });
    if (!packet) return;  // not in this draw
    const PacketLayout& in = level(0).inputs;
    std::vector<Vec4> values(in.params.size());
    formats::unpack_packet(in, vertex_in_plan, *packet, values);
    Batch b(1, uint32_t(in.params.size()), uint32_t(level(0).outputs.params.size()));
    for (uint32_t r = 0; r < b.input_regs; ++r)
      for (uint32_t c = 0; c < 4; ++c) b.in(r, c, 0) = values[r][c];
    t.result.vertex = VertexTrace{t.result.draws, *t.result.request.vertex, t.vertex->trace(b, constants, &textures, 0)};
  }

  // Shades the buffered fragment batches in parallel, then composites them
  // in the order the rasterizer produced them.
  void drain(std::span<detail::ShadedFragments> window, uint32_t& used, detail::FragmentCounters& counted,
             DrawControl& control) {
    pool->parallel_for(used, [&](uint32_t i, uint32_t worker) { shade(window[i], worker, control); },
                       control.poll());
    for (uint32_t i = 0; i < used; ++i) composite(window[i], counted);
    used = 0;
  }

  // The whole pipeline over the host stream.
  void draw() {
    require_program("draw");
    if (module.levels.size() < 2) throw ApiError("draw: the program '" + name + "' has no fragment level");
    if (fb.width() == 0) throw ApiError("draw: no framebuffer; call set_framebuffer (smFramebuffer) first");
    if (depth_test != DepthTest::Off && !fb.has_depth()) {
      require_memory("draw: the depth buffer", uint64_t(fb.width()) * fb.height() * 4, held_bytes());
      fb.ensure_depth();
    }
    if (!vertex_units.engine || units_precision != options.precision || units_threads != thread_count() ||
        units_budget != options.instruction_budget || units_engine != options.engine ||
        units_native_object != options.native_object)
      make_units();  // first draw since the bind, or options changed
    if (hidden_precision != options.precision) recompute_hidden();  // the host program computes in the mode
    if (tracing) prepare_trace();
    if (options.stats) {
      stats.host_to_vertex += StreamStats{host.packets(), host.words()};
    }
    trace.set_limit(options.trace_limit);
    if (options.trace == ContextOptions::TraceStream::HostToVertex) {
      trace.heading("host -> vertex");
      host.for_each([&](const formats::PacketHeader& h, std::span<const uint32_t> p) {
        trace.packet(h, p, &level(0).inputs);
      });
    }
    const std::vector<detail::Primitive> prims = detail::read_primitives(host, std::move(host_elements));
    host_elements.clear();
    // The draw's own arrays: the host stream, the shaded vertices, and per
    // vertex reference an element and at most a triangle (12 bytes).
    uint64_t references = 0;
    for (const detail::Primitive& p : prims) references += p.references();
    require_memory("draw: its vertices and triangles",
                   host.words() * 4 + host.packets() * uint64_t(level(0).outputs.params.size()) * 16 + references * 16,
                   held_bytes());
    DrawControl control(options, name);
    detail::VertexCounters vertex_counted;  // always: the work budget counts level 0's instructions
    vertex_stage->run(host, vertex_units, *pool, {constants, &textures}, shaded_vertices, &vertex_counted,
                      options.trace == ContextOptions::TraceStream::VertexToRaster ? &trace : nullptr);
    if (tracing) trace_vertex();
    host.clear();
    try {
      control.charge(vertex_counted.level.instructions);
      draw_fragments(prims, vertex_counted, control);
      control.check();  // cancelled while the calling thread waited for the last items
    } catch (const Stopped&) {
      control.rethrow();
    }
    control.report_done();
    last_engine = {vertex_units.engine->kind(), fragment_units.engine->kind()};
  }

  // The stages after the vertex stage: rasterizer, fragment stage, compositor.
  void draw_fragments(const std::vector<detail::Primitive>& prims, const detail::VertexCounters& vertex_counted,
                      DrawControl& control) {
    if (options.stats) {
      stats.vertices += vertex_counted.level.invocations;
      for (const detail::Primitive& p : prims) stats.indices_referenced += p.references();
      stats.add_level(0, vertex_counted.level);
      stats.vertex_to_raster += vertex_counted.to_raster;
    }

    const uint32_t nout = shaded_vertices.registers;
    RasterConfig rc;
    rc.width = fb.width();
    rc.height = fb.height();
    rc.cull = cull;
    // A program that needs no quads has no use for helper lanes; without
    // them the lanes shaded (and the statistics) do not depend on batching.
    rc.whole_quads = detail::needs_quads(level(1), textures);
    if (tracing) tracing->whole_quads = rc.whole_quads;
    // The reference mode keeps the exact barycentrics; the others take the
    // plane equations' one division per fragment (formats/SPEC.md, 12.1).
    rc.interpolation = options.precision == Precision::Reference ? Interpolation::Exact : Interpolation::Planes;
    const auto vertex = [&](uint32_t v) { return shaded_vertices.vertex(v); };
    std::vector<RasterStats> raster_stats;
    detail::FragmentCounters fragment_counted;
    if (pool->size() > 1 && fragment_position_passes) {
      // Tiles: the triangles are binned into the framebuffer's tiles, and
      // the threads take tiles; each rasterizes, shades and composites its
      // tile's triangles in primitive order, so no stage after the vertex
      // stage is left to one thread. Per-pixel results do not depend on the
      // tile and each pixel belongs to one tile, so the image is the one a
      // single rasterizer makes. (At one thread the tiles cost more
      // instructions than one rasterizer, and were no faster measurably:
      // docs/performance.md, "Scan conversion per quad; binning by the
      // rasterizer's boxes".)
      triangles.clear();
      triangles.reserve(detail::triangle_count(prims));
      detail::assemble(prims, [&](uint32_t a, uint32_t b, uint32_t c) { triangles.push_back({a, b, c}); });
      // Binned in parallel, a range of triangles per work item into its own
      // Bins; a tile's list is the ranges' lists in range order
      // (detail::gather_tile), so each tile still sees its triangles in
      // primitive order. Four ranges a thread, for the balance. Each range
      // classifies its triangles with a rasterizer of its own
      // (Rasterizer::bounds): a culled triangle goes to no tile, a drawn
      // one to the tiles its scan conversion visits, and the ranges'
      // statistics are the triangle counts.
      const detail::TileGrid grid{rc.width, rc.height, kTileSize};
      const uint32_t triangle_count = uint32_t(triangles.size());
      const uint32_t range = std::max(kMinBinRange, (triangle_count + 4 * pool->size() - 1) / (4 * pool->size()));
      const uint32_t ranges = std::max(1u, (triangle_count + range - 1) / range);
      while (bin_parts.size() < ranges) bin_parts.emplace_back(grid);
      const std::span<detail::Bins> parts = std::span(bin_parts).first(ranges);
      std::vector<RasterStats> range_stats(ranges);
      pool->parallel_for(ranges, [&](uint32_t r, uint32_t) {
        detail::Bins& bins = parts[r];
        bins.reset(grid);
        Rasterizer classify(rc, nout - 1, 4, nullptr);  // emits nothing: the smallest batch
        for (uint32_t t = r * range; t < std::min(triangle_count, (r + 1) * range); ++t)
          if (const std::optional<PixelBox> box =
                  classify.bounds(vertex(triangles[t][0]), vertex(triangles[t][1]), vertex(triangles[t][2])))
            bins.add(t, *box);
        range_stats[r] = classify.stats();
      });
      const uint32_t tiles = grid.count();
      // raster_stats[0]: the triangle counts, the ranges' together;
      // raster_stats[1 + t]: tile t's rasterizer (its quads and fragments).
      raster_stats.resize(tiles + 1);
      for (const RasterStats& r : range_stats) {
        raster_stats[0].triangles_in += r.triangles_in;
        raster_stats[0].triangles_culled += r.triangles_culled;
        raster_stats[0].triangles_clipped += r.triangles_clipped;
        raster_stats[0].triangles_drawn += r.triangles_drawn;
      }
      std::vector<detail::FragmentCounters> tile_counted(tiles);
      fragment_batches.resize(std::max<size_t>(fragment_batches.size(), pool->size()));
      const std::span<detail::ShadedFragments> shading(fragment_batches);  // per worker
      std::vector<std::vector<uint32_t>> gathered(pool->size());   // per worker
      control.set_total(tiles);
      control.report(0);  // the first call, before any fragment
      pool->parallel_for(tiles, [&](uint32_t tile, uint32_t worker) {
        control.check();
        RasterConfig trc = rc;
        const std::span<const uint32_t> binned = detail::gather_tile(parts, tile, gathered[worker]);
        const detail::TileGrid::Rect r = grid.rect(tile);
        trc.scissor_x0 = r.x0;
        trc.scissor_y0 = r.y0;
        trc.scissor_x1 = r.x1;
        trc.scissor_y1 = r.y1;
        if (!binned.empty()) {
          detail::ShadedFragments& s = shading[worker];
          Rasterizer raster(trc, nout - 1, kFragmentLanes, [&](FragmentBatch& f) {
            std::swap(s.frags, f);
            shade(s, worker, control);
            composite(s, tile_counted[tile], binned);
          });
          for (uint32_t t : binned)
            raster.triangle(vertex(triangles[t][0]), vertex(triangles[t][1]), vertex(triangles[t][2]));
          raster.flush();
          raster_stats[1 + tile] = raster.stats();
        }
        control.item_done();
        control.report(worker);
      }, control.poll());
      for (const detail::FragmentCounters& c : tile_counted) fragment_counted += c;
    } else {
      // One rasterizer; its batches are shaded in parallel a window at a
      // time and composited in the order they were produced.
      fragment_batches.resize(std::max<size_t>(fragment_batches.size(), kWindowBatches));
      const std::span<detail::ShadedFragments> window = std::span(fragment_batches).first(kWindowBatches);
      uint32_t used = 0;
      Rasterizer raster(rc, nout - 1, kFragmentLanes, [&](FragmentBatch& f) {
        std::swap(window[used++].frags, f);
        if (used == kWindowBatches) drain(window, used, fragment_counted, control);
      });
      control.set_total(detail::triangle_count(prims));
      control.report(0);  // the first call, before any fragment
      detail::assemble(prims, [&](uint32_t a, uint32_t b, uint32_t c) {
        raster.triangle(vertex(a), vertex(b), vertex(c));
        control.item_done();
      });
      raster.flush();
      drain(window, used, fragment_counted, control);
      raster_stats.push_back(raster.stats());
    }
    if (options.stats) {
      fragment_counted.add_to(stats, 1);
      // Triangle counts are raster_stats[0]'s, which saw every triangle;
      // quads and fragments are every rasterizer's (each quad in one tile).
      const RasterStats& r = raster_stats[0];
      stats.triangles += r.triangles_in;
      stats.raster.triangles_in += r.triangles_in;
      stats.raster.triangles_culled += r.triangles_culled;
      stats.raster.triangles_clipped += r.triangles_clipped;
      stats.raster.triangles_drawn += r.triangles_drawn;
      for (const RasterStats& b : raster_stats) {
        stats.raster.quads += b.quads;
        stats.raster.fragments_live += b.fragments_live;
      }
    }
    if (tracing) ++tracing->result.draws;
  }

  Precision hidden_precision = Precision::Accurate;  // the mode the hidden attributes were computed in
  void recompute_hidden() {
    HostProgramResult r = run_host_program(module, constants, options.precision);
    hidden_precision = options.precision;
    (void)r;  // warnings (a singular matrix) are reported by the artifact's tools, not per draw
  }
};

Context::Context(ContextOptions options) : impl_(std::make_unique<Impl>(options)) {}
Context::~Context() = default;

ContextOptions& Context::options() { return impl_->options; }

void Context::set_engine(EngineKind engine) {
  if (engine != EngineKind::Auto && engine != EngineKind::Interpreter && engine != EngineKind::Native)
    throw ApiError("set_engine: " + std::to_string(unsigned(engine)) +
                   " is not an engine; choose auto, interpreter or native");
  impl_->options.engine = engine;
}

EngineKind Context::engine() const { return impl_->options.engine; }

std::optional<EngineKind> Context::last_engine(uint32_t level) const {
  if (level > 1)
    throw ApiError("last_engine: level " + std::to_string(level) + " does not exist; a draw runs level 0 (vertex) "
                   "and level 1 (fragment)");
  return impl_->last_engine[level];
}

void Context::bind_program(const formats::Module& module, std::string name) {
  Impl& s = *impl_;
  if (s.in_primitive) throw ApiError("bind_program: called between begin and end");
  s.name = std::move(name);
  s.module = module;
  s.vertex_in_plan = s.module.levels.empty() ? LayoutPlan{} : formats::plan_layout(s.module.levels[0].inputs);
  s.download(module);
  s.last_engine = {};
  s.constants = module.constants;
  s.attribute_index.clear();
  for (size_t i = 0; i < module.attributes.size(); ++i) s.attribute_index[module.attributes[i].name] = i;
  s.texture_units.clear();
  for (const auto& t : module.textures) s.texture_units[t.name] = t.unit;
  s.textures = TextureBindings();
  s.bound_texture_bytes.clear();
  s.bound = true;
  s.recompute_hidden();
}

bool Context::has_program() const { return impl_->bound; }

const formats::Module& Context::module() const {
  impl_->require_program("module");
  return impl_->module;
}

void Context::set_attribute(const std::string& name, std::span<const float> values) {
  Impl& s = *impl_;
  s.require_program("set_attribute");
  auto it = s.attribute_index.find(name);
  if (it == s.attribute_index.end())
    throw ApiError("set_attribute: the program '" + s.name + "' has no attribute named '" + name +
                   "' (shc info lists its attributes)");
  const formats::AttributeBinding& a = s.module.attributes[it->second];
  if (a.hidden)
    throw ApiError("set_attribute: '" + name + "' is computed from other attributes and cannot be set");
  if (a.kind == formats::AttributeKind::Tuple) {
    if (values.size() != a.components)
      throw ApiError("set_attribute: '" + name + "' has " + std::to_string(a.components) + " components, " +
                     std::to_string(values.size()) + " values given");
    for (size_t c = 0; c < values.size(); ++c) s.constants[a.slot][c] = values[c];
  } else {
    bool affine = a.kind == formats::AttributeKind::AffineXform;
    if (values.size() != 16 && !(affine && values.size() == 12))
      throw ApiError("set_attribute: '" + name + "' is a " + std::string(formats::attribute_kind_name(a.kind)) +
                     " matrix: give 16 values row-major" + (affine ? " (or 12 for the 3x4 part)" : ""));
    for (size_t i = 0; i < values.size(); ++i) s.constants[a.slot + i / 4][i % 4] = values[i];
    if (affine) s.constants[a.slot + 3] = {0, 0, 0, 1};
  }
  s.recompute_hidden();
}

std::vector<float> Context::attribute(const std::string& name) const {
  const Impl& s = *impl_;
  s.require_program("attribute");
  auto it = s.attribute_index.find(name);
  if (it == s.attribute_index.end()) throw ApiError("attribute: no attribute named '" + name + "'");
  const formats::AttributeBinding& a = s.module.attributes[it->second];
  std::vector<float> out;
  uint32_t n = formats::attribute_slot_count(a.kind);
  for (uint32_t r = 0; r < n; ++r)
    for (uint32_t c = 0; c < (a.kind == formats::AttributeKind::Tuple ? a.components : 4u); ++c)
      out.push_back(s.constants[a.slot + r][c]);
  return out;
}

void Context::bind_texture(const std::string& name, Texture texture, Sampler sampler) {
  Impl& s = *impl_;
  s.require_program("bind_texture");
  auto it = s.texture_units.find(name);
  if (it == s.texture_units.end())
    throw ApiError("bind_texture: the program '" + s.name + "' has no texture named '" + name + "'");
  for (const auto& t : s.module.textures)
    if (t.name == name && t.target != texture.target())
      throw ApiError("bind_texture: '" + name + "' is a " + std::string(formats::texture_target_name(t.target)) +
                     " texture, but a " + std::string(formats::texture_target_name(texture.target())) +
                     " texture was given");
  const uint32_t unit = it->second;
  // The image counts against the memory budget unless another unit holds it.
  const uint64_t held = s.framebuffer_bytes_held() + s.texture_bytes(unit);
  bool elsewhere = false;
  for (const auto& [u, image] : s.bound_texture_bytes) elsewhere = elsewhere || (u != unit && image.first == texture.data.get());
  const uint64_t bytes = texture_bytes_with_mips(texture.target(), texture.format(), texture.channels(), texture.width(),
                                                 texture.height(), texture.depth());
  s.require_memory("bind_texture: the texture for '" + name + "' (" + std::to_string(texture.width()) + "x" +
                       std::to_string(texture.height()) + "x" + std::to_string(texture.depth()) +
                       ", its MIP chain included)",
                   elsewhere ? 0 : bytes, held);
  s.bound_texture_bytes[unit] = {texture.data.get(), bytes};
  s.textures.bind(unit, std::move(texture), sampler);
}

void Context::set_framebuffer(uint32_t width, uint32_t height) {
  if (width == 0 || height == 0 || width > 16384 || height > 16384)
    throw ApiError("set_framebuffer: " + std::to_string(width) + "x" + std::to_string(height) +
                   " is outside 1..16384 on an axis");
  Impl& s = *impl_;
  const bool depth = s.depth_test != DepthTest::Off;
  s.require_memory("set_framebuffer: " + std::to_string(width) + "x" + std::to_string(height) +
                       " (16 bytes a pixel" + (depth ? ", 4 more for depth)" : ")"),
                   framebuffer_bytes(width, height, depth), s.texture_bytes());
  s.fb = Framebuffer();  // the old one goes first: the two are never held together
  s.fb = Framebuffer(width, height, depth);
}

void Context::clear(const std::array<float, 4>& color, float depth) { impl_->fb.clear(color, depth); }
void Context::set_depth_test(DepthTest test) { impl_->depth_test = test; }
void Context::set_cull(CullMode cull) { impl_->cull = cull; }
const Framebuffer& Context::framebuffer() const { return impl_->fb; }

void Context::begin(formats::PrimitiveMode mode) {
  Impl& s = *impl_;
  s.require_program("begin");
  if (s.in_primitive) throw ApiError("begin: already inside begin/end; call end first");
  s.in_primitive = true;
  s.primitive_held = s.held_bytes();
  s.mode = mode;
  s.vertices_in_primitive = 0;
  uint32_t word = uint32_t(mode);
  s.host.push({PacketType::BeginPrimitive, 1, false, 0}, std::span(&word, 1));
}

void Context::param(std::span<const float> values, formats::Semantic semantic) {
  Impl& s = *impl_;
  if (!s.in_primitive) throw ApiError("param: called outside begin/end");
  if (values.empty() || values.size() > 4) throw ApiError("param: 1 to 4 values, " + std::to_string(values.size()) + " given");
  Vec4 v{0, 0, 0, 1};
  std::copy(values.begin(), values.end(), v.begin());
  s.current.push_back(v);
  s.current_semantics.push_back(semantic);
}

void Context::vertex(std::span<const float> position) {
  Impl& s = *impl_;
  param(position, formats::Semantic::Point);
  s.send_vertex();
}

void Context::end() {
  Impl& s = *impl_;
  if (!s.in_primitive) throw ApiError("end: called without begin");
  s.in_primitive = false;
  s.host.push({PacketType::EndPrimitive, 0, false, 0}, {});
  try {
    s.draw();
  } catch (...) {
    s.host.clear();
    s.host_elements.clear();
    throw;
  }
}

void Context::draw_elements(formats::PrimitiveMode mode, const VertexArrays& arrays, std::span<const uint32_t> indices) {
  Impl& s = *impl_;
  s.require_program("draw_elements");
  if (arrays.params.size() != arrays.components.size())
    throw ApiError("draw_elements: " + std::to_string(arrays.params.size()) + " arrays but " +
                   std::to_string(arrays.components.size()) + " component counts");
  for (size_t p = 0; p < arrays.params.size(); ++p) {
    uint32_t c = arrays.components[p];
    if (c < 1 || c > 4) throw ApiError("draw_elements: array " + std::to_string(p) + " has " + std::to_string(c) + " components per vertex");
  }
  uint32_t max_index = 0;
  for (uint32_t i : indices) max_index = std::max(max_index, i);
  // Every index is within every array when the largest is; else the first
  // that is not, in index order, is the one reported.
  bool within = true;
  for (size_t p = 0; p < arrays.params.size(); ++p)
    within = within && (indices.empty() || (size_t(max_index) + 1) * arrays.components[p] <= arrays.params[p].size());
  for (size_t k = 0; !within && k < indices.size(); ++k)
    for (size_t p = 0; p < arrays.params.size(); ++p)
      if ((size_t(indices[k]) + 1) * arrays.components[p] > arrays.params[p].size())
        throw ApiError("draw_elements: index " + std::to_string(indices[k]) + " is past the end of array " +
                       std::to_string(p));
  // Each distinct index is sent, and so shaded, once per draw, in the order
  // of its first reference; the primitive references the sent vertices
  // through its element list (primitive_assembly.h), so the triangles are
  // the ones the indices make.
  constexpr uint32_t kUnsent = ~0u;
  std::vector<uint32_t> sent_as(indices.empty() ? 0 : size_t(max_index) + 1, kUnsent);  // index -> vertex sent
  std::vector<uint32_t> sent;  // the indices, in the order sent
  std::vector<uint32_t> elements;
  elements.reserve(indices.size());
  for (uint32_t i : indices) {
    if (sent_as[i] == kUnsent) {
      sent_as[i] = uint32_t(sent.size());
      sent.push_back(i);
    }
    elements.push_back(sent_as[i]);
  }
  // Without a repeated index the elements are 0, 1, 2, ...: the primitive's
  // vertices in order, which an empty element list says.
  if (sent.size() == indices.size()) elements.clear();
  s.require_memory("draw_elements: the host stream of " + std::to_string(sent.size()) + " vertices",
                   uint64_t(sent.size()) * (1 + s.vertex_in_plan.words) * 4 + uint64_t(elements.size()) * 4,
                   s.held_bytes());
  if (s.tracing && s.tracing->result.request.vertex) {
    const uint32_t v = *s.tracing->result.request.vertex;
    s.tracing->vertex_sent = v < sent_as.size() && sent_as[v] != kUnsent ? sent_as[v] : Impl::kNotSent;
  }
  begin(mode);
  try {
    // The first vertex as immediate mode sends it (param, vertex), checked;
    // the others alike, in parallel (Impl::send_vertices).
    if (!sent.empty() && !arrays.params.empty()) {
      for (size_t p = 0; p < arrays.params.size(); ++p) {
        uint32_t c = arrays.components[p];
        auto v = arrays.params[p].subspan(size_t(sent[0]) * c, c);
        if (p + 1 == arrays.params.size())
          vertex(v);
        else
          param(v);
      }
      s.send_vertices(arrays, std::span(sent).subspan(1));
    }
  } catch (...) {
    s.in_primitive = false;
    s.host.clear();
    throw;
  }
  s.host_elements = std::move(elements);
  end();
}

void Context::draw_arrays(formats::PrimitiveMode mode, const VertexArrays& arrays, uint32_t first, uint32_t count) {
  std::vector<uint32_t> indices(count);
  for (uint32_t i = 0; i < count; ++i) indices[i] = first + i;
  draw_elements(mode, arrays, indices);
}

const std::string& Context::trace() const { return impl_->trace.text(); }

void Context::set_trace(const TraceRequest& request) {
  impl_->tracing = std::make_unique<Impl::ShaderTracing>();
  impl_->tracing->result.request = request;
}

ShaderTrace Context::take_trace() {
  if (!impl_->tracing) throw ApiError("take_trace: no trace was started; call set_trace first");
  ShaderTrace t = std::move(impl_->tracing->result);
  impl_->tracing.reset();
  return t;
}
const RenderStats& Context::stats() const { return impl_->stats; }
void Context::reset_stats() { impl_->stats = RenderStats{}; }

}  // namespace smash
