// A SMASH machine with its state: the bound artifact, attributes, textures,
// render state, framebuffer, and the immediate-mode and vertex-array calls
// of the paper's low-level API (the sm* functions of smash/sm.h are thin
// wrappers over a current Context).
//
// A draw runs the pipeline, each stage a module joined to the next by a
// stream (docs/pipeline.md; libsmash/src/pipeline/):
//
//   host command stream (vertex packets, packed by the level-0 input layout)
//     -> vertex unit(s)         (level 0: packets in, packets out)
//     -> primitive assembly (draw_elements' element lists), clipping and
//        rasterizer (smash/raster.h)
//     -> fragment unit(s)       (level 1, 2x2 quads)
//     -> compositor             (depth test, framebuffer write)
//
// Program downloads travel down the same stream as ProgramChunk packets
// with a depth counter: a unit absorbs a program whose counter is zero and
// forwards the others with the counter decremented.
//
// Threads: vertex batches are shaded by a pool of units, one per thread.
// After the vertex stage the triangles are binned into 64x64 tiles of the
// framebuffer and the threads take tiles: each rasterizes, shades and
// composites its tile's triangles, in primitive order; a fragment program
// that may move fragments to other pixels instead keeps one rasterizer
// whose batches are shaded in parallel and composited in order. Either way
// the image (and RenderStats) are bit-identical for every thread count.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "formats/module.h"
#include "smash/budget.h"
#include "smash/engine_kind.h"
#include "smash/framebuffer.h"
#include "smash/precision.h"
#include "smash/raster.h"
#include "smash/shader_trace.h"
#include "smash/stream.h"
#include "smash/texture.h"

namespace smash {

enum class DepthTest : uint8_t { Off, Less, LessEqual, Always };

// Errors of the API: a draw with no program, an unknown attribute, a wrong
// value count, a type mismatch in debug mode. The context stays usable.
class ApiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the programs of one level did.
struct LevelStats {
  uint64_t invocations = 0;      // lanes run: vertices shaded at level 0; fragment lanes, helpers included, after
  uint64_t instructions = 0;     // lane-instructions (summed over the lanes active at each)
  uint64_t texture_lookups = 0;  // lanes active at a lookup, summed
  LevelStats& operator+=(const LevelStats& o) {
    invocations += o.invocations;
    instructions += o.instructions;
    texture_lookups += o.texture_lookups;
    return *this;
  }
};

// Counters of the draws since the context was made (or reset_stats), with
// ContextOptions::stats on (docs/pipeline.md, "Statistics").
struct RenderStats {
  // vertices: vertices shaded (level-0 invocations). indices_referenced: the
  // vertices the primitives referenced: every index of draw_elements (which
  // shades each distinct index once per draw), every vertex of begin/end
  // and draw_arrays. A draw's indices_referenced / vertices is its reuse.
  uint64_t vertices = 0, indices_referenced = 0, triangles = 0;
  // Per level of the programs drawn, as many as the most levels of any:
  // levels[l] is level l's.
  std::vector<LevelStats> levels;
  // levels[0].instructions and levels[1].instructions, from when the count
  // was fixed at two; kept for the callers that read them.
  uint64_t instructions[2] = {0, 0};
  uint64_t fragments_shaded = 0, fragments_killed = 0, fragments_written = 0, helper_lanes = 0;
  uint64_t texture_lookups = 0;  // every level's
  StreamStats host_to_vertex, vertex_to_raster, raster_to_fragment, fragment_to_compositor;
  RasterStats raster;

