// Sutherland-Hodgman clipping in homogeneous clip space (see clip.h).
#include "raster/clip.h"

#include <algorithm>
#include <utility>

#include "smash/raster.h"

namespace smash::raster {

GuardBand guard_band(uint32_t width, uint32_t height) {
  // x_w = (x/w + 1) / 2 * width lies in [-B, width + B] exactly when
  // |x/w| <= 1 + 2B / width.
  GuardBand g;
  g.gx = 1.0 + 2.0 * kGuardBandPixels / double(width);
  g.gy = 1.0 + 2.0 * kGuardBandPixels / double(height);
  return g;
}

namespace {

// Moves an intersection point exactly onto its plane (rounding leaves it a
// little off, and far off where the edge's endpoints are huge).
void project_onto(ClipPlane plane, double* pos, const GuardBand& g) {
  double& x = pos[0];
  double& y = pos[1];
  double& z = pos[2];
  double& w = pos[3];
  switch (plane) {
    case kClipW: w = kMinW; break;
    case kClipNear: z = -w; break;
    case kClipFar: z = w; break;
    case kClipRight: x = g.gx * w; break;
    case kClipLeft: x = -g.gx * w; break;
    case kClipBottom: y = -g.gy * w; break;
    case kClipTop: y = g.gy * w; break;
    case kClipPlaneCount: break;
  }
}

}  // namespace

size_t clip_polygon(std::vector<double>& poly, std::vector<double>& scratch, size_t n, size_t stride,
                    uint32_t planes, const GuardBand& g) {
  const size_t pos = stride - 4;
  double dist[kMaxClipVertices];
  for (uint32_t p = 0; p < kClipPlaneCount && n >= 3; ++p) {
    if (!(planes & (1u << p))) continue;
    const ClipPlane plane = ClipPlane(p);
    bool any_out = false;
    for (size_t i = 0; i < n; ++i) {
      dist[i] = plane_distance(plane, &poly[i * stride + pos], g);
      if (!(dist[i] >= 0)) any_out = true;
    }
    if (!any_out) continue;
    size_t m = 0;
    for (size_t i = 0; i < n; ++i) {
      const size_t j = i + 1 == n ? 0 : i + 1;
      const bool in_i = dist[i] >= 0, in_j = dist[j] >= 0;
      const double* vi = &poly[i * stride];
      const double* vj = &poly[j * stride];
      if (in_i) {
        std::copy(vi, vi + stride, &scratch[m * stride]);
        ++m;
      }
      if (in_i != in_j) {
        // Interpolate from the endpoint nearer the plane (t <= 1/2, the
        // smaller rounding error; ties go to the inside one), so the point
        // depends only on the edge, not on its direction: triangles sharing
        // an edge get the same point. Then put it exactly on the plane.
        const double* in = in_i ? vi : vj;
        const double* out_v = in_i ? vj : vi;
        const double d_in = in_i ? dist[i] : dist[j];
        const double d_out = in_i ? dist[j] : dist[i];
        const bool from_in = d_in <= -d_out;
        const double* a = from_in ? in : out_v;
        const double* b = from_in ? out_v : in;
        const double da = from_in ? d_in : d_out;
        const double db = from_in ? d_out : d_in;
        const double t = da / (da - db);
        double* out = &scratch[m * stride];
        for (size_t k = 0; k < stride; ++k) out[k] = a[k] + t * (b[k] - a[k]);
        project_onto(plane, out + pos, g);
        ++m;
      }
    }
    std::swap(poly, scratch);
    n = m;
  }
  return n >= 3 ? n : 0;
}

}  // namespace smash::raster
