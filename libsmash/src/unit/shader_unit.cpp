// The SMASH shader unit (see smash/shader_unit.h).
//
// Shape: ShaderUnit::Impl owns an Executor<Policy> for the precision mode.
// The executor decodes the program once into Ins records whose operands are
// resolved pointers into its own structure-of-arrays register file (one row
// of kBatchWidth lanes per register component; constants the program reads
// are broadcast into rows once per run). Each instruction is a kernel over
// lane ranges of a compile-time length: the whole chunk when every lane is
// active, else only the groups of G lanes that still hold an active lane.
// A kernel loads its operands into local arrays, computes, and writes the
// result back under the write mask and the execution mask, so its loops
// have fixed trip counts and no aliasing and the compiler vectorizes them.
// In an outermost loop, the lanes still in it are regrouped at the back edge
// into as few groups as they fill (compact_loop_lanes), and writes no lane
// that has left can read again skip the mask (mark_unmasked_writes).
#include "smash/shader_unit.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "formats/text.h"
#include "formats/semantics/modes.h"
#include "formats/semantics/ops.h"

namespace smash {

namespace {

using formats::Instruction;
using formats::Opcode;
using formats::RegFile;
using formats::SrcOperand;
using formats::Vec4;
namespace ops = formats::ops;

// The per-lane-range helpers below must inline into their kernels: a call
// per group of lanes costs more than the group's arithmetic.
#if defined(__GNUC__)
#define SMASH_INLINE [[gnu::always_inline]] inline
#define SMASH_INLINE_LAMBDA __attribute__((always_inline))
#else
#define SMASH_INLINE inline
#define SMASH_INLINE_LAMBDA
#endif

constexpr uint32_t W = kBatchWidth;
// Lanes per group: two quads, and one AVX register of floats.
constexpr uint32_t G = 8;
// Lanes per kernel call when the whole chunk is active.
constexpr uint32_t kFullBlock = 64;
static_assert(W % G == 0 && W / G <= 64 && G % 4 == 0);
static_assert(W % kFullBlock == 0 && kFullBlock % G == 0 && kFullBlock > G);
// Bit g: group g (lanes gG .. gG+G-1).
using GroupMask = uint64_t;
using Mask = std::array<uint32_t, W>;

uint64_t count_lanes(const Mask& m) {
  uint64_t n = 0;
  for (uint32_t l = 0; l < W; ++l) n += m[l];
  return n;
}

bool per_component(Opcode op) {
  switch (op) {
    case Opcode::Mov: case Opcode::Add: case Opcode::Mul: case Opcode::Mad:
    case Opcode::Min: case Opcode::Max: case Opcode::Abs: case Opcode::Flr:
    case Opcode::Frc: case Opcode::Slt: case Opcode::Sge: case Opcode::Seq:
    case Opcode::Sne: case Opcode::Cmp: case Opcode::Lrp:
      return true;
    default:
      return false;
  }
}

}  // namespace

class ExecBase {
 public:
  virtual ~ExecBase() = default;
  virtual void run(Batch& b, std::span<const Vec4> constants, TextureUnits* tex, Stats* stats) = 0;
};

namespace {

template <class P>
class Executor final : public ExecBase {
  using T = typename P::T;
  using Bits = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;  // T's bits

  struct Src {
    const T* p[4] = {};   // per swizzled component
    T* scratch[4] = {};   // where modifiers are applied
    bool neg = false, abs = false;
    // The modifiers as bit operations on T's bits: (x & keep) ^ flip is
    // |x| when abs, then its negation when neg (both exact, NaN included).
    Bits keep = ~Bits(0), flip = 0;
    uint8_t need = 0xF;   // components read
  };
  struct Ins;
  using Handler = void (Executor::*)(const Ins&);
  struct Ins {
    Opcode op = Opcode::Mov;
    uint8_t control = 0;
    uint8_t mask = 0xF;
    int8_t single = -1;  // the one component the write mask names, or -1
    bool plain = true;   // no source has a modifier
    // The lanes the execution mask excludes never read this write's
    // destination again, so it needs no blend (see mark_unmasked_writes).
    bool unmasked = false;
    Handler handler = nullptr;  // set at decode (decoded_handler), else run by the switch
    T* dst[4] = {};
    Src s[3];
    uint8_t nsrc = 0;
    uint32_t tex_unit = 0;
    uint32_t jump = 0;        // IF: its ELSE/ENDIF; ELSE: ENDIF; BRK: ENDLOOP; ENDLOOP: LOOP + 1
    int32_t frame = -1;       // IF/ELSE/ENDIF/LOOP/ENDLOOP: own frame; BRK: its loop's frame
    int32_t loop_frame = -1;  // ELSE/ENDIF: innermost enclosing loop's frame, or -1
    // BRK/ENDIF inside a loop that leave no lane active: where the mask can
    // next change (the enclosing IF's ELSE/ENDIF, when lanes remain in the
    // loop) or the loop's ENDLOOP (when none remain).
    uint32_t if_exit = UINT32_MAX;
    uint32_t loop_end = UINT32_MAX;
    // LOOP/ENDLOOP of a loop whose lanes may be regrouped (mark_compacting_loops).
    bool compact = false;
  };
  struct Frame {
    Mask saved{};
    Mask cond{};  // IF: the lanes that took it; LOOP: the lanes that left it
  };

