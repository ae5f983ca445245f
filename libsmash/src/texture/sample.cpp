// Texture lookups of the SMASH machine (Texture::sample).
//
// Semantics (tests/smash_texture/ checks each one):
//
// Coordinates. Normalized: on an axis of n texels, texel i covers [i/n,
//   (i+1)/n) and has its centre at (i + 0.5) / n (the OpenGL convention).
//   Coordinate (0, 0) is the top-left corner of the image: row 0 is the top
//   row of the file. 1D uses coord[0]; 2D coord[0..1]; 3D coord[0..2]
//   (z: slice 0 first); cube maps take coord[0..2] as a direction.
//
// Wrap, per axis (s: normalized coordinate, u = s * n in texels; all in
//   double in the reference sampler, so huge coordinates never reach an
//   integer conversion unreduced; the specialized sampler computes the same
//   taps in integers, for every float coordinate: taps.h):
//   Repeat: s -> s - floor(s); texel indices wrap modulo n.
//   Clamp:  clamp to edge: s -> clamp(s, 0, 1); texel indices clamp to
//           [0, n-1] (so filtering never reaches outside the edge texels).
//   Mirror: GL_MIRRORED_REPEAT: s -> s - 2 floor(s / 2) (period 2), texel
//           index m = i mod 2n reads m for m < n, else 2n - 1 - m.
//   Special values: NaN -> 0 before wrapping in every mode (so NaN reads like
//   coordinate 0). +-inf: Repeat and Mirror read like 0; Clamp clamps to the
//   edge (+inf -> the last texel, -inf -> the first). Huge finite values are
//   reduced exactly in floating point (1e30 is an even integer, so it reads
//   like 0 in Repeat and Mirror and like the last edge in Clamp).
//
// Filters. Nearest: the texel containing the (wrapped) coordinate,
//   i = floor(u). Linear: i0 = floor(u - 0.5), i1 = i0 + 1 with weight
//   a = (u - 0.5) - i0 on i1 (1D linear, 2D bilinear, 3D trilinear in space),
//   both indices wrapped as above. Taps of weight 0 are skipped, so an inf or
//   NaN texel never leaks into a neighbour's exact lookup. Weights and sums are
//   float, in a fixed order (deterministic; no FMA contraction).
//
// Cube maps. Face selection follows the OpenGL table (major axis ma, sc, tc):
//     +x: face 0, sc = -rz, tc = -ry     -x: face 1, sc = +rz, tc = -ry
//     +y: face 2, sc = +rx, tc = +rz     -y: face 3, sc = +rx, tc = -rz
//     +z: face 4, sc = +rx, tc = -ry     -z: face 5, sc = -rx, tc = -ry
//   s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2, then a 2D lookup in that
//   face with clamp to edge on both axes (the sampler's wrap is ignored).
//   Ties of the major axis go to x, then y (|x| >= |y|, |x| >= |z| picks x;
//   else |y| >= |z| picks y; else z), so the diagonal (1, 1, 1) reads +x. A
//   zero direction reads the centre of +x; a NaN component reads as above.
//   The selection is comparisons and sign changes of floats, the same in
//   every mode (select_face here, lod.h's cube_project for the binary32
//   rule: the same comparisons); s, t and their derivatives (below) are
//   double in reference (select_face) and binary32 in accurate, fast and
//   half (lod32::cube_lane; SPEC 7.6, "Cube maps").
//
// LOD. With derivatives (args.ddx / args.ddy, implicit or TXD):
//   rho = max(|(du/dx, dv/dx, dw/dx)|, |(du/dy, dv/dy, dw/dy)|) in texels of
//   level 0 (the GL spec's exact form, not its approximation), for cube maps
//   from the derivatives of the face coordinates s, t (quotient rule, GL 4.6
//   section 8.13.4; in double or binary32 by the mode's rule), lambda =
//   log2(rho) + bias (bias: args.bias, TXB). Two rules (SPEC 7.6), chosen by
//   the draw's mode (args.precision): reference takes the exact rule, in
//   double with log2 from <cmath> (lod_rho, lod_lambda: it only chooses
//   levels and blend weights, and every host's log2 is exact at the powers of
//   two that tests and typical renders hit; the specialized sampler computes
//   it without libm and picks the same levels and weights, below); accurate,
//   fast and half take the binary32 rule of lod.h (rho squared and lambda in
//   float, the fast mode's log2, the level picks in float), which both
//   samplers share. Without derivatives (vertex level): lambda = bias (0
//   without TXB).
//   NaN lambda reads as 0; a NaN in either derivative makes lambda NaN.
//   lambda <= 0: magnification, the mag filter on level 0.
//   lambda > 0: minification, the min filter; mip None: level 0; mip Nearest:
//   level d = 0 for lambda <= 1/2, else ceil(lambda + 1/2) - 1 (GL), clamped
//   to the last level; mip Linear: levels floor(lambda) and floor(lambda) + 1
//   blended by frac(lambda) (lambda past the last level: the last level).
//   The MIP chain (texture.cpp) is built on the first lookup that minifies
//   with a MIP filter, so a render that never minifies never builds one.
//
// Results: four components per active lane; channels beyond the texture's
// count read (0, 0, 0, 1). Inactive lanes (args.active[l] == 0) are left
// untouched; active == nullptr means every lane.
//
// Texture::sample and bound texture units run the specialized sampler
// (SamplePlan, texture_data.h; the last section of this file), chosen once
// per texture and sampler. The reference sampler (sample_reference), which
// it is tested against bit for bit, has two paths: a per-lane path for
// every target, format and sampler, and a staged path for the common case
// (linear 1D and 2D lookups of u8 textures: the procedural textures of
// scenes, 8-bit images), which takes a batch in stages over arrays: the
// active lanes, every lane's LOD and levels, the wrap reduction of every
// coordinate (once per lane, not once per level read), then the taps with
// the channel count known at compile time. All share the helpers below, in
// the same order of operations, so they give the same bits
// (tests/smash_texture checks it).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "formats/semantics/math.h"
#include "texture/lod.h"
#include "texture/taps.h"
#include "texture/texture_data.h"

