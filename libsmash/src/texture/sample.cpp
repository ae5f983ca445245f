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
//   NaN lambda reads as 0.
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
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "smash_math.h"
#include "texture/texture_data.h"

namespace smash {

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

// Reduces a normalized coordinate to texel space u (bounded: [0, n] or
// [0, 2n]) and returns the tap(s) of one axis.
[[gnu::always_inline]] inline Axis make_axis(float coord, uint32_t size, Wrap w, Filter f) {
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
  ax[0] = make_axis(st[0], lv.width, wrap[0], f);
  if (dims >= 2) ax[1] = make_axis(st[1], lv.height, wrap[1], f);
  if (dims >= 3) ax[2] = make_axis(st[2], lv.depth, wrap[2], f);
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

template <TexelFormat F>
void sample_impl(Texture::Data& data, const Sampler& smp, const LookupArgs& args) {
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
  // Without a MIP filter and with one filter for both cases, every lambda
  // reads the same level the same way: the LOD need not be computed.
  const bool lod_matters = smp.mip != MipFilter::None || smp.min != smp.mag;
  bool mips_ready = false;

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

    double lambda = args.bias ? static_cast<double>(args.bias[l]) : 0.0;
    if (have_derivs && lod_matters) {
      double len2[2] = {0.0, 0.0};
      for (int k = 0; k < 2; ++k) {
        for (int c = 0; c < dims; ++c) {
          const double v = dd[k][c] * size[c];
          len2[k] += v * v;
        }
      }
      const double rho = std::sqrt(std::max(len2[0], len2[1]));
      lambda += std::log2(rho);  // LOD selection only (see the header comment)
    }
    if (std::isnan(lambda)) lambda = 0.0;

    float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if (lambda <= 0.0) {
      lookup_level<F>(data.base, channels, dims, st, wrap, smp.mag, face, acc);
    } else if (smp.mip == MipFilter::None) {
      lookup_level<F>(data.base, channels, dims, st, wrap, smp.min, face, acc);
    } else {
      if (!mips_ready) {  // once per call, on the first lane that minifies
        data.ensure_mips();
        mips_ready = true;
      }
      const uint32_t q = data.built_levels() - 1;
      const double lam = std::min(lambda, static_cast<double>(q) + 1.0);  // bounded before int conversion
      if (smp.mip == MipFilter::Nearest) {
        uint32_t d = lam <= 0.5 ? 0u : static_cast<uint32_t>(std::ceil(lam + 0.5)) - 1u;
        d = std::min(d, q);
        lookup_level<F>(data.level(d), channels, dims, st, wrap, smp.min, face, acc);
      } else if (lam >= static_cast<double>(q)) {
        lookup_level<F>(data.level(q), channels, dims, st, wrap, smp.min, face, acc);
      } else {
        const auto d1 = static_cast<uint32_t>(math::floor_exact(lam));
        const auto f = static_cast<float>(lam - math::floor_exact(lam));
        float a1[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        float a2[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        lookup_level<F>(data.level(d1), channels, dims, st, wrap, smp.min, face, a1);
        lookup_level<F>(data.level(d1 + 1), channels, dims, st, wrap, smp.min, face, a2);
        for (uint32_t c = 0; c < channels; ++c) {
          acc[c] = f == 0.0f ? a1[c] : (1.0f - f) * a1[c] + f * a2[c];
        }
      }
    }
    for (uint32_t c = channels; c < 4; ++c) acc[c] = c == 3 ? 1.0f : 0.0f;
    for (int c = 0; c < 4; ++c) args.out[c][l] = acc[c];
  }
}

}  // namespace

void Texture::sample(const Sampler& s, const LookupArgs& args) const {
  if (!data) throw TextureError("texture: cannot sample an empty texture; create or load one first");
  switch (data->format) {
    case TexelFormat::U8: sample_impl<TexelFormat::U8>(*data, s, args); return;
    case TexelFormat::U16: sample_impl<TexelFormat::U16>(*data, s, args); return;
    case TexelFormat::F16: sample_impl<TexelFormat::F16>(*data, s, args); return;
    case TexelFormat::F32: sample_impl<TexelFormat::F32>(*data, s, args); return;
  }
}

}  // namespace smash