 public:
  Executor(const formats::Module& m, const formats::Level& lvl, std::string name, UnitOptions opts)
      : name_(std::move(name)), level_(lvl.level), options_(opts), fragment_(lvl.level >= 1) {
    ni_ = uint32_t(lvl.inputs.params.size());
    no_ = uint32_t(lvl.outputs.params.size());
    nt_ = lvl.program.temp_count;
    const auto& code = lvl.program.code;
    // Constants the program reads get broadcast rows.
    std::vector<uint32_t> slot_of(m.constants.size(), UINT32_MAX);
    for (const Instruction& ins : code)
      for (int i = 0; i < ins.src_count(); ++i)
        if (ins.src[i].file == RegFile::Constant && slot_of[ins.src[i].index] == UINT32_MAX) {
          slot_of[ins.src[i].index] = uint32_t(consts_.size());
          consts_.push_back(ins.src[i].index);
        }
    nc_ = uint32_t(consts_.size());
    in_row_ = 0;
    out_row_ = in_row_ + 4 * ni_;
    temp_row_ = out_row_ + 4 * no_;
    const_row_ = temp_row_ + 4 * nt_;
    scratch_row_ = const_row_ + 4 * nc_;
    size_t rows = scratch_row_ + 12;
    regs_.assign(rows * W, T(0));
    tex_.assign(size_t(17) * W, 0.0f);

    auto row = [&](uint32_t r) { return regs_.data() + size_t(r) * W; };
    auto reg_row = [&](RegFile f, uint32_t index) -> uint32_t {
      switch (f) {
        case RegFile::Input: return in_row_ + 4 * index;
        case RegFile::Output: return out_row_ + 4 * index;
        case RegFile::Temp: return temp_row_ + 4 * index;
        case RegFile::Constant: return const_row_ + 4 * slot_of[index];
        case RegFile::TexUnit: break;
      }
      return scratch_row_;  // unreachable for a validated program
    };

    // Control-flow structure: static frame depth and jump targets.
    struct Open {
      size_t pc;
      bool loop;
      int32_t frame;
      int32_t loop_frame;
      std::vector<size_t> pending;  // instructions whose if_exit / loop_end this closes
    };
    std::vector<Open> open;
    auto wait_for_exit = [&](size_t pc) {
      // the innermost open IF (inside the innermost loop) gives if_exit; the
      // innermost loop gives loop_end
      for (size_t k = open.size(); k-- > 0;) {
        open[k].pending.push_back(pc);
        if (open[k].loop) break;
      }
    };
    auto patch_if_exit = [&](Open& o, size_t pc) {
      for (size_t k : o.pending) ins_[k].if_exit = uint32_t(pc);
      o.pending.clear();
    };
    std::vector<int32_t> loop_frames;
    int32_t depth = 0, max_depth = 0;
    // Per output and temporary row (from out_row_): written unconditionally
    // so far; read before that.
    std::vector<bool> written(4 * (no_ + nt_), false), needs_zero(4 * (no_ + nt_), false);
    ins_.resize(code.size());
    source_ = code;
    for (size_t pc = 0; pc < code.size(); ++pc) {
      const Instruction& in = code[pc];
      const formats::OpInfo& info = in.info();
      Ins& I = ins_[pc];
      I.op = in.op;
      I.control = in.control;
      I.mask = in.dst.mask;
      if (std::popcount(unsigned(in.dst.mask)) == 1) I.single = int8_t(std::countr_zero(unsigned(in.dst.mask)));
      if (info.has_dst()) {
        uint32_t r = reg_row(in.dst.file, in.dst.index);
        for (uint32_t c = 0; c < 4; ++c) I.dst[c] = row(r + c);
      }
      int ns = in.src_count();
      for (int i = 0; i < ns; ++i) {
        const SrcOperand& o = in.src[i];
        if (o.file == RegFile::TexUnit) {
          I.tex_unit = o.index;
          continue;
        }
        Src& s = I.s[I.nsrc];
        uint32_t r = reg_row(o.file, o.index);
        for (int c = 0; c < 4; ++c) {
          s.p[c] = row(r + uint32_t(formats::swizzle_component(o.swizzle, c)));
          s.scratch[c] = row(scratch_row_ + 4 * I.nsrc + uint32_t(c));
        }
        s.neg = o.negate;
        s.abs = o.abs;
        constexpr Bits kSign = Bits(1) << (8 * sizeof(T) - 1);
        if (s.abs) s.keep = ~kSign;
        if (s.neg) s.flip = kSign;
        if (s.neg || s.abs) I.plain = false;
        if (info.has(formats::kScalar) || in.op == Opcode::If || in.op == Opcode::Brk)
          s.need = 1;
        else if (per_component(in.op) || in.op == Opcode::Ddx || in.op == Opcode::Ddy)
          s.need = in.dst.mask;
        else
          s.need = 0xF;
        // A temporary or output component read before any unconditional
        // write to it reads the 0 every run starts with.
        if (o.file == RegFile::Temp || o.file == RegFile::Output)
          for (int c = 0; c < 4; ++c)
            if (s.need >> c & 1) {
              const uint32_t rc = r + uint32_t(formats::swizzle_component(o.swizzle, c));
              if (!written[rc - out_row_]) needs_zero[rc - out_row_] = true;
            }
        ++I.nsrc;
      }
      if (info.has(formats::kTexture)) uses_textures_ = true;
      // Outside IF and LOOP a write reaches every active lane.
      if (info.has_dst() && depth == 0 && (in.dst.file == RegFile::Temp || in.dst.file == RegFile::Output))
        for (uint32_t c = 0; c < 4; ++c)
          if (in.dst.mask >> c & 1) written[reg_row(in.dst.file, in.dst.index) + c - out_row_] = true;

      switch (in.op) {
        case Opcode::If:
        case Opcode::Loop:
          I.frame = depth;
          open.push_back({pc, in.op == Opcode::Loop, depth,
                          loop_frames.empty() ? -1 : loop_frames.back(), {}});
          if (in.op == Opcode::Loop) loop_frames.push_back(depth);
          max_depth = std::max(max_depth, ++depth);
          break;
        case Opcode::Else:
          I.frame = open.back().frame;
          I.loop_frame = open.back().loop_frame;
          ins_[open.back().pc].jump = uint32_t(pc);
          open.back().pc = pc;
          patch_if_exit(open.back(), pc);
          break;
        case Opcode::Endif:
          I.frame = open.back().frame;
          I.loop_frame = open.back().loop_frame;
          ins_[open.back().pc].jump = uint32_t(pc);
          patch_if_exit(open.back(), pc);
          open.pop_back();
          --depth;
          if (I.loop_frame >= 0) wait_for_exit(pc);
          break;
        case Opcode::Brk:
          I.frame = loop_frames.back();
          I.loop_frame = I.frame;
          wait_for_exit(pc);
          break;
        case Opcode::Endloop: {
          I.frame = open.back().frame;
          I.jump = uint32_t(open.back().pc + 1);
          for (size_t k : open.back().pending) ins_[k].loop_end = uint32_t(pc);
          open.pop_back();
          loop_frames.pop_back();
          --depth;
          break;
        }
        default:
          break;
      }
    }
    stack_.resize(size_t(max_depth));
    mark_unmasked_writes(code);
    mark_compacting_loops(code);
    for (Ins& I : ins_) I.handler = decoded_handler(I);
    // Rows each run must clear: temporaries read before an unconditional
    // write, and output components not written unconditionally (every
    // output component of a lane is reported; unwritten ones are 0).
    for (uint32_t k = 0; k < 4 * (no_ + nt_); ++k)
      if (needs_zero[k] || (k < 4 * no_ && !written[k])) zero_rows_.push_back(out_row_ + k);
  }

  bool uses_textures() const { return uses_textures_; }