namespace smash {

namespace math = formats::math;

using formats::TextureTarget;

namespace {

using namespace taps;  // the taps of one axis (taps.h)


// Filtered lookup of one level: dims 1, 2 or 3 axes (cube faces: 2 axes at
// slice `face`). Adds the weighted texels into acc[0..channels).
template <TexelFormat F>
void lookup_level(const Level& lv, uint32_t channels, int dims, const float* st, const Wrap* wrap, Filter f,
                  uint32_t face, float* acc) {
  Axis ax[3] = {};
  ax[0] = axis_taps(reduce_coord(st[0], wrap[0]), lv.width, wrap[0], f);
  if (dims >= 2) ax[1] = axis_taps(reduce_coord(st[1], wrap[1]), lv.height, wrap[1], f);
  if (dims >= 3) ax[2] = axis_taps(reduce_coord(st[2], wrap[2]), lv.depth, wrap[2], f);
  if (dims < 3) ax[2].i0 = ax[2].i1 = face;
  const uint8_t* bytes = lv.bytes.data();
  const float wx[2] = {1.0f - ax[0].a, ax[0].a};
  const float wy[2] = {1.0f - ax[1].a, ax[1].a};
  const float wz[2] = {1.0f - ax[2].a, ax[2].a};
  const uint32_t xs[2] = {ax[0].i0, ax[0].i1};
  const uint32_t ys[2] = {ax[1].i0, ax[1].i1};
  const uint32_t zs[2] = {ax[2].i0, ax[2].i1};
  for (int k = 0; k < 2; ++k) {
    if (wz[k] == 0.0f) continue;
    for (int j = 0; j < 2; ++j) {
      const float wzy = wz[k] * wy[j];
      if (wzy == 0.0f) continue;
      const size_t row = (static_cast<size_t>(zs[k]) * lv.height + ys[j]) * lv.width;
      for (int i = 0; i < 2; ++i) {
        const float w = wzy * wx[i];
        if (w == 0.0f) continue;
        const size_t o = (row + xs[i]) * channels;
        for (uint32_t c = 0; c < channels; ++c) acc[c] += w * texel::load<F>(bytes, o + c);
      }
    }
  }
}

// Cube face selection (table in the header comment) and the exact rule
// (reference; SPEC 7.6, "Cube maps"). Writes the face and the face
// coordinates, and when `d` is given (derivatives of the direction,
// d[axis][component]) the derivatives of s and t into ds[axis], dt[axis].
// The binary32 rule's cube_project (lod.h) selects the same face for every
// direction (tests/smash_texture/cube_binary32_test.cpp).
struct CubeFace {
  uint32_t face = 0;
  float s = 0.5f, t = 0.5f;
};

CubeFace select_face(const float r[3], const float (*d)[3], double ds[2], double dt[2]) {
  const float ax = std::fabs(r[0]), ay = std::fabs(r[1]), az = std::fabs(r[2]);
  int im, is, it;
  float ss, st;  // signs of sc and tc
  uint32_t face;
  if (ax >= ay && ax >= az) {
    im = 0, is = 2, it = 1;
    const bool pos = !(r[0] < 0.0f);
    face = pos ? 0 : 1, ss = pos ? -1.0f : 1.0f, st = -1.0f;
  } else if (ay >= az) {
    im = 1, is = 0, it = 2;
    const bool pos = !(r[1] < 0.0f);
    face = pos ? 2 : 3, ss = 1.0f, st = pos ? 1.0f : -1.0f;
  } else {
    im = 2, is = 0, it = 1;
    const bool pos = !(r[2] < 0.0f);
    face = pos ? 4 : 5, ss = pos ? 1.0f : -1.0f, st = -1.0f;
  }
  CubeFace cf;
  cf.face = face;
  const double ma = std::fabs(static_cast<double>(r[im]));
  if (ds) ds[0] = ds[1] = dt[0] = dt[1] = 0.0;
  if (ma == 0.0) return cf;  // zero direction: centre of +x
  const double sc = ss * static_cast<double>(r[is]), tc = st * static_cast<double>(r[it]);
  cf.s = static_cast<float>(0.5 * (sc / ma + 1.0));
  cf.t = static_cast<float>(0.5 * (tc / ma + 1.0));
  if (d) {
    const double sgn = r[im] < 0.0f ? -1.0 : 1.0;  // d|ma| = sgn * d ma
    for (int k = 0; k < 2; ++k) {
      const double dsc = ss * static_cast<double>(d[k][is]);
      const double dtc = st * static_cast<double>(d[k][it]);
      const double dma = sgn * static_cast<double>(d[k][im]);
      ds[k] = 0.5 * (dsc * ma - sc * dma) / (ma * ma);
      dt[k] = 0.5 * (dtc * ma - tc * dma) / (ma * ma);
    }
  }
  return cf;
}

// The face of lane l of a cube lookup, and in dd[d/dx, d/dy][axis] the
// derivatives of its face coordinates s and t (0 without derivatives; the
// third axis 0).
[[gnu::always_inline]] inline CubeFace lane_face(const LookupArgs& args, uint32_t l, bool have_derivs,
                                                 double (&dd)[2][3]) {
  const float r[3] = {args.coord[0][l], args.coord[1][l], args.coord[2][l]};
  float d[2][3] = {};
  if (have_derivs) {
    for (int c = 0; c < 3; ++c) d[0][c] = args.ddx[c][l], d[1][c] = args.ddy[c][l];
  }
  double ds[2], dt[2];
  const CubeFace cf = select_face(r, have_derivs ? d : nullptr, ds, dt);
  for (int k = 0; k < 2; ++k) dd[k][0] = ds[k], dd[k][1] = dt[k], dd[k][2] = 0.0;
  return cf;
}

// Lane l of a cube lookup by the binary32 rule (lod32::cube_lane; the
// derivatives read where `lod`: the level of detail matters).
[[gnu::always_inline]] inline lod32::CubeLane lane_face_binary32(const LookupArgs& args, uint32_t l, bool lod,
                                                                 float bias, const float (&size)[3]) {
  const float r[3] = {args.coord[0][l], args.coord[1][l], args.coord[2][l]};
  float d[2][3] = {};
  if (!lod) return lod32::cube_lane<false>(r, d, bias, size);
  for (int c = 0; c < 3; ++c) d[0][c] = args.ddx[c][l], d[1][c] = args.ddy[c][l];
  return lod32::cube_lane<true>(r, d, bias, size);
}

// lambda from the derivatives dd[d/dx, d/dy][axis] of the `dims` filtered
// coordinates (header comment, LOD), added to `bias`; NaN reads as 0.
// rho (header comment, LOD) from the derivatives dd of the `dims` filtered
// coordinates.
template <int MaxDims = 3>
[[gnu::always_inline]] inline double lod_rho(const double (*dd)[3], const double* size, int dims) {
  double len2[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    for (int c = 0; c < dims && c < MaxDims; ++c) {
      const double v = dd[k][c] * size[c];
      len2[k] += v * v;
    }
  }
  // A NaN in either derivative vector makes lambda NaN (read as 0, SPEC
  // 7.6), whichever of the two it is in: std::max drops a NaN second
  // argument, so it would take d/dx alone when only d/dy is NaN.
  const double longer = std::isnan(len2[1]) ? len2[1] : std::max(len2[0], len2[1]);
  return std::sqrt(longer);
}

template <int MaxDims = 3>
[[gnu::always_inline]] inline double lod_lambda(double bias, const double (*dd)[3], const double* size, int dims) {
  double lambda = bias;
  if (dd) lambda += std::log2(lod_rho<MaxDims>(dd, size, dims));  // LOD selection only (header comment)
  if (std::isnan(lambda)) lambda = 0.0;
  return lambda;
}

// The binary32 rule's lambda (lod.h) of the reference sampler's 1D, 2D and
// 3D lanes, from the derivatives dd as the exact rule takes them (nullptr:
// none): floats widened, exactly. Cube maps take lane_face_binary32.
template <int MaxDims = 3>
[[gnu::always_inline]] inline float binary32_lambda(float bias, const double (*dd)[3], const double* size, int dims) {
  if (!dd) return lod32::lambda(bias);
  float dd32[2][3] = {}, size32[3] = {};
  for (int c = 0; c < dims && c < MaxDims; ++c) {
    size32[c] = static_cast<float>(size[c]);
    for (int k = 0; k < 2; ++k) dd32[k][c] = static_cast<float>(dd[k][c]);
  }
  const float rho2 = dims == 1   ? lod32::rho2<1>(dd32, size32)
                     : dims == 2 ? lod32::rho2<2>(dd32, size32)
                                 : lod32::rho2<3>(dd32, size32);
  return lod32::lambda(bias, rho2);
}

// The level(s) a lane of LOD lambda reads (header comment, LOD).
struct LevelPick {
  uint32_t level = 0;     // the level read (mip Linear: the finer of two)
  float blend = 0.0f;     // mip Linear: the weight of level + 1; 0 reads `level` alone
  bool minified = false;  // the min filter applies, else the mag filter
};

// `last` is the last level of the chain; the chain must be built when
// lambda > 0 and the sampler has a MIP filter. Real: double for the exact
// rule (reference), float for the binary32 rule (lod.h); lambda is not NaN.
template <class Real>
[[gnu::always_inline]] inline LevelPick pick_levels(Real lambda, MipFilter mip, uint32_t last) {
  LevelPick p;
  if (lambda <= Real(0)) return p;
  p.minified = true;
  if (mip == MipFilter::None) return p;
  const Real lam = std::min(lambda, static_cast<Real>(last) + Real(1));  // bounded before int conversion
  if (mip == MipFilter::Nearest) {
    // ceil(lam + 1/2) - 1 for lam > 1/2, by the truncation (floor here:
    // 1 < t <= last + 3/2): t's integer part, less 1 where t is an
    // integer. In float, t = lam + 1/2 is exact for lam < 15.5, and a
    // larger lam reads the last level (a chain has at most 15) either way.
    uint32_t d = 0;
    if (lam > Real(0.5)) {
      const Real t = lam + Real(0.5);
      const auto i = static_cast<uint32_t>(t);
      d = static_cast<Real>(i) == t ? i - 1u : i;
    }
    p.level = std::min(d, last);
  } else if (lam >= static_cast<Real>(last)) {
    p.level = last;
  } else {
    // 0 < lam < last < 32: the conversion truncates, which is floor here,
    // and lam - level is exact (in float too: the fraction of a float).
    p.level = static_cast<uint32_t>(lam);
    p.blend = static_cast<float>(lam - static_cast<Real>(p.level));
  }
  return p;
}

// Whether a lookup with derivatives needs its LOD: without a MIP filter and
// with one filter for both cases, every lambda reads the same level the same
// way.
bool lod_matters(const Sampler& smp) { return smp.mip != MipFilter::None || smp.min != smp.mag; }

template <TexelFormat F>
void sample_per_lane_impl(Texture::Data& data, const Sampler& smp, const LookupArgs& args) {
  const TextureTarget target = data.target;
  const bool cube = target == TextureTarget::Cube;
  const int dims = cube ? 2 : formats::texture_target_dims(target);  // axes filtered within a level
  const int cdims = cube ? 3 : dims;                                  // coordinate components read
  bool have_derivs = true;
  for (int c = 0; c < cdims; ++c) have_derivs = have_derivs && args.ddx[c] && args.ddy[c];
  const Wrap clamp2[3] = {Wrap::Clamp, Wrap::Clamp, Wrap::Clamp};
  const Wrap* wrap = cube ? clamp2 : smp.wrap.data();
  const double size[3] = {static_cast<double>(data.base.width), static_cast<double>(data.base.height),
                          static_cast<double>(data.base.depth)};
  const float size32[3] = {static_cast<float>(size[0]), static_cast<float>(size[1]), static_cast<float>(size[2])};
  const uint32_t channels = data.channels;
  const bool use_lod = have_derivs && lod_matters(smp);
  const bool exact_lod = args.precision == Precision::Reference;
  bool mips_ready = false;
  uint32_t last = 0;

  for (uint32_t l = 0; l < args.lanes; ++l) {
    if (args.active && args.active[l] == 0) continue;
    float st[3] = {args.coord[0][l], dims >= 2 ? args.coord[1][l] : 0.0f, dims >= 3 ? args.coord[2][l] : 0.0f};
    uint32_t face = 0;
    const float bias = args.bias ? args.bias[l] : 0.0f;
    // lambda by the mode's rule (SPEC 7.6); a binary32 lambda widens exactly.
    double lambda;
    if (cube && !exact_lod) {  // the binary32 cube rule: face, s, t and lambda in float
      const lod32::CubeLane cl = lane_face_binary32(args, l, use_lod, bias, size32);
      face = cl.face, st[0] = cl.s, st[1] = cl.t;
      lambda = static_cast<double>(cl.lambda);
    } else {
      double dd[2][3] = {};  // d/dx, d/dy of the level-filtered coordinates
      if (cube) {
        const CubeFace cf = lane_face(args, l, have_derivs, dd);
        face = cf.face;
        st[0] = cf.s, st[1] = cf.t;
      } else if (have_derivs) {
        for (int c = 0; c < dims; ++c) dd[0][c] = args.ddx[c][l], dd[1][c] = args.ddy[c][l];
      }
      lambda = exact_lod ? lod_lambda(static_cast<double>(bias), use_lod ? dd : nullptr, size, dims)
                         : static_cast<double>(binary32_lambda(bias, use_lod ? dd : nullptr, size, dims));
    }
    if (lambda > 0.0 && smp.mip != MipFilter::None && !mips_ready) {  // once per call
      data.ensure_mips();
      mips_ready = true;
      last = data.built_levels() - 1;
    }
    const LevelPick pick = exact_lod ? pick_levels(lambda, smp.mip, last)
                                     : pick_levels(static_cast<float>(lambda), smp.mip, last);
    const Filter filter = pick.minified ? smp.min : smp.mag;
    float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    lookup_level<F>(data.level(pick.level), channels, dims, st, wrap, filter, face, acc);
    if (pick.blend != 0.0f) {
      float a2[4] = {0.0f, 0.0f, 0.0f, 0.0f};
      lookup_level<F>(data.level(pick.level + 1), channels, dims, st, wrap, filter, face, a2);
      for (uint32_t c = 0; c < channels; ++c) acc[c] = (1.0f - pick.blend) * acc[c] + pick.blend * a2[c];
    }
    for (uint32_t c = channels; c < 4; ++c) acc[c] = c == 3 ? 1.0f : 0.0f;
    for (int c = 0; c < 4; ++c) args.out[c][l] = acc[c];
  }
}

// ---------------------------------------------------------------------------
// The specialized sampler (texture_data.h, SamplePlan): the reference's
// rules and order of operations, staged over blocks of kStageLanes lanes
// like the staged path, each stage a function chosen by plan_sampler for the
// static state (format, target, channels, filters, MIP filter, wrap of each
// axis; the stages are the last section of this file, where its linear 1D
// and 2D u8 lookups run lane by lane: planned_linear_u8). Two changes of
// method, each proven to give the reference's bits:
//
// Taps in integers (taps.h, planned_axis_taps): the wrap reduction in fixed
// point, then index and weight by shifts and masks, and for tiny
// coordinates (0 < |x| < 2^-15) the reference's roundings of its doubles
// reproduced in integers; no double for any coordinate.
//
// log2 without libm, for the exact rule (reference mode; the binary32
// rule's lambda, below, is its own). lambda = bias + log2(rho) comes from the exponent of
// rho, a table and a series for the log2 of its significand: within a slack
// of 2^-43 + 2^-48 |lambda| of the reference's lambda (both are within a few
// ulps of bias + the exact log2: libm's log2 is within an ulp). The levels
// and blend weight are picked at both ends of that interval; when they
// agree, they are the reference's picks (each is monotone in lambda between
// the steps of the level pick); when they do not (lambda within the slack
// of a level step or of a rounding edge of the float blend weight), the
// lane takes the reference's lod_lambda. A power of two rho has an exact
// log2 (its integer exponent) and no slack.
//
// The exact rule stays double (reference mode): rho is its double
// arithmetic, and the blend weight float(lambda - level) carries lambda's
// bits down to the float's last place, so the check above needs a log2
// within about 2^-43 of libm's. Accurate, fast and half take the binary32
// rule instead (lod.h, SPEC 7.6: its own bits, within a stated bound of the
// exact rule's lambda): planned_levels_binary32 computes the lambda of
// every lane of a block in one loop of float operations without branches
// (vector code), no double, no libm, no slack, no fallback, no memo.


// log2(rho) for a positive normal finite rho: rho = m 2^e with m in [1, 2),
// m = c (1 + r) with c the centre of m's 1/128 of [1, 2) (a table of 1/c and
// log2 c, made once with <cmath>), |r| < 2^-8, and log2(1 + r) by its
// series to r^5 (the first term left out is below r^6 / (6 ln 2) < 1e-15).
// The table's entries and r (from one rounded product) are within an ulp:
// all within the 2^-43 of the slack (above).
struct Log2Table {
  double inv_centre[128], log2_centre[128];
  Log2Table() {
    for (int i = 0; i < 128; ++i) {
      const double c = 1.0 + (i + 0.5) / 128.0;
      inv_centre[i] = 1.0 / c;
      log2_centre[i] = std::log2(c);
    }
  }
};
// Made on first use (a function-local static), so a lookup from any static
// initializer finds it made.
inline const Log2Table& log2_table() {
  static const Log2Table table;
  return table;
}

inline double log2_normal(double rho, const Log2Table& table) {
  const auto b = std::bit_cast<uint64_t>(rho);
  const int e = static_cast<int>(b >> 52) - 1023;
  const double m = std::bit_cast<double>((b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
  const auto i = static_cast<size_t>((b >> 45) & 127);  // m's top 7 fraction bits
  const double r = m * table.inv_centre[i] - 1.0;
  constexpr double kInvLn2 = 1.4426950408889634;  // 1 / ln 2
  double p = r * (1.0 / 5.0) - 0.25;
  p = p * r + 1.0 / 3.0;
  p = p * r - 0.5;
  p = p * r + 1.0;
  return (static_cast<double>(e) + table.log2_centre[i]) + r * p * kInvLn2;
}

// lambda (lod_lambda) within `slack` of the reference's.
struct Lambda {
  double value = 0.0;
  double slack = 0.0;
};

// planned_lambda from rho (lod_rho) and the bias. Magnified lanes take no
// log2: where rho <= 1 (log2(rho) <= 0, the reference's too: libm's log2 is
// 0 at 1 and negative below) or NaN, and the bias is <= 0 or NaN, the
// reference's lambda is <= 0 or NaN (read as 0), which picks as 0 does.
[[gnu::always_inline]] inline Lambda planned_lambda_of_rho(double bias, double rho, const Log2Table& table) {
  if (!(rho > 1.0) && !(bias > 0.0)) return {0.0, 0.0};
  Lambda lam{bias, 0.0};
  const auto b = std::bit_cast<uint64_t>(rho);
  const uint64_t exponent = (b >> 52) & 0x7FF;
  if (exponent != 0 && exponent != 0x7FF && (b >> 63) == 0) {
    if ((b & 0x000FFFFFFFFFFFFFull) == 0) {  // a power of two: its exponent
      lam.value += static_cast<double>(static_cast<int>(exponent) - 1023);
    } else {
      lam.value += log2_normal(rho, table);
      lam.slack = 0x1p-43 + std::fabs(lam.value) * 0x1p-48;
    }
  } else if (rho == 0.0) {
    lam.value += -std::numeric_limits<double>::infinity();
  } else if (exponent == 0x7FF) {
    lam.value += rho;  // +inf, or NaN
  } else {
    lam.value += std::log2(rho);  // subnormal
  }
  if (std::isnan(lam.value)) lam = {0.0, 0.0};
  return lam;
}

template <int Dims>
[[gnu::always_inline]] inline Lambda planned_lambda(double bias, const double (*dd)[3], const double* size) {
  if (dd) return planned_lambda_of_rho(bias, lod_rho<Dims>(dd, size, Dims), log2_table());
  return std::isnan(bias) ? Lambda{} : Lambda{bias, 0.0};
}

// The levels of a lane of lambda `lam` (planned_lambda): pick_levels at both
// ends of its interval, or where they differ at the reference's lambda
// (`exact()`).
template <class Exact>
[[gnu::always_inline]] inline LevelPick verified_pick(const Lambda& lam, MipFilter mip, uint32_t last, Exact exact) {
  if (lam.slack == 0.0) return pick_levels(lam.value, mip, last);
  const LevelPick lo = pick_levels(lam.value - lam.slack, mip, last);
  const LevelPick hi = pick_levels(lam.value + lam.slack, mip, last);
  if (lo.level == hi.level && lo.minified == hi.minified &&
      std::bit_cast<uint32_t>(lo.blend) == std::bit_cast<uint32_t>(hi.blend))
    return lo;
  return pick_levels(exact(), mip, last);
}

// ---------------------------------------------------------------------------
// The staged path: linear (mag and min) 1D/2D lookups of u8 textures, in
// blocks of kStageLanes lanes. The arithmetic stages run over the whole block
// (fixed trip counts, local arrays: GCC vectorizes them); LOD, wrap
// reduction and texel reads run over the active lanes.

constexpr uint32_t kStageLanes = 64;  // the shader unit's chunk

struct LevelView {
  const uint8_t* bytes = nullptr;
  uint32_t width = 1, height = 1;
};

// math::floor_exact for |v| < 2^31 other than -0 (texel coordinates of a
// reduced coordinate, v = u - 0.5 >= -0.5), through the int32 conversion
// SSE2 has for two doubles at once.
[[gnu::always_inline]] inline double floor_bounded(double v) {
  const double t = static_cast<double>(static_cast<int32_t>(v));
  return t > v ? t - 1.0 : t;
}

// Linear taps of one axis for every lane of a block (axis_taps), from the
// reduced coordinates s and the axis' size at each lane's level. The indices
// of a reduced coordinate are bounded (i0 in [-1, n - 1] for Repeat and
// Clamp, [-1, 2n - 1] for Mirror; i1 = i0 + 1), so wrap_index's modulo is a
// conditional add or subtract here.
template <Wrap W>
[[gnu::always_inline]] inline void linear_taps(const double* __restrict s, const int32_t* __restrict size,
                                               int32_t* __restrict i0, int32_t* __restrict i1,
                                               float* __restrict a) {
  for (uint32_t l = 0; l < kStageLanes; ++l) {
    const int32_t n = size[l];
    const double u = s[l] * static_cast<double>(n);
    const double v = u - 0.5;
    const double fl = floor_bounded(v);
    int32_t j0 = static_cast<int32_t>(fl);
    int32_t j1 = j0 + 1;
    if constexpr (W == Wrap::Repeat) {
      j0 = j0 < 0 ? j0 + n : j0;
      j1 = j1 >= n ? j1 - n : j1;
    } else if constexpr (W == Wrap::Clamp) {
      j0 = j0 < 0 ? 0 : j0;
      j1 = j1 > n - 1 ? n - 1 : j1;
    } else {  // i mod 2n, then reflected
      const int32_t period = 2 * n;
      j0 = j0 < 0 ? j0 + period : j0;
      j1 = j1 >= period ? j1 - period : j1;
      j0 = j0 < n ? j0 : period - 1 - j0;
      j1 = j1 < n ? j1 : period - 1 - j1;
    }
    i0[l] = j0;
    i1[l] = j1;
    a[l] = static_cast<float>(v - fl);
  }
}

[[gnu::always_inline]] inline void linear_taps(Wrap w, const double* s, const int32_t* size, int32_t* i0,
                                               int32_t* i1, float* a) {
  switch (w) {
    case Wrap::Repeat: linear_taps<Wrap::Repeat>(s, size, i0, i1, a); return;
    case Wrap::Clamp: linear_taps<Wrap::Clamp>(s, size, i0, i1, a); return;
    case Wrap::Mirror: linear_taps<Wrap::Mirror>(s, size, i0, i1, a); return;
  }
}

template <Wrap W>
void reduce_lanes(const float* coord, uint32_t begin, const uint32_t* lane, uint32_t n, double* s) {
  for (uint32_t k = 0; k < n; ++k) s[lane[k]] = reduce_coord(coord[begin + lane[k]], W);
}

void reduce_lanes(const float* coord, uint32_t begin, const uint32_t* lane, uint32_t n, Wrap w, double* s) {
  switch (w) {
    case Wrap::Repeat: reduce_lanes<Wrap::Repeat>(coord, begin, lane, n, s); return;
    case Wrap::Clamp: reduce_lanes<Wrap::Clamp>(coord, begin, lane, n, s); return;
    case Wrap::Mirror: reduce_lanes<Wrap::Mirror>(coord, begin, lane, n, s); return;
  }
}

// One linear lookup for every lane of a block at level[l] (lookup_level's
// taps and sums for a linear filter): 2 taps per lane in 1D, 4 in 2D, summed
// in lookup_level's order. A 2D lookup's slice weight is 1 (wz * wy = wy
// exactly), a 1D lookup's row weight too; a tap of weight 0 adds +0 (u8
// texels are finite), which leaves a sum that starts at +0 as it is, the same
// as skipping it. Texels are read for the lanes in `lane`, or for the whole
// block where `lane` is null (every lane's level and reduced coordinates
// are valid: inactive lanes read coordinate 0 of level 0); acc is
// meaningful for those lanes.
template <int Dims, uint32_t C>
[[gnu::always_inline]] inline void linear_u8_lanes(const LevelView* views, const uint32_t* level,
                                                   const double (&s)[2][kStageLanes], const Wrap* wrap,
                                                   const uint32_t* lane, uint32_t n,
                                                   float (&acc)[C][kStageLanes]) {
  constexpr int kTaps = 2 * Dims;
  int32_t size[2][kStageLanes];
  for (uint32_t l = 0; l < kStageLanes; ++l) {
    size[0][l] = static_cast<int32_t>(views[level[l]].width);
    size[1][l] = static_cast<int32_t>(views[level[l]].height);
  }
  int32_t i0[2][kStageLanes], i1[2][kStageLanes];
  float a[2][kStageLanes];
  for (int d = 0; d < Dims; ++d) linear_taps(wrap[d], s[d], size[d], i0[d], i1[d], a[d]);

  float w[kTaps][kStageLanes];  // tap order: (y0 x0, y0 x1, y1 x0, y1 x1)
  for (uint32_t l = 0; l < kStageLanes; ++l) {
    const float wx0 = 1.0f - a[0][l], wx1 = a[0][l];
    if constexpr (Dims == 1) {
      w[0][l] = wx0, w[1][l] = wx1;
    } else {
      const float wy0 = 1.0f - a[1][l], wy1 = a[1][l];
      w[0][l] = wy0 * wx0, w[1][l] = wy0 * wx1, w[2][l] = wy1 * wx0, w[3][l] = wy1 * wx1;
    }
  }

  float t[kTaps][C][kStageLanes];
  const auto read_texels = [&](uint32_t l) [[gnu::always_inline]] {
    const LevelView& lv = views[level[l]];
    const size_t xs[2] = {static_cast<size_t>(i0[0][l]), static_cast<size_t>(i1[0][l])};
    size_t rows[2] = {0, 0};
    if constexpr (Dims == 2) {
      rows[0] = static_cast<size_t>(i0[1][l]) * lv.width, rows[1] = static_cast<size_t>(i1[1][l]) * lv.width;
    }
#pragma GCC unroll 4
    for (int k = 0; k < kTaps; ++k) {
      const uint8_t* texel = lv.bytes + (rows[k / 2] + xs[k % 2]) * C;
#pragma GCC unroll 4
      for (uint32_t c = 0; c < C; ++c) t[k][c][l] = texel::kUnorm8[texel[c]];
    }
  };
  if (lane) {
    std::fill(&t[0][0][0], &t[0][0][0] + sizeof t / sizeof(float), 0.0f);
    for (uint32_t k = 0; k < n; ++k) read_texels(lane[k]);
  } else {
    for (uint32_t l = 0; l < kStageLanes; ++l) read_texels(l);
  }

  for (uint32_t c = 0; c < C; ++c) {
    for (uint32_t l = 0; l < kStageLanes; ++l) {
      float sum = 0.0f;
#pragma GCC unroll 4
      for (int k = 0; k < kTaps; ++k) sum += w[k][l] * t[k][c][l];
      acc[c][l] = sum;
    }
  }
}

template <int Dims, uint32_t C>
void sample_staged_block(Texture::Data& data, const Sampler& smp, const LookupArgs& args, uint32_t begin,
                         uint32_t end) {
  // The active lanes (offsets from `begin`).
  uint32_t lane[kStageLanes];
  uint32_t n = 0;
  for (uint32_t l = begin; l < end; ++l) {
    if (!args.active || args.active[l] != 0) lane[n++] = l - begin;
  }
  if (n == 0) return;

  // LOD and levels of every active lane.
  bool have_derivs = true;
  for (int c = 0; c < Dims; ++c) have_derivs = have_derivs && args.ddx[c] && args.ddy[c];
  const bool use_lod = have_derivs && smp.mip != MipFilter::None;  // min == mag
  const double size[3] = {static_cast<double>(data.base.width), static_cast<double>(data.base.height), 1.0};
  const bool exact_lod = args.precision == Precision::Reference;
  double lambda[kStageLanes];  // by the mode's rule (SPEC 7.6); a binary32 lambda widens exactly
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t l = begin + lane[k];
    double dd[2][3] = {};
    if (use_lod) {
      for (int c = 0; c < Dims; ++c) dd[0][c] = args.ddx[c][l], dd[1][c] = args.ddy[c][l];
    }
    const float bias = args.bias ? args.bias[l] : 0.0f;
    lambda[k] = exact_lod ? lod_lambda<Dims>(static_cast<double>(bias), use_lod ? dd : nullptr, size, Dims)
                          : static_cast<double>(binary32_lambda<Dims>(bias, use_lod ? dd : nullptr, size, Dims));
  }
  uint32_t last = 0;
  if (smp.mip != MipFilter::None) {
    bool minifies = false;
    for (uint32_t k = 0; k < n; ++k) minifies = minifies || lambda[k] > 0.0;
    if (minifies) {
      data.ensure_mips();
      last = data.built_levels() - 1;
    }
  }
  LevelView views[32];  // a chain has at most log2(16384) + 1 levels
  for (uint32_t k = 0; k <= last; ++k) {
    const Level& lv = data.level(k);
    views[k] = {lv.bytes.data(), lv.width, lv.height};
  }
  uint32_t level[kStageLanes] = {}, level2[kStageLanes] = {};
  float blend[kStageLanes] = {};
  uint32_t blended[kStageLanes];  // the active lanes that read two levels
  uint32_t nb = 0;
  for (uint32_t k = 0; k < n; ++k) {
    const LevelPick p = exact_lod ? pick_levels(lambda[k], smp.mip, last)
                                  : pick_levels(static_cast<float>(lambda[k]), smp.mip, last);
    const uint32_t l = lane[k];
    level[l] = level2[l] = p.level;
    blend[l] = p.blend;
    if (p.blend != 0.0f) {
      level2[l] = p.level + 1;
      blended[nb++] = l;
    }
  }

  // Wrap reduction of every coordinate, once for all the levels a lane reads.
  double s[2][kStageLanes] = {};
  for (int d = 0; d < Dims; ++d) {
    reduce_lanes(args.coord[d], begin, lane, n, smp.wrap[static_cast<size_t>(d)], s[d]);
  }

  // Taps, and the blend of two levels.
  float acc[C][kStageLanes];
  linear_u8_lanes<Dims, C>(views, level, s, smp.wrap.data(), nullptr, 0, acc);
  if (nb != 0) {
    float acc2[C][kStageLanes];
    linear_u8_lanes<Dims, C>(views, level2, s, smp.wrap.data(), blended, nb, acc2);
    for (uint32_t c = 0; c < C; ++c) {
      for (uint32_t l = 0; l < kStageLanes; ++l) {
        const float f = blend[l];
        const float mixed = (1.0f - f) * acc[c][l] + f * acc2[c][l];
        acc[c][l] = f == 0.0f ? acc[c][l] : mixed;
      }
    }
  }
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t l = lane[k];
    for (uint32_t c = 0; c < 4; ++c) args.out[c][begin + l] = c < C ? acc[c < C ? c : 0][l] : (c == 3 ? 1.0f : 0.0f);
  }
}

template <int Dims, uint32_t C>
void sample_staged_impl(Texture::Data& data, const Sampler& smp, const LookupArgs& args) {
  for (uint32_t begin = 0; begin < args.lanes; begin += kStageLanes) {
    sample_staged_block<Dims, C>(data, smp, args, begin, std::min(args.lanes, begin + kStageLanes));
  }
}

template <int Dims>
void sample_staged_dims(Texture::Data& data, const Sampler& smp, const LookupArgs& args) {
  switch (data.channels) {
    case 1: sample_staged_impl<Dims, 1>(data, smp, args); return;
    case 2: sample_staged_impl<Dims, 2>(data, smp, args); return;
    case 3: sample_staged_impl<Dims, 3>(data, smp, args); return;
    default: sample_staged_impl<Dims, 4>(data, smp, args); return;
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// The specialized sampler's stages (SamplePlan).

// The state of one block of a planned lookup. Per active lane k (0..n): its
// offset from `begin`, level, blend weight, filter; per lane j of the
// blended list (0..nb): the index k of a lane that reads two levels. Taps
// and sums: [second level][axis or channel][k or j].
struct SampleBlock {
  const LookupArgs* args = nullptr;
  uint32_t begin = 0;
  uint32_t n = 0, nb = 0;
  uint32_t lane[kStageLanes];
  uint32_t level[kStageLanes];
  float blend[kStageLanes];
  bool minified[kStageLanes];
  uint32_t blended[kStageLanes];
  uint32_t last = 0;
  Level const* views[32];  // the chain, levels 0..last
  Axis ax[2][3][kStageLanes];
  float acc[2][4][kStageLanes];
  // Cube maps: per lane offset, the face and the coordinates in it.
  uint32_t face[kStageLanes];
  float face_st[2][kStageLanes];
};

namespace {

// The block's lanes from `begin` whose result is used (b.lane, b.n);
// false where there are none.
bool active_lanes(SampleBlock& b, const LookupArgs& args, uint32_t begin) {
  const uint32_t end = std::min(args.lanes, begin + kStageLanes);
  b.begin = begin;
  b.n = 0;
  if (!args.active) {
    for (uint32_t l = begin; l < end; ++l) b.lane[b.n++] = l - begin;
    return b.n != 0;
  }
  for (uint32_t l = begin; l < end; ++l) {  // without a branch: the lane is written, and kept where active
    b.lane[b.n] = l - begin;
    b.n += args.active[l] != 0 ? 1 : 0;
  }
  return b.n != 0;
}

// Lanes whose bias and rho have the same bits have the same lambda and
// level picks, the reference's too (both are functions of the two), so a
// lane takes those of one of the two lanes before it where they match: the
// lanes of a 2x2 quad share d/dx along a row and d/dy along a column, and
// rho is the longer of the two, so where one of them is the longer for a
// quad, lanes of that quad share rho.
struct LodMemo {
  uint64_t rho[kStageLanes], bias[kStageLanes];
  uint32_t same[kStageLanes];  // per lane k: k, or an earlier lane of the same bias and rho
  // Records lane k's bias and rho; returns same[k].
  [[gnu::always_inline]] uint32_t record(uint32_t k, double bias_k, double rho_k) {
    rho[k] = std::bit_cast<uint64_t>(rho_k), bias[k] = std::bit_cast<uint64_t>(bias_k);
    uint32_t match = k;
    if (k >= 1 && rho[k - 1] == rho[k] && bias[k - 1] == bias[k]) {
      match = same[k - 1];
    } else if (k >= 2 && rho[k - 2] == rho[k] && bias[k - 2] == bias[k]) {
      match = same[k - 2];
    }
    return same[k] = match;
  }
};

// The levels of the block's lanes from their lambdas (planned_lambda):
// builds the MIP chain where one may minify, and takes `exact(k)`, the
// reference's lambda of lane k, where verified_pick needs it. A lane k with
// same[k] != k takes that lane's picks (LodMemo).
// The block's view of the MIP chain (b.last, b.views), built first where a
// lane of the block may minify (`minifies`) with a MIP filter.
template <MipFilter Mip>
[[gnu::always_inline]] inline void block_chain(Texture::Data& data, SampleBlock& b, bool minifies) {
  b.last = 0;
  if (Mip != MipFilter::None && minifies) {
    data.ensure_mips();
    b.last = data.built_levels() - 1;
  }
  for (uint32_t k = 0; k <= b.last; ++k) b.views[k] = &data.level(k);
}

template <MipFilter Mip, class Exact>
[[gnu::always_inline]] inline void pick_block_levels(Texture::Data& data, SampleBlock& b, const Lambda* lam,
                                                     const uint32_t* same, Exact exact) {
  bool minifies = false;
  for (uint32_t k = 0; k < b.n; ++k) minifies = minifies || lam[k].value + lam[k].slack > 0.0;
  block_chain<Mip>(data, b, minifies);
  b.nb = 0;
  for (uint32_t k = 0; k < b.n; ++k) {
    const uint32_t m = same[k];
    if (m != k) {
      b.level[k] = b.level[m], b.blend[k] = b.blend[m], b.minified[k] = b.minified[m];
    } else {
      const LevelPick p = verified_pick(lam[k], Mip, b.last, [&] { return exact(k); });
      b.level[k] = p.level, b.blend[k] = p.blend, b.minified[k] = p.minified;
    }
    if (b.blend[k] != 0.0f) b.blended[b.nb++] = k;
  }
}

template <int Dims, MipFilter Mip>
void planned_levels(Texture::Data& data, const SamplePlan& plan, SampleBlock& b) {
  const LookupArgs& args = *b.args;
  bool have_derivs = true;
  for (int c = 0; c < Dims; ++c) have_derivs = have_derivs && args.ddx[c] && args.ddy[c];
  const bool use_lod = have_derivs && lod_matters(plan.sampler);
  const double size[3] = {static_cast<double>(data.base.width), static_cast<double>(data.base.height),
                          static_cast<double>(data.base.depth)};
  Lambda lam[kStageLanes];
  LodMemo memo;
  const Log2Table& table = log2_table();
  for (uint32_t k = 0; k < b.n; ++k) {
    const uint32_t l = b.begin + b.lane[k];
    const double bias = args.bias ? static_cast<double>(args.bias[l]) : 0.0;
    if (use_lod) {
      double dd[2][3] = {};
      for (int c = 0; c < Dims; ++c) dd[0][c] = args.ddx[c][l], dd[1][c] = args.ddy[c][l];
      const double rho = lod_rho<Dims>(dd, size, Dims);
      const uint32_t m = memo.record(k, bias, rho);
      lam[k] = m != k ? lam[m] : planned_lambda_of_rho(bias, rho, table);
    } else {
      memo.same[k] = k;
      lam[k] = planned_lambda<Dims>(bias, nullptr, size);
    }
  }
  pick_block_levels<Mip>(data, b, lam, memo.same, [&](uint32_t k) {
    const uint32_t l = b.begin + b.lane[k];
    double dd[2][3] = {};
    for (int c = 0; c < Dims; ++c) dd[0][c] = args.ddx[c][l], dd[1][c] = args.ddy[c][l];
    return lod_lambda<Dims>(args.bias ? static_cast<double>(args.bias[l]) : 0.0, dd, size, Dims);
  });
}

// What both rules' cube_levels read of a lookup: whether it has the three
// derivatives, whether its level of detail matters, and level 0's size.
struct CubeLodInputs {
  bool have_derivs = true;
  bool use_lod = false;
  double size[3];
  CubeLodInputs(const Texture::Data& data, const SamplePlan& plan, const LookupArgs& args)
      : size{static_cast<double>(data.base.width), static_cast<double>(data.base.height),
             static_cast<double>(data.base.depth)} {
    for (int c = 0; c < 3; ++c) have_derivs = have_derivs && args.ddx[c] && args.ddy[c];
    use_lod = have_derivs && lod_matters(plan.sampler);
  }
};

// Cube maps: each lane's face, face coordinates and their derivatives
// (select_face, as the reference takes them), then the levels of the face
// coordinates' lambda.
template <MipFilter Mip>
void cube_levels(Texture::Data& data, const SamplePlan& plan, SampleBlock& b) {
  const LookupArgs& args = *b.args;
  const CubeLodInputs in(data, plan, args);
  const bool have_derivs = in.have_derivs, use_lod = in.use_lod;
  const double(&size)[3] = in.size;
  // The face of lane k, and (face_derivs) the derivatives of its face coordinates.
  const auto face_of = [&](uint32_t k, double (&dd)[2][3]) [[gnu::always_inline]] {
    return lane_face(args, b.begin + b.lane[k], have_derivs, dd);
  };
  Lambda lam[kStageLanes];
  LodMemo memo;
  const Log2Table& table = log2_table();
  for (uint32_t k = 0; k < b.n; ++k) {
    double dd[2][3];
    const CubeFace cf = face_of(k, dd);
    const uint32_t o = b.lane[k];
    b.face[o] = cf.face, b.face_st[0][o] = cf.s, b.face_st[1][o] = cf.t;
    const double bias = args.bias ? static_cast<double>(args.bias[b.begin + o]) : 0.0;
    if (use_lod) {
      const double rho = lod_rho<2>(dd, size, 2);
      const uint32_t m = memo.record(k, bias, rho);
      lam[k] = m != k ? lam[m] : planned_lambda_of_rho(bias, rho, table);
    } else {
      memo.same[k] = k;
      lam[k] = planned_lambda<2>(bias, nullptr, size);
    }
  }
  pick_block_levels<Mip>(data, b, lam, memo.same, [&](uint32_t k) {  // only where use_lod: else no slack
    double dd[2][3];
    face_of(k, dd);
    return lod_lambda<2>(args.bias ? static_cast<double>(args.bias[b.begin + b.lane[k]]) : 0.0, dd, size, 2);
  });
}

// The binary32 rule (lod.h): the levels of the block's lanes from their
// binary32 lambdas lam[k] (k: the active lanes), no slack, no fallback.
template <MipFilter Mip>
[[gnu::always_inline]] inline void pick_block_levels(Texture::Data& data, SampleBlock& b, const float* lam) {
  bool minifies = false;
  for (uint32_t k = 0; k < b.n; ++k) minifies = minifies || lam[k] > 0.0f;
  block_chain<Mip>(data, b, minifies);
  b.nb = 0;
  for (uint32_t k = 0; k < b.n; ++k) {
    const LevelPick p = pick_levels(lam[k], Mip, b.last);
    b.level[k] = p.level, b.blend[k] = p.blend, b.minified[k] = p.minified;
    if (p.blend != 0.0f) b.blended[b.nb++] = k;
  }
}

// The binary32 lambda of kStageLanes lanes from the derivatives dx[axis],
// dy[axis] and biases there: one loop without branches of a fixed trip
// count (GCC -O2 vectorizes only such loops), vector code.
template <int Dims, bool kBias>
[[gnu::always_inline]] inline void stage_lambdas_binary32(const float* const* dx, const float* const* dy,
                                                          const float* __restrict bias, const float (&size)[3],
                                                          float* __restrict lambda) {
  const float* __restrict x[3] = {dx[0], dx[Dims >= 2 ? 1 : 0], dx[Dims >= 3 ? 2 : 0]};
  const float* __restrict y[3] = {dy[0], dy[Dims >= 2 ? 1 : 0], dy[Dims >= 3 ? 2 : 0]};
  for (uint32_t o = 0; o < kStageLanes; ++o) {
    float dd[2][3] = {};
#pragma GCC unroll 3
    for (int c = 0; c < Dims; ++c) dd[0][c] = x[c][o], dd[1][c] = y[c][o];
    lambda[o] = lod32::lambda(kBias ? bias[o] : 0.0f, lod32::rho2<Dims>(dd, size));
  }
}

// The binary32 lambda of every lane of the block from `begin`, active or
// not (an inactive lane's lambda is computed and not used): a whole block
// read in place, a last partial one (count < kStageLanes) copied first.
template <int Dims, bool kBias>
[[gnu::always_inline]] inline void block_lambdas_binary32(const LookupArgs& args, uint32_t begin, uint32_t count,
                                                          const float (&size)[3], float* lambda) {
  const float* dx[3] = {};
  const float* dy[3] = {};
  const float* bias = kBias ? args.bias + begin : nullptr;
  for (int c = 0; c < Dims; ++c) dx[c] = args.ddx[c] + begin, dy[c] = args.ddy[c] + begin;
  if (count == kStageLanes) {
    stage_lambdas_binary32<Dims, kBias>(dx, dy, bias, size, lambda);
    return;
  }
  float part[2][3][kStageLanes] = {}, part_bias[kStageLanes] = {};
  for (int c = 0; c < Dims; ++c) {
    std::copy(dx[c], dx[c] + count, part[0][c]), std::copy(dy[c], dy[c] + count, part[1][c]);
    dx[c] = part[0][c], dy[c] = part[1][c];
  }
  if (kBias) std::copy(bias, bias + count, part_bias);
  stage_lambdas_binary32<Dims, kBias>(dx, dy, part_bias, size, lambda);
}

template <int Dims, MipFilter Mip>
void planned_levels_binary32(Texture::Data& data, const SamplePlan& plan, SampleBlock& b) {
  const LookupArgs& args = *b.args;
  bool have_derivs = true;
  for (int c = 0; c < Dims; ++c) have_derivs = have_derivs && args.ddx[c] && args.ddy[c];
  float lam[kStageLanes];
  if (have_derivs && lod_matters(plan.sampler)) {
    const float size[3] = {static_cast<float>(data.base.width), static_cast<float>(data.base.height),
                           static_cast<float>(data.base.depth)};
    float lambda[kStageLanes];  // by lane offset
    const uint32_t count = std::min(kStageLanes, args.lanes - b.begin);
    if (args.bias) {
      block_lambdas_binary32<Dims, true>(args, b.begin, count, size, lambda);
    } else {
      block_lambdas_binary32<Dims, false>(args, b.begin, count, size, lambda);
    }
    for (uint32_t k = 0; k < b.n; ++k) lam[k] = lambda[b.lane[k]];
  } else {
    for (uint32_t k = 0; k < b.n; ++k) lam[k] = lod32::lambda(args.bias ? args.bias[b.begin + b.lane[k]] : 0.0f);
  }
  pick_block_levels<Mip>(data, b, lam);
}

// The kStageLanes values of a block of lanes from `begin` of `values`,
// which has `count` of them from there: in place for a whole block, a last
// partial one (count < kStageLanes) copied into `part` (zeros after), so
// that a stage reads every lane of a block, active or not (the cube
// stage's inputs; block_lambdas_binary32 tests the count once for all its
// arrays).
[[gnu::always_inline]] inline const float* block_values(const float* values, uint32_t begin, uint32_t count,
                                                        float (&part)[kStageLanes]) {
  if (count == kStageLanes) return values + begin;
  std::copy(values + begin, values + begin + count, part);
  std::fill(part + count, part + kStageLanes, 0.0f);
  return part;
}

// The binary32 cube rule (lod32::cube_lane, the reference sampler's too)
// for the kStageLanes lanes of a block: directions r[component], their
// derivatives dx, dy (read where kLod) and biases (where kBias), into each
// lane's face, face coordinates s, t and lambda. One loop without branches
// of a fixed trip count over float operations: vector code, no double.
template <bool kLod, bool kBias>
[[gnu::always_inline]] inline void stage_cube_binary32(const float* const* r, const float* const* dx,
                                                       const float* const* dy, const float* __restrict bias,
                                                       const float (&size)[3], uint32_t* __restrict face,
                                                       float* __restrict s, float* __restrict t,
                                                       float* __restrict lambda) {
  const float* __restrict rs[3] = {r[0], r[1], r[2]};
  const float* __restrict x[3] = {dx[0], dx[1], dx[2]};
  const float* __restrict y[3] = {dy[0], dy[1], dy[2]};
  for (uint32_t o = 0; o < kStageLanes; ++o) {
    const float dir[3] = {rs[0][o], rs[1][o], rs[2][o]};
    float d[2][3] = {};
    if constexpr (kLod) {
#pragma GCC unroll 3
      for (int c = 0; c < 3; ++c) d[0][c] = x[c][o], d[1][c] = y[c][o];
    }
    const lod32::CubeLane lane = lod32::cube_lane<kLod, true>(dir, d, kBias ? bias[o] : 0.0f, size);
    face[o] = lane.face, s[o] = lane.s, t[o] = lane.t, lambda[o] = lane.lambda;
  }
}

// Cube maps by the binary32 rule: every lane of the block, active or not
// (block_values), then the levels of the active ones.
template <bool kLod, bool kBias>
[[gnu::always_inline]] inline void block_cube_binary32(SampleBlock& b, const float (&size)[3], float* lambda) {
  const LookupArgs& args = *b.args;
  const uint32_t count = std::min(kStageLanes, args.lanes - b.begin);
  float part[3][3][kStageLanes], part_bias[kStageLanes];  // [r, d/dx, d/dy][component]
  const float* r[3];
  const float* dx[3] = {};
  const float* dy[3] = {};
  for (int c = 0; c < 3; ++c) {
    r[c] = block_values(args.coord[c], b.begin, count, part[0][c]);
    if (kLod) {
      dx[c] = block_values(args.ddx[c], b.begin, count, part[1][c]);
      dy[c] = block_values(args.ddy[c], b.begin, count, part[2][c]);
    }
  }
  const float* bias = kBias ? block_values(args.bias, b.begin, count, part_bias) : nullptr;
  stage_cube_binary32<kLod, kBias>(r, dx, dy, bias, size, b.face, b.face_st[0], b.face_st[1], lambda);
}

template <MipFilter Mip>
void cube_levels_binary32(Texture::Data& data, const SamplePlan& plan, SampleBlock& b) {
  const CubeLodInputs in(data, plan, *b.args);
  const float size[3] = {static_cast<float>(in.size[0]), static_cast<float>(in.size[1]), 1.0f};
  float lambda[kStageLanes];  // by lane offset
  const bool bias = b.args->bias != nullptr;
  if (in.use_lod) {
    bias ? block_cube_binary32<true, true>(b, size, lambda) : block_cube_binary32<true, false>(b, size, lambda);
  } else {
    bias ? block_cube_binary32<false, true>(b, size, lambda) : block_cube_binary32<false, false>(b, size, lambda);
  }
  float lam[kStageLanes];
  for (uint32_t k = 0; k < b.n; ++k) lam[k] = lambda[b.lane[k]];
  pick_block_levels<Mip>(data, b, lam);
}

// The face axis of a cube map's lookup: slice b.face, weight 0 on the second.
void cube_face_taps(SampleBlock& b, int axis, bool second) {
  const uint32_t count = second ? b.nb : b.n;
  for (uint32_t j = 0; j < count; ++j) {
    const uint32_t k = second ? b.blended[j] : j;
    const uint32_t face = b.face[b.lane[k]];
    b.ax[second][axis][j] = Axis{face, face, 0.0f};
  }
}

inline uint32_t level_size(const Level& lv, int axis) {
  return axis == 0 ? lv.width : (axis == 1 ? lv.height : lv.depth);
}

template <Wrap W, Filter Mag, Filter Min>
void planned_taps(SampleBlock& b, int axis, bool second) {
  const uint32_t count = second ? b.nb : b.n;
  const float* coord = b.args->coord[axis] + b.begin;
  Axis* out = b.ax[second][axis];
  for (uint32_t j = 0; j < count; ++j) {
    const uint32_t k = second ? b.blended[j] : j;
    const uint32_t size = level_size(*b.views[b.level[k] + (second ? 1 : 0)], axis);
    const float x = coord[b.lane[k]];
    if constexpr (Mag == Min) {
      out[j] = planned_axis_taps<W, Mag>(x, size);
    } else {
      out[j] = b.minified[k] ? planned_axis_taps<W, Min>(x, size) : planned_axis_taps<W, Mag>(x, size);
    }
  }
}

// lookup_level<F> for the block's lanes, the same taps in the same order.
template <TexelFormat F, int Dims, uint32_t C>
void planned_fetch(SampleBlock& b, bool second) {
  const uint32_t count = second ? b.nb : b.n;
  for (uint32_t j = 0; j < count; ++j) {
    const uint32_t k = second ? b.blended[j] : j;
    const Level& lv = *b.views[b.level[k] + (second ? 1 : 0)];
    const Axis& ax = b.ax[second][0][j];
    const Axis ay = Dims >= 2 ? b.ax[second][1][j] : Axis{};
    const Axis az = Dims >= 3 ? b.ax[second][2][j] : Axis{};
    const float wx[2] = {1.0f - ax.a, ax.a};
    const float wy[2] = {1.0f - ay.a, ay.a};
    const float wz[2] = {1.0f - az.a, az.a};
    const uint32_t xs[2] = {ax.i0, ax.i1};
    const uint32_t ys[2] = {ay.i0, ay.i1};
    const uint32_t zs[2] = {az.i0, az.i1};
    const uint8_t* bytes = lv.bytes.data();
    float acc[C] = {};
    for (int kz = 0; kz < (Dims >= 3 ? 2 : 1); ++kz) {
      if (wz[kz] == 0.0f) continue;
      for (int jy = 0; jy < (Dims >= 2 ? 2 : 1); ++jy) {
        const float wzy = wz[kz] * wy[jy];
        if (wzy == 0.0f) continue;
        const size_t row = (static_cast<size_t>(zs[kz]) * lv.height + ys[jy]) * lv.width;
        for (int ix = 0; ix < 2; ++ix) {
          const float w = wzy * wx[ix];
          if (w == 0.0f) continue;
          const size_t o = (row + xs[ix]) * C;
          for (uint32_t c = 0; c < C; ++c) acc[c] += w * texel::load<F>(bytes, o + c);
        }
      }
    }
    for (uint32_t c = 0; c < C; ++c) b.acc[second][c][j] = acc[c];
  }
}

// The taps and texels of the block's lanes at their levels (b.level,
// b.blend), blended, into out's lanes from `begin`.
template <int Dims, uint32_t C>
void filter_block(const SamplePlan& plan, SampleBlock& b, const LookupArgs& out, uint32_t begin) {
  for (int d = 0; d < Dims; ++d) plan.taps[d](b, d, false);
  plan.fetch(b, false);
  if (b.nb != 0) {
    for (int d = 0; d < Dims; ++d) plan.taps[d](b, d, true);
    plan.fetch(b, true);
    for (uint32_t j = 0; j < b.nb; ++j) {
      const uint32_t k = b.blended[j];
      const float f = b.blend[k];
      for (uint32_t c = 0; c < C; ++c) b.acc[0][c][k] = (1.0f - f) * b.acc[0][c][k] + f * b.acc[1][c][j];
    }
  }
  for (uint32_t k = 0; k < b.n; ++k) {
    const uint32_t l = begin + b.lane[k];
    for (uint32_t c = 0; c < 4; ++c) out.out[c][l] = c < C ? b.acc[0][c][k] : (c == 3 ? 1.0f : 0.0f);
  }
}

template <int Dims, uint32_t C>
void planned_run(Texture::Data& data, const SamplePlan& plan, const LookupArgs& args) {
  SampleBlock b;
  b.args = &args;
  for (uint32_t begin = 0; begin < args.lanes; begin += kStageLanes) {
    if (!active_lanes(b, args, begin)) continue;
    plan.levels[lod_rule(args.precision)](data, plan, b);
    filter_block<Dims, C>(plan, b, args, begin);
  }
}

// Cube maps: the taps read the face coordinates (b.face_st, by lane offset
// as the block's coordinates are) with clamp to edge, and the face as a
// third axis, a 2D lookup in that slice (lookup_level's order).
template <uint32_t C>
void planned_cube(Texture::Data& data, const SamplePlan& plan, const LookupArgs& args) {
  SampleBlock b;
  LookupArgs faces;
  faces.coord[0] = b.face_st[0], faces.coord[1] = b.face_st[1];
  for (uint32_t begin = 0; begin < args.lanes; begin += kStageLanes) {
    b.args = &args;
    if (!active_lanes(b, args, begin)) continue;
    plan.levels[lod_rule(args.precision)](data, plan, b);
    b.args = &faces, b.begin = 0;
    filter_block<3, C>(plan, b, args, begin);
  }
}

// Linear (mag and min) 1D and 2D lookups of u8 textures: the levels as
// above (planned_levels), then lane by lane the taps of each level read
// (planned_axis_taps) and the texels and their weighted sum as vectors of
// the four channels, weighted and summed in linear_u8_lanes's order, every
// channel with the same float operations. A texel is read from the level's
// float copy (Level::unorm: 16 bytes, kUnorm8's values) where it has one,
// else from its bytes, widened and converted together and divided by 255
// (kUnorm8's values: the same correctly rounded quotient), so both give
// the same bits. A vector's channels past C are not used.
using Channels = float __attribute__((vector_size(16)));

// The C channels of the u8 texel at bytes[o], with 4 bytes readable there
// (`whole`) or not (the last texel(s) of the level).
template <uint32_t C, bool whole>
[[gnu::always_inline]] inline Channels u8_texel(const uint8_t* bytes, size_t o) {
#if defined(__SSE2__)
  uint32_t packed = 0;  // little endian (x86): channel c in byte c
  if constexpr (whole) {
    std::memcpy(&packed, bytes + o, 4);  // bytes past the texel's C are loaded and not used
  } else {
    for (uint32_t c = 0; c < C; ++c) packed |= static_cast<uint32_t>(bytes[o + c]) << (8 * c);  // in registers
  }
  const __m128i zero = _mm_setzero_si128();
  const __m128i wide = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(static_cast<int>(packed)), zero), zero);
  return reinterpret_cast<Channels>(_mm_cvtepi32_ps(wide)) / 255.0f;
#else
  Channels t = {0.0f, 0.0f, 0.0f, 0.0f};
  for (uint32_t c = 0; c < C; ++c) t[c] = texel::kUnorm8[bytes[o + c]];
  return t;
#endif
}

// Texel i of a level's float copy (Level::unorm).
[[gnu::always_inline]] inline Channels unorm_texel(const float* unorm, size_t i) {
  Channels t;
  std::memcpy(&t, unorm + 4 * i, sizeof t);
  return t;
}

// The weighted sum of the texels i[0..kTaps) (texel(i[k]): their channels),
// left to right: ((w0 t0 + w1 t1) + w2 t2) + w3 t3 (linear_u8_lanes' order).
template <int kTaps, class Texel>
[[gnu::always_inline]] inline Channels weighted_u8_sum(const size_t* i, const float* w, Texel texel) {
  Channels sum = w[0] * texel(i[0]);
#pragma GCC unroll 4
  for (int k = 1; k < kTaps; ++k) sum = sum + w[k] * texel(i[k]);
  return sum;
}

// One lane's linear lookup of level `lv` at coordinates x[0..Dims) whose
// reductions are s[0..Dims) (reduce_fixed).
template <int Dims, uint32_t C, Wrap Wx, Wrap Wy>
[[gnu::always_inline]] inline Channels linear_u8_level(const Level& lv, const float* x, const int64_t* s) {
  constexpr int kTaps = 2 * Dims;
  const Axis ax = planned_axis_taps<Wx, Filter::Linear>(x[0], s[0], lv.width);
  const float wx0 = 1.0f - ax.a, wx1 = ax.a;
  size_t i[kTaps];  // texel indices
  float w[kTaps];
  size_t last_texel;  // the largest of i
  if constexpr (Dims == 1) {
    i[0] = ax.i0, i[1] = ax.i1;
    w[0] = wx0, w[1] = wx1;
    last_texel = std::max(ax.i0, ax.i1);
  } else {
    const Axis ay = planned_axis_taps<Wy, Filter::Linear>(x[1], s[1], lv.height);
    const float wy0 = 1.0f - ay.a, wy1 = ay.a;
    const size_t row0 = size_t{ay.i0} * lv.width, row1 = size_t{ay.i1} * lv.width;
    i[0] = row0 + ax.i0, i[1] = row0 + ax.i1, i[2] = row1 + ax.i0, i[3] = row1 + ax.i1;
    w[0] = wy0 * wx0, w[1] = wy0 * wx1, w[2] = wy1 * wx0, w[3] = wy1 * wx1;
    last_texel = std::max(row0, row1) + std::max(ax.i0, ax.i1);
  }
  if (!lv.unorm.empty()) {
    const float* unorm = lv.unorm.data();
    return weighted_u8_sum<kTaps>(i, w, [unorm](size_t t) [[gnu::always_inline]] { return unorm_texel(unorm, t); });
  }
  const uint8_t* bytes = lv.bytes.data();
  if (last_texel * C + 4 <= lv.bytes.size()) {
    return weighted_u8_sum<kTaps>(i, w, [bytes](size_t t) [[gnu::always_inline]] { return u8_texel<C, true>(bytes, t * C); });
  }
  return weighted_u8_sum<kTaps>(i, w, [bytes](size_t t) [[gnu::always_inline]] { return u8_texel<C, false>(bytes, t * C); });
}

template <int Dims, uint32_t C, Wrap Wx, Wrap Wy>
void planned_linear_u8(Texture::Data& data, const SamplePlan& plan, const LookupArgs& args) {
  data.ensure_base_unorm();  // the chain's levels get theirs with the chain
  SampleBlock b;
  b.args = &args;
  for (uint32_t begin = 0; begin < args.lanes; begin += kStageLanes) {
    if (!active_lanes(b, args, begin)) continue;
    if (plan.sampler.mip == MipFilter::None) {  // min == mag: level 0 whatever lambda is
      b.views[0] = &data.base;
      std::fill(b.level, b.level + b.n, 0u);
      std::fill(b.blend, b.blend + b.n, 0.0f);
    } else {
      plan.levels[lod_rule(args.precision)](data, plan, b);
    }
    for (uint32_t k = 0; k < b.n; ++k) {
      const uint32_t l = begin + b.lane[k];
      const float x[2] = {args.coord[0][l], Dims >= 2 ? args.coord[1][l] : 0.0f};
      const int64_t s[2] = {reduce_fixed<Wx>(x[0]), Dims >= 2 ? reduce_fixed<Wy>(x[1]) : 0};  // once for both levels
      Channels acc = linear_u8_level<Dims, C, Wx, Wy>(*b.views[b.level[k]], x, s);
      const float f = b.blend[k];
      if (f != 0.0f) acc = (1.0f - f) * acc + f * linear_u8_level<Dims, C, Wx, Wy>(*b.views[b.level[k] + 1], x, s);
      for (uint32_t c = 0; c < 4; ++c) args.out[c][l] = c < C ? acc[c] : (c == 3 ? 1.0f : 0.0f);
    }
  }
}

// planned_linear_u8 for the sampler's wraps (1D: the first).
template <int Dims, uint32_t C>
auto linear_u8_for(const std::array<Wrap, 3>& wrap) -> void (*)(Texture::Data&, const SamplePlan&, const LookupArgs&) {
  const auto with_x = [&]<Wrap Wy>() {
    switch (wrap[0]) {
      case Wrap::Repeat: return planned_linear_u8<Dims, C, Wrap::Repeat, Wy>;
      case Wrap::Clamp: return planned_linear_u8<Dims, C, Wrap::Clamp, Wy>;
      default: return planned_linear_u8<Dims, C, Wrap::Mirror, Wy>;
    }
  };
  if constexpr (Dims == 1) {
    return with_x.template operator()<Wrap::Repeat>();  // Wy unused
  } else {
    switch (wrap[1]) {
      case Wrap::Repeat: return with_x.template operator()<Wrap::Repeat>();
      case Wrap::Clamp: return with_x.template operator()<Wrap::Clamp>();
      default: return with_x.template operator()<Wrap::Mirror>();
    }
  }
}


template <Wrap W>
auto taps_for(Filter mag, Filter min) -> void (*)(SampleBlock&, int, bool) {
  if (mag == Filter::Nearest) {
    return min == Filter::Nearest ? planned_taps<W, Filter::Nearest, Filter::Nearest>
                                  : planned_taps<W, Filter::Nearest, Filter::Linear>;
  }
  return min == Filter::Nearest ? planned_taps<W, Filter::Linear, Filter::Nearest>
                                : planned_taps<W, Filter::Linear, Filter::Linear>;
}

auto taps_for(Wrap w, Filter mag, Filter min) -> void (*)(SampleBlock&, int, bool) {
  switch (w) {
    case Wrap::Repeat: return taps_for<Wrap::Repeat>(mag, min);
    case Wrap::Clamp: return taps_for<Wrap::Clamp>(mag, min);
    case Wrap::Mirror: return taps_for<Wrap::Mirror>(mag, min);
  }
  return nullptr;
}

template <int Dims>
void plan_dims(SamplePlan& p, TexelFormat format, uint32_t channels) {
  switch (p.sampler.mip) {
    case MipFilter::None:
      p.levels[0] = planned_levels<Dims, MipFilter::None>;
      p.levels[1] = planned_levels_binary32<Dims, MipFilter::None>;
      break;
    case MipFilter::Nearest:
      p.levels[0] = planned_levels<Dims, MipFilter::Nearest>;
      p.levels[1] = planned_levels_binary32<Dims, MipFilter::Nearest>;
      break;
    case MipFilter::Linear:
      p.levels[0] = planned_levels<Dims, MipFilter::Linear>;
      p.levels[1] = planned_levels_binary32<Dims, MipFilter::Linear>;
      break;
  }
  const auto with_channels = [&]<TexelFormat F>() {
    switch (channels) {
      case 1: p.fetch = planned_fetch<F, Dims, 1>, p.run = planned_run<Dims, 1>; return;
      case 2: p.fetch = planned_fetch<F, Dims, 2>, p.run = planned_run<Dims, 2>; return;
      case 3: p.fetch = planned_fetch<F, Dims, 3>, p.run = planned_run<Dims, 3>; return;
      default: p.fetch = planned_fetch<F, Dims, 4>, p.run = planned_run<Dims, 4>; return;
    }
  };
  switch (format) {
    case TexelFormat::U8: with_channels.template operator()<TexelFormat::U8>(); break;
    case TexelFormat::U16: with_channels.template operator()<TexelFormat::U16>(); break;
    case TexelFormat::F16: with_channels.template operator()<TexelFormat::F16>(); break;
    case TexelFormat::F32: with_channels.template operator()<TexelFormat::F32>(); break;
  }
  for (int d = 0; d < Dims; ++d) p.taps[d] = taps_for(p.sampler.wrap[static_cast<size_t>(d)], p.sampler.mag, p.sampler.min);
  // Linear 1D and 2D lookups of u8 textures (the staged path's lookups):
  // their texels as vectors of channels.
  if constexpr (Dims <= 2) {
    if (format != TexelFormat::U8 || p.sampler.mag != Filter::Linear || p.sampler.min != Filter::Linear) return;
    switch (channels) {
      case 1: p.run = linear_u8_for<Dims, 1>(p.sampler.wrap); break;
      case 2: p.run = linear_u8_for<Dims, 2>(p.sampler.wrap); break;
      case 3: p.run = linear_u8_for<Dims, 3>(p.sampler.wrap); break;
      default: p.run = linear_u8_for<Dims, 4>(p.sampler.wrap); break;
    }
  }
}

// Cube maps: 2D taps with clamp to edge (the sampler's wrap is ignored) in
// the slice of each lane's face.
void plan_cube(SamplePlan& p, TexelFormat format, uint32_t channels) {
  switch (p.sampler.mip) {
    case MipFilter::None:
      p.levels[0] = cube_levels<MipFilter::None>, p.levels[1] = cube_levels_binary32<MipFilter::None>;
      break;
    case MipFilter::Nearest:
      p.levels[0] = cube_levels<MipFilter::Nearest>, p.levels[1] = cube_levels_binary32<MipFilter::Nearest>;
      break;
    case MipFilter::Linear:
      p.levels[0] = cube_levels<MipFilter::Linear>, p.levels[1] = cube_levels_binary32<MipFilter::Linear>;
      break;
  }
  const auto with_channels = [&]<TexelFormat F>() {
    switch (channels) {
      case 1: p.fetch = planned_fetch<F, 3, 1>, p.run = planned_cube<1>; return;
      case 2: p.fetch = planned_fetch<F, 3, 2>, p.run = planned_cube<2>; return;
      case 3: p.fetch = planned_fetch<F, 3, 3>, p.run = planned_cube<3>; return;
      default: p.fetch = planned_fetch<F, 3, 4>, p.run = planned_cube<4>; return;
    }
  };
  switch (format) {
    case TexelFormat::U8: with_channels.template operator()<TexelFormat::U8>(); break;
    case TexelFormat::U16: with_channels.template operator()<TexelFormat::U16>(); break;
    case TexelFormat::F16: with_channels.template operator()<TexelFormat::F16>(); break;
    case TexelFormat::F32: with_channels.template operator()<TexelFormat::F32>(); break;
  }
  p.taps[0] = p.taps[1] = taps_for(Wrap::Clamp, p.sampler.mag, p.sampler.min);
  p.taps[2] = cube_face_taps;
}

}  // namespace

void sample_per_lane(Texture::Data& data, const Sampler& s, const LookupArgs& args) {
  switch (data.format) {
    case TexelFormat::U8: sample_per_lane_impl<TexelFormat::U8>(data, s, args); return;
    case TexelFormat::U16: sample_per_lane_impl<TexelFormat::U16>(data, s, args); return;
    case TexelFormat::F16: sample_per_lane_impl<TexelFormat::F16>(data, s, args); return;
    case TexelFormat::F32: sample_per_lane_impl<TexelFormat::F32>(data, s, args); return;
  }
}

bool sample_staged(Texture::Data& data, const Sampler& s, const LookupArgs& args) {
  if (data.format != TexelFormat::U8 || s.mag != Filter::Linear || s.min != Filter::Linear) return false;
  switch (data.target) {
    case TextureTarget::Tex1D: sample_staged_dims<1>(data, s, args); return true;
    case TextureTarget::Tex2D: sample_staged_dims<2>(data, s, args); return true;
    default: return false;
  }
}

void sample_reference(Texture::Data& data, const Sampler& s, const LookupArgs& args) {
  if (!sample_staged(data, s, args)) sample_per_lane(data, s, args);
}

SamplePlan plan_sampler(const Texture::Data& data, const Sampler& s) {
  SamplePlan p;
  p.sampler = s;
  switch (data.target) {
    case TextureTarget::Tex1D: plan_dims<1>(p, data.format, data.channels); break;
    case TextureTarget::Tex2D: plan_dims<2>(p, data.format, data.channels); break;
    case TextureTarget::Tex3D: plan_dims<3>(p, data.format, data.channels); break;
    case TextureTarget::Cube: plan_cube(p, data.format, data.channels); break;
  }
  return p;
}

void Texture::sample(const Sampler& s, const LookupArgs& args) const {
  if (!data) throw TextureError("texture: cannot sample an empty texture; create or load one first");
  sample_planned(*data, plan_sampler(*data, s), args);
}

}  // namespace smash
