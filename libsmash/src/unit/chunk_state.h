// The interpreter's machine state while it runs one chunk of lanes, the
// decoded instructions bound to it, and the lane-group primitives every
// handler is built from.
//
// Registers are rows of W lanes (decoded_program.h's layout). Arithmetic
// runs over lane ranges of a compile-time length L: blocks of kFullBlock
// lanes when every lane of the chunk is active, else each group of G lanes
// that holds an active lane, so a loop that most lanes have left costs only
// the groups still in it. Every kernel loads its operands into local
// arrays, computes, then writes back under the write mask and the execution
// mask, so it cannot read what it writes (no aliasing for the vectorizer to
// fear, no swizzle hazards) and its loops have fixed trip counts. The
// blocks are smaller than the chunk: a kernel's local arrays of a whole
// 128-lane chunk made the 4-component instructions slower (bench_scaling's
// length series) than blocks of 64.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "formats/semantics/ops.h"
#include "smash/shader_unit.h"
#include "smash/texture_units.h"
#include "unit/decoded_program.h"

// The per-lane-range helpers must inline into their kernels: a call per
// group of lanes costs more than the group's arithmetic.
#if defined(__GNUC__)
#define SMASH_INLINE [[gnu::always_inline]] inline
#define SMASH_INLINE_LAMBDA __attribute__((always_inline))
#else
#define SMASH_INLINE inline
#define SMASH_INLINE_LAMBDA
#endif