 private:
  // A write directly in the body of a loop that is not itself inside an IF
  // or LOOP runs with the lanes still in the loop active; the others have
  // left it for good (or are padding beyond the batch). When none of the
  // written components is read after the loop before an unconditional write
  // (and none is an output, which is reported at the end), no lane that is
  // masked off can ever read what the write leaves in it, so the write may
  // store every lane of its groups: a plain store instead of a blend. In
  // libsh's loops this holds for the body's temporaries, all but the
  // loop-carried values read after the loop.
  // The loops outside any IF or LOOP of a validated program: (LOOP, its
  // ENDLOOP) index pairs.
  static std::vector<std::pair<size_t, size_t>> outermost_loops(const std::vector<Instruction>& code) {
    std::vector<std::pair<size_t, size_t>> loops;
    int depth = 0;
    size_t begin = 0;
    for (size_t pc = 0; pc < code.size(); ++pc) {
      const Opcode op = code[pc].op;
      if (op == Opcode::If || op == Opcode::Loop) {
        if (op == Opcode::Loop && depth == 0) begin = pc;
        ++depth;
      }
      if (op == Opcode::Endif || op == Opcode::Endloop) {
        --depth;
        if (op == Opcode::Endloop && depth == 0) loops.emplace_back(begin, pc);
      }
    }
    return loops;
  }

  void mark_unmasked_writes(const std::vector<Instruction>& code) {
    const size_t n = code.size();
    auto comp_key = [&](RegFile f, uint32_t index, int c) -> int64_t {
      if (f == RegFile::Temp) return int64_t(4 * index + uint32_t(c));
      if (f == RegFile::Output) return -1 - int64_t(4 * index + uint32_t(c));
      return INT64_MIN;  // inputs and constants are never written
    };
    for (const auto& [pc, end] : outermost_loops(code)) {
      // Its direct body is depth 1. Components read after the loop before an unconditional write.
      std::vector<int64_t> live, killed;
      auto has = [](const std::vector<int64_t>& v, int64_t k) { return std::find(v.begin(), v.end(), k) != v.end(); };
      int after = 0;
      for (size_t q = end + 1; q < n; ++q) {
        const Instruction& in = code[q];
        for (int i = 0; i < in.src_count(); ++i) {
          const SrcOperand& o = in.src[i];
          for (int c = 0; c < 4; ++c) {
            const int64_t k = comp_key(o.file, o.index, formats::swizzle_component(o.swizzle, c));
            if (k != INT64_MIN && !has(killed, k) && !has(live, k)) live.push_back(k);
          }
        }
        if (in.op == Opcode::If || in.op == Opcode::Loop) ++after;
        if (in.op == Opcode::Endif || in.op == Opcode::Endloop) --after;
        if (after == 0 && in.info().has_dst())
          for (int c = 0; c < 4; ++c)
            if (in.dst.mask >> c & 1) killed.push_back(comp_key(in.dst.file, in.dst.index, c));
      }
      for (size_t q = pc + 1, d = 1; q < end; ++q) {
        const Instruction& in = code[q];
        if (in.op == Opcode::If || in.op == Opcode::Loop) ++d;
        if (in.op == Opcode::Endif || in.op == Opcode::Endloop) --d;
        if (d != 1 || !in.info().has_dst() || in.op == Opcode::If || in.op == Opcode::Loop) continue;
        bool dead = in.dst.file == RegFile::Temp;
        for (int c = 0; c < 4 && dead; ++c)
          if (in.dst.mask >> c & 1) dead = !has(live, comp_key(in.dst.file, in.dst.index, c));
        ins_[q].unmasked = dead;
      }
    }
  }

  // Lanes that stay long in a loop are spread over many groups of G, and a
  // group costs the same whether one lane or G are active. At the back edge
  // of a loop outside any IF or LOOP, the lanes still in it can be moved
  // (their whole state swapped with lanes that have left) into as few
  // groups as they fill; the order is restored when the loop ends. Lanes
  // are independent except in a quad: a loop whose body takes derivatives
  // (DDX, DDY, a lookup with implicit derivatives) keeps its lanes in place.
  void mark_compacting_loops(const std::vector<Instruction>& code) {
    for (const auto& [begin, end] : outermost_loops(code)) {
      bool quads = false;
      for (size_t pc = begin + 1; pc < end; ++pc) quads |= uses_quads(code[pc].op);
      if (quads) continue;
      ins_[begin].compact = ins_[end].compact = true;
      compacts_ = true;
    }
  }
  bool uses_quads(Opcode op) const {
    if (!fragment_) return false;  // level 0 has no quads (implicit LOD 0)
    switch (op) {
      case Opcode::Ddx: case Opcode::Ddy: case Opcode::Tex: case Opcode::Txp: case Opcode::Txb:
        return true;
      default:
        return false;
    }
  }

  // At a compacting loop's back edge: when the lanes still in the loop fit
  // in fewer groups than they occupy, the fullest groups keep their lanes
  // and take the others' into their holes.
  void compact_loop_lanes() {
    const uint32_t have = uint32_t(std::popcount(groups_));
    const uint32_t need = (in_loop_ + G - 1) / G;
    if (need >= have) return;
    constexpr uint32_t NG = W / G;
    uint32_t count[NG] = {};
    for (GroupMask g = groups_; g; g &= g - 1) {
      const uint32_t k = uint32_t(std::countr_zero(g));
      for (uint32_t i = 0; i < G; ++i) count[k] += mask_[k * G + i];
    }
    GroupMask keep = 0;
    for (uint32_t t = 0; t < need; ++t) {
      uint32_t best = NG;
      for (uint32_t k = 0; k < NG; ++k)
        if (!(keep >> k & 1) && (best == NG || count[k] > count[best])) best = k;
      keep |= GroupMask(1) << best;
    }
    uint32_t hole = 0, lane = 0;
    for (;; ++hole, ++lane) {
      while (hole < W && !((keep >> (hole / G) & 1) && !mask_[hole])) ++hole;
      while (lane < W && !(!(keep >> (lane / G) & 1) && mask_[lane])) ++lane;
      if (hole == W || lane == W) break;
      swap_lanes(hole, lane);
    }
    permuted_ = true;
    update_mask();
  }
  void swap_lanes(uint32_t a, uint32_t b) {
    for (uint32_t r = in_row_; r < const_row_; ++r) std::swap(regs_[size_t(r) * W + a], regs_[size_t(r) * W + b]);
    for (Mask* m : {&mask_, &live_, &killed_, &stack_[0].saved, &stack_[0].cond}) std::swap((*m)[a], (*m)[b]);
    std::swap(perm_[a], perm_[b]);
  }
  // When the loop ends: every lane's state back at its own position (only
  // the positions that hold another lane's state move).
  void restore_lane_order() {
    uint32_t moved[W], n = 0;
    for (uint32_t p = 0; p < W; ++p)
      if (perm_[p] != p) moved[n++] = p;
    T tmp[W];
    for (uint32_t r = in_row_; r < const_row_; ++r) {
      T* x = row(r);
      for (uint32_t k = 0; k < n; ++k) tmp[k] = x[moved[k]];
      for (uint32_t k = 0; k < n; ++k) x[perm_[moved[k]]] = tmp[k];
    }
    for (Mask* m : {&live_, &killed_, &stack_[0].saved, &stack_[0].cond}) {
      uint32_t t[W];
      for (uint32_t k = 0; k < n; ++k) t[k] = (*m)[moved[k]];
      for (uint32_t k = 0; k < n; ++k) (*m)[perm_[moved[k]]] = t[k];
    }
    for (uint32_t p = 0; p < W; ++p) perm_[p] = p;
    permuted_ = false;
  }
 public:

