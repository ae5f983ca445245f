// The rasterizer stage: triangles of vertex-level outputs in, batches of
// fragments out (section 4 of the paper: it "parses sequences of vertex
// packets according to the current geometry mode, reconstructs triangles
// from them, and converts them into streams of fragment packets").
//
// Coordinate spaces: a vertex's position (the last output of level 0) is a
// homogeneous clip-space point (x, y, z, w). Triangles are clipped in
// homogeneous space against the near plane z >= -w, the far plane z <= w,
// w >= kMinW (so nothing divides by w <= 0) and a guard band on x and y,
// then divided to normalized device coordinates. Window coordinates: pixel
// (px, py) covers [px, px+1) x [py, py+1), py = 0 is the top row; NDC x = -1
// is the left edge, y = +1 the top edge. Depth = z_ndc / 2 + 1/2, in [0, 1],
// interpolated linearly in screen space. Every other vertex output is
// interpolated perspective-correctly ("ratiolinearly"). Coverage uses
// fixed-point window coordinates with kSubpixelBits fractional bits and a
// top-left fill rule, sampled at pixel centres, so triangles sharing an edge
// cover each pixel exactly once.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "formats/packet.h"

namespace smash {

inline constexpr int kSubpixelBits = 8;
// Clip-space w below this is clipped away (the plane w >= kMinW), so the
// divide to NDC and the 1/w of perspective-correct interpolation stay finite.
inline constexpr double kMinW = 1e-6;
// Guard band: triangles are clipped against x, y = +-G*w with G chosen per
// axis so clipped window coordinates stay within kGuardBandPixels of the
// framebuffer: G_x = 1 + 2 * kGuardBandPixels / width (likewise y). With the
// framebuffer at most 16384 pixels, fixed-point window coordinates stay below
// 2^23 in magnitude and edge functions below 2^50: exact in int64 and double.
inline constexpr double kGuardBandPixels = 8192;
inline constexpr uint32_t kMaxFramebufferSize = 16384;

enum class CullMode : uint8_t { None, Back, Front };

// How a fragment's barycentrics are made from the triangle (formats/SPEC.md,
// 12.1, "Interpolation"). Exact: each divided by the doubled area and
// normalized by a division per barycentric, in double (the reference
// precision mode's rule). Planes: the per-triangle coefficients 1/(w_i A)
// and (d_i - d_0)/A are set up once, and a fragment evaluates the planes of
// 1/w and depth from its exact edge functions with one division (1/q) per
// fragment, in double; the results differ from Exact's by the bound the
// SPEC states (every other precision mode).
enum class Interpolation : uint8_t { Exact, Planes };

struct RasterConfig {
  uint32_t width = 0, height = 0;  // framebuffer size, at most 16384 each
  // Front faces are counter-clockwise on screen as the viewer sees it, that
  // is counter-clockwise in NDC (y up, OpenGL's default); in window
  // coordinates (y down) their signed area (x1-x0)(y2-y0) - (x2-x0)(y1-y0)
  // is negative.
  CullMode cull = CullMode::None;
  // Row bands, for rendering one framebuffer with several rasterizers at
  // once: the rows are cut into stripes of band_rows rows (even, so quads
  // stay whole), stripe k belongs to band k % band_count, and this
  // rasterizer emits only the quads of band band_index. The defaults emit
  // every row. Per-pixel results do not depend on the band (see
  // Rasterizer), so the union of the bands' fragments is the unbanded
  // rasterizer's, pixel for pixel.
  uint32_t band_rows = 16;
  uint32_t band_count = 1;
  uint32_t band_index = 0;
  // Scissor, for rendering one framebuffer tile by tile: only the quads of
  // pixels in [scissor_x0, scissor_x1) x [scissor_y0, scissor_y1) are
  // emitted (the edges even, so quads stay whole; they may lie past the
  // framebuffer). As with bands, the union over tiles is the unscissored
  // rasterizer's fragments; an empty scissor emits nothing but still
  // classifies every triangle (RasterStats' triangle counts).
  uint32_t scissor_x0 = 0, scissor_y0 = 0;
  uint32_t scissor_x1 = kMaxFramebufferSize, scissor_y1 = kMaxFramebufferSize;
  // false: only covered pixels are emitted (no helper lanes; lanes are then
  // not in quads), for fragment programs that take no derivatives. The live
  // lanes and their values are the same as with whole quads, in the same
  // order.
  bool whole_quads = true;
  Interpolation interpolation = Interpolation::Exact;
};

// Fragments in 2x2 quads, structure-of-arrays. Lane 4q+i is pixel i of quad
// q (0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right); a lane whose
// pixel the triangle does not cover (or that lies outside the framebuffer)
// is a helper: live = 0, with its varyings still interpolated (extrapolated)
// so derivatives are defined. (Without whole_quads: only the live lanes.)
struct FragmentBatch {
  uint32_t varyings = 0;  // vertex outputs interpolated (all but the position)
  uint32_t count = 0;     // lanes used, a multiple of 4 with whole_quads
  uint32_t capacity = 0;  // lanes allocated, a multiple of 4
  // varying v component c of lane l: values[(v * 4 + c) * capacity + l]
  std::vector<float> values;
  std::vector<float> depth;   // per lane
  std::vector<uint16_t> x, y; // pixel coordinates per lane
  std::vector<uint8_t> live;  // 1 = covered pixel inside the framebuffer
  // Which triangle each lane came from: lanes [starts[k].lane, starts[k+1].lane)
  // from triangle starts[k].triangle, counted in the order the rasterizer
  // was given them (Rasterizer::triangle calls, from 0). One entry per
  // triangle and batch, so it costs nothing per lane (shader traces read it).
  struct TriangleStart {
    uint32_t lane = 0, triangle = 0;
  };
  std::vector<TriangleStart> starts;
  // Sizes the arrays for `capacity_` lanes (rounded up to a multiple of 4) of
  // `varyings_` varyings; count = 0.
  void reset(uint32_t varyings_, uint32_t capacity_);
  float& value(uint32_t v, uint32_t c, uint32_t lane) { return values[(size_t(v) * 4 + c) * capacity + lane]; }
};

// Called with a full (or, at flush, partial) batch. The sink may change the
// batch or swap its contents with another FragmentBatch (so a consumer can
// keep batches without copying them); afterwards the rasterizer reuses the
// batch, resetting it first if it no longer has the rasterizer's shape.
using FragmentSink = std::function<void(FragmentBatch&)>;

// triangles_in = triangles_culled + triangles_drawn. Culled: a non-finite
// position, entirely outside the clip volume, zero area after snapping, or
// removed by the cull mode. Clipped: crossed a clip plane (counted whether or
// not anything was left). Drawn: reached scan conversion (it may still cover
// no pixel centre). quads: 2x2 quads emitted; fragments_live: live lanes.
// blocks_*: the coverage blocks (4 quads of a quad row) scan conversion
// visited, by class: outside an edge (skipped), partly covered (a test per
// lane) and fully covered (no test). Where blocks start depends on the
// scissor and bands, so these are the rasterizer's own and are not summed
// into RenderStats.
struct RasterStats {
  uint64_t triangles_in = 0, triangles_culled = 0, triangles_clipped = 0, triangles_drawn = 0;
  uint64_t quads = 0, fragments_live = 0;
  uint64_t blocks_empty = 0, blocks_partial = 0, blocks_full = 0;
};

// Pixels [x0, x1] x [y0, y1], both ends included (Rasterizer::bounds).
struct PixelBox {
  uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool operator==(const PixelBox&) const = default;
};

class Rasterizer {
 public:
  // `varyings` = the number of vertex outputs before the position.
  // Fragments are delivered to `sink` in batches of `batch_lanes` lanes.
  // Throws std::invalid_argument if batch_lanes is not a positive multiple of
  // 4, the framebuffer is larger than kMaxFramebufferSize, the band
  // settings are inconsistent (band_rows odd or 0, band_count 0,
  // band_index >= band_count) or a scissor edge is odd.
  //
  // Per-pixel results are a pure function of the triangle and the pixel
  // (never of batching or emission order): barycentrics come from the exact
  // int64 edge functions at the pixel centre and the exact doubled area, in
  // double, by the rule of `config.interpolation`; varyings are
  // v0 + p1 (v1 - v0) + p2 (v2 - v0) with p_i the perspective-corrected
  // barycentrics (b_i / w_i normalized), in double, rounded to float once.
  // Depth uses the screen-space barycentrics.
  Rasterizer(const RasterConfig& config, uint32_t varyings, uint32_t batch_lanes, FragmentSink sink);

