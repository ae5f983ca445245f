// The common shading functions every shading language has: sign, step,
// smoothstep, reflect, refract, faceforward and lerp, with GLSL's
// definitions (The OpenGL Shading Language 4.60, sections 8.3 and 8.5) and
// HLSL's name and argument order for lerp. Each is built from the
// operators and the library's functions (sh/library.h), as user code could
// define its own: no new instruction, so every target and engine runs them.
// (mix, clamp, min, max, abs, floor, frac, normalize, dot, length are in
// sh/library.h and sh/generic.h.)
//
// Arguments are tuples; a scalar argument (an edge, eta) may be a 1-tuple or
// a host number (wrapped in a constant here). Results keep the semantic of
// the value argument (x, or the incident / normal vector). docs/language.md
// ("Functions") lists them with their formulas.
#pragma once

#include "sh/generic.h"
#include "sh/library.h"

namespace sh {

#define SH_LOC std::source_location loc = std::source_location::current()
#define SH_NOTE ::sh::detail::note_loc(::sh::detail::to_loc(loc))

namespace detail {
template <int N>
using ParamTuple = ShGeneric<N, Semantic::Param>;
// `x` as a parameter tuple: the same node, no instruction; the functions
// below compute on these so that no semantic rule (Point - Point) applies.
template <int N, Semantic S>
ParamTuple<N> as_param(const ShGeneric<N, S>& x) {
  return ParamTuple<N>(x.ref());
}
inline ParamTuple<1> number(double v) { return ParamTuple<1>(v); }
}  // namespace detail

// sign(x) = 1 where x > 0, -1 where x < 0, else 0, per component:
// (0 < x) - (x < 0). (A NaN component gives 0.)
template <int N, Semantic S>
ShGeneric<N, S> sign(const ShGeneric<N, S>& x, SH_LOC) {
  SH_NOTE;
  const detail::ParamTuple<N> v = detail::as_param(x);
  const detail::ParamTuple<1> zero = detail::number(0);
  return ShGeneric<N, S>(((zero < v) - (v < zero)).ref());
}

// step(edge, x) = 0 where x < edge, else 1, per component (x >= edge); edge
// an N-tuple or a scalar.
template <int M, Semantic SE, int N, Semantic S>
  requires(M == N || M == 1)
ShGeneric<N, S> step(const ShGeneric<M, SE>& edge, const ShGeneric<N, S>& x, SH_LOC) {
  SH_NOTE;
  return ShGeneric<N, S>((detail::as_param(x) >= detail::as_param(edge)).ref());
}
template <int N, Semantic S>
ShGeneric<N, S> step(double edge, const ShGeneric<N, S>& x, SH_LOC) {
  return step(detail::number(edge), x, loc);
}

// smoothstep(e0, e1, x) = t * t * (3 - 2 t) with t = clamp((x - e0) / (e1 - e0), 0, 1),
// per component: 0 below e0, 1 above e1, Hermite between. As in GLSL, the
// result is undefined where e0 >= e1. Edges N-tuples or scalars.
template <int M0, Semantic S0, int M1, Semantic S1, int N, Semantic S>
  requires((M0 == N || M0 == 1) && (M1 == N || M1 == 1))
ShGeneric<N, S> smoothstep(const ShGeneric<M0, S0>& e0, const ShGeneric<M1, S1>& e1, const ShGeneric<N, S>& x,
                           SH_LOC) {
  SH_NOTE;
  const detail::ParamTuple<M0> lo = detail::as_param(e0);
  const detail::ParamTuple<N> from_lo = detail::as_param(x) - lo;
  const auto width = detail::as_param(e1) - lo;  // an M-tuple, M = max(M0, M1)
  const detail::ParamTuple<N> t = clamp(from_lo / width, detail::number(0), detail::number(1), loc);
  return ShGeneric<N, S>((t * t * (detail::number(3) - detail::number(2) * t)).ref());
}
template <int N, Semantic S>
ShGeneric<N, S> smoothstep(double e0, double e1, const ShGeneric<N, S>& x, SH_LOC) {
  return smoothstep(detail::number(e0), detail::number(e1), x, loc);
}
// One edge a number: smoothstep(lo, 1.0, x), smoothstep(0.0, hi, x).
template <int M0, Semantic S0, int N, Semantic S>
ShGeneric<N, S> smoothstep(const ShGeneric<M0, S0>& e0, double e1, const ShGeneric<N, S>& x, SH_LOC) {
  return smoothstep(e0, detail::number(e1), x, loc);
}
template <int M1, Semantic S1, int N, Semantic S>
ShGeneric<N, S> smoothstep(double e0, const ShGeneric<M1, S1>& e1, const ShGeneric<N, S>& x, SH_LOC) {
  return smoothstep(detail::number(e0), e1, x, loc);
}

// reflect(i, n) = i - 2 dot(n, i) n: the direction i reflected about the
// plane of normal n, which must be normalized for the result to be.
template <int N, Semantic SI, Semantic SN>
ShGeneric<N, SI> reflect(const ShGeneric<N, SI>& i, const ShGeneric<N, SN>& n, SH_LOC) {
  SH_NOTE;
  const detail::ParamTuple<N> vi = detail::as_param(i), vn = detail::as_param(n);
  const detail::ParamTuple<1> d = dot(vn, vi, loc);
  return ShGeneric<N, SI>((vi - (detail::number(2) * d) * vn).ref());
}

// refract(i, n, eta): the direction i refracted at a surface of normal n with
// the ratio of indices of refraction eta (i and n normalized), GLSL's
// definition: k = 1 - eta^2 (1 - dot(n, i)^2); 0 where k < 0 (total internal
// reflection), else eta i - (eta dot(n, i) + sqrt(k)) n.
template <int N, Semantic SI, Semantic SN, Semantic SE>
ShGeneric<N, SI> refract(const ShGeneric<N, SI>& i, const ShGeneric<N, SN>& n, const ShGeneric<1, SE>& eta,
                         SH_LOC) {
  SH_NOTE;
  const detail::ParamTuple<N> vi = detail::as_param(i), vn = detail::as_param(n);
  const detail::ParamTuple<1> e = detail::as_param(eta);
  const detail::ParamTuple<1> d = dot(vn, vi, loc);
  const detail::ParamTuple<1> k = detail::number(1) - e * e * (detail::number(1) - d * d);
  // sqrt of max(k, 0) keeps the discarded branch finite, so that multiplying
  // by (k >= 0) gives exactly 0 there.
  const detail::ParamTuple<1> root = sqrt(max(k, detail::number(0)), loc);
  const detail::ParamTuple<N> r = e * vi - (e * d + root) * vn;
  return ShGeneric<N, SI>((r * (k >= detail::number(0))).ref());
}
template <int N, Semantic SI, Semantic SN>
ShGeneric<N, SI> refract(const ShGeneric<N, SI>& i, const ShGeneric<N, SN>& n, double eta, SH_LOC) {
  return refract(i, n, detail::number(eta), loc);
}

// faceforward(n, i, nref) = n where dot(nref, i) < 0, else -n: n turned to
// face against the incident direction i.
template <int N, Semantic SN, Semantic SI, Semantic SR>
ShGeneric<N, SN> faceforward(const ShGeneric<N, SN>& n, const ShGeneric<N, SI>& i, const ShGeneric<N, SR>& nref,
                             SH_LOC) {
  SH_NOTE;
  const detail::ParamTuple<1> facing = dot(detail::as_param(nref), detail::as_param(i), loc) < detail::number(0);
  const detail::ParamTuple<1> flip = facing * detail::number(2) - detail::number(1);  // 1 or -1
  return ShGeneric<N, SN>((detail::as_param(n) * flip).ref());
}

// lerp(a, b, t) = a + t (b - a), HLSL's name and order (t last), the same
// function as GLSL's mix(a, b, t) in sh/library.h (computed by the machine's
// LRP: t b + (1 - t) a); t a scalar, an N-tuple or a host number.
template <int N, Semantic S1, Semantic S2, int M, Semantic S3>
  requires(M == N || M == 1)
ShGeneric<N, S1> lerp(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b, const ShGeneric<M, S3>& t, SH_LOC) {
  return mix(a, b, t, loc);
}
template <int N, Semantic S1, Semantic S2>
ShGeneric<N, S1> lerp(const ShGeneric<N, S1>& a, const ShGeneric<N, S2>& b, double t, SH_LOC) {
  return mix(a, b, t, loc);
}

// Arguments whose sizes disagree: a message that says which, instead of a
// list of candidates.
template <int M, Semantic SE, int N, Semantic S>
  requires(M != N && M != 1)
ShGeneric<N, S> step(const ShGeneric<M, SE>&, const ShGeneric<N, S>& x, SH_LOC) {
  detail::scalar_or_same_sizes<M, N>();
  return x;
}
template <int M0, Semantic S0, int M1, Semantic S1, int N, Semantic S>
  requires(!((M0 == N || M0 == 1) && (M1 == N || M1 == 1)))
ShGeneric<N, S> smoothstep(const ShGeneric<M0, S0>&, const ShGeneric<M1, S1>&, const ShGeneric<N, S>& x, SH_LOC) {
  if constexpr (M0 != N && M0 != 1)
    detail::scalar_or_same_sizes<M0, N>();
  else
    detail::scalar_or_same_sizes<M1, N>();
  return x;
}
template <int N, Semantic SI, int M, Semantic SN>
  requires(M != N)
ShGeneric<N, SI> reflect(const ShGeneric<N, SI>& i, const ShGeneric<M, SN>&, SH_LOC) {
  detail::same_sizes<N, M>();
  return i;
}
template <int N, Semantic SI, int M, Semantic SN, class E>
  requires(M != N || !(std::is_arithmetic_v<E> || detail::part_size<E> == 1))
ShGeneric<N, SI> refract(const ShGeneric<N, SI>& i, const ShGeneric<M, SN>&, const E&, SH_LOC) {
  detail::same_sizes<N, M>();
  static_assert(M != N || detail::part_size<E> == 1,
                "sh: eta, the ratio of indices of refraction, is a number or a 1-component tuple");
  return i;
}
template <int N, Semantic SN, int M, Semantic SI, int K, Semantic SR>
  requires(M != N || K != N)
ShGeneric<N, SN> faceforward(const ShGeneric<N, SN>& n, const ShGeneric<M, SI>&, const ShGeneric<K, SR>&, SH_LOC) {
  if constexpr (M != N)
    detail::same_sizes<N, M>();
  else
    detail::same_sizes<N, K>();
  return n;
}
template <int N, Semantic S1, int N2, Semantic S2, class T>
  requires(!detail::mix_sizes_ok<N, N2, T>)
ShGeneric<N, S1> lerp(const ShGeneric<N, S1>& a, const ShGeneric<N2, S2>&, const T&, SH_LOC) {
  detail::mix_sizes<N, N2, T>();
  return a;
}

#undef SH_NOTE
#undef SH_LOC

}  // namespace sh