namespace smash::interpreter {

constexpr uint32_t W = kBatchWidth;
// Lanes per group: two quads, and one AVX register of floats.
constexpr uint32_t G = 8;
// Lanes per kernel call when the whole chunk is active.
constexpr uint32_t kFullBlock = 64;
static_assert(W % G == 0 && W / G <= 64 && G % 4 == 0);
static_assert(W % kFullBlock == 0 && kFullBlock % G == 0 && kFullBlock > G);
// Bit g: group g (lanes gG .. gG+G-1).
using GroupMask = uint64_t;
// Per lane: 1 or 0.
using Mask = std::array<uint32_t, W>;

inline uint64_t count_lanes(const Mask& m) {
  uint64_t n = 0;
  for (uint32_t l = 0; l < W; ++l) n += m[l];
  return n;
}

// One IF or LOOP level of the execution mask stack.
struct Frame {
  Mask saved{};
  Mask cond{};  // IF: the lanes that took it; LOOP: the lanes that left it
};

template <class P> struct ChunkState;
template <class P> struct BoundInstruction;
// Runs instruction `pc` and returns the next one to run.
template <class P> using Handler = size_t (*)(ChunkState<P>&, const BoundInstruction<P>&, size_t pc);

template <class P> struct BoundSource {
  using T = typename P::T;
  using Bits = formats::ops::Bits<T>;
  const T* p[4] = {};  // row of each swizzled component
  T* scratch[4] = {};  // where whole-chunk reads apply the modifiers
  bool neg = false, abs = false;
  // The modifiers as bit operations on T's bits: (x & keep) ^ flip is |x|
  // when abs, then its negation when neg (both exact, NaN included).
  Bits keep = ~Bits(0), flip = 0;
  uint8_t need = 0xF;  // components read
};

// A DecodedInstruction with its operands as pointers into one worker's
// rows and the handler that runs it.
template <class P> struct BoundInstruction {
  using T = typename P::T;
  Handler<P> handler = nullptr;
  uint8_t control = 0;
  uint8_t mask = 0xF;
  int8_t single = -1;
  bool plain = true;
  bool unmasked = false;
  bool compact = false;
  bool reads_quad = false;
  bool live_lanes_only = false;
  T* dst[4] = {};
  BoundSource<P> s[3];
  uint8_t nsrc = 0;
  uint32_t tex_unit = 0;
  uint32_t jump = 0;
  int32_t frame = -1, loop_frame = -1;
  uint32_t if_exit = kNoInstruction, loop_end = kNoInstruction;
};

template <class P> struct ChunkState {
  using T = typename P::T;
  using Bits = formats::ops::Bits<T>;
  static constexpr GroupMask kAllGroups = W / G == 64 ? ~GroupMask(0) : (GroupMask(1) << (W / G)) - 1;

  std::vector<T> regs;
  uint32_t lane_rows = 0;  // rows [0, lane_rows) hold per-lane state (inputs, outputs, temporaries)
  // A lookup's rows: coordinates (4), d/dx (4), d/dy (4), results (4), bias.
  std::vector<float> lookup = std::vector<float>(size_t(17) * W, 0.0f);
  std::vector<Frame> stack;
  Mask mask{}, live{}, killed{};
  // Lane regrouping in loops (compact_loop_lanes): perm[position] is the
  // lane whose state is at that position while permuted.
  std::array<uint32_t, W> perm{};
  bool permuted = false;
  uint32_t in_loop = 0;   // lanes still in the compacting loop being run
  GroupMask groups = 0;   // bit g: group g has an active lane
  GroupMask full = 0;     // bit g: every lane of group g is active
  // Active lanes, kept by update_mask: the statistics and the per-draw work
  // budget add it at every instruction, so it must not cost a count of W
  // lanes each time.
  uint32_t active = 0;
  std::array<uint32_t, W / G> group_active{};
  std::array<Bits, W> select{};  // mask as all-ones / all-zeros words of T's width
  TextureUnits* textures = nullptr;
  Stats* stats = nullptr;  // when the run gathers statistics

  T* row(uint32_t r) { return regs.data() + size_t(r) * W; }

  // Recomputes the group bits and blend words of the groups in `changed`
  // (the others' lanes must be as they were).
  void update_mask(GroupMask changed = kAllGroups) {
    for (GroupMask g = changed; g; g &= g - 1) {
      const uint32_t k = uint32_t(std::countr_zero(g)), l0 = k * G;
      uint32_t any = 0, all = 1, count = 0;
      for (uint32_t i = 0; i < G; ++i) {
        any |= mask[l0 + i];
        all &= mask[l0 + i];
        count += mask[l0 + i];
        select[l0 + i] = Bits(0) - Bits(mask[l0 + i]);
      }
      active = active - group_active[k] + count;
      group_active[k] = count;
      groups = (groups & ~(GroupMask(1) << k)) | (GroupMask(any) << k);
      full = (full & ~(GroupMask(1) << k)) | (GroupMask(all) << k);
    }
  }

  // After a BRK or an ENDIF inside a loop left no lane active: go to the
  // enclosing IF's ELSE/ENDIF if lanes remain in the loop, else to ENDLOOP.
  size_t skip_empty(const BoundInstruction<P>& I) const {
    const Frame& lf = stack[size_t(I.loop_frame)];
    uint32_t remain = 0;
    for (uint32_t l = 0; l < W; ++l) remain |= lf.saved[l] & ~lf.cond[l] & 1u;
    return remain && I.if_exit != kNoInstruction ? I.if_exit : I.loop_end;
  }
};

// k(l0, integral_constant<L>) over the active lane ranges.
template <class P, class K> SMASH_INLINE void for_lanes(const ChunkState<P>& m, K&& k) {
  if (m.full == ChunkState<P>::kAllGroups) {
    for (uint32_t l0 = 0; l0 < W; l0 += kFullBlock) k(l0, std::integral_constant<uint32_t, kFullBlock>{});
    return;
  }
  for (GroupMask g = m.groups; g; g &= g - 1) k(uint32_t(std::countr_zero(g)) * G, std::integral_constant<uint32_t, G>{});
}

// Component c of source s at lanes [l0, l0 + L), modifiers applied: the
// register row itself when there are none, else a copy in buf.
template <uint32_t L, class P>
SMASH_INLINE const typename P::T* load_source(const BoundSource<P>& s, int c, uint32_t l0, typename P::T* buf) {
  const typename P::T* x = s.p[c] + l0;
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
template <uint32_t L, class P>
SMASH_INLINE void write_lanes(const ChunkState<P>& m, const BoundInstruction<P>& I, uint32_t c, uint32_t l0,
                              const typename P::T* r) {
  using T = typename P::T;
  using Bits = typename ChunkState<P>::Bits;
  T* d = I.dst[c] + l0;
  if constexpr (L == kFullBlock) {
    for (uint32_t i = 0; i < L; ++i) d[i] = P::store(r[i]);
  } else if (I.unmasked) {
    for (uint32_t i = 0; i < L; ++i) d[i] = P::store(r[i]);
  } else {
    // A bitwise blend: the form of a select the vectorizer always takes.
    const Bits* sel = m.select.data() + l0;
    for (uint32_t i = 0; i < L; ++i) {
      const Bits v = std::bit_cast<Bits>(P::store(r[i])), old = std::bit_cast<Bits>(d[i]);
      d[i] = std::bit_cast<T>((v & sel[i]) | (old & ~sel[i]));
    }
  }
}
template <uint32_t L, class P>
SMASH_INLINE void write_all(const ChunkState<P>& m, const BoundInstruction<P>& I, uint32_t l0,
                            const typename P::T (*res)[L]) {
  for (uint32_t c = 0; c < 4; ++c)
    if (I.mask >> c & 1) write_lanes<L>(m, I, c, l0, res[c]);
}
// Scalar results: r into every component of the write mask.
template <uint32_t L, class P>
SMASH_INLINE void write_replicated(const ChunkState<P>& m, const BoundInstruction<P>& I, uint32_t l0,
                                   const typename P::T* r) {
  for (uint32_t c = 0; c < 4; ++c)
    if (I.mask >> c & 1) write_lanes<L>(m, I, c, l0, r);
}

// Whole-chunk source access with modifiers applied into scratch rows
// (control flow, KIL and texture lookups: W lanes, no write-back).
template <class P> void fetch(const BoundSource<P>& s, const typename P::T* out[4]) {
  if (!s.neg && !s.abs) {
    for (int c = 0; c < 4; ++c) out[c] = s.p[c];
    return;
  }
  for (int c = 0; c < 4; ++c) out[c] = s.need >> c & 1 ? load_source<W>(s, c, 0, s.scratch[c]) : s.scratch[c];
}

}  // namespace smash::interpreter
