// What the C++ that `shc native` writes for a SMASH program is built from
// (docs/native.md): one gang of N lanes in structure-of-arrays form, its
// execution mask, and the runtime table. The emitter
// (libsmash/src/native/emit.cpp) writes each instruction as loops over the
// gang's lanes that call formats/semantics (ops.h, modes.h, scalar.h), the
// same definitions the interpreter calls, so the two engines agree bit for
// bit by construction; the control flow follows the interpreter's handlers
// (libsmash/src/unit/control_handlers.h) lane for lane.
//
// Only generated code includes this header, in a translation unit of its
// own: it defines the out-of-line functions of formats/semantics/math.h as
// calls into the runtime table.
#pragma once

#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "formats/isa.h"
#include "formats/native/abi.h"
#include "formats/semantics/modes.h"
#include "formats/semantics/ops.h"
#include "formats/semantics/scalar.h"

namespace formats::native {

// Set by the entry point before any run; the same table for every call.
inline std::atomic<const smash_native_runtime*> g_runtime{nullptr};
inline const smash_native_runtime& rt() { return *g_runtime.load(std::memory_order_relaxed); }

// The gang's execution state. mask/live/killed are 1 or 0 per lane (as
// the interpreter's), sel the mask as all-ones words of T's width (the
// blend of a masked write).
template <class M, uint32_t N> struct Gang {
  using T = typename M::T;
  using B = ops::Bits<T>;
  uint32_t mask[N];
  uint32_t live[N];
  uint32_t killed[N];
  B sel[N];
  uint32_t active = 0;  // lanes in the mask

  void update() {
    uint32_t a = 0;
    for (uint32_t i = 0; i < N; ++i) {
      sel[i] = B(0) - B(mask[i]);
      a += mask[i];
    }
    active = a;
  }
  // Lanes [0, n) run; live lanes as the batch says (null: all).
  void begin(uint32_t n, const uint8_t* live_bytes) {
    if (n == N && live_bytes) {  // a whole gang with live flags: the loop vectorizes
      for (uint32_t i = 0; i < N; ++i) {
        mask[i] = 1u;
        live[i] = live_bytes[i] != 0 ? 1u : 0u;
        killed[i] = 0;
      }
      update();
      return;
    }
    for (uint32_t i = 0; i < N; ++i) {
      mask[i] = i < n ? 1u : 0u;
      live[i] = i < n && (!live_bytes || live_bytes[i] != 0) ? 1u : 0u;
      killed[i] = 0;
    }
    update();
  }
  // Lane i's register after a masked write of r over old: M::store(r)
  // where the lane is active, old where not (a bitwise select).
  T put(uint32_t i, T r, T old) const {
    const B v = std::bit_cast<B>(M::store(r)), o = std::bit_cast<B>(old);
    return std::bit_cast<T>((v & sel[i]) | (o & ~sel[i]));
  }
  // d = M::store(r) where the lane is active, d where not.
  void write(T* d, const T* r) const {
    for (uint32_t i = 0; i < N; ++i) d[i] = put(i, r[i], d[i]);
  }
  // d = M::store(r) in every lane: a write no lane outside the mask can
  // tell from a masked one (the interpreter's unmasked_writes analysis).
  void write_all_lanes(T* d, const T* r) const {
    for (uint32_t i = 0; i < N; ++i) d[i] = M::store(r[i]);
  }
  // update() for lane i alone: its blend mask; returns whether it is in
  // the mask (the caller sums these into active, in a loop of its own).
  uint32_t lane_update(uint32_t i) {
    sel[i] = B(0) - B(mask[i]);
    return mask[i];
  }
  void assign(const uint32_t* m) {
    for (uint32_t i = 0; i < N; ++i) mask[i] = m[i];
    update();
  }
};

// What an instruction reads from a register that an earlier instruction
// of the same loop over lanes wrote without the mask: `raw`, the value
// before M::store, where M's store only makes a NaN canonical (accurate,
// reference; fast's is a copy), else `stored`. No fusable opcode's result
// depends on a NaN's sign or payload, only on whether it is one
// (modes.h, Fast), and the reader's own store makes its result canonical,
// so both give the same bits; `raw` keeps the canonical NaN select out of
// the chain of dependent operations (docs/native.md, "Loops"). Every mode
// whose store does not round a number (ops::StoreRounds: half's does).
template <class M> inline constexpr bool kStoreOnlyCanonicalizesNaN = !ops::StoreRounds<M>;
template <class M> inline typename M::T reread(typename M::T raw, typename M::T stored) {
  if constexpr (kStoreOnlyCanonicalizesNaN<M>)
    return raw;
  else
    return stored;
}

// One input row of a gang: lanes [0, n) loaded (M::load), the rest 0.
// (A register row and a batch row never overlap: __restrict spares the
// loops their overlap checks.)
template <class M, uint32_t N>
inline void load_row(typename M::T* __restrict d, const float* __restrict s, uint32_t n) {
  using T = typename M::T;
  if (n == N) {  // a whole gang (all but a batch's last): a loop of constant length, vectorized
    for (uint32_t i = 0; i < N; ++i) d[i] = M::load(static_cast<T>(s[i]));
    return;
  }
  for (uint32_t i = 0; i < N; ++i) d[i] = i < n ? M::load(static_cast<T>(s[i])) : T(0);
}
// One output row back to the batch: lanes [0, n) that are live and not
// killed (as the value leaves the machine, modes::leave); the others keep
// the batch's value.
template <class M, uint32_t N>
inline void store_row(float* __restrict d, const typename M::T* __restrict s, const uint32_t* __restrict keep,
                      uint32_t n) {
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t v = std::bit_cast<uint32_t>(modes::leave(static_cast<float>(s[i]))),
                   old = std::bit_cast<uint32_t>(d[i]);
    d[i] = std::bit_cast<float>((v & keep[i]) | (old & ~keep[i]));
  }
}

