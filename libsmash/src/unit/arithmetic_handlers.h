// The interpreter's handlers for the opcodes that compute a value: classes
// PerComponent, Scalar, Dot, Vec3, Quad and Noise of isa.def. Each applies
// formats/semantics' definition (ops.h, the mode P) over lane ranges; none
// does arithmetic of its own. handler_table.h picks one per instruction.
#pragma once

#include <type_traits>

#include "formats/isa.h"
#include "formats/semantics/scalar.h"
#include "unit/chunk_state.h"

namespace smash::interpreter {

namespace ops = formats::ops;

// r[i] = f(a[0][off + i], ...) for i < L (r is a local: no aliasing),
// through F's own form over rows where it has one (fast's fused MAD).
template <uint32_t L, int NS, class F, class T> SMASH_INLINE void apply(F f, const T* const* a, uint32_t off, T* r) {
  if constexpr (NS == 3 && requires { F::rows(a[0], a[1], a[2], r, L); })
    F::rows(a[0] + off, a[1] + off, a[2] + off, r, L);
  else if constexpr (NS == 1)
    for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][off + i]);
  else if constexpr (NS == 2)
    for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][off + i], a[1][off + i]);
  else
    for (uint32_t i = 0; i < L; ++i) r[i] = f(a[0][off + i], a[1][off + i], a[2][off + i]);
}

// ---- PerComponent: d.c = f(s0.c, s1.c, s2.c), F an ops.h function object.

// One component written, no source modifier (scalar code, the common
// case): the source and destination rows are resolved once, not per
// group, and whether the write needs the blend is a template argument.
template <class P, int NS, class F, bool kUnmasked>
size_t single_plain(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  constexpr F f{};
  const int c = I.single;
  const T* p[NS];
  for (int k = 0; k < NS; ++k) p[k] = I.s[k].p[c];
  T* const d = I.dst[c];
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T r[L];
    apply<L, NS>(f, p, l0, r);
    if constexpr (kUnmasked)
      for (uint32_t i = 0; i < L; ++i) d[l0 + i] = P::store(r[i]);
    else
      write_lanes<L>(m, I, uint32_t(c), l0, r);
  });
  return pc + 1;
}

// One component written, a modifier on some source: the rows are resolved
// once and the modifiers applied as bit operations.
template <class P, int NS, class F> size_t single_modified(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  using Bits = typename ChunkState<P>::Bits;
  constexpr F f{};
  const int c = I.single;
  const T* p[NS];
  Bits keep[NS], flip[NS];
  for (int k = 0; k < NS; ++k) p[k] = I.s[k].p[c], keep[k] = I.s[k].keep, flip[k] = I.s[k].flip;
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T buf[NS][L], r[L];
    const T* a[NS];
    for (int k = 0; k < NS; ++k) {
      for (uint32_t i = 0; i < L; ++i)
        buf[k][i] = std::bit_cast<T>((std::bit_cast<Bits>(p[k][l0 + i]) & keep[k]) ^ flip[k]);
      a[k] = buf[k];
    }
    apply<L, NS>(f, a, 0, r);
    write_lanes<L>(m, I, uint32_t(c), l0, r);
  });
  return pc + 1;
}

// Several components written.
template <class P, int NS, class F>
size_t several_components(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  constexpr F f{};
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T res[4][L];
    for (uint32_t c = 0; c < 4; ++c) {
      if (!(I.mask >> c & 1)) continue;
      T buf[NS][L];
      const T* a[NS];
      for (int k = 0; k < NS; ++k) a[k] = load_source<L>(I.s[k], int(c), l0, buf[k]);
      apply<L, NS>(f, a, 0, res[c]);
    }
    write_all<L>(m, I, l0, res);
  });
  return pc + 1;
}

// The PerComponent handler for this instruction's write mask, source
// modifiers and whether its write needs the blend.
template <class P, int NS, class F> Handler<P> per_component_handler(const BoundInstruction<P>& I) {
  if (I.single < 0) return &several_components<P, NS, F>;
  if (!I.plain) return &single_modified<P, NS, F>;
  return I.unmasked ? &single_plain<P, NS, F, true> : &single_plain<P, NS, F, false>;
}

// ---- Scalar: f of the sources' x components, replicated.

template <class P, int NS, formats::Opcode op> size_t scalar(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T buf[NS][L], r[L];
    const T* a[NS];
    for (int k = 0; k < NS; ++k) a[k] = load_source<L>(I.s[k], 0, l0, buf[k]);
    ops::scalar_rows<op, P>(a, r, L);
    write_replicated<L>(m, I, l0, r);
  });
  return pc + 1;
}

