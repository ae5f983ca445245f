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
//   double, so huge coordinates never reach an integer conversion unreduced):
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
//
// LOD. With derivatives (args.ddx / args.ddy, implicit or TXD):
//   rho = max(|(du/dx, dv/dx, dw/dx)|, |(du/dy, dv/dy, dw/dy)|) in texels of
//   level 0 (the GL spec's exact form, not its approximation), for cube maps
//   from the derivatives of the face coordinates s, t (quotient rule, GL 4.6
//   section 8.13.4), lambda = log2(rho) + bias (bias: args.bias, TXB). log2
//   comes from <cmath>: it only chooses levels and blend weights, and every
//   host's log2 is exact at the powers of two that tests and typical renders
//   hit. Without derivatives (vertex level): lambda = bias (0 without TXB).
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
// Two paths compute these rules: a per-lane path for every target, format
// and sampler, and a staged path for the common case (linear 1D and 2D
// lookups of u8 textures: the procedural textures of scenes, 8-bit images),
// which takes a batch in stages over arrays: the active lanes, every lane's
// LOD and levels, the wrap reduction of every coordinate (once per lane,
// not once per level read), then the taps with the channel count known at
// compile time. Both share the helpers below, in the same order of
// operations, so they give the same bits (tests/smash_texture checks it).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "formats/semantics/math.h"
#include "texture/texture_data.h"

namespace smash {

namespace math = formats::math;

using formats::TextureTarget;

namespace {

struct Axis {
  uint32_t i0 = 0, i1 = 0;
  float a = 0.0f;  // weight of i1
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
  Axis ax;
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

// Filtered lookup of one level: dims 1, 2 or 3 axes (cube faces: 2 axes at
// slice `face`). Adds the weighted texels into acc[0..channels).
template <TexelFormat F>
void lookup_level(const Level& lv, uint32_t channels, int dims, const float* st, const Wrap* wrap, Filter f,
                  uint32_t face, float* acc) {
  Axis ax[3];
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

// Cube face selection (table in the header comment). Writes the face and the
// face coordinates, and when `d` is given (derivatives of the direction,
// d[axis][component]) the derivatives of s and t into ds[axis], dt[axis].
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

// lambda from the derivatives dd[d/dx, d/dy][axis] of the `dims` filtered
// coordinates (header comment, LOD), added to `bias`; NaN reads as 0.
template <int MaxDims = 3>
[[gnu::always_inline]] inline double lod_lambda(double bias, const double (*dd)[3], const double* size, int dims) {
  double lambda = bias;
  if (dd) {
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
    const double rho = std::sqrt(longer);
    lambda += std::log2(rho);  // LOD selection only (see the header comment)
  }
  if (std::isnan(lambda)) lambda = 0.0;
  return lambda;
}

// The level(s) a lane of LOD lambda reads (header comment, LOD).
struct LevelPick {
  uint32_t level = 0;     // the level read (mip Linear: the finer of two)
  float blend = 0.0f;     // mip Linear: the weight of level + 1; 0 reads `level` alone
  bool minified = false;  // the min filter applies, else the mag filter
};

// `last` is the last level of the chain; the chain must be built when
// lambda > 0 and the sampler has a MIP filter.
[[gnu::always_inline]] inline LevelPick pick_levels(double lambda, MipFilter mip, uint32_t last) {
  LevelPick p;
  if (lambda <= 0.0) return p;
  p.minified = true;
  if (mip == MipFilter::None) return p;
  const double lam = std::min(lambda, static_cast<double>(last) + 1.0);  // bounded before int conversion
  if (mip == MipFilter::Nearest) {
    const uint32_t d = lam <= 0.5 ? 0u : static_cast<uint32_t>(std::ceil(lam + 0.5)) - 1u;
    p.level = std::min(d, last);
  } else if (lam >= static_cast<double>(last)) {
    p.level = last;
  } else {
    p.level = static_cast<uint32_t>(math::floor_exact(lam));
    p.blend = static_cast<float>(lam - math::floor_exact(lam));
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
  const uint32_t channels = data.channels;
  const bool use_lod = have_derivs && lod_matters(smp);
  bool mips_ready = false;
  uint32_t last = 0;

  for (uint32_t l = 0; l < args.lanes; ++l) {
    if (args.active && args.active[l] == 0) continue;
    float st[3] = {args.coord[0][l], dims >= 2 ? args.coord[1][l] : 0.0f, dims >= 3 ? args.coord[2][l] : 0.0f};
    uint32_t face = 0;
    double dd[2][3] = {};  // d/dx, d/dy of the level-filtered coordinates
    if (cube) {
      const float r[3] = {args.coord[0][l], args.coord[1][l], args.coord[2][l]};
      float d[2][3] = {};
      if (have_derivs) {
        for (int c = 0; c < 3; ++c) d[0][c] = args.ddx[c][l], d[1][c] = args.ddy[c][l];
      }
      double ds[2], dt[2];
      const CubeFace cf = select_face(r, have_derivs ? d : nullptr, ds, dt);
      face = cf.face;
      st[0] = cf.s, st[1] = cf.t;
      for (int k = 0; k < 2; ++k) dd[k][0] = ds[k], dd[k][1] = dt[k];
    } else if (have_derivs) {
      for (int c = 0; c < dims; ++c) dd[0][c] = args.ddx[c][l], dd[1][c] = args.ddy[c][l];
    }

    const double lambda =
        lod_lambda(args.bias ? static_cast<double>(args.bias[l]) : 0.0, use_lod ? dd : nullptr, size, dims);
    if (lambda > 0.0 && smp.mip != MipFilter::None && !mips_ready) {  // once per call
      data.ensure_mips();
      mips_ready = true;
      last = data.built_levels() - 1;
    }
    const LevelPick pick = pick_levels(lambda, smp.mip, last);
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
  double lambda[kStageLanes];
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t l = begin + lane[k];
    double dd[2][3] = {};
    if (use_lod) {
      for (int c = 0; c < Dims; ++c) dd[0][c] = args.ddx[c][l], dd[1][c] = args.ddy[c][l];
    }
    lambda[k] = lod_lambda<Dims>(args.bias ? static_cast<double>(args.bias[l]) : 0.0, use_lod ? dd : nullptr, size,
                                 Dims);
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
    const LevelPick p = pick_levels(lambda[k], smp.mip, last);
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
  for (int d = 0; d < Dims; ++d) reduce_lanes(args.coord[d], begin, lane, n, smp.wrap[static_cast<size_t>(d)], s[d]);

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

void Texture::sample(const Sampler& s, const LookupArgs& args) const {
  if (!data) throw TextureError("texture: cannot sample an empty texture; create or load one first");
  if (!sample_staged(*data, s, args)) sample_per_lane(*data, s, args);
}

}  // namespace smash