  // One triangle: each vertex is (varyings + 1) x 4 floats, register-major
  // (varying 0 xyzw, varying 1 xyzw, ..., position xyzw). Non-finite
  // positions cull the triangle (counted in triangles_culled). Throws
  // std::invalid_argument if a span is shorter than (varyings + 1) * 4.
  void triangle(std::span<const float> v0, std::span<const float> v1, std::span<const float> v2);
  // Delivers the fragments still buffered.
  void flush();
  // Classifies one triangle as triangle() does, counting it in the same
  // statistics, but scan-converts nothing: the box of the pixels whose
  // centre lies in the bounding box of the triangle as it reaches scan
  // conversion (after clipping and snapping; the union over a clipped
  // polygon's fan), within the framebuffer (the scissor and bands aside),
  // or nothing when no part of it reaches scan conversion there. Every
  // quad triangle() emits for it holds a pixel of the box (with a scissor
  // of even edges: only the scissor's part of the box), so tiles can be
  // given exactly the triangles they draw. Throws as triangle() does.
  std::optional<PixelBox> bounds(std::span<const float> v0, std::span<const float> v1, std::span<const float> v2);

  const RasterStats& stats() const { return stats_; }

 private:
  // The clipped polygon in poly_ (n vertices of stride_ doubles, in
  // homogeneous clip space): snapped, face-culled and fanned into triangles.
  // Returns whether anything reached scan conversion.
  bool raster_clipped(uint32_t n);
  // raster_clipped's steps: the divide and snap of the positions of poly_'s
  // first n vertices (into fx_, fy_, inv_w_, depth_); the snapped polygon's
  // doubled signed area; whether a polygon of that area is drawn (not zero,
  // not culled); and the fan of the snapped polygon of that area.
  void snap(uint32_t n);
  int64_t snapped_area(uint32_t n) const;
  bool faces_drawn(int64_t area) const;
  bool raster_fan(uint32_t n, int64_t area);
  // Hands the batch to the sink and makes it an empty batch of this
  // rasterizer's shape again.
  void deliver();
  // Scan-converts the triangle of polygon vertices i0, i1, i2 (indices into
  // poly_ and the snapped arrays), whose snapped area is positive: through
  // the variant of scan_triangle this CPU runs.
  void raster_triangle(uint32_t i0, uint32_t i1, uint32_t i2);
  // raster_triangle's body, inlined into a variant compiled for baseline
  // x86-64 and one compiled for AVX2 (rasterizer.cpp).
  void scan_triangle(uint32_t i0, uint32_t i1, uint32_t i2);
  void scan_triangle_baseline(uint32_t i0, uint32_t i1, uint32_t i2);
  void scan_triangle_avx2(uint32_t i0, uint32_t i1, uint32_t i2);
  RasterConfig config_;
  uint32_t varyings_;
  FragmentBatch batch_;
  FragmentSink sink_;
  RasterStats stats_;
  bool bounding_ = false;            // in bounds(): raster_triangle extends bounds_
  std::optional<PixelBox> bounds_;  // bounds()' box so far
  uint32_t stride_ = 0;               // doubles per vertex: (varyings + 1) * 4
  double guard_x_ = 0, guard_y_ = 0;  // guard-band factors G per axis
  std::vector<double> poly_, scratch_;  // clip polygons
  // Per polygon vertex after the divide: fixed-point window x, y, 1/w, depth.
  std::vector<int64_t> fx_, fy_;
  std::vector<double> inv_w_, depth_;
  // Per triangle and varying_ entry: its component at vertex 0 and minus it
  // at vertices 1 and 2, each four times (rasterizer.cpp).
  std::vector<double> varying_lanes_;
  // Per triangle: the varying components that differ between its vertices,
  // and those equal at all three with their value.
  struct Flat {
    uint32_t component;
    float value;
  };
  std::vector<uint32_t> varying_;
  std::vector<Flat> flat_;
};

// Primitive assembly: the triangles of a vertex sequence in a mode, as index
// triples (strips alternate winding so every triangle keeps its orientation).
std::vector<std::array<uint32_t, 3>> assemble_triangles(formats::PrimitiveMode mode, uint32_t vertex_count);

}  // namespace smash