// ---- Dot: N components summed in order, plus b.w when H (DPH). Without
// modifiers the source rows are resolved once, not per group.
template <class P, int N, bool H> size_t dot(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  if (I.plain) {
    const T* a[4];
    const T* b[4];
    for (int c = 0; c < 4; ++c) a[c] = I.s[0].p[c], b[c] = I.s[1].p[c];
    for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
      constexpr uint32_t L = decltype(len)::value;
      T r[L];
      for (uint32_t i = 0; i < L; ++i)
        r[i] = ops::dot<N, H>([&](int c) { return a[c][l0 + i]; }, [&](int c) { return b[c][l0 + i]; });
      write_replicated<L>(m, I, l0, r);
    });
    return pc + 1;
  }
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T abuf[4][L], bbuf[4][L], r[L];
    const T* a[4];
    const T* b[4];
    for (int c = 0; c < 4; ++c) {
      a[c] = c < N ? load_source<L>(I.s[0], c, l0, abuf[c]) : nullptr;
      b[c] = c < N || (H && c == 3) ? load_source<L>(I.s[1], c, l0, bbuf[c]) : nullptr;
    }
    for (uint32_t i = 0; i < L; ++i)
      r[i] = ops::dot<N, H>([&](int c) { return a[c][i]; }, [&](int c) { return b[c][i]; });
    write_replicated<L>(m, I, l0, r);
  });
  return pc + 1;
}

// Operations that need several components of their sources: f(a, b, res,
// L) fills res[4][L] from the component rows a[4] (and b[4] when NS == 2).
template <class P, int NS, class F> SMASH_INLINE void vector_op(ChunkState<P>& m, const BoundInstruction<P>& I, F f) {
  using T = typename P::T;
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T buf[NS][4][L], res[4][L];
    const T* a[NS][4];
    for (int k = 0; k < NS; ++k)
      for (int c = 0; c < 4; ++c)
        a[k][c] = I.s[k].need >> c & 1 ? load_source<L>(I.s[k], c, l0, buf[k][c]) : I.s[k].p[c] + l0;
    if constexpr (NS == 1)
      f(a[0], a[0], res, std::integral_constant<uint32_t, L>{});
    else
      f(a[0], a[1], res, std::integral_constant<uint32_t, L>{});
    write_all<L>(m, I, l0, res);
  });
}

// ---- Vec3.
template <class P> size_t cross(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  vector_op<P, 2>(m, I, [](const auto& a, const auto& b, auto& o, auto len) {
    for (uint32_t l = 0; l < len; ++l) {
      auto A = [&](int c) { return a[c][l]; };
      auto B = [&](int c) { return b[c][l]; };
      for (int k = 0; k < 4; ++k) o[k][l] = ops::cross(A, B, k);
    }
  });
  return pc + 1;
}
template <class P> size_t normalize(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  vector_op<P, 1>(m, I, [](const auto& a, const auto&, auto& o, auto len) {
    for (uint32_t l = 0; l < len; ++l) {
      auto A = [&](int c) { return a[c][l]; };
      for (int k = 0; k < 4; ++k) o[k][l] = ops::normalize3<P>(A, k);
    }
  });
  return pc + 1;
}

// ---- Quad: DDX (kX) or DDY within each quad of the lane range (ranges
// are whole quads: G and kFullBlock are multiples of 4).
template <class P, bool kX> size_t derivative(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  vector_op<P, 1>(m, I, [&](const auto& a, const auto&, auto& o, auto len) {
    constexpr uint32_t L = decltype(len)::value;
    for (uint32_t c = 0; c < 4; ++c) {
      if (!(I.mask >> c & 1)) continue;
      if constexpr (kX)
        ops::quad_ddx<L>(a[c], o[c]);
      else
        ops::quad_ddy<L>(a[c], o[c]);
    }
  });
  return pc + 1;
}

// ---- Noise: the dimension in the control field.
template <class P> size_t noise(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  const int dims = I.control;
  vector_op<P, 1>(m, I, [&](const auto& a, const auto&, auto& o, auto len) {
    constexpr uint32_t L = decltype(len)::value;
    for (uint32_t c = 0; c < 4; ++c) {
      if (!(I.mask >> c & 1)) continue;
      // The scaled point of every lane first: the noise takes the lanes at
      // once (its arithmetic vectorizes).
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
  return pc + 1;
}

}  // namespace smash::interpreter