  void run(Batch& b, std::span<const Vec4> constants, TextureUnits* tex, Stats* stats) override {
    if (uses_textures_ && !tex)
      throw MachineError("program '" + name_ + "' level " + std::to_string(level_) +
                         " does texture lookups, but no texture units were given to run it");
    for (uint32_t k = 0; k < nc_; ++k)
      for (uint32_t c = 0; c < 4; ++c) {
        T v = P::load(static_cast<T>(constants[consts_[k]][c]));
        T* r = regs_.data() + size_t(const_row_ + 4 * k + c) * W;
        for (uint32_t l = 0; l < W; ++l) r[l] = v;
      }
    b.killed.assign(b.count, 0);
    for (uint32_t base = 0; base < b.count; base += W) {
      uint32_t n = std::min(W, b.count - base);
      if (stats)
        run_chunk<true>(b, base, n, tex, stats);
      else
        run_chunk<false>(b, base, n, tex, nullptr);
    }
  }

 private:
  T* row(uint32_t r) { return regs_.data() + size_t(r) * W; }

  // Lane groups. Arithmetic runs over lane ranges of a compile-time length L:
  // blocks of kFullBlock lanes when every lane of the chunk is active, else
  // each group of G lanes that holds an active lane, so a loop that most
  // lanes have left costs only the groups still in it. Every kernel loads
  // its operands into local arrays, computes, then writes back, so it cannot
  // read what it writes (no aliasing for the vectorizer to fear, no swizzle
  // hazards). The blocks are smaller than the chunk: a kernel's local arrays
  // of a whole 128-lane chunk made the 4-component instructions slower
  // (bench_scaling's length series) than blocks of 64.
  template <class K>
  SMASH_INLINE void for_lanes(K&& k) {
    if (full_ == kAllGroups) {  // every lane active
      for (uint32_t l0 = 0; l0 < W; l0 += kFullBlock) k(l0, std::integral_constant<uint32_t, kFullBlock>{});
      return;
    }
    for (GroupMask g = groups_; g; g &= g - 1)
      k(uint32_t(std::countr_zero(g)) * G, std::integral_constant<uint32_t, G>{});
  }

  // Component c of source s at lanes [l0, l0 + L), modifiers applied: the
  // register row itself when there are none, else a copy in buf.
  template <uint32_t L>
  SMASH_INLINE static const T* load(const Src& s, int c, uint32_t l0, T* buf) {
    const T* x = s.p[c] + l0;
    if (!s.abs && !s.neg) return x;
    for (uint32_t i = 0; i < L; ++i) buf[i] = x[i];
    if (s.abs)
      for (uint32_t i = 0; i < L; ++i) buf[i] = std::fabs(buf[i]);
    if (s.neg)
      for (uint32_t i = 0; i < L; ++i) buf[i] = -buf[i];
    return buf;
  }

  // Writes result r into component c of the destination at [l0, l0 + L),
  // under the execution mask (blocks of kFullBlock run only when every lane
  // is active).
  template <uint32_t L>
  SMASH_INLINE void write(const Ins& I, uint32_t c, uint32_t l0, const T* r) {
    T* d = I.dst[c] + l0;
    if constexpr (L == kFullBlock) {
      for (uint32_t i = 0; i < L; ++i) d[i] = P::store(r[i]);
    } else if (I.unmasked) {
      for (uint32_t i = 0; i < L; ++i) d[i] = P::store(r[i]);
    } else {
      // A bitwise blend: the form of a select the vectorizer always takes.
      const Bits* m = select_.data() + l0;
      for (uint32_t i = 0; i < L; ++i) {
        const Bits v = std::bit_cast<Bits>(P::store(r[i])), old = std::bit_cast<Bits>(d[i]);
        d[i] = std::bit_cast<T>((v & m[i]) | (old & ~m[i]));
      }
    }
  }
  template <uint32_t L>
  SMASH_INLINE void write_all(const Ins& I, uint32_t l0, const T (*res)[L]) {
    for (uint32_t c = 0; c < 4; ++c)
      if (I.mask >> c & 1) write<L>(I, c, l0, res[c]);
  }
  // Scalar results: r into every component of the write mask.
  template <uint32_t L>
  SMASH_INLINE void write_replicated(const Ins& I, uint32_t l0, const T* r) {
    for (uint32_t c = 0; c < 4; ++c)
      if (I.mask >> c & 1) write<L>(I, c, l0, r);
  }

