// The Context: state of one SMASH machine, and the pipeline a draw runs.
//
// Stages and the streams between them (smash/context.h):
//   host stream    PacketStream of Vertex packets (and program downloads)
//   vertex stage   unpack -> level-0 engine (unit/engine.h) -> pack: PacketStream out
//   assembly       unpack positions and varyings, triangles by mode
//   rasterizer     FragmentBatch (SoA quads) out
//   fragment stage FragmentBatch -> level-1 engine inputs -> outputs
//   compositor     depth test and framebuffer write, in primitive order
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <thread>
#include <utility>

#include "formats/smb.h"
#include "pipeline/thread_pool.h"
#include "smash/context.h"
#include "smash/host_program.h"
#include "smash/shader_unit.h"
#include "formats/semantics/math.h"
#include "unit/engine.h"

namespace smash {

namespace math = formats::math;

using formats::LayoutPlan;
using formats::PacketHeader;
using formats::PacketLayout;
using formats::PacketType;
using formats::Vec4;

namespace {

constexpr uint32_t kVertexChunk = 256;    // vertices per vertex-unit work item
constexpr uint32_t kFragmentLanes = 256;  // lanes per fragment batch
constexpr uint32_t kWindowBatches = 64;   // fragment batches shaded in parallel, then composited

uint32_t pack_word(const uint8_t* b) {
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}

// A unit's program store: absorbs ProgramChunk packets of depth 0 and
// forwards the others with the counter decremented (section 4).
class ProgramReceiver {
 public:
  // Returns true when the packet was absorbed.
  bool accept(const PacketHeader& h, std::span<const uint32_t> payload, PacketStream& forward) {
    if (h.type != PacketType::ProgramChunk) {
      forward.push(h, payload);
      return false;
    }
    if (h.depth > 0) {
      PacketHeader down = h;
      --down.depth;
      forward.push(down, payload);
      return false;
    }
    uint32_t offset = payload[0], total = payload[1];
    if (offset == 0) bytes_.assign(total, 0);
    for (size_t w = 2; w < payload.size(); ++w)
      for (int k = 0; k < 4; ++k) {
        size_t at = size_t(offset) + (w - 2) * 4 + k;
        if (at < bytes_.size()) bytes_[at] = uint8_t(payload[w] >> (8 * k));
      }
    complete_ = size_t(offset) + (payload.size() - 2) * 4 >= total;
    return true;
  }
  bool complete() const { return complete_; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  bool complete_ = false;
};

// Quantizes values through one parameter's storage, as packing them into a
// packet and unpacking them again would: each of its components through
// the storage, the missing ones (0, 0, 0, 1).
class StorageRoundTrip {
 public:
  explicit StorageRoundTrip(const formats::ParamDecl& p)
      : storage_(p.storage), normalized_(p.normalized), components_(p.components) {}
  Vec4 operator()(const Vec4& v) const {
    Vec4 back{0, 0, 0, 1};
    for (uint32_t c = 0; c < components_ && c < 4; ++c) back[c] = formats::storage_round_trip(v[c], storage_, normalized_);
    return back;
  }