  // Adds `s` to level `level`'s counters (growing `levels` to reach it),
  // to the sums over levels and to the fields kept for two levels.
  void add_level(uint32_t level, const LevelStats& s);
};

struct ContextOptions {
  Precision precision = Precision::Accurate;
  EngineKind engine = EngineKind::Auto;  // Context::set_engine
  // A native object the host vouches for (smash/native.h, docs/native.md):
  // when set, the native engine takes its code from this file instead of the
  // per-user cache. It must hold the bound program's code.
  std::string native_object;
  uint32_t threads = 1;     // 0 = the cores available
  bool debug = false;       // check every vertex against the program's input layout
  bool stats = false;       // gather RenderStats
  // Record the stream between two stages of the next draws in readable form
  // (Context::trace): the host -> vertex stream or the vertex -> rasterizer
  // stream. At most trace_limit packets are kept.
  enum class TraceStream : uint8_t { None, HostToVertex, VertexToRaster } trace = TraceStream::None;
  uint32_t trace_limit = 10000;
  uint64_t instruction_budget = uint64_t(1) << 20;
  // Budgets (smash/budget.h, docs/limits.md): the bytes the context may hold
  // (framebuffer, depth, bound textures with their MIP chains, a draw's
  // vertices), checked before each allocation; and the lane-instructions one
  // draw may run, both levels together (a deterministic count: whether a
  // draw exceeds it is the same for every thread count and engine). Over
  // either, the call throws BudgetExceeded naming it.
  uint64_t memory_budget = kDefaultMemoryBudget;
  uint64_t draw_instruction_budget = kDefaultDrawInstructionBudget;
  // Progress of each draw (docs/limits.md, "Progress and cancelling"):
  // called on the thread that called the draw, with the work items done and
  // in all (tiles, or triangles with one rasterizer): first with done = 0
  // before any fragment is shaded, then between fragment batches (and while
  // the thread waits for the others) at most about 20 times a second, and
  // last with done == total when the draw's work is done (that return value
  // is ignored).
  // Returning false (or throwing) cancels the draw: the workers stop at their
  // next batch and the draw throws DrawCancelled (or the exception); the
  // framebuffer then holds a partial image (each pixel as before the draw,
  // or as some of the draw's fragments left it). It must not call into this
  // context.
  std::function<bool(uint64_t done, uint64_t total)> progress;
};

class Context {
 public:
  explicit Context(ContextOptions options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  ContextOptions& options();

  // The engine the next draws run their programs with (docs/engine.md).
  // Any listed kind is accepted here, Native too: whether native code exists
  // is a property of each program, so a draw that needs an engine the
  // program lacks throws EngineUnavailable, before it writes any pixel.
  // Throws ApiError for a value outside EngineKind.
  void set_engine(EngineKind engine);
  EngineKind engine() const;
  // The engine that ran level `level` (0 vertex, 1 fragment) in the last
  // draw that completed since the program was bound; nullopt before one.
  // Never Auto: Auto resolves to the engine it picked. Throws ApiError for
  // another level.
  std::optional<EngineKind> last_engine(uint32_t level) const;

  // Binds an artifact (validated by formats::read_smb) under `name`: its
  // programs are downloaded to the units, its constants reset to the
  // defaults and its host program run.
  void bind_program(const formats::Module& module, std::string name);
  bool has_program() const;
  const formats::Module& module() const;

  // Attributes by manifest name; `values` holds the tuple's components, or
  // 16 (4x4) / 12 (3x4 affine) matrix values row-major. Dependent (hidden)
  // attributes are recomputed. Throws ApiError on an unknown name, a hidden
  // attribute or a wrong count.
  void set_attribute(const std::string& name, std::span<const float> values);
  std::vector<float> attribute(const std::string& name) const;
  // Binds a texture by the module's texture name. Throws ApiError if the
  // name is unknown or the texture's target differs.
  void bind_texture(const std::string& name, Texture texture, Sampler sampler = {});

  void set_framebuffer(uint32_t width, uint32_t height);
  void clear(const std::array<float, 4>& color = {0, 0, 0, 1}, float depth = 1.0f);
  void set_depth_test(DepthTest test);
  void set_cull(CullMode cull);
  const Framebuffer& framebuffer() const;

  // Immediate mode: params accumulate into the current vertex packet in
  // declaration order; vertex() adds the last one (the position) and sends
  // the packet. `semantic` is checked in debug mode only.
  void begin(formats::PrimitiveMode mode);
  void param(std::span<const float> values, formats::Semantic semantic = formats::Semantic::Param);
  void vertex(std::span<const float> position);
  void end();

  // Vertex arrays: `params[i]` holds the values of input parameter i for
  // every vertex, `components[i]` per vertex (the position is the last
  // parameter). draw_elements reads vertices through `indices`; it sends
  // each distinct index down the host stream once per draw, in the order of
  // its first reference, so each is shaded once (RenderStats::vertices),
  // and assembles the primitive over the indices as given. In debug mode
  // an error's "vertex N" counts the vertices sent.
  struct VertexArrays {
    std::vector<std::span<const float>> params;
    std::vector<uint32_t> components;
  };
  void draw_arrays(formats::PrimitiveMode mode, const VertexArrays& arrays, uint32_t first, uint32_t count);
  void draw_elements(formats::PrimitiveMode mode, const VertexArrays& arrays, std::span<const uint32_t> indices);

  // The packet trace recorded so far (ContextOptions::trace), one packet a line.
  const std::string& trace() const;

  // Shader traces (smash/shader_trace.h, docs/debugging.md): from now on the
  // draws record every fragment rasterized at request.pixel, and the vertex
  // request.vertex of the first draw that references it, until take_trace()
  // returns what they recorded and stops. The images are the same bits as
  // untraced draws'. A new request drops what an earlier one recorded.
  void set_trace(const TraceRequest& request);
  ShaderTrace take_trace();

  const RenderStats& stats() const;
  void reset_stats();

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace smash
