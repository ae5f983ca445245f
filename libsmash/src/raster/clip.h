// Homogeneous clipping of the rasterizer (private to libsmash).
//
// A polygon is n vertices of `stride` doubles each: the varyings first, the
// clip-space position (x, y, z, w) in the last 4. Sutherland-Hodgman against
// the planes below, in this order; each plane keeps the points where its
// distance is >= 0:
//   kClipW      w - kMinW            (nothing divides by w <= 0)
//   kClipNear   z + w
//   kClipFar    w - z
//   kClipRight  G_x w - x            (guard band: see smash/raster.h)
//   kClipLeft   G_x w + x
//   kClipBottom G_y w + y
//   kClipTop    G_y w - y
// Every value (position and varyings) is interpolated linearly in clip space
// at an intersection, which keeps perspective-correct interpolation exact.
// An intersection is computed from the edge's endpoint nearer the plane (ties:
// the inside one), so it depends on the edge only, never on its direction, and
// two triangles sharing an edge get the same point; it is then moved exactly
// onto the plane (which keeps huge, still finite, coordinates sane).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "smash/raster.h"

namespace smash::raster {

enum ClipPlane : uint32_t {
  kClipW = 0,
  kClipNear,
  kClipFar,
  kClipRight,
  kClipLeft,
  kClipBottom,
  kClipTop,
  kClipPlaneCount,
};

// A polygon clipped by every plane has at most 3 + kClipPlaneCount vertices.
inline constexpr size_t kMaxClipVertices = 3 + kClipPlaneCount;

struct GuardBand {
  double gx = 1, gy = 1;  // x, y within +-G * w
};

// The guard-band factors for a framebuffer (width and height > 0).
GuardBand guard_band(uint32_t width, uint32_t height);

// Signed distance of a clip-space position (x, y, z, w) to a plane.
// (Inline, as outcode: they run for every vertex of every triangle.)
inline double plane_distance(ClipPlane plane, const double* pos, const GuardBand& g) {
  const double x = pos[0], y = pos[1], z = pos[2], w = pos[3];
  switch (plane) {
    case kClipW: return w - kMinW;
    case kClipNear: return z + w;
    case kClipFar: return w - z;
    case kClipRight: return g.gx * w - x;
    case kClipLeft: return g.gx * w + x;
    case kClipBottom: return g.gy * w + y;
    case kClipTop: return g.gy * w - y;
    case kClipPlaneCount: break;
  }
  return 0;
}

// Bit p set where the position is outside plane p (distance < 0).
inline uint32_t outcode(const double* pos, const GuardBand& g) {
  const auto out = [&](ClipPlane p) { return plane_distance(p, pos, g) >= 0 ? 0u : 1u << p; };
  static_assert(kClipPlaneCount == 7, "outcode names every plane");
  return out(kClipW) | out(kClipNear) | out(kClipFar) | out(kClipRight) | out(kClipLeft) | out(kClipBottom) |
         out(kClipTop);
}

// Clips the polygon of n vertices in `poly` against the planes whose bits
// are in `planes`; `scratch` is working space. Both hold at least
// kMaxClipVertices * stride doubles. Returns the vertex count of the result,
// left in `poly` (fewer than 3: nothing is left).
size_t clip_polygon(std::vector<double>& poly, std::vector<double>& scratch, size_t n, size_t stride,
                    uint32_t planes, const GuardBand& g);

}  // namespace smash::raster
