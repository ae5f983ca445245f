// The interpreter's handlers for the opcodes that change lanes rather than
// registers: classes Control (IF/ELSE/ENDIF, LOOP/BRK/ENDLOOP under the
// execution mask stack, SPEC 7.5) and Effect (KIL), and the regrouping of
// lanes at a loop's back edge.
//
// A body no lane enters is skipped; a LOOP ends when no lane is left in it.
// KIL demotes a lane: it goes on computing (so the derivatives of its quad
// stay defined) but its outputs are never written and it is reported
// killed.
#pragma once

#include <string>
#include <utility>

#include "smash/machine_error.h"
#include "unit/chunk_state.h"

namespace smash::interpreter {

// ---- lane regrouping (compacting_loops) ------------------------------------

template <class P> void swap_lanes(ChunkState<P>& m, uint32_t a, uint32_t b) {
  for (uint32_t r = 0; r < m.lane_rows; ++r) std::swap(m.regs[size_t(r) * W + a], m.regs[size_t(r) * W + b]);
  for (Mask* x : {&m.mask, &m.live, &m.killed, &m.stack[0].saved, &m.stack[0].cond}) std::swap((*x)[a], (*x)[b]);
  std::swap(m.perm[a], m.perm[b]);
}

// At a compacting loop's back edge: when the lanes still in the loop fit
// in fewer groups than they occupy, the fullest groups keep their lanes
// and take the others' into their holes.
template <class P> void compact_loop_lanes(ChunkState<P>& m) {
  const uint32_t have = uint32_t(std::popcount(m.groups));
  const uint32_t need = (m.in_loop + G - 1) / G;
  if (need >= have) return;
  constexpr uint32_t NG = W / G;
  uint32_t count[NG] = {};
  for (GroupMask g = m.groups; g; g &= g - 1) {
    const uint32_t k = uint32_t(std::countr_zero(g));
    for (uint32_t i = 0; i < G; ++i) count[k] += m.mask[k * G + i];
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
    while (hole < W && !((keep >> (hole / G) & 1) && !m.mask[hole])) ++hole;
    while (lane < W && !(!(keep >> (lane / G) & 1) && m.mask[lane])) ++lane;
    if (hole == W || lane == W) break;
    swap_lanes(m, hole, lane);
  }
  m.permuted = true;
  m.update_mask();
}

// When the loop ends: every lane's state back at its own position (only
// the positions that hold another lane's state move).
template <class P> void restore_lane_order(ChunkState<P>& m) {
  using T = typename P::T;
  uint32_t moved[W], n = 0;
  for (uint32_t p = 0; p < W; ++p)
    if (m.perm[p] != p) moved[n++] = p;
  T tmp[W];
  for (uint32_t r = 0; r < m.lane_rows; ++r) {
    T* x = m.row(r);
    for (uint32_t k = 0; k < n; ++k) tmp[k] = x[moved[k]];
    for (uint32_t k = 0; k < n; ++k) x[m.perm[moved[k]]] = tmp[k];
  }
  for (Mask* x : {&m.live, &m.killed, &m.stack[0].saved, &m.stack[0].cond}) {
    uint32_t t[W];
    for (uint32_t k = 0; k < n; ++k) t[k] = (*x)[moved[k]];
    for (uint32_t k = 0; k < n; ++k) (*x)[m.perm[moved[k]]] = t[k];
  }
  for (uint32_t p = 0; p < W; ++p) m.perm[p] = p;
  m.permuted = false;
}

// ---- Control ------------------------------------------------------------------

template <class P> size_t take_if(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  const typename P::T* a[4];
  fetch(I.s[0], a);
  Frame& f = m.stack[size_t(I.frame)];
  f.saved = m.mask;
  for (uint32_t l = 0; l < W; ++l) f.cond[l] = m.mask[l] & (formats::ops::is_true(a[0][l]) ? 1u : 0u);
  m.mask = f.cond;
  m.update_mask();
  return m.groups ? pc + 1 : I.jump;  // no lane took it: run the ELSE or ENDIF
}

template <class P> size_t take_else(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  const Frame& f = m.stack[size_t(I.frame)];
  if (I.loop_frame >= 0) {
    const Mask& gone = m.stack[size_t(I.loop_frame)].cond;
    for (uint32_t l = 0; l < W; ++l) m.mask[l] = f.saved[l] & ~f.cond[l] & ~gone[l] & 1u;
  } else {
    for (uint32_t l = 0; l < W; ++l) m.mask[l] = f.saved[l] & ~f.cond[l] & 1u;
  }
  m.update_mask();
  return m.groups ? pc + 1 : I.jump;  // no lane takes it: run the ENDIF
}

template <class P> size_t close_if(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  const Frame& f = m.stack[size_t(I.frame)];
  if (I.loop_frame < 0) {
    m.mask = f.saved;
    m.update_mask();
    return pc + 1;
  }
  const Mask& gone = m.stack[size_t(I.loop_frame)].cond;
  for (uint32_t l = 0; l < W; ++l) m.mask[l] = f.saved[l] & ~gone[l] & 1u;
  m.update_mask();
  return m.groups ? pc + 1 : m.skip_empty(I);
}

template <class P> size_t enter_loop(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  Frame& f = m.stack[size_t(I.frame)];
  f.saved = m.mask;
  f.cond.fill(0);
  if (I.compact) m.in_loop = uint32_t(count_lanes(m.mask));
  return pc + 1;
}

template <class P> size_t break_loop(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  const typename P::T* a[4];
  fetch(I.s[0], a);
  Mask& gone = m.stack[size_t(I.frame)].cond;
  // Only lanes of active groups can leave.
  const GroupMask before = m.groups;
  for (GroupMask g = before; g; g &= g - 1) {
    const uint32_t l0 = uint32_t(std::countr_zero(g)) * G;
    uint32_t leave[G];  // a local: the loops below cannot alias
    for (uint32_t i = 0; i < G; ++i) leave[i] = m.mask[l0 + i] & (formats::ops::is_true(a[0][l0 + i]) ? 1u : 0u);
    for (uint32_t i = 0; i < G; ++i) gone[l0 + i] |= leave[i];
    for (uint32_t i = 0; i < G; ++i) m.mask[l0 + i] &= ~leave[i];
    if (I.frame == 0)  // leaving the outermost loop (counted for compact_loop_lanes)
      for (uint32_t i = 0; i < G; ++i) m.in_loop -= leave[i];
  }
  m.update_mask(before);
  return m.groups ? pc + 1 : m.skip_empty(I);
}

template <class P> size_t repeat_loop(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  if (m.groups) {
    if (I.compact) compact_loop_lanes(m);
    return I.jump;
  }
  if (I.compact && m.permuted) restore_lane_order(m);
  m.mask = m.stack[size_t(I.frame)].saved;
  m.update_mask();
  return pc + 1;
}

// ---- Effect -------------------------------------------------------------------

template <class P> size_t kill_lanes(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  const typename P::T* a[4];
  fetch(I.s[0], a);
  for (uint32_t l = 0; l < W; ++l) {
    const bool neg = formats::ops::kills(a[0][l], a[1][l], a[2][l], a[3][l]);
    m.killed[l] |= (m.mask[l] & m.live[l] & (neg ? 1u : 0u));
  }
  return pc + 1;
}

// ---- Matrix: the host program's opcodes, which a validated level program
// never holds (formats::read_smb refuses them there).
template <class P> size_t host_only(ChunkState<P>&, const BoundInstruction<P>&, size_t pc) {
  throw MachineError("instruction #" + std::to_string(pc) + " is a host-program opcode, which a level cannot run");
}

}  // namespace smash::interpreter
