// The library of the language: the functions of the paper's listings.
// Each is a C++ function on expression handles, exactly as user code could
// define its own (section 5.1.3); each records where it was called.
#pragma once

#include <array>
#include <cstddef>

#include "sh/generic.h"

namespace sh {

#define SH_LOC std::source_location loc = std::source_location::current()
#define SH_NOTE ::sh::detail::note_loc(::sh::detail::to_loc(loc))

template <int N, Semantic S>
ShGeneric<N, S> normalize(const ShGeneric<N, S>& v, SH_LOC) {
  SH_NOTE;
  if constexpr (N == 3) {
    return detail::make<3, S>(detail::emit(Opcode::Nrm3, 3, S, {v.ref()}));
  } else {
    detail::Ref len2 = detail::dot(v.ref(), v.ref(), N);
    detail::Ref inv = detail::emit(Opcode::Rsq, 1, Semantic::Param, {len2});
    return detail::make<N, S>(detail::emit(Opcode::Mul, N, S, {v.ref(), detail::broadcast(inv, N)}));
  }
}
// The paper uses both names (5.1 and 5.3).
template <int N, Semantic S>
ShGeneric<N, S> norm(const ShGeneric<N, S>& v, SH_LOC) {
  return normalize(v, loc);
}

#define SH_DETAIL_SCALAR_FN(NAME, OP)                                    \
  template <int N, Semantic S>                                           \
  ShGeneric<N, S> NAME(const ShGeneric<N, S>& a, SH_LOC) {               \
    SH_NOTE;                                                             \
    return detail::make<N, S>(detail::per_component(OP, a.ref(), N, S)); \
  }
SH_DETAIL_SCALAR_FN(sqrt, Opcode::Sqrt)
SH_DETAIL_SCALAR_FN(rsqrt, Opcode::Rsq)
SH_DETAIL_SCALAR_FN(exp2, Opcode::Ex2)
SH_DETAIL_SCALAR_FN(log2, Opcode::Lg2)
SH_DETAIL_SCALAR_FN(sin, Opcode::Sin)
SH_DETAIL_SCALAR_FN(cos, Opcode::Cos)
SH_DETAIL_SCALAR_FN(rcp, Opcode::Rcp)
#undef SH_DETAIL_SCALAR_FN

#define SH_DETAIL_UNARY_FN(NAME, OP)                                    \
  template <int N, Semantic S>                                          \
  ShGeneric<N, S> NAME(const ShGeneric<N, S>& a, SH_LOC) {              \
    SH_NOTE;                                                            \
    return detail::make<N, S>(detail::emit(OP, N, S, {a.ref()}));       \
  }
SH_DETAIL_UNARY_FN(floor, Opcode::Flr)
SH_DETAIL_UNARY_FN(frac, Opcode::Frc)
#undef SH_DETAIL_UNARY_FN

template <int N, Semantic S>
ShGeneric<N, S> abs(const ShGeneric<N, S>& a, SH_LOC) {
  SH_NOTE;
  detail::Ref r = a.ref();
  r.abs = true;
  r.neg = false;
  return detail::make<N, S>(detail::emit(Opcode::Mov, N, S, {r}));
}

// (Any sizes: operator| says which disagree.)
template <int N, Semantic S1, int M, Semantic S2>
ShGeneric<1, Semantic::Param> dot(const ShGeneric<N, S1>& a, const ShGeneric<M, S2>& b, SH_LOC) {
  SH_NOTE;
  return a | b;
}
// A number is that number in every component: dot(v, 1.0) sums v.
template <int N, Semantic S>
ShGeneric<1, Semantic::Param> dot(const ShGeneric<N, S>& a, double b, SH_LOC) {
  SH_NOTE;
  return a | b;
}
template <int N, Semantic S>
ShGeneric<1, Semantic::Param> dot(double a, const ShGeneric<N, S>& b, SH_LOC) {
  SH_NOTE;
  return a | b;
}
template <int N, Semantic S1, int M, Semantic S2>
ShGeneric<3, S1> cross(const ShGeneric<N, S1>& a, const ShGeneric<M, S2>& b, SH_LOC) {
  SH_NOTE;
  return a & b;
}
template <int N, Semantic S>
ShGeneric<1, Semantic::Param> length(const ShGeneric<N, S>& a, SH_LOC) {
  SH_NOTE;
  return detail::make<1, Semantic::Param>(
      detail::emit(Opcode::Sqrt, 1, Semantic::Param, {detail::dot(a.ref(), a.ref(), N)}));
}

// clamp(x, lo, hi) = min(max(x, lo), hi), per component.
template <int N, Semantic S, class L, class H>
ShGeneric<N, S> clamp(const ShGeneric<N, S>& x, const L& lo, const H& hi, SH_LOC) {
  SH_NOTE;
  return min(max(x, lo), hi);
}

// mix(a, b, t) = a*(1-t) + b*t, per component (t a scalar or an N-tuple).
template <int N, Semantic S1, Semantic S2, int M, Semantic S3>
  requires(M == N || M == 1)
ShGeneric<N, S1> mix(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b, const ShGeneric<M, S3>& t, SH_LOC) {
  SH_NOTE;
  detail::Ref rt = M == 1 ? detail::broadcast(t.ref(), N) : t.ref();
  return detail::make<N, S1>(detail::emit(Opcode::Lrp, N, S1, {rt, b.ref(), a.ref()}));
}
template <int N, Semantic S1, Semantic S2>
ShGeneric<N, S1> mix(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b, double t, SH_LOC) {
  return mix(a, b, ShGeneric<1, Semantic::Param>(t), loc);
}
// Either end a number: mix(0.0, c, t), mix(c, 1.0, t).
template <int N, Semantic S, class T>
ShGeneric<N, S> mix(double a, const ShGeneric<N, S>& b, const T& t, SH_LOC) {
  return mix(ShGeneric<N, S>(detail::literal_ref(a, N)), b, t, loc);
}
template <int N, Semantic S, class T>
ShGeneric<N, S> mix(const ShGeneric<N, S>& a, double b, const T& t, SH_LOC) {
  return mix(a, ShGeneric<N, S>(detail::literal_ref(b, N)), t, loc);
}

// Ends of different sizes, or a weight t that is neither 1 component, a
// number, nor the ends' size: the message says which sizes disagree.
namespace detail {
template <int N, int N2, class T>
inline constexpr bool mix_sizes_ok =
    N == N2 && (std::is_arithmetic_v<T> || part_size<T> == 1 || part_size<T> == N);
template <int N, int N2, class T>
constexpr void mix_sizes() {
  same_sizes<N, N2>();
  if constexpr (N == N2 && part_size<T> > 0) scalar_or_same_sizes<part_size<T>, N>();
  static_assert(part_size<T> > 0, "sh: the weight t of mix or lerp is a number or a tuple");
}
}  // namespace detail
template <int N, Semantic S1, int N2, Semantic S2, class T>
  requires(!detail::mix_sizes_ok<N, N2, T>)
ShGeneric<N, S1> mix(const ShGeneric<N, S1>& a, const ShGeneric<N2, S2>&, const T&, SH_LOC) {
  detail::mix_sizes<N, N2, T>();
  return a;
}

// Projective normalization: a 3D point gains w = 1; a homogeneous point is
// divided by its w. Both give 4-tuples (x = projnorm(pm) in 5.3.1).
template <Semantic S>
ShGeneric<4, S> projnorm(const ShGeneric<3, S>& p, SH_LOC) {
  SH_NOTE;
  return detail::make<4, S>(detail::extend(p.ref(), 3, 1.0f, S));
}
template <Semantic S>
ShGeneric<4, S> projnorm(const ShGeneric<4, S>& p, SH_LOC) {
  SH_NOTE;
  detail::Ref w = detail::broadcast(detail::swizzled(p.ref(), {3}, detail::to_loc(loc)), 4);
  return detail::make<4, S>(detail::divide(p.ref(), w, 4));
}

// Perlin noise (the SMASH NOISE opcode, or the compiler's synthesis of it
// from a hash texture on a target without one): 1 to 3 dimensions; a
// 4-component coordinate is a homogeneous point already normalized, so its
// x, y, z are used. Octaves: component c of noise4 is noise(2^c x).
template <int N, Semantic S>
ShGeneric<4, Semantic::Param> noise4(const ShGeneric<N, S>& x, SH_LOC) {
  SH_NOTE;
  return detail::make<4, Semantic::Param>(detail::noise(x.ref(), N));
}
template <int N, Semantic S>
ShGeneric<1, Semantic::Param> noise(const ShGeneric<N, S>& x, SH_LOC) {
  return noise4(x, loc)(0, loc);
}

// Turbulence t(x) = sum_i alpha_i |n(2^i x)| (section 5.3). The number of
// octaves is the size of alpha (1..4 per NOISE); with an array of K alpha
// 4-tuples, 4K octaves: t_{0:7}(x) = t_{0:3}(x) + t_{4:7}(16 x).
template <int M, Semantic SA, int N, Semantic S>
ShGeneric<1, Semantic::Param> turbulence(const ShGeneric<M, SA>& alpha, const ShGeneric<N, S>& x, SH_LOC) {
  SH_NOTE;
  detail::Ref n = detail::noise(x.ref(), N);
  n.abs = true;
  return detail::make<1, Semantic::Param>(detail::dot(alpha.ref(), n, M));
}
template <int M, Semantic SA, size_t K, int N, Semantic S>
ShGeneric<1, Semantic::Param> turbulence(const ShAttribute<M, SA> (&alpha)[K], const ShGeneric<N, S>& x,
                                         SH_LOC) {
  SH_NOTE;
  detail::Ref sum = turbulence(alpha[0], x, loc).ref();
  for (size_t k = 1; k < K; ++k) {
    double scale = double(1u << (4 * k));
    sum = detail::emit(Opcode::Add, 1, Semantic::Param, {sum, turbulence(alpha[k], x * scale, loc).ref()});
  }
  return detail::make<1, Semantic::Param>(sum);
}

// Discards the fragment where any component of c is negative (KIL).
template <int N, Semantic S>
void discard(const ShGeneric<N, S>& c, SH_LOC) {
  detail::kill(c.ref(), detail::to_loc(loc));
}

#undef SH_NOTE
#undef SH_LOC

}  // namespace sh