  // r[i] = f(a[0][off + i], ...) for i < L (r is a local: no aliasing).
  template <uint32_t L, int NS, class F>
  SMASH_INLINE static void apply(F f, const T* const* a, uint32_t off, T* r) {
    if constexpr (NS == 1)
      for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][off + i]);
    else if constexpr (NS == 2)
      for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][off + i], a[1][off + i]);
    else
      for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][off + i], a[1][off + i], a[2][off + i]);
  }

  // The per-component operations: SPEC 7.2's definitions (formats/semantics/ops.h).
  static constexpr ops::Mov kMov{};
  static constexpr ops::Add kAdd{};
  static constexpr ops::Mul kMul{};
  static constexpr ops::Mad kMad{};
  static constexpr ops::Min kMin{};
  static constexpr ops::Max kMax{};
  static constexpr ops::Abs kAbs{};
  static constexpr ops::Flr kFlr{};
  static constexpr ops::Frc kFrc{};
  static constexpr ops::Slt kSlt{};
  static constexpr ops::Sge kSge{};
  static constexpr ops::Seq kSeq{};
  static constexpr ops::Sne kSne{};
  static constexpr ops::Cmp kCmp{};
  static constexpr ops::Lrp kLrp{};

  // One component written, no source modifier (scalar code, the common
  // case): the source and destination rows are resolved once, not per
  // group, and whether the write needs the blend is a template argument.
  template <int NS, class F, bool kUnmasked>
  void single_plain(const Ins& I) {
    constexpr F f{};
    const int c = I.single;
    const T* p[NS];
    for (int k = 0; k < NS; ++k) p[k] = I.s[k].p[c];
    T* const d = I.dst[c];
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T r[L];
      apply<L, NS>(f, p, l0, r);
      if constexpr (kUnmasked)
        for (uint32_t i = 0; i < L; ++i) d[l0 + i] = P::store(r[i]);
      else
        write<L>(I, uint32_t(c), l0, r);
    });
  }
  // One component written, a modifier on some source: the rows are
  // resolved once and the modifiers applied as bit operations.
  template <int NS, class F>
  void single_modified(const Ins& I) {
    constexpr F f{};
    const int c = I.single;
    const T* p[NS];
    Bits keep[NS], flip[NS];
    for (int k = 0; k < NS; ++k) p[k] = I.s[k].p[c], keep[k] = I.s[k].keep, flip[k] = I.s[k].flip;
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T buf[NS][L], r[L];
      const T* a[NS];
      for (int k = 0; k < NS; ++k) {
        for (uint32_t i = 0; i < L; ++i)
          buf[k][i] = std::bit_cast<T>((std::bit_cast<Bits>(p[k][l0 + i]) & keep[k]) ^ flip[k]);
        a[k] = buf[k];
      }
      apply<L, NS>(f, a, 0, r);
      write<L>(I, uint32_t(c), l0, r);
    });
  }
  template <int NS, const auto& F>
  static Handler per_component_handler(const Ins& I) {
    using Fn = std::remove_cvref_t<decltype(F)>;
    if (I.single < 0) return &Executor::several_components<NS, Fn>;
    if (!I.plain) return &Executor::single_modified<NS, Fn>;
    return I.unmasked ? &Executor::single_plain<NS, Fn, true> : &Executor::single_plain<NS, Fn, false>;
  }
  // Decoding once: the dot products and the per-component instructions run
  // through a handler chosen here by opcode, write mask, source modifiers
  // and whether the write needs the blend; the switch in run_chunk has the
  // rest.
  static Handler decoded_handler(const Ins& I) {
    switch (I.op) {
      case Opcode::Dp2: return &Executor::dot<2, false>;
      case Opcode::Dp3: return &Executor::dot<3, false>;
      case Opcode::Dp4: return &Executor::dot<4, false>;
      case Opcode::Dph: return &Executor::dot<3, true>;
      default: break;
    }
    switch (I.op) {
      case Opcode::Mov: return per_component_handler<1, kMov>(I);
      case Opcode::Add: return per_component_handler<2, kAdd>(I);
      case Opcode::Mul: return per_component_handler<2, kMul>(I);
      case Opcode::Mad: return per_component_handler<3, kMad>(I);
      case Opcode::Min: return per_component_handler<2, kMin>(I);
      case Opcode::Max: return per_component_handler<2, kMax>(I);
      case Opcode::Abs: return per_component_handler<1, kAbs>(I);
      case Opcode::Flr: return per_component_handler<1, kFlr>(I);
      case Opcode::Frc: return per_component_handler<1, kFrc>(I);
      case Opcode::Slt: return per_component_handler<2, kSlt>(I);
      case Opcode::Sge: return per_component_handler<2, kSge>(I);
      case Opcode::Seq: return per_component_handler<2, kSeq>(I);
      case Opcode::Sne: return per_component_handler<2, kSne>(I);
      case Opcode::Cmp: return per_component_handler<3, kCmp>(I);
      case Opcode::Lrp: return per_component_handler<3, kLrp>(I);
      default: return nullptr;
    }
  }

  // Per-component operation of NS sources, several components written:
  // dst.c = f(s0.c, s1.c, s2.c).
  template <int NS, class F>
  void several_components(const Ins& I) {
    constexpr F f{};
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T res[4][L];
      for (uint32_t c = 0; c < 4; ++c) {
        if (!(I.mask >> c & 1)) continue;
        T buf[NS][L];
        const T* a[NS];
        for (int k = 0; k < NS; ++k) a[k] = load<L>(I.s[k], int(c), l0, buf[k]);
        apply<L, NS>(f, a, 0, res[c]);
      }
      write_all<L>(I, l0, res);
    });
  }
  // Scalar operation of NS sources' x components, replicated. f maps one
  // lane's values, or (taking the source rows, the result and the lane
  // count) all the group's lanes at once: the policy's batch forms.
  using SourceRows = const T* const*;
  template <int NS, class F>
  void scalar(const Ins& I, F f) {
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T buf[NS][L], r[L];
      const T* a[NS];
      for (int k = 0; k < NS; ++k) a[k] = load<L>(I.s[k], 0, l0, buf[k]);
      if constexpr (std::is_invocable_v<F, SourceRows, T*, uint32_t>)
        f(a, r, L);
      else if constexpr (NS == 1)
        for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][i]);
      else
        for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][i], a[1][i]);
      write_replicated<L>(I, l0, r);
    });
  }
  // DP2/DP3/DP4 (N components) and DPH (N = 3, H: plus b.w), summed in
  // component order. Without modifiers the source rows are resolved once,
  // not per group.
  template <int N, bool H>
  void dot(const Ins& I) {
    if (I.plain) {
      const T* a[4];
      const T* b[4];
      for (int c = 0; c < 4; ++c) a[c] = I.s[0].p[c], b[c] = I.s[1].p[c];
      for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
        constexpr uint32_t L = decltype(len)::value;
        T r[L];
        for (uint32_t i = 0; i < L; ++i)
          r[i] = ops::dot<N, H>([&](int c) { return a[c][l0 + i]; }, [&](int c) { return b[c][l0 + i]; });
        write_replicated<L>(I, l0, r);
      });
      return;
    }
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T abuf[4][L], bbuf[4][L], r[L];
      const T* a[4];
      const T* b[4];
      for (int c = 0; c < 4; ++c) {
        a[c] = c < N ? load<L>(I.s[0], c, l0, abuf[c]) : nullptr;
        b[c] = c < N || (H && c == 3) ? load<L>(I.s[1], c, l0, bbuf[c]) : nullptr;
      }
      for (uint32_t i = 0; i < L; ++i)
        r[i] = ops::dot<N, H>([&](int c) { return a[c][i]; }, [&](int c) { return b[c][i]; });
      write_replicated<L>(I, l0, r);
    });
  }
  // Operations that need every component of their sources: f(a, b, res)
  // fills res[4][L] from the component rows a[4] (and b[4] when NS == 2).
  template <int NS, class F>
  void vector_op(const Ins& I, F f) {
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T buf[NS][4][L], res[4][L];
      const T* a[NS][4];
      for (int k = 0; k < NS; ++k)
        for (int c = 0; c < 4; ++c)
          a[k][c] = I.s[k].need >> c & 1 ? load<L>(I.s[k], c, l0, buf[k][c]) : I.s[k].p[c] + l0;
      if constexpr (NS == 1)
        f(a[0], a[0], res, std::integral_constant<uint32_t, L>{});
      else
        f(a[0], a[1], res, std::integral_constant<uint32_t, L>{});
      write_all<L>(I, l0, res);
    });
  }

  // Whole-chunk source access with modifiers applied into scratch rows
  // (control flow, KIL and texture lookups: W lanes, no write-back).
  void fetch(const Src& s, const T* out[4]) {
    if (!s.neg && !s.abs) {
      for (int c = 0; c < 4; ++c) out[c] = s.p[c];
      return;
    }
    for (int c = 0; c < 4; ++c) {
      out[c] = s.need >> c & 1 ? load<W>(s, c, 0, s.scratch[c]) : s.scratch[c];
    }
  }

  // Recomputes the group bits and blend words of the groups in `changed`
  // (the others' lanes must be as they were).
  void update_mask(GroupMask changed = kAllGroups) {
    for (GroupMask g = changed; g; g &= g - 1) {
      const uint32_t k = uint32_t(std::countr_zero(g)), l0 = k * G;
      uint32_t any = 0, all = 1;
      for (uint32_t i = 0; i < G; ++i) {
        any |= mask_[l0 + i];
        all &= mask_[l0 + i];
        select_[l0 + i] = Bits(0) - Bits(mask_[l0 + i]);
      }
      groups_ = (groups_ & ~(GroupMask(1) << k)) | (GroupMask(any) << k);
      full_ = (full_ & ~(GroupMask(1) << k)) | (GroupMask(all) << k);
    }
  }

  // After a BRK or an ENDIF inside a loop left no lane active: go to the
  // enclosing IF's ELSE/ENDIF if lanes remain in the loop, else to ENDLOOP.
  size_t skip_empty(const Ins& I) const {
    const Frame& lf = stack_[size_t(I.loop_frame)];
    uint32_t remain = 0;
    for (uint32_t l = 0; l < W; ++l) remain |= lf.saved[l] & ~lf.cond[l] & 1u;
    return remain && I.if_exit != UINT32_MAX ? I.if_exit : I.loop_end;
  }

  [[noreturn]] void budget_exceeded(size_t pc) {
    throw MachineError("program '" + name_ + "' level " + std::to_string(level_) +
                       ": instruction budget exceeded at instruction #" + std::to_string(pc) + " (" +
                       std::string(source_[pc].info().mnemonic) + ": " +
                       formats::format_instruction(source_[pc]) + "): a lane ran more than " +
                       std::to_string(options_.instruction_budget) +
                       " instructions; a LOOP probably never ends (raise "
                       "UnitOptions::instruction_budget if it is meant to run longer)");
  }

  void texture(const Ins& I, TextureUnits* tex) {
    auto target = formats::TextureTarget(I.control);
    uint32_t d = uint32_t(formats::texture_target_dims(target));
    float* t = tex_.data();
    float* coord[4];
    float* ddx[4];
    float* ddy[4];
    float* out[4];
    for (uint32_t c = 0; c < 4; ++c) {
      coord[c] = t + size_t(c) * W;
      ddx[c] = t + size_t(4 + c) * W;
      ddy[c] = t + size_t(8 + c) * W;
      out[c] = t + size_t(12 + c) * W;
    }
    float* bias = t + size_t(16) * W;
    const T* a[4];
    fetch(I.s[0], a);
    if (I.op == Opcode::Txp) {
      const T* q = a[d];
      for (uint32_t c = 0; c < 4; ++c)
        if (c < d)
          for (uint32_t l = 0; l < W; ++l) coord[c][l] = static_cast<float>(ops::project(a[c][l], q[l]));
        else
          for (uint32_t l = 0; l < W; ++l) coord[c][l] = static_cast<float>(a[c][l]);
    } else {
      for (uint32_t c = 0; c < 4; ++c)
        for (uint32_t l = 0; l < W; ++l) coord[c][l] = static_cast<float>(a[c][l]);
    }
    LookupArgs args;
    args.lanes = W;
    args.active = mask_.data();
    for (uint32_t c = 0; c < 4; ++c) {
      args.coord[c] = coord[c];
      args.out[c] = out[c];
    }
    if (I.op == Opcode::Txd) {
      const T *gx[4], *gy[4];
      fetch(I.s[1], gx);
      fetch(I.s[2], gy);
      for (uint32_t c = 0; c < 4; ++c)
        for (uint32_t l = 0; l < W; ++l) {
          ddx[c][l] = static_cast<float>(gx[c][l]);
          ddy[c][l] = static_cast<float>(gy[c][l]);
        }
      args.explicit_derivatives = true;
    } else if (fragment_) {
      for (uint32_t c = 0; c < 4; ++c) {
        ops::quad_ddx<W>(coord[c], ddx[c]);
        ops::quad_ddy<W>(coord[c], ddy[c]);
      }
    }
    if (I.op == Opcode::Txd || fragment_)
      for (uint32_t c = 0; c < 4; ++c) {
        args.ddx[c] = ddx[c];
        args.ddy[c] = ddy[c];
      }
    if (I.op == Opcode::Txb) {
      const T* bb[4];
      fetch(I.s[1], bb);
      for (uint32_t l = 0; l < W; ++l) bias[l] = static_cast<float>(bb[0][l]);
      args.bias = bias;
    }
    tex->sample(I.tex_unit, target, args);
    for_lanes([&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T res[4][L];
      for (uint32_t c = 0; c < 4; ++c)
        for (uint32_t i = 0; i < L; ++i) res[c][i] = static_cast<T>(out[c][l0 + i]);
      write_all<L>(I, l0, res);
    });
  }

  template <bool kStats>
  void run_chunk(Batch& b, uint32_t base, uint32_t n, TextureUnits* tex, Stats* st) {
    // Load inputs; clear the outputs and temporaries that could be read or
    // reported before the program writes them (deterministic results).
    for (uint32_t r = 0; r < 4 * ni_; ++r) {
      T* d = row(in_row_ + r);
      const float* s = b.inputs.data() + size_t(r) * b.count + base;
      if constexpr (P::kLoadIsCopy)
        std::memcpy(d, s, n * sizeof(float));
      else
        for (uint32_t l = 0; l < n; ++l) d[l] = P::load(static_cast<T>(s[l]));
      for (uint32_t l = n; l < W; ++l) d[l] = T(0);
    }
    for (uint32_t r : zero_rows_) std::fill(row(r), row(r + 1), T(0));
    if (compacts_) {  // a chunk stopped by the budget may have left lanes moved
      for (uint32_t l = 0; l < W; ++l) perm_[l] = l;
      permuted_ = false;
    }
    for (uint32_t l = 0; l < W; ++l) {
      mask_[l] = l < n ? 1u : 0u;
      live_[l] = (l < n && (b.live.empty() || b.live[base + l] != 0)) ? 1u : 0u;
      killed_[l] = 0;
    }
    update_mask();

    const size_t size = ins_.size();
    const uint64_t budget = options_.instruction_budget;
    uint64_t executed = 0;
    size_t pc = 0;
    while (pc < size) {
      const Ins& I = ins_[pc];
      if (++executed > budget) budget_exceeded(pc);
      if constexpr (kStats) {
        ++st->instructions;
        st->lane_instructions += count_lanes(mask_);
      }
      if (I.handler) {  // decoded_handler's opcodes
        (this->*I.handler)(I);
        ++pc;
        continue;
      }
      switch (I.op) {
        case Opcode::Xpd:
          vector_op<2>(I, [](const auto& a, const auto& bb, auto& o, auto len) {
            for (uint32_t l = 0; l < len; ++l) {
              auto A = [&](int c) { return a[c][l]; };
              auto B = [&](int c) { return bb[c][l]; };
              for (int k = 0; k < 4; ++k) o[k][l] = ops::cross(A, B, k);
            }
          });
          break;
        case Opcode::Rcp: scalar<1>(I, [](T x) { return P::rcp(x); }); break;
        case Opcode::Rsq: scalar<1>(I, [](T x) { return P::rsq(x); }); break;
        case Opcode::Sqrt: scalar<1>(I, [](T x) { return P::sqrt(x); }); break;
        case Opcode::Ex2: scalar<1>(I, [](SourceRows a, T* r, uint32_t lanes) { P::ex2(a[0], r, lanes); }); break;
        case Opcode::Lg2: scalar<1>(I, [](SourceRows a, T* r, uint32_t lanes) { P::lg2(a[0], r, lanes); }); break;
        case Opcode::Sin: scalar<1>(I, [](SourceRows a, T* r, uint32_t lanes) { P::sin(a[0], r, lanes); }); break;
        case Opcode::Cos: scalar<1>(I, [](SourceRows a, T* r, uint32_t lanes) { P::cos(a[0], r, lanes); }); break;
        case Opcode::Pow: scalar<2>(I, [](SourceRows a, T* r, uint32_t lanes) { P::pow(a[0], a[1], r, lanes); }); break;
        case Opcode::Nrm3:
          vector_op<1>(I, [](const auto& a, const auto&, auto& o, auto len) {
            for (uint32_t l = 0; l < len; ++l) {
              auto A = [&](int c) { return a[c][l]; };
              for (int k = 0; k < 4; ++k) o[k][l] = ops::normalize3<P>(A, k);
            }
          });
          break;
        case Opcode::Ddx:
        case Opcode::Ddy: {
          const bool ddx = I.op == Opcode::Ddx;
          vector_op<1>(I, [&](const auto& a, const auto&, auto& o, auto len) {
            constexpr uint32_t L = decltype(len)::value;
            for (uint32_t c = 0; c < 4; ++c) {
              if (!(I.mask >> c & 1)) continue;
              if (ddx)
                ops::quad_ddx<L>(a[c], o[c]);
              else
                ops::quad_ddy<L>(a[c], o[c]);
            }
          });
          break;
        }
        case Opcode::Tex:
        case Opcode::Txp:
        case Opcode::Txb:
        case Opcode::Txd:
          if constexpr (kStats) st->texture_lookups += count_lanes(mask_);
          texture(I, tex);
          break;
        case Opcode::Noise: {
          const int dims = I.control;
          vector_op<1>(I, [&](const auto& a, const auto&, auto& o, auto len) {
            constexpr uint32_t L = decltype(len)::value;
            for (uint32_t c = 0; c < 4; ++c) {
              if (!(I.mask >> c & 1)) continue;
              // The scaled point of every lane first: the noise takes the
              // lanes at once (its arithmetic vectorizes).
              T x[L], y[L], z[L];
              for (uint32_t l = 0; l < L; ++l) {
                const ops::NoisePoint<T> q = ops::noise_point(dims, int(c), a[0][l], a[1][l], a[2][l]);
                x[l] = q.x;
                y[l] = q.y;
                z[l] = q.z;
              }
              P::noise(x, y, z, o[c], L);
            }
          });
          break;
        }
        case Opcode::Kil: {
          const T* a[4];
          fetch(I.s[0], a);
          for (uint32_t l = 0; l < W; ++l) {
            const bool neg = ops::kills(a[0][l], a[1][l], a[2][l], a[3][l]);
            killed_[l] |= (mask_[l] & live_[l] & (neg ? 1u : 0u));
          }
          break;
        }
        case Opcode::If: {
          const T* a[4];
          fetch(I.s[0], a);
          Frame& f = stack_[size_t(I.frame)];
          f.saved = mask_;
          for (uint32_t l = 0; l < W; ++l) f.cond[l] = mask_[l] & (ops::is_true(a[0][l]) ? 1u : 0u);
          mask_ = f.cond;
          update_mask();
          if (!groups_) {
            pc = I.jump;  // run the ELSE or ENDIF
            continue;
          }
          break;
        }
        case Opcode::Else: {
          const Frame& f = stack_[size_t(I.frame)];
          if (I.loop_frame >= 0) {
            const Mask& gone = stack_[size_t(I.loop_frame)].cond;
            for (uint32_t l = 0; l < W; ++l) mask_[l] = f.saved[l] & ~f.cond[l] & ~gone[l] & 1u;
          } else {
            for (uint32_t l = 0; l < W; ++l) mask_[l] = f.saved[l] & ~f.cond[l] & 1u;
          }
          update_mask();
          if (!groups_) {
            pc = I.jump;  // run the ENDIF
            continue;
          }
          break;
        }
        case Opcode::Endif: {
          const Frame& f = stack_[size_t(I.frame)];
          if (I.loop_frame >= 0) {
            const Mask& gone = stack_[size_t(I.loop_frame)].cond;
            for (uint32_t l = 0; l < W; ++l) mask_[l] = f.saved[l] & ~gone[l] & 1u;
            update_mask();
            if (!groups_) {
              pc = skip_empty(I);
              continue;
            }
          } else {
            mask_ = f.saved;
            update_mask();
          }
          break;
        }
        case Opcode::Loop: {
          Frame& f = stack_[size_t(I.frame)];
          f.saved = mask_;
          f.cond.fill(0);
          if (I.compact) in_loop_ = uint32_t(count_lanes(mask_));
          break;
        }
        case Opcode::Brk: {
          const T* a[4];
          fetch(I.s[0], a);
          Mask& gone = stack_[size_t(I.frame)].cond;
          // Only lanes of active groups can leave.
          const GroupMask before = groups_;
          for (GroupMask g = before; g; g &= g - 1) {
            const uint32_t l0 = uint32_t(std::countr_zero(g)) * G;
            uint32_t leave[G];  // a local: the loops below cannot alias
            for (uint32_t i = 0; i < G; ++i) leave[i] = mask_[l0 + i] & (ops::is_true(a[0][l0 + i]) ? 1u : 0u);
            for (uint32_t i = 0; i < G; ++i) gone[l0 + i] |= leave[i];
            for (uint32_t i = 0; i < G; ++i) mask_[l0 + i] &= ~leave[i];
            if (I.frame == 0)  // leaving the outermost loop (counted for compact_loop_lanes)
              for (uint32_t i = 0; i < G; ++i) in_loop_ -= leave[i];
          }
          update_mask(before);
          if (!groups_) {
            pc = skip_empty(I);
            continue;
          }
          break;
        }
        case Opcode::Endloop: {
          if (groups_) {
            if (I.compact) compact_loop_lanes();
            pc = I.jump;
            continue;
          }
          if (I.compact && permuted_) restore_lane_order();
          mask_ = stack_[size_t(I.frame)].saved;
          update_mask();
          break;
        }
        default:  // decoded handlers run the per-component ops and dot
          break;  // products; host-only opcodes never reach a level program
      }
      ++pc;
    }

    // Outputs of live, surviving lanes go back to the batch: a blend that
    // stores every lane (the others get their own value back), or a copy
    // when every lane is live and survived.
    uint32_t keep[W];
    uint32_t all = 1;
    for (uint32_t l = 0; l < n; ++l) {
      keep[l] = 0u - (live_[l] & ~killed_[l] & 1u);
      all &= keep[l] & 1u;
    }
    for (uint32_t r = 0; r < 4 * no_; ++r) {
      const T* s = row(out_row_ + r);
      float* d = b.outputs.data() + size_t(r) * b.count + base;
      if constexpr (std::is_same_v<T, float>)
        if (all) {
          std::memcpy(d, s, n * sizeof(float));
          continue;
        }
      for (uint32_t l = 0; l < n; ++l) {
        const uint32_t v = std::bit_cast<uint32_t>(static_cast<float>(s[l])), old = std::bit_cast<uint32_t>(d[l]);
        d[l] = std::bit_cast<float>((v & keep[l]) | (old & ~keep[l]));
      }
    }
    uint64_t kills = 0;
    for (uint32_t l = 0; l < n; ++l) {
      b.killed[base + l] = uint8_t(killed_[l]);
      kills += killed_[l];
    }
    if constexpr (kStats) {
      ++st->batches;
      st->lanes += n;
      st->lanes_killed += kills;
    }
  }

  std::string name_;
  uint32_t level_;
  UnitOptions options_;
  bool fragment_;
  bool uses_textures_ = false;
  bool compacts_ = false;  // some loop regroups its lanes
  uint32_t ni_ = 0, no_ = 0, nt_ = 0, nc_ = 0;
  uint32_t in_row_ = 0, out_row_ = 0, temp_row_ = 0, const_row_ = 0, scratch_row_ = 0;
  std::vector<uint32_t> consts_;  // constant register of each broadcast slot
  std::vector<uint32_t> zero_rows_;  // output and temporary rows cleared per run
  std::vector<T> regs_;
  std::vector<float> tex_;
  std::vector<Ins> ins_;
  std::vector<Instruction> source_;
  std::vector<Frame> stack_;
  Mask mask_{}, live_{}, killed_{};
  // Lane regrouping in loops (compact_loop_lanes): perm_[position] is the
  // lane whose state is at that position while permuted_.
  std::array<uint32_t, W> perm_{};
  bool permuted_ = false;
  uint32_t in_loop_ = 0;  // lanes still in the compacting loop being run
  static constexpr GroupMask kAllGroups = W / G == 64 ? ~GroupMask(0) : (GroupMask(1) << (W / G)) - 1;
  GroupMask groups_ = 0;  // bit g: group g (lanes gG .. gG+G-1) has an active lane
  GroupMask full_ = 0;    // bit g: every lane of group g is active
  std::array<Bits, W> select_{};  // mask_ as all-ones / all-zeros words of T's width
};

}  // namespace