// The start and the end of a gang in a level's run function, out of line:
// an object then holds one copy of them per mode and row count, not one
// per level function, and the compiler's time for the differential tests'
// objects (many small level functions) fell by about a quarter
// (docs/native.md, "Build cost"). Each runs once per gang; the row counts
// are template arguments so that their loops have constant bounds, as
// inline.
//
// begin_gang: rows [0, InRows) of R (the inputs) loaded from the batch
// for lanes [0, n), the mask begun (lanes [0, n), live as the batch says).
// (The generated code zeroes the other rows itself: here the compiler
// made that a call of memset per row.)
template <class M, uint32_t N, uint32_t InRows>
[[gnu::noinline]] void begin_gang(typename M::T (*R)[N], Gang<M, N>& g, const smash_native_run* run, uint32_t base,
                                  uint32_t n) {
  for (uint32_t r = 0; r < InRows; ++r) load_row<M, N>(R[r], run->inputs + size_t(r) * run->count + base, n);
  g.begin(n, run->live ? run->live + base : nullptr);
}
// end_gang: the OutRows rows from `out` (the outputs) back to the batch
// for the lanes that are live and not killed, the killed flags written;
// returns the lanes killed.
template <class M, uint32_t N, uint32_t OutRows>
[[gnu::noinline]] uint64_t end_gang(const typename M::T (*out)[N], const Gang<M, N>& g, smash_native_run* run,
                                    uint32_t base, uint32_t n) {
  // `lanes`: n, or N as a constant for a whole gang, so that its loops vectorize.
  const auto finish = [&](auto lanes) {
    uint32_t keep[N];
    for (uint32_t i = 0; i < uint32_t(lanes); ++i) keep[i] = 0u - (g.live[i] & ~g.killed[i] & 1u);
    for (uint32_t r = 0; r < OutRows; ++r)
      store_row<M, N>(run->outputs + size_t(r) * run->count + base, out[r], keep, uint32_t(lanes));
    uint32_t kills = 0;
    for (uint32_t i = 0; i < uint32_t(lanes); ++i) {
      run->killed[base + i] = uint8_t(g.killed[i]);
      kills += g.killed[i];
    }
    return uint64_t(kills);
  };
  if (n == N) return finish(std::integral_constant<uint32_t, N>{});
  return finish(n);
}

// After a BRK or ENDIF inside a loop left no lane active: whether lanes
// remain in the loop (frame `saved` minus the lanes that left, `gone`).
template <uint32_t N> inline bool lanes_remain(const uint32_t* saved, const uint32_t* gone) {
  uint32_t r = 0;
  for (uint32_t i = 0; i < N; ++i) r |= saved[i] & ~gone[i] & 1u;
  return r != 0;
}

}  // namespace formats::native

// formats/semantics/math.h's out-of-line functions, through the runtime:
// the machine code that computes them is the runtime's own. (exp2_fast,
// log2_fast and pow_fast are inline, fast_math.h: the generated code
// computes them itself, with the same bits.) Inline, because an object's
// translation units (smash/native.h, generate_sources) each include them.
namespace formats::math {
inline float rcp_accurate(float x) { return native::rt().rcp_accurate(x); }
inline float rsqrt_accurate(float x) { return native::rt().rsqrt_accurate(x); }
inline float sqrt_accurate(float x) { return native::rt().sqrt_accurate(x); }
inline float exp2_accurate(float x) { return native::rt().exp2_accurate(x); }
inline float log2_accurate(float x) { return native::rt().log2_accurate(x); }
inline float pow_accurate(float x, float y) { return native::rt().pow_accurate(x, y); }
inline float sin_accurate(float x) { return native::rt().sin_accurate(x); }
inline float cos_accurate(float x) { return native::rt().cos_accurate(x); }
inline void exp2_accurate(const float* x, float* out, std::size_t n) { native::rt().exp2_accurate_n(x, out, n); }
inline void log2_accurate(const float* x, float* out, std::size_t n) { native::rt().log2_accurate_n(x, out, n); }
inline void pow_accurate(const float* x, const float* y, float* out, std::size_t n) {
  native::rt().pow_accurate_n(x, y, out, n);
}
inline void sin_accurate(const float* x, float* out, std::size_t n) { native::rt().sin_accurate_n(x, out, n); }
inline void cos_accurate(const float* x, float* out, std::size_t n) { native::rt().cos_accurate_n(x, out, n); }
inline float sin_fast(float x) { return native::rt().sin_fast(x); }
inline float cos_fast(float x) { return native::rt().cos_fast(x); }
inline float perlin_noise(float x, float y, float z) { return native::rt().perlin_noise_f(x, y, z); }
inline double perlin_noise(double x, double y, double z) { return native::rt().perlin_noise_d(x, y, z); }
inline void perlin_noise(const float* x, const float* y, const float* z, float* out, std::size_t n) {
  native::rt().perlin_noise_fn(x, y, z, out, n);
}
inline void perlin_noise(const double* x, const double* y, const double* z, double* out, std::size_t n) {
  native::rt().perlin_noise_dn(x, y, z, out, n);
}
}  // namespace formats::math
