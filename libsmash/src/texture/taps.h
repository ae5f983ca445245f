// The taps of one axis of a texture lookup: the rule the SMASH texture unit
// defines (sample.cpp's header comment: wrap, filters; `axis_taps` of
// `reduce_coord`, in double, the reference sampler's), and the specialized
// sampler's integer method for it (`planned_axis_taps`), which gives the
// same bits for every float coordinate and every size 1..16384 with no
// floating-point operation but the final rounding of the weight to float.
// Shared by sample.cpp and tests/smash_texture/integer_taps_test.cpp.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "formats/semantics/math.h"
#include "smash/texture.h"

namespace smash::taps {

namespace math = formats::math;

// ---------------------------------------------------------------------------
// The rule, in double (the reference sampler's arithmetic).

// No member initializers: the arrays of them in a SampleBlock are written
// before they are read (an initialized Axis is value-initialized: `Axis{}`).
struct Axis {
  uint32_t i0, i1;
  float a;  // weight of i1
};

// Indices inside the level (every tap of a reduced coordinate but the ones
// past an edge) take the early return: the modulo is for the rest.
[[gnu::always_inline]] inline uint32_t wrap_index(int64_t i, int64_t n, Wrap w) {
  if (i >= 0 && i < n) return static_cast<uint32_t>(i);
  switch (w) {
    case Wrap::Repeat:
      if (i < 0 && i >= -n) return static_cast<uint32_t>(i + n);
      return static_cast<uint32_t>(((i % n) + n) % n);
    case Wrap::Clamp: return static_cast<uint32_t>(std::clamp<int64_t>(i, 0, n - 1));
    case Wrap::Mirror: {
      const int64_t m = ((i % (2 * n)) + 2 * n) % (2 * n);
      return static_cast<uint32_t>(m < n ? m : 2 * n - 1 - m);
    }
  }
  return 0;
}

// Reduces a normalized coordinate by the wrap mode, to [0, 1) (Repeat),
// [0, 1] (Clamp) or [0, 2) (Mirror). The result does not depend on the
// level, so a lookup that reads two levels reduces once.
[[gnu::always_inline]] inline double reduce_coord(float coord, Wrap w) {
  double s = static_cast<double>(coord);
  if (std::isnan(s)) s = 0.0;
  switch (w) {
    case Wrap::Repeat:
      if (!std::isfinite(s)) s = 0.0;
      s -= math::floor_exact(s);
      if (!(s < 1.0)) s = 0.0;  // s = -tiny rounds to 1
      break;
    case Wrap::Clamp: s = std::clamp(s, 0.0, 1.0); break;
    case Wrap::Mirror:
      if (!std::isfinite(s)) s = 0.0;
      s -= 2.0 * math::floor_exact(s * 0.5);
      if (!(s < 2.0) || s < 0.0) s = 0.0;  // -tiny rounds to 2, which mirrors to 0
      break;
  }
  return s;
}

// The tap(s) of one axis of `size` texels at a reduced coordinate s (texel
// space u = s * size is bounded: [0, size] or [0, 2 size]).
[[gnu::always_inline]] inline Axis axis_taps(double s, uint32_t size, Wrap w, Filter f) {
  const auto n = static_cast<int64_t>(size);
  const double u = s * static_cast<double>(size);
  Axis ax{};
  if (f == Filter::Nearest) {
    ax.i0 = ax.i1 = wrap_index(static_cast<int64_t>(math::floor_exact(u)), n, w);
    return ax;
  }
  const double v = u - 0.5;
  const double fl = math::floor_exact(v);
  const auto i = static_cast<int64_t>(fl);
  ax.i0 = wrap_index(i, n, w);
  ax.i1 = wrap_index(i + 1, n, w);
  ax.a = static_cast<float>(v - fl);
  return ax;
}

// ---------------------------------------------------------------------------
// The same taps in integer arithmetic (the specialized sampler's).
//
// Wrap reduction in fixed point. A float x with 2^-15 <= |x| < 2^24 is a
// multiple of 2^-38 (its last significand bit is worth at least 2^-38), so
// X = x * 2^38 is an exact int64 (|X| < 2^62), and the reduced coordinate s
// of every wrap mode is S * 2^-38 with S = X mod 2^38 (Repeat), X mod 2^39
// (Mirror) or X (Clamp, x in [2^-15, 1]). Every double the reference
// computes from such an s is exact (S * n < 2^53 for n <= 2^14: u = s n,
// v = u - 1/2 and v - floor(v) are multiples of 2^-38 below 2^15), so its
// taps are floor(v) = V >> 38 and a = float(V mod 2^38) * 2^-38 with
// V = S n - 2^37: one rounding to float of the same exact value. Zero, NaN,
// infinities and |x| >= 2^24 (even integers) reduce to 0 or the clamp edge
// without arithmetic. Tiny coordinates, 0 < |x| < 2^-15, are where the
// reference's doubles round (below 2^-15 a float's last bit is worth less
// than 2^-38): tiny_axis_taps reproduces each of those roundings exactly in
// integers (round to nearest, ties to even, with the discarded bits).

constexpr int kFixBits = 38;
constexpr int64_t kFixOne = int64_t(1) << kFixBits;

// The reduced coordinate of x as S (above), or -1 for a tiny coordinate
// (0 < |x| < 2^-15; Clamp: 0 < x < 2^-15), whose taps tiny_axis_taps takes.
template <Wrap W>
[[gnu::always_inline]] inline int64_t reduce_fixed(float x) {
  if constexpr (W == Wrap::Clamp) {
    if (!(x > 0.0f)) return 0;  // NaN, -inf, negatives and zeros
    if (x >= 1.0f) return kFixOne;
    if (x < 0x1p-15f) return -1;
    return static_cast<int64_t>(x * 0x1p38f);
  } else {
    const float ax = std::fabs(x);
    if (!(ax < 0x1p24f)) return 0;  // NaN, infinities, even integers
    if (ax < 0x1p-15f) return ax == 0.0f ? 0 : -1;
    const int64_t period = W == Wrap::Repeat ? kFixOne : 2 * kFixOne;
    return static_cast<int64_t>(x * 0x1p38f) & (period - 1);  // two's complement: X mod period
  }
}

// An index of a reduced coordinate's taps (in [-1, n] for Repeat and Clamp,
// [-1, 2n] for Mirror) wrapped into the level: wrap_index for that range.
template <Wrap W>
[[gnu::always_inline]] inline uint32_t wrap_bounded(int64_t i, int64_t n) {
  if constexpr (W == Wrap::Repeat) {
    return static_cast<uint32_t>(i < 0 ? i + n : (i >= n ? i - n : i));
  } else if constexpr (W == Wrap::Clamp) {
    return static_cast<uint32_t>(i < 0 ? 0 : (i >= n ? n - 1 : i));
  } else {
    const int64_t m = i < 0 ? i + 2 * n : (i >= 2 * n ? i - 2 * n : i);
    return static_cast<uint32_t>(m < n ? m : 2 * n - 1 - m);
  }
}

// axis_taps(reduce_coord(x, W), size, W, Fl) for the reduced coordinate
// S = reduce_fixed<W>(x) >= 0 of x, the same bits.
template <Wrap W, Filter Fl>
[[gnu::always_inline]] inline Axis fixed_axis_taps(int64_t s, uint32_t size) {
  const auto n = static_cast<int64_t>(size);
  const int64_t u = s * n;
  Axis ax{};
  if constexpr (Fl == Filter::Nearest) {
    ax.i0 = ax.i1 = wrap_bounded<W>(u >> kFixBits, n);
  } else {
    const int64_t v = u - kFixOne / 2;
    const int64_t i = v >> kFixBits;  // floor: arithmetic shift (C++20)
    if constexpr (W == Wrap::Repeat) {  // i in [-1, n - 1], i + 1 in [0, n]
      ax.i0 = static_cast<uint32_t>(i < 0 ? i + n : i);
      ax.i1 = static_cast<uint32_t>(i + 1 == n ? 0 : i + 1);
    } else {
      ax.i0 = wrap_bounded<W>(i, n);
      ax.i1 = wrap_bounded<W>(i + 1, n);
    }
    ax.a = static_cast<float>(v & (kFixOne - 1)) * 0x1p-38f;
  }
  return ax;
}


// |x| = m 2^e exactly: m < 2^24 the significand as an integer (its leading
// bit included for a normal x), e >= -149.
struct FloatParts {
  uint64_t m;
  int e;
};
inline FloatParts float_parts(float x) {
  const uint32_t b = std::bit_cast<uint32_t>(x);
  const uint32_t field = (b >> 23) & 0xFFu, fraction = b & 0x7FFFFFu;
  if (field == 0) return {fraction, -149};  // zero or subnormal
  return {fraction | 0x800000u, static_cast<int>(field) - 150};
}

// v 2^-shift rounded to the nearest integer, ties to even (what a double
// operation does with the bits below its last place); v < 2^63, shift >= 0.
inline uint64_t shift_round_even(uint64_t v, int shift) {
  if (shift == 0) return v;
  if (shift >= 64) return 0;  // v 2^-shift < 1/2
  const uint64_t q = v >> shift, r = v & ((uint64_t{1} << shift) - 1), half = uint64_t{1} << (shift - 1);
  return q + ((r > half || (r == half && (q & 1) != 0)) ? 1 : 0);
}

// m 2^e rounded to an integer, ties to even (exact for e >= 0, where the
// product must be below 2^64).
inline uint64_t scale_round_even(uint64_t m, int e) { return e >= 0 ? m << e : shift_round_even(m, -e); }

// 2^k as a float, for a normal power of two (-126 <= k <= 127).
inline float pow2f(int k) { return std::bit_cast<float>(static_cast<uint32_t>(k + 127) << 23); }

// axis_taps(reduce_coord(x, W), size, W, Fl) for a tiny x (reduce_fixed<W>(x)
// is -1: 0 < |x| < 2^-15, Clamp 0 < x < 2^-15), the same bits. The
// reference's operations on it, n = size <= 2^14 (every bound below uses
// |x| <= 2^-15 - 2^-39, the largest float under 2^-15):
//
// x > 0 (every wrap): s = x and u = x n < 1/2 are exact, so Nearest reads
//   texel 0 and Linear has i0 = -1 (wrapped), i1 = 0 and a = v - floor(v) =
//   (u - 1/2) + 1 with two roundings to double and one to float:
//   a = float(round53(1 - round53(1/2 - u))). For u <= 1/4, w = 1/2 - u lies
//   in [1/4, 1/2), where a double's last place is 2^-54, and 1 - w in
//   [1/2, 3/4], last place 2^-53; both roundings are done below in units of
//   2^-56 with a sticky bit for the bits of u under 2^-56 (x down to 2^-149).
//   For u > 1/4, x > 2^-16 is a multiple of 2^-39 and both are exact. These
//   roundings matter: x = 80581 2^-55, n = 13325 gives u = 2^-25 + 2^-55, an
//   exact 1/2 + u just above a float's rounding midpoint that the doubles
//   round onto it (the tests hold it).
// x < 0 (Repeat, period p = 1, or Mirror, p = 2): s = p + x rounds to the
//   double p - m q, with q = 2^-53 p the last place below p and m =
//   round(|x| / q); m = 0 reads as s = 0 (the reference's guard against
//   s = p), which the formulas below give too. u = s n
//   = p n - n m q rounds to a double of last place 2^b q with b =
//   bit_width(n - 1) (u lies in [2^(b-1) p, 2^b p): its last place is
//   2^(b-53) p = 2^b q), so
//   u = p n - R 2^b q with R = round(n m / 2^b) (p n / (2^b q) is even, so
//   the tie goes the same way). v = u - 1/2 is exact, floor(v) = p n - 1 (R
//   2^b q < 1/2), so a = 1/2 - R 2^b q exactly before its rounding to float;
//   i0 = p n - 1 and i1 = p n wrap to n - 1 and 0 (Repeat), 0 and 0
//   (Mirror). Nearest: floor(u) = p n - 1 where m > 0, else 0: texel n - 1
//   or 0 (Repeat), 0 (Mirror).
template <Wrap W, Filter Fl>
[[gnu::always_inline]] inline Axis tiny_axis_taps(float x, uint32_t size) {
  const auto n = static_cast<uint64_t>(size);
  const FloatParts p = float_parts(x);
  Axis ax{};
  if (W == Wrap::Clamp || x > 0.0f) {
    ax.i0 = ax.i1 = 0;
    if constexpr (Fl == Filter::Linear) {
      ax.i0 = wrap_bounded<W>(-1, static_cast<int64_t>(n));
      constexpr uint64_t kQuarter = uint64_t{1} << 54, kHalf = uint64_t{1} << 55, kOne = uint64_t{1} << 56;
      // u in units of 2^-56: floor, and whether bits were left below it.
      const uint64_t un = p.m * n;  // u = un 2^e, un < 2^38
      const int shift = p.e + 56;   // <= 17: u56 < 2^55
      uint64_t u56 = 0;
      bool sticky = true;
      if (shift >= 0) {
        u56 = un << shift, sticky = false;
      } else if (shift > -64) {
        u56 = un >> -shift, sticky = (un & ((uint64_t{1} << -shift) - 1)) != 0;
      }
      uint64_t y;  // round53(1 - round53(1/2 - u)), units of 2^-56
      if (u56 < kQuarter || (u56 == kQuarter && !sticky)) {
        const uint64_t w = kHalf - u56 - (sticky ? 1 : 0);  // floor of 1/2 - u
        const uint64_t q = w >> 2, r = w & 3;                 // to 2^-54: 4 units
        const bool up = r == 3 || (r == 2 && (sticky || (q & 1) != 0));
        y = kOne - ((q + (up ? 1 : 0)) << 2);
        if ((y & 4) != 0) {  // to 2^-53 (8 units): a tie, to even
          const uint64_t q8 = y >> 3;
          y = (q8 + (q8 & 1)) << 3;
        }
      } else {
        y = kHalf + u56;  // exact (above)
      }
      ax.a = static_cast<float>(static_cast<int64_t>(y)) * 0x1p-56f;
    }
    return ax;
  } else {
    constexpr int kPlace = W == Wrap::Repeat ? 53 : 52;  // q = 2^-kPlace
    const uint64_t m = scale_round_even(p.m, p.e + kPlace);  // < 2^38
    if constexpr (Fl == Filter::Nearest) {
      ax.i0 = ax.i1 = W == Wrap::Repeat && m != 0 ? size - 1 : 0;
    } else {
      const int b = static_cast<int>(std::bit_width(n - 1));  // <= 14
      const uint64_t r = shift_round_even(n * m, b);  // n m < 2^52
      ax.i0 = W == Wrap::Repeat ? size - 1 : 0, ax.i1 = 0;
      const uint64_t half = uint64_t{1} << (kPlace - 1 - b);  // 1/2 in units of 2^b q
      ax.a = static_cast<float>(static_cast<int64_t>(half - r)) * pow2f(b - kPlace);
    }
    return ax;
  }
}

// axis_taps(reduce_coord(x, W), size, W, Fl), the same bits, given
// s = reduce_fixed<W>(x).
template <Wrap W, Filter Fl>
[[gnu::always_inline]] inline Axis planned_axis_taps(float x, int64_t s, uint32_t size) {
  if (s < 0) [[unlikely]] return tiny_axis_taps<W, Fl>(x, size);
  return fixed_axis_taps<W, Fl>(s, size);
}

template <Wrap W, Filter Fl>
[[gnu::always_inline]] inline Axis planned_axis_taps(float x, uint32_t size) {
  return planned_axis_taps<W, Fl>(x, reduce_fixed<W>(x), size);
}

}  // namespace smash::taps