class ShaderUnit::Impl {
 public:
  std::string name;
  uint32_t level = 0;
  Precision precision = Precision::Accurate;
  uint32_t inputs = 0, outputs = 0;
  size_t constants = 0;
  bool uses_textures = false;
  std::unique_ptr<ExecBase> exec;
};

ShaderUnit::ShaderUnit(const formats::Module& m, uint32_t level, std::string name, Precision precision,
                       UnitOptions options)
    : impl_(std::make_unique<Impl>()) {
  const formats::Level* lvl = nullptr;
  for (const formats::Level& l : m.levels)
    if (l.level == level) lvl = &l;
  if (!lvl)
    throw std::invalid_argument("program '" + name + "' has no level " + std::to_string(level));
  impl_->level = level;
  impl_->precision = precision;
  impl_->inputs = uint32_t(lvl->inputs.params.size());
  impl_->outputs = uint32_t(lvl->outputs.params.size());
  impl_->constants = m.constants.size();
  auto make = [&](auto policy) {
    using Pol = decltype(policy);
    auto e = std::make_unique<Executor<Pol>>(m, *lvl, name, options);
    impl_->uses_textures = e->uses_textures();
    impl_->exec = std::move(e);
  };
  switch (precision) {
    case Precision::Reference: make(formats::modes::Reference{}); break;
    case Precision::Accurate: make(formats::modes::Accurate{}); break;
    case Precision::Fast: make(formats::modes::Fast{}); break;
    case Precision::Half: make(formats::modes::Half{}); break;
  }
  impl_->name = std::move(name);
}

