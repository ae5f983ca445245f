// The scalar functions (class Scalar of isa.def, SPEC 7.3) by opcode: which
// function of the precision mode M each computes, and whether over a lane
// group at once (the modes' batch forms, bit for bit their per-lane
// functions) or lane by lane (the IEEE operations, inline so that a loop
// over lanes vectorizes). Shared by every engine.
#pragma once

#include <cstdint>

#include "formats/isa.h"

namespace formats::ops {

template <Opcode> struct ScalarFunction;
template <> struct ScalarFunction<Opcode::Rcp> {
  template <class M, class T> static T lane(T x) { return M::rcp(x); }
};
template <> struct ScalarFunction<Opcode::Rsq> {
  template <class M, class T> static T lane(T x) { return M::rsq(x); }
};
template <> struct ScalarFunction<Opcode::Sqrt> {
  template <class M, class T> static T lane(T x) { return M::sqrt(x); }
};
template <> struct ScalarFunction<Opcode::Ex2> {
  template <class M, class T> static void rows(const T* const* a, T* r, uint32_t n) { M::ex2(a[0], r, n); }
};
template <> struct ScalarFunction<Opcode::Lg2> {
  template <class M, class T> static void rows(const T* const* a, T* r, uint32_t n) { M::lg2(a[0], r, n); }
};
template <> struct ScalarFunction<Opcode::Sin> {
  template <class M, class T> static void rows(const T* const* a, T* r, uint32_t n) { M::sin(a[0], r, n); }
};
template <> struct ScalarFunction<Opcode::Cos> {
  template <class M, class T> static void rows(const T* const* a, T* r, uint32_t n) { M::cos(a[0], r, n); }
};
template <> struct ScalarFunction<Opcode::Pow> {
  template <class M, class T> static void rows(const T* const* a, T* r, uint32_t n) { M::pow(a[0], a[1], r, n); }
};

template <class F, class M>
concept RowsForm = requires(const typename M::T* const* a, typename M::T* r) { F::template rows<M>(a, r, 1u); };

// r[i] = the opcode's function of the sources' x values a[k][i], i < n.
template <Opcode op, class M, class T> inline void scalar_rows(const T* const* a, T* r, uint32_t n) {
  using F = ScalarFunction<op>;
  if constexpr (RowsForm<F, M>)
    F::template rows<M>(a, r, n);
  else
    for (uint32_t i = 0; i < n; ++i) r[i] = F::template lane<M>(a[0][i]);
}

}  // namespace formats::ops