 private:
  formats::Storage storage_;
  bool normalized_;
  uint32_t components_;
};

// Whether fragment level `l1` writes the pixel position it was given, so
// every fragment lands on the pixel the rasterizer produced it for: the x
// and y of the last output are written only by a MOV of the same components
// of the last input (no modifiers), at least once outside any IF or LOOP,
// and both are stored alike in a way that round-trips pixel indices exactly
// (f32, or unnormalized integers). Then rows of the framebuffer can be
// rasterized, shaded and composited independently of each other.
bool position_passes_through(const formats::Level& l1) {
  const size_t nin = l1.inputs.params.size(), nout = l1.outputs.params.size();
  if (nin < 2 || nout < 2) return false;
  const formats::ParamDecl& in = l1.inputs.params[nin - 1];
  const formats::ParamDecl& out = l1.outputs.params[nout - 1];
  const bool exact = in.storage == formats::Storage::F32 || !in.normalized;
  if (!exact || in.storage != out.storage || in.normalized != out.normalized || in.components < 2 ||
      out.components < 2)
    return false;
  int depth = 0;
  uint8_t written = 0;  // of x, y: written unconditionally
  for (const formats::Instruction& ins : l1.program.code) {
    const formats::OpInfo& info = ins.info();
    if (info.flags & (formats::kIfOpen | formats::kLoopOpen)) ++depth;
    if (info.flags & (formats::kIfClose | formats::kLoopClose)) --depth;
    if (!info.has_dst() || ins.dst.file != formats::RegFile::Output || ins.dst.index != nout - 1) continue;
    const uint8_t xy = ins.dst.mask & 3;
    if (!xy) continue;
    const formats::SrcOperand& a = ins.src[0];
    if (ins.op != formats::Opcode::Mov || a.file != formats::RegFile::Input || a.index != nin - 1 || a.negate ||
        a.abs)
      return false;
    for (int c = 0; c < 2; ++c)
      if ((xy >> c & 1) && formats::swizzle_component(a.swizzle, c) != c) return false;
    if (depth == 0) written |= xy;
  }
  return written == 3;
}

bool all_f32(const PacketLayout& l, size_t first, size_t last) {
  for (size_t i = first; i < last; ++i)
    if (l.params[i].storage != formats::Storage::F32) return false;
  return true;
}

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
  std::string trace;
  uint64_t traced = 0;

  void trace_packet(const PacketHeader& h, std::span<const uint32_t> payload, const PacketLayout* layout) {
    if (traced++ < options.trace_limit) trace += format_packet(h, payload, layout) + "\n";
    else if (traced == uint64_t(options.trace_limit) + 1) trace += "... (trace_limit reached)\n";
  }

  // The engine of each level, bound from the downloaded program, and one
  // worker of it per thread.
  std::unique_ptr<LevelEngine> vertex_engine, fragment_engine;
  std::vector<std::unique_ptr<LevelWorker>> vertex_workers, fragment_workers;
  // Kept from draw to draw so their memory is reused: per-thread vertex
  // batches, and every vertex's outputs.
  std::vector<Batch> vertex_batches;
  std::vector<float> vertex_outputs;
  std::unique_ptr<detail::ThreadPool> pool;
  uint32_t pool_threads = 0;
  bool fragment_position_passes = false;  // position_passes_through(level 1)
  uint32_t fragment_in_words = 0, fragment_out_words = 0;  // payload words of level 1's packets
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
  uint64_t vertices_in_primitive = 0;
  LayoutPlan vertex_in_plan;          // of level 0's inputs, made at bind
  std::vector<uint32_t> vertex_words;  // send_vertex's packet payload

  uint32_t thread_count() const {
    uint32_t t = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    return std::min(t, 64u);
  }

  void require_program(const char* what) const {
    if (!bound) throw ApiError(std::string(what) + ": no program is bound; call bind_program (smBindProgram) first");
  }

  const formats::Level& level(uint32_t l) const { return module.levels[l]; }