ShaderUnit::~ShaderUnit() = default;
ShaderUnit::ShaderUnit(ShaderUnit&&) noexcept = default;
ShaderUnit& ShaderUnit::operator=(ShaderUnit&&) noexcept = default;

void ShaderUnit::run(Batch& batch, std::span<const formats::Vec4> constants, TextureUnits* textures,
                     Stats* stats) {
  const Impl& p = *impl_;
  if (batch.input_regs != p.inputs || batch.output_regs != p.outputs ||
      batch.inputs.size() != size_t(p.inputs) * 4 * batch.count ||
      batch.outputs.size() != size_t(p.outputs) * 4 * batch.count ||
      (!batch.live.empty() && batch.live.size() != batch.count))
    throw std::invalid_argument("program '" + p.name + "' level " + std::to_string(p.level) + " takes " +
                                std::to_string(p.inputs) + " input and " + std::to_string(p.outputs) +
                                " output registers; the batch is shaped for another program "
                                "(use Batch::resize)");
  if (constants.size() < p.constants)
    throw std::invalid_argument("program '" + p.name + "' reads " + std::to_string(p.constants) +
                                " constant registers, but " + std::to_string(constants.size()) +
                                " were given");
  impl_->exec->run(batch, constants, textures, stats);
}

const std::string& ShaderUnit::name() const { return impl_->name; }
uint32_t ShaderUnit::level() const { return impl_->level; }
Precision ShaderUnit::precision() const { return impl_->precision; }
uint32_t ShaderUnit::input_count() const { return impl_->inputs; }
uint32_t ShaderUnit::output_count() const { return impl_->outputs; }
bool ShaderUnit::uses_textures() const { return impl_->uses_textures; }

}  // namespace smash
