// The interpreter's worker in precision mode P: its own register file and
// execution masks (ChunkState), the decoded program bound to them, and the
// loop that runs a batch as chunks of W lanes, one handler call per
// instruction.
#pragma once

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include "unit/chunk_state.h"
#include "unit/decoded_program.h"
#include "unit/engine.h"
#include "unit/handler_table.h"
#include "unit/lane_trace.h"

namespace smash::interpreter {

template <class P> class Executor final : public LevelWorker {
  using T = typename P::T;
  using Ins = BoundInstruction<P>;

 public:
  Executor(std::shared_ptr<const LevelShape> shape, std::shared_ptr<const DecodedProgram> program)
      : LevelWorker(std::move(shape)), program_(std::move(program)) {
    const DecodedProgram& p = *program_;
    m_.regs.assign(size_t(p.layout.rows()) * W, T(0));
    m_.lane_rows = p.layout.constant_row();
    m_.stack.resize(p.frame_depth);
    code_.reserve(p.code.size());
    for (const DecodedInstruction& d : p.code) code_.push_back(bind(d));
  }

 protected:
  void execute(Batch& b, std::span<const formats::Vec4> constants, TextureUnits* textures, Stats* stats) override {
    broadcast_constants(constants);
    m_.textures = textures;
    m_.stats = stats;
    b.killed.assign(b.count, 0);
    for (uint32_t base = 0; base < b.count; base += W) {
      const uint32_t n = std::min(W, b.count - base);
      load_chunk(b, base, n);
      if (observer_)
        run_program<false, true>();
      else if (stats)
        run_program<true>();
      else
        run_program<false>();
      store_chunk(b, base, n);
    }
    m_.textures = nullptr;
    m_.stats = nullptr;
  }

 private:
  Ins bind(const DecodedInstruction& d) {
    Ins I;
    I.control = d.control;
    I.mask = d.mask;
    I.single = d.single;
    I.plain = d.plain;
    I.unmasked = d.unmasked;
    I.compact = d.compact;
    I.reads_quad = d.reads_quad;
    I.live_lanes_only = d.live_lanes_only;
    I.tex_unit = d.tex_unit;
    I.jump = d.jump;
    I.frame = d.frame;
    I.loop_frame = d.loop_frame;
    I.if_exit = d.if_exit;
    I.loop_end = d.loop_end;
    if (d.dst_row != kNoRow)
      for (uint32_t c = 0; c < 4; ++c) I.dst[c] = m_.row(d.dst_row + c);
    I.nsrc = d.source_count;
    constexpr typename ChunkState<P>::Bits kSign = typename ChunkState<P>::Bits(1) << (8 * sizeof(T) - 1);
    for (uint32_t k = 0; k < d.source_count; ++k) {
      const DecodedSource& ds = d.src[k];
      BoundSource<P>& s = I.s[k];
      for (uint32_t c = 0; c < 4; ++c) {
        s.p[c] = m_.row(ds.row[c]);
        s.scratch[c] = m_.row(program_->layout.scratch_row() + 4 * k + c);
      }
      s.neg = ds.negate;
      s.abs = ds.abs;
      if (s.abs) s.keep = ~kSign;
      if (s.neg) s.flip = kSign;
      s.need = ds.reads;
    }
    I.handler = kHandlerChoices<P>[uint8_t(d.op)](I);
    return I;
  }

  void broadcast_constants(std::span<const formats::Vec4> constants) {
    const DecodedProgram& p = *program_;
    for (uint32_t k = 0; k < p.layout.constants; ++k)
      for (uint32_t c = 0; c < 4; ++c) {
        const T v = P::load(static_cast<T>(constants[p.broadcast_constants[k]][c]));
        std::fill_n(m_.row(p.layout.constant_row() + 4 * k + c), W, v);
      }
  }

  // Loads the inputs of lanes [base, base + n) and clears the outputs and
  // temporaries that could be read or reported before the program writes
  // them (deterministic results).
  void load_chunk(const Batch& b, uint32_t base, uint32_t n) {
    const DecodedProgram& p = *program_;
    for (uint32_t r = 0; r < 4 * p.layout.inputs; ++r) {
      T* d = m_.row(p.layout.input_row() + r);
      const float* s = b.inputs.data() + size_t(r) * b.count + base;
      for (uint32_t l = 0; l < n; ++l) d[l] = P::load(static_cast<T>(s[l]));
      for (uint32_t l = n; l < W; ++l) d[l] = T(0);
    }
    for (uint32_t r : p.rows_to_clear) std::fill(m_.row(r), m_.row(r + 1), T(0));
    // The lanes past n never execute, but a partial last quad's lanes read
    // them through DDX/DDY and implicit-LOD lookups: they read zeros, not
    // what the previous chunk left (Batch::live's promise). Only the last
    // chunk of a run can be partial, so this costs nothing per lane.
    if (n < W)
      for (uint32_t r = 0; r < m_.lane_rows; ++r) std::fill(m_.row(r) + n, m_.row(r + 1), T(0));
    if (p.compacts) {  // a chunk stopped by the budget may have left lanes moved
      for (uint32_t l = 0; l < W; ++l) m_.perm[l] = l;
      m_.permuted = false;
    }
    for (uint32_t l = 0; l < W; ++l) {
      m_.mask[l] = l < n ? 1u : 0u;
      m_.live[l] = (l < n && (b.live.empty() || b.live[base + l] != 0)) ? 1u : 0u;
      m_.killed[l] = 0;
    }
    m_.update_mask();
  }

  // kTrace: the tracing instantiation (trace_lane); the others never
  // look at an observer.
  template <bool kStats, bool kTrace = false> void run_program() {
    const Ins* code = code_.data();
    const size_t size = code_.size();
    const uint64_t budget = shape().options.instruction_budget;
    uint64_t executed = 0;
    size_t pc = 0;
    while (pc < size) {
      const Ins& I = code[pc];
      if (++executed > budget) budget_exceeded(pc);
      if constexpr (kStats) {
        ++m_.stats->instructions;
        m_.stats->lane_instructions += m_.active;
      }
      if constexpr (kTrace) {
        const uint32_t at = lane_position(observer_->lane);
        const bool active = m_.mask[at] != 0;
        const size_t next = I.handler(m_, I, pc);
        const uint32_t after = lane_position(observer_->lane);
        std::array<double, 4> written{};
        if (active && I.dst[0])
          for (uint32_t c = 0; c < 4; ++c)
            if (I.mask >> c & 1) written[c] = double(I.dst[c][at]);
        observer_->step(program_->source[pc], pc, next, active, m_.mask[after] != 0, m_.killed[after] != 0, written);
        pc = next;
      } else {
        pc = I.handler(m_, I, pc);
      }
    }
  }

 public:
  // Runs `b` (at most one chunk) through the tracing instantiation, recording
  // what lane `observer.lane` did, and then the lane's outputs (register
  // values, written to the batch only for a live, surviving lane).
  void trace_lane(Batch& b, std::span<const formats::Vec4> constants, TextureUnits* textures, LaneObserver& observer) {
    observer_ = &observer;
    try {
      run(b, constants, textures, nullptr);
    } catch (...) {
      observer_ = nullptr;
      throw;
    }
    observer_ = nullptr;
    const DecodedProgram& p = *program_;
    observer.outputs.assign(p.layout.outputs, {});
    for (uint32_t r = 0; r < p.layout.outputs; ++r)
      for (uint32_t c = 0; c < 4; ++c) observer.outputs[r][c] = double(m_.row(p.layout.output_row() + 4 * r + c)[observer.lane]);
    observer.killed = m_.killed[observer.lane] != 0;
  }

 private:
  // Where lane `lane`'s state is while a compacting loop has moved lanes.
  uint32_t lane_position(uint32_t lane) const {
    if (!m_.permuted) return lane;
    for (uint32_t p = 0; p < W; ++p)
      if (m_.perm[p] == lane) return p;
    return lane;
  }

  // Outputs of live, surviving lanes go back to the batch: a blend that
  // stores every lane (the others get their own value back), or a copy
  // when every lane is live and survived.
  void store_chunk(Batch& b, uint32_t base, uint32_t n) {
    const DecodedProgram& p = *program_;
    uint32_t keep[W];
    uint32_t all = 1;
    for (uint32_t l = 0; l < n; ++l) {
      keep[l] = 0u - (m_.live[l] & ~m_.killed[l] & 1u);
      all &= keep[l] & 1u;
    }
    for (uint32_t r = 0; r < 4 * p.layout.outputs; ++r) {
      const T* s = m_.row(p.layout.output_row() + r);
      float* d = b.outputs.data() + size_t(r) * b.count + base;
      // (A copy where the registers hold canonical NaNs already.)
      if constexpr (std::is_same_v<T, float> && !formats::modes::AnyNaNInRegisters<P>)
        if (all) {
          std::memcpy(d, s, n * sizeof(float));
          continue;
        }
      for (uint32_t l = 0; l < n; ++l) {
        const uint32_t v = std::bit_cast<uint32_t>(formats::modes::leave(static_cast<float>(s[l]))),
                       old = std::bit_cast<uint32_t>(d[l]);
        d[l] = std::bit_cast<float>((v & keep[l]) | (old & ~keep[l]));
      }
    }
    uint64_t kills = 0;
    for (uint32_t l = 0; l < n; ++l) {
      b.killed[base + l] = uint8_t(m_.killed[l]);
      kills += m_.killed[l];
    }
    if (m_.stats) {
      ++m_.stats->batches;
      m_.stats->lanes += n;
      m_.stats->lanes_killed += kills;
    }
  }

  [[noreturn]] void budget_exceeded(size_t pc) const { throw_budget_exceeded(shape(), program_->source[pc], pc); }

  std::shared_ptr<const DecodedProgram> program_;
  LaneObserver* observer_ = nullptr;  // set only inside trace_lane
  ChunkState<P> m_;
  std::vector<Ins> code_;
};

}  // namespace smash::interpreter