  // Downloads the module to the units through the stream, as packets.
  void download(const formats::Module& m) {
    std::vector<uint8_t> bytes = formats::write_smb(m);
    bytes.resize((bytes.size() + 3) & ~size_t(3), 0);
    PacketStream stream;
    constexpr size_t kDataWords = formats::kMaxPacketWords - 2;
    for (uint32_t lvl = 0; lvl < m.levels.size(); ++lvl) {
      for (size_t off = 0; off < bytes.size(); off += kDataWords * 4) {
        std::vector<uint32_t> payload = {uint32_t(off), uint32_t(bytes.size())};
        for (size_t w = off; w < std::min(bytes.size(), off + kDataWords * 4); w += 4) payload.push_back(pack_word(&bytes[w]));
        stream.push({PacketType::ProgramChunk, uint8_t(payload.size()), true, uint8_t(lvl)}, payload);
      }
    }
    // The vertex unit absorbs depth 0; the rasterizer forwards everything;
    // the fragment unit absorbs what reaches it with depth 0.
    ProgramReceiver vertex_store, fragment_store;
    PacketStream after_vertex, after_fragment;
    stream.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) { vertex_store.accept(h, p, after_vertex); });
    after_vertex.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) { fragment_store.accept(h, p, after_fragment); });
    formats::ReadOptions ro;
    ro.source_name = name;
    drop_units();
    vertex_module = formats::read_smb(vertex_store.bytes(), ro);
    fragment_module.reset();
    if (m.levels.size() > 1) {
      fragment_module = formats::read_smb(fragment_store.bytes(), ro);
      fragment_position_passes = position_passes_through(m.levels[1]);
      fragment_in_words = formats::plan_layout(m.levels[1].inputs).words;
      fragment_out_words = formats::plan_layout(m.levels[1].outputs).words;
    }
  }

  void drop_units() {
    vertex_workers.clear();
    fragment_workers.clear();
    vertex_engine.reset();
    fragment_engine.reset();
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
    vertex_batches.assign(n, Batch{});
    for (uint32_t t = 0; t < n; ++t) vertex_workers.push_back(v->make_worker());
    if (f)
      for (uint32_t t = 0; t < n; ++t) fragment_workers.push_back(f->make_worker());
    vertex_engine = std::move(v);
    fragment_engine = std::move(f);
    units_precision = options.precision;
    units_budget = options.instruction_budget;
    units_engine = options.engine;
    units_native_object = options.native_object;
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
    vertex_words.resize(vertex_in_plan.words);
    formats::pack_packet(in, vertex_in_plan, current, vertex_words);
    host.push({PacketType::Vertex, uint8_t(vertex_words.size()), false, 0}, vertex_words);
    current.clear();
    current_semantics.clear();
    ++vertices_in_primitive;
  }

  // Runs the vertex stage over the Vertex packets of `host`: returns every
  // vertex's outputs (register-major, 4 floats each) after they went through
  // the output layout's packing, and the primitive modes in order.
  struct Primitive {
    formats::PrimitiveMode mode;
    uint32_t first, count;
  };
  void vertex_stage(std::vector<float>& out_regs, std::vector<Primitive>& prims) {
    const formats::Level& l0 = level(0);
    LayoutPlan in_plan = formats::plan_layout(l0.inputs), out_plan = formats::plan_layout(l0.outputs);
    uint32_t nin = uint32_t(l0.inputs.params.size()), nout = uint32_t(l0.outputs.params.size());
    std::vector<const uint32_t*> packets;
    host.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) {
      if (h.type == PacketType::Vertex) {
        packets.push_back(p.data());
      } else if (h.type == PacketType::BeginPrimitive) {
        prims.push_back({formats::PrimitiveMode(p[0]), uint32_t(packets.size()), 0});
      } else if (h.type == PacketType::EndPrimitive && !prims.empty()) {
        prims.back().count = uint32_t(packets.size()) - prims.back().first;
      }
    });
    if (options.trace == ContextOptions::TraceStream::HostToVertex) {
      trace += "host -> vertex\n";
      host.for_each([&](const PacketHeader& h, std::span<const uint32_t> p) { trace_packet(h, p, &l0.inputs); });
    }
    uint32_t n = uint32_t(packets.size());
    out_regs.resize(size_t(n) * nout * 4);  // every element is written below
    bool trace_out = options.trace == ContextOptions::TraceStream::VertexToRaster;
    std::vector<uint32_t> out_words(trace_out ? size_t(n) * out_plan.words : 0);
    uint32_t chunks = (n + kVertexChunk - 1) / kVertexChunk;
    std::vector<Stats> unit_stats(pool->size());
    // All-f32 layouts (the common case) move words as they are: packing an
    // f32 is its bit pattern, and unpacking gives the missing components
    // (0, 0, 0, 1), which is all the round trip through a packet changes.
    const bool in_f32 = all_f32(l0.inputs, 0, nin), out_f32 = all_f32(l0.outputs, 0, nout) && !trace_out;
    pool->parallel_for(chunks, [&](uint32_t chunk, uint32_t worker) {
      uint32_t first = chunk * kVertexChunk, count = std::min(kVertexChunk, n - first);
      // Every input of every lane is written below, and run() writes every
      // output of a vertex level's lanes (all live, none killed).
      Batch& b = vertex_batches[worker];
      b.reshape(count, nin, nout);
      std::vector<Vec4> values(nin);
      for (uint32_t v = 0; v < count; ++v) {
        if (in_f32) {
          const uint32_t* words = packets[first + v];
          for (uint32_t r = 0; r < nin; ++r) {
            const uint32_t comps = l0.inputs.params[r].components, at = in_plan.params[r].byte_offset / 4;
            for (uint32_t c = 0; c < 4; ++c)
              b.in(r, c, v) = c < comps ? std::bit_cast<float>(words[at + c]) : (c == 3 ? 1.0f : 0.0f);
          }
          continue;
        }
        formats::unpack_packet(l0.inputs, in_plan, std::span(packets[first + v], in_plan.words), values);
        for (uint32_t r = 0; r < nin; ++r)
          for (uint32_t c = 0; c < 4; ++c) b.in(r, c, v) = values[r][c];
      }
      vertex_workers[worker]->run(b, constants, &textures, options.stats ? &unit_stats[worker] : nullptr);
      std::vector<Vec4> outs(nout);
      std::vector<uint32_t> words(out_plan.words);
      for (uint32_t v = 0; v < count; ++v) {
        float* dst = &out_regs[(size_t(first) + v) * nout * 4];
        if (out_f32) {
          for (uint32_t r = 0; r < nout; ++r) {
            const uint32_t comps = l0.outputs.params[r].components;
            for (uint32_t c = 0; c < 4; ++c) dst[4 * r + c] = c < comps ? b.out(r, c, v) : (c == 3 ? 1.0f : 0.0f);
          }
          continue;
        }
        for (uint32_t r = 0; r < nout; ++r)
          for (uint32_t c = 0; c < 4; ++c) outs[r][c] = b.out(r, c, v);
        // Through the packet the rasterizer receives (storage quantization).
        formats::pack_packet(l0.outputs, out_plan, outs, words);
        formats::unpack_packet(l0.outputs, out_plan, words, outs);
        if (trace_out) std::copy(words.begin(), words.end(), out_words.begin() + (size_t(first) + v) * out_plan.words);
        for (uint32_t r = 0; r < nout; ++r) std::memcpy(dst + 4 * r, outs[r].data(), 16);
      }
    });
    if (trace_out) {
      trace += "vertex -> rasterizer\n";
      for (uint32_t v = 0; v < n; ++v)
        trace_packet({PacketType::Vertex, uint8_t(out_plan.words), false, 0},
                     std::span<const uint32_t>(&out_words[size_t(v) * out_plan.words], out_plan.words), &l0.outputs);
    }
    if (options.stats) {
      stats.vertices += n;
      for (const Stats& s : unit_stats) {
        stats.instructions[0] += s.lane_instructions;
        stats.texture_lookups += s.texture_lookups;
      }
      stats.vertex_to_raster.packets += n;
      stats.vertex_to_raster.words += uint64_t(n) * (1 + out_plan.words);
    }
  }

  // ----------------------------------------------------------- fragments

  struct Shaded {
    FragmentBatch frags;
    Batch batch;
    Stats unit_stats;
  };

  // Whether the fragment program needs whole 2x2 quads: an instruction that
  // reads its quad (kQuadRead), unless it is a lookup whose sampler has no
  // level of detail to choose. If not, helper lanes are not modeled: only
  // covered pixels are shaded.
  bool fragment_needs_quads() const {
    for (const formats::Instruction& ins : level(1).program.code) {
      const formats::OpInfo& info = ins.info();
      if (!info.has(formats::kQuadRead)) continue;
      if (!info.has(formats::kTexture)) return true;
      const Sampler* smp = textures.sampler(ins.src[ins.src_count() - 1].index);
      if (!smp || smp->mip != MipFilter::None || smp->min != smp->mag) return true;
    }
    return false;
  }

  void shade(Shaded& s, uint32_t worker) {
    const formats::Level& l1 = level(1);
    const FragmentBatch& f = s.frags;
    uint32_t nin = uint32_t(l1.inputs.params.size()), nout = uint32_t(l1.outputs.params.size());
    uint32_t nv = f.varyings;
    Batch& b = s.batch;
    if (nin == nv + 2)
      b.reshape(f.count, nin, nout);  // every input is written below
    else
      b.resize(f.count, nin, nout);
    b.live.assign(f.live.begin(), f.live.begin() + f.count);
    bool exact = all_f32(l1.inputs, 0, nv);
    for (uint32_t v = 0; v < nv; ++v)
      for (uint32_t c = 0; c < 4; ++c)
        std::memcpy(&b.in(v, c, 0), &f.values[(size_t(v) * 4 + c) * f.capacity], f.count * sizeof(float));
    if (!exact) {
      for (uint32_t v = 0; v < nv; ++v) {
        const formats::ParamDecl& p = l1.inputs.params[v];
        if (p.storage == formats::Storage::F32) continue;
        StorageRoundTrip through(p);
        for (uint32_t lane = 0; lane < f.count; ++lane) {
          Vec4 q = through({b.in(v, 0, lane), b.in(v, 1, lane), b.in(v, 2, lane), b.in(v, 3, lane)});
          for (uint32_t c = 0; c < 4; ++c) b.in(v, c, lane) = q[c];
        }
      }
    }
    // Depth and x,y: the rasterizer appends them after the varyings.
    const formats::ParamDecl& pz = l1.inputs.params[nv];
    const formats::ParamDecl& pxy = l1.inputs.params[nv + 1];
    bool xy_normalized = pxy.storage != formats::Storage::F32 && pxy.normalized;
    // The common layouts need no round trip: an f32 depth, and pixel
    // indices (below kMaxFramebufferSize) as f32 or unnormalized u16.
    const bool z_exact = pz.storage == formats::Storage::F32;
    const bool xy_exact = pxy.components >= 2 && (pxy.storage == formats::Storage::F32 ||
                                                  (pxy.storage == formats::Storage::U16 && !pxy.normalized));
    static_assert(kMaxFramebufferSize <= 65536);
    if (z_exact && xy_exact) {
      auto row = [&](uint32_t reg, uint32_t c) { return b.inputs.data() + (size_t(reg) * 4 + c) * b.count; };
      float *z = row(nv, 0), *x = row(nv + 1, 0), *y = row(nv + 1, 1);
      for (uint32_t lane = 0; lane < f.count; ++lane) {
        z[lane] = f.depth[lane];
        x[lane] = float(f.x[lane]);
        y[lane] = float(f.y[lane]);
      }
      for (uint32_t c : {1u, 2u, 3u}) std::fill_n(row(nv, c), f.count, c == 3 ? 1.0f : 0.0f);
      for (uint32_t c : {2u, 3u}) std::fill_n(row(nv + 1, c), f.count, c == 3 ? 1.0f : 0.0f);
    } else {
      StorageRoundTrip z_through(pz), xy_through(pxy);
      for (uint32_t lane = 0; lane < f.count; ++lane) {
        Vec4 z = z_through({f.depth[lane], 0, 0, 1});
        Vec4 xy = xy_normalized ? Vec4{(f.x[lane] + 0.5f) / float(fb.width()), (f.y[lane] + 0.5f) / float(fb.height()), 0, 1}
                                : Vec4{float(f.x[lane]), float(f.y[lane]), 0, 1};
        xy = xy_through(xy);
        for (uint32_t c = 0; c < 4; ++c) {
          b.in(nv, c, lane) = z[c];
          b.in(nv + 1, c, lane) = xy[c];
        }
      }
    }
    s.unit_stats = Stats{};
    fragment_workers[worker]->run(b, constants, &textures, options.stats ? &s.unit_stats : nullptr);
  }

  // Writes the surviving fragments of one shaded batch, in lane order, and
  // counts them into `st`. In a row band every surviving fragment lies in the
  // band (position_passes_through), so bands never write one pixel.
  void composite(const Shaded& s, RenderStats& st) {
    const formats::Level& l1 = level(1);
    const Batch& b = s.batch;
    uint32_t nout = uint32_t(l1.outputs.params.size());
    const formats::ParamDecl& pc = l1.outputs.params[0];
    const formats::ParamDecl& pz = l1.outputs.params[nout - 2];
    const formats::ParamDecl& pxy = l1.outputs.params[nout - 1];
    bool xy_normalized = pxy.storage != formats::Storage::F32 && pxy.normalized;
    uint32_t w = fb.width(), h = fb.height();
    StorageRoundTrip color_through(pc), z_through(pz), xy_through(pxy);
    const bool color_f32 = pc.storage == formats::Storage::F32, z_f32 = pz.storage == formats::Storage::F32;
    uint64_t written = 0, killed = 0, helpers = 0;
    for (uint32_t lane = 0; lane < b.count; ++lane) {
      if (!b.live[lane]) {
        ++helpers;
        continue;
      }
      if (b.killed[lane]) {
        ++killed;
        continue;
      }
      Vec4 xy = xy_through({b.out(nout - 1, 0, lane), b.out(nout - 1, 1, lane), 0, 1});
      float fx = xy_normalized ? math::floor_exact(xy[0] * float(w)) : math::floor_exact(xy[0] + 0.5f);
      float fy = xy_normalized ? math::floor_exact(xy[1] * float(h)) : math::floor_exact(xy[1] + 0.5f);
      if (!(fx >= 0 && fy >= 0 && fx < float(w) && fy < float(h))) continue;  // also drops NaN
      uint32_t px = uint32_t(fx), py = uint32_t(fy);
      float z = z_f32 ? b.out(nout - 2, 0, lane) : z_through({b.out(nout - 2, 0, lane), 0, 0, 1})[0];
      if (depth_test != DepthTest::Off) {
        float* d = fb.depth_at(px, py);
        bool pass = depth_test == DepthTest::Always || (depth_test == DepthTest::Less ? z < *d : z <= *d);
        if (!pass) continue;
        *d = z;
      }
      Vec4 color{0, 0, 0, 1};
      for (uint32_t c = 0; c < pc.components; ++c) color[c] = b.out(0, c, lane);
      if (!color_f32) color = color_through(color);
      if (pc.components < 4) color[3] = 1.0f;
      std::memcpy(fb.color_at(px, py), color.data(), 16);
      ++written;
    }
    if (options.stats) {
      st.fragments_shaded += b.count - helpers;
      st.helper_lanes += helpers;
      st.fragments_killed += killed;
      st.fragments_written += written;
      st.instructions[1] += s.unit_stats.lane_instructions;
      st.texture_lookups += s.unit_stats.texture_lookups;
      st.raster_to_fragment.packets += b.count - helpers;
      st.raster_to_fragment.words += (b.count - helpers) * uint64_t(1 + fragment_in_words);
      st.fragment_to_compositor.packets += b.count - helpers - killed;
      st.fragment_to_compositor.words += (b.count - helpers - killed) * uint64_t(1 + fragment_out_words);
    }
  }

  // Adds the fragment-stage counters of one band to the context's.
  void add_fragment_stats(const RenderStats& b) {
    stats.fragments_shaded += b.fragments_shaded;
    stats.helper_lanes += b.helper_lanes;
    stats.fragments_killed += b.fragments_killed;
    stats.fragments_written += b.fragments_written;
    stats.instructions[1] += b.instructions[1];
    stats.texture_lookups += b.texture_lookups;
    for (auto [to, from] : {std::pair{&stats.raster_to_fragment, &b.raster_to_fragment},
                            std::pair{&stats.fragment_to_compositor, &b.fragment_to_compositor}}) {
      to->packets += from->packets;
      to->words += from->words;
    }
  }

  // Shades the buffered fragment batches in parallel, then composites them
  // in the order the rasterizer produced them.
  void drain(std::vector<Shaded>& window, uint32_t& used) {
    pool->parallel_for(used, [&](uint32_t i, uint32_t worker) { shade(window[i], worker); });
    for (uint32_t i = 0; i < used; ++i) composite(window[i], stats);
    used = 0;
  }

  // The whole pipeline over the host stream.
  void draw() {
    require_program("draw");
    if (module.levels.size() < 2) throw ApiError("draw: the program '" + name + "' has no fragment level");
    if (fb.width() == 0) throw ApiError("draw: no framebuffer; call set_framebuffer (smFramebuffer) first");
    if (depth_test != DepthTest::Off) fb.ensure_depth();
    if (!vertex_engine || units_precision != options.precision || pool_threads != thread_count() ||
        units_budget != options.instruction_budget || units_engine != options.engine ||
        units_native_object != options.native_object)
      make_units();  // first draw since the bind, or options changed
    if (hidden_precision != options.precision) recompute_hidden();  // the host program computes in the mode
    if (options.stats) {
      stats.host_to_vertex.packets += host.packets();
      stats.host_to_vertex.words += host.words();
    }
    std::vector<float>& regs = vertex_outputs;
    std::vector<Primitive> prims;
    vertex_stage(regs, prims);
    host.clear();

    uint32_t nout = uint32_t(level(0).outputs.params.size());
    RasterConfig rc;
    rc.width = fb.width();
    rc.height = fb.height();
    rc.cull = cull;
    // A program that needs no quads has no use for helper lanes; without
    // them the lanes shaded (and the statistics) do not depend on batching.
    rc.whole_quads = fragment_needs_quads();
    auto feed = [&](Rasterizer& raster) {
      for (const Primitive& p : prims) {
        for (const auto& t : assemble_triangles(p.mode, p.count)) {
          auto vert = [&](uint32_t i) { return std::span<const float>(&regs[(size_t(p.first) + i) * nout * 4], nout * 4); };
          raster.triangle(vert(t[0]), vert(t[1]), vert(t[2]));
        }
      }
      raster.flush();
    };
    std::vector<RasterStats> raster_stats;
    if (pool->size() > 1 && fragment_position_passes) {
      // Every thread rasterizes, shades and composites its own band of
      // rows (interleaved stripes, so the work evens out), so no stage is
      // left to one thread. Per-pixel results do not depend on the band
      // and each pixel belongs to one band, so the image is the one a
      // single thread makes.
      const uint32_t bands = pool->size();
      raster_stats.resize(bands);
      std::vector<RenderStats> band_stats(bands);
      pool->parallel_for(bands, [&](uint32_t band, uint32_t worker) {
        RasterConfig brc = rc;
        brc.band_count = bands;
        brc.band_index = band;
        Shaded s;
        Rasterizer raster(brc, nout - 1, kFragmentLanes, [&](FragmentBatch& f) {
          std::swap(s.frags, f);
          shade(s, worker);
          composite(s, band_stats[band]);
        });
        feed(raster);
        raster_stats[band] = raster.stats();
      });
      for (const RenderStats& b : band_stats) add_fragment_stats(b);
    } else {
      // One rasterizer; its batches are shaded in parallel a window at a
      // time and composited in the order they were produced.
      std::vector<Shaded> window(kWindowBatches);
      uint32_t used = 0;
      Rasterizer raster(rc, nout - 1, kFragmentLanes, [&](FragmentBatch& f) {
        std::swap(window[used++].frags, f);
        if (used == kWindowBatches) drain(window, used);
      });
      feed(raster);
      drain(window, used);
      raster_stats.push_back(raster.stats());
    }
    if (options.stats) {
      // Every band sees every triangle: triangle counts are any band's.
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
    last_engine = {vertex_engine->kind(), fragment_engine->kind()};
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
  s.textures.bind(it->second, std::move(texture), sampler);
}

void Context::set_framebuffer(uint32_t width, uint32_t height) {
  if (width == 0 || height == 0 || width > 16384 || height > 16384)
    throw ApiError("set_framebuffer: " + std::to_string(width) + "x" + std::to_string(height) +
                   " is outside 1..16384 on an axis");
  impl_->fb = Framebuffer(width, height, impl_->depth_test != DepthTest::Off);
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
  for (uint32_t i : indices)
    for (size_t p = 0; p < arrays.params.size(); ++p)
      if ((size_t(i) + 1) * arrays.components[p] > arrays.params[p].size())
        throw ApiError("draw_elements: index " + std::to_string(i) + " is past the end of array " + std::to_string(p));
  begin(mode);
  try {
    for (uint32_t i : indices) {
      for (size_t p = 0; p < arrays.params.size(); ++p) {
        uint32_t c = arrays.components[p];
        auto v = arrays.params[p].subspan(size_t(i) * c, c);
        if (p + 1 == arrays.params.size())
          vertex(v);
        else
          param(v);
      }
    }
  } catch (...) {
    s.in_primitive = false;
    s.host.clear();
    throw;
  }
  end();
}

void Context::draw_arrays(formats::PrimitiveMode mode, const VertexArrays& arrays, uint32_t first, uint32_t count) {
  std::vector<uint32_t> indices(count);
  for (uint32_t i = 0; i < count; ++i) indices[i] = first + i;
  draw_elements(mode, arrays, indices);
}

const std::string& Context::trace() const { return impl_->trace; }
const RenderStats& Context::stats() const { return impl_->stats; }
void Context::reset_stats() { impl_->stats = RenderStats{}; }

}  // namespace smash
