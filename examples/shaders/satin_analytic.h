// The ground truth of the satin panel (issue 19): the analytic BRDF that
// examples/tools/factor_brdf factors (Ashikhmin-Shirley's anisotropic lobe
// with Schlick's Fresnel, plus the model's diffuse term;
// docs/brdf-factorization.md), evaluated per fragment with no BRDF textures.
// Same vertex shader (listings::brdf_vertex), lighting and material maps as
// the factored shaders of section 5.2, so the two renders differ only by the
// factorization.
#pragma once

#include "paper_listings.h"

namespace listings {

struct SatinAnalytic {
  // The same material maps as Brdf (hf_mat0, hf_mat1).
  ShTextureParam1f hf_mat[M] = {ShTexture2DParam1f{"hf_mat0"}, ShTexture2DParam1f{"hf_mat1"}};
  // Per material: the exponents (nu along the primary tangent, nv along the
  // secondary), the Fresnel reflectance at normal incidence and the diffuse
  // albedo, per channel.
  ShAttributeParam2f as_n[M] = {ShAttributeParam2f{"as_n0"}, ShAttributeParam2f{"as_n1"}};
  ShAttributeColor3f as_rs[M] = {ShAttributeColor3f{"as_rs0"}, ShAttributeColor3f{"as_rs1"}};
  ShAttributeColor3f as_rd[M] = {ShAttributeColor3f{"as_rd0"}, ShAttributeColor3f{"as_rd1"}};
  SatinAnalytic() {
    for (int m = 0; m < M; ++m) {
      as_n[m].set(10.0, 10.0);
      as_rs[m].set(0.05, 0.05, 0.05);
      as_rd[m].set(0.0, 0.0, 0.0);
    }
  }
};

// f = sqrt((nu+1)(nv+1)) / (8 pi) (n.h)^((nu hx^2 + nv hy^2) / (hx^2 + hy^2))
//     / ((h.v) max(n.v, n.l)) (rs + (1 - rs)(1 - h.v)^5)
//   + 28 rd / (23 pi) (1 - rs) (1 - (1 - n.v / 2)^5) (1 - (1 - n.l / 2)^5)
// in the surface frame (x = primary tangent, y = secondary, z = normal),
// summed over the materials weighted by their maps and multiplied by the
// irradiance, as the factored shaders do.
inline ShShader satin_analytic_fragment(SatinAnalytic& s) {
  auto& hf_mat = s.hf_mat;
  auto& as_n = s.as_n;
  auto& as_rs = s.as_rs;
  auto& as_rd = s.as_rd;
  ShShader as1 = SH_BEGIN_SHADER(1) {
    ShInputVector3f vv;     // view-vector (SCS)
    ShInputVector3f hv;     // half-vector (SCS), unused: h is computed from v and l
    ShInputVector3f lv;     // light-vector (SCS)
    ShInputTexCoord2f u;    // texture coordinates
    ShInputColor3f ec;      // irradiance
    ShInputParam1f pdz;     // fragment depth (DCS)
    ShInputParam2us pdxy;   // fragment position (DCS)

    ShOutputColor3f fc;             // fragment color
    ShOutputParam1f fpdz(pdz);      // fragment depth
    ShOutputParam2us fpdxy(pdxy);   // fragment position

    const double pi = 3.14159265358979323846;
    ShRegVector3f v = normalize(vv);
    ShRegVector3f l = normalize(lv);
    ShRegVector3f h = normalize(v + l);
    ShRegParam1f hk = max(h | v, 1e-6);
    ShRegParam1f hz = max(h(2), 1e-6);
    ShRegParam1f hx2 = h(0) * h(0);
    ShRegParam1f hy2 = h(1) * h(1);
    ShRegParam1f vz = max(v(2), 0.0);
    ShRegParam1f lz = max(l(2), 0.0);
    ShRegParam1f denom = hk * max(max(vz, lz), 1e-6);
    ShRegParam1f a = 1.0 - hk;
    ShRegParam1f a2 = a * a;
    ShRegParam1f schlick = a2 * a2 * a;
    ShRegParam1f dv = 1.0 - 0.5 * vz;
    ShRegParam1f dl = 1.0 - 0.5 * lz;
    ShRegParam1f dv2 = dv * dv;
    ShRegParam1f dl2 = dl * dl;
    ShRegParam1f diffuse = (1.0 - dv2 * dv2 * dv) * (1.0 - dl2 * dl2 * dl);
    fc = ShColor3f(0.0, 0.0, 0.0);
    for (int m = 0; m < M; m++) {
      ShRegParam1f nu = as_n[m](0);
      ShRegParam1f nv = as_n[m](1);
      ShRegParam1f e = (nu * hx2 + nv * hy2) / max(hx2 + hy2, 1e-12);
      ShRegParam1f spec = sqrt((nu + 1.0) * (nv + 1.0)) * (1.0 / (8.0 * pi)) * pow(hz, e) / denom;
      ShRegColor3f rs = as_rs[m];
      ShRegColor3f fm = spec * (rs + (1.0 - rs) * schlick) + (28.0 / (23.0 * pi)) * diffuse * as_rd[m] * (1.0 - rs);
      fc += hf_mat[m][u] * fm;
    }
    fc *= ec;
  } SH_END_SHADER;
  as1.set_name("satin_analytic1");
  return as1;
}

}  // namespace listings
