// The listings of section 5 of "Shader Metaprogramming" (McCool, Qin,
// Popa), as C++ against libsh. Each follows the paper line for line; the
// typos fixed are marked "paper:" and listed in docs/paper-listings.md.
//
// The attributes and textures the listings assume "have been previously
// defined" are declared here with the names the paper uses.
#pragma once

#include <sh/sh.h>

namespace listings {

// Section 3: named transformation and light attributes.
struct Globals {
  ShAttributeAffXform3x4f modelview{"modelview"};
  ShAttributeProjXform4x4f perspective{"perspective"};
  ShAttributeColor3f light_color{"light_color"};
  ShAttributePoint3f light_position{"light_position"};
  // 5.1.2
  ShTexture2DColor3f phong_kd{"phong_kd"};
  ShTexture2DColor3f phong_ks{"phong_ks"};
  ShAttributeParam1f phong_exp{"phong_exp"};
  // 5.3
  ShAttributeMatrix4x4f quadric_coefficients{"quadric_coefficients"};
  ShAttributeParam4f pnm_alpha{"pnm_alpha"};
  ShAttributeParam4f pnm_alpha8[2] = {ShAttributeParam4f{"pnm_alpha0"}, ShAttributeParam4f{"pnm_alpha1"}};
  ShTexture1DColor3f pnm_cd{"pnm_cd"};
  ShTexture1DColor3f pnm_cs{"pnm_cs"};
  // 5.4
  ShAttributeParam1f julia_max_iter{"julia_max_iter"};
  ShAttributeParam2f julia_c{"julia_c"};
  ShAttributeParam1f julia_scale{"julia_scale"};
  ShTexture1DColor3f julia_map{"julia_map"};

  Globals() {
    light_color.set(1.0, 1.0, 1.0);
    light_position.set(2.0, 3.0, 4.0);
    phong_exp.set(32.0);
    julia_max_iter.set(64.0);
    julia_c.set(-0.8, 0.156);
    julia_scale.set(1.0 / 64.0);
    pnm_alpha.set(1.0, 0.5, 0.25, 0.125);
  }
};

struct ShaderPair {
  ShShader vertex, fragment;
};

// ---- 5.1.1 and 5.1.2: Blinn-Phong -------------------------------------------
inline ShaderPair phong(Globals& g) {
  auto& modelview = g.modelview;
  auto& perspective = g.perspective;
  auto& light_color = g.light_color;
  auto& light_position = g.light_position;
  auto& phong_kd = g.phong_kd;
  auto& phong_ks = g.phong_ks;
  auto& phong_exp = g.phong_exp;

  ShShader phong0 = SH_BEGIN_SHADER(0) {
    // declare input vertex parameters
    // unpacked in order given
    ShInputTexCoord2f ui;        // texture coords
    ShInputNormal3f nm;          // normal vector (MCS)
    ShInputPoint3f pm;           // position (MCS)

    // declare outputs vertex parameters
    // packed in order given
    ShOutputVector3f hv;         // half-vector (VCS)
    ShOutputTexCoord2f uo(ui);   // texture coords
    ShOutputNormal3f nv;         // normal (VCS)
    ShOutputColor3f ec;          // irradiance
    ShOutputPoint4f pd;          // position (HDCS)

    // compute VCS position
    ShRegPoint3f pv = modelview * pm;
    // compute DCS position
    pd = perspective * pv;
    // compute normalized VCS normal
    nv = normalize(nm * inverse(modelview));
    // compute normalized VCS light vector
    ShRegVector3f lvv = light_position - pv;
    ShRegParam1f rsq = 1.0 / (lvv | lvv);
    lvv *= sqrt(rsq);
    // compute irradiance
    ShRegParam1f ct = max(0, (nv | lvv));
    ec = light_color * rsq * ct;
    // compute normalized VCS view vector
    ShRegVector3f vvv = -normalize(ShVector3f(pv));
    // compute normalized VCS half vector
    hv = normalize(lvv + vvv);
  } SH_END_SHADER;

  ShShader phong1 = SH_BEGIN_SHADER(1) {
    // declare input fragment parameters
    // unpacked in order given
    ShInputVector3f hv;      // half-vector (VCS)
    ShInputTexCoord2f u;     // texture coordinates
    ShInputNormal3f nv;      // normal (VCS)  (paper: declared "rv", used as "nv")
    ShInputColor3f ec;       // irradiance
    ShInputParam1f pdz;      // fragment depth (DCS)
    ShInputParam2us pdxy;    // fragment 2D position (DCS)

    // declare output fragment parameters
    // packed in order given
    ShOutputColor3f fc;             // fragment color
    ShOutputParam1f fpdz(pdz);      // fragment depth
    ShOutputParam2us fpdxy(pdxy);   // fragment 2D position

    // compute texture-mapped Blinn-Phong model
    fc = phong_kd[u] + phong_ks[u] * pow((normalize(hv) | normalize(nv)), phong_exp);
    // multiply lighting model by irradiance
    fc *= ec;
  } SH_END_SHADER;
  phong0.set_name("phong0");
  phong1.set_name("phong1");
  return {phong0, phong1};
}

// ---- 5.1.3: modularity --------------------------------------------------------
inline ShColor3f phong(ShVector3f hv, ShVector3f nv, ShColor3f kd, ShColor3f ks, ShParam1f exp) {
  ShRegParam1f hn = (normalize(hv) | normalize(nv));
  return kd + ks * pow(hn, exp);
}

class Phong {
 private:
  ShShader phong0, phong1;
  Globals& g_;

 public:
  ShTexture2DColor3f kd;
  ShAttributeColor3f ks;
  Phong(Globals& g, double exp, const char* kd_name, const char* ks_name) : g_(g), kd(kd_name), ks(ks_name) {
    auto& modelview = g.modelview;
    auto& perspective = g.perspective;
    auto& light_color = g.light_color;
    auto& light_position = g.light_position;
    // paper: "ShShader phong0 = ..." declared a local that shadowed the member.
    phong0 = SH_BEGIN_SHADER(0) {
      ShInputTexCoord2f ui;
      ShInputNormal3f nm;
      ShInputPoint3f pm;

      ShOutputVector3f hv;
      ShOutputTexCoord2f uo(ui);
      ShOutputNormal3f nv;
      ShOutputColor3f ec;
      ShOutputPoint4f pd;

      ShRegPoint3f pv = modelview * pm;
      pd = perspective * pv;
      nv = normalize(nm * inverse(modelview));
      ShRegVector3f lvv = light_position - pv;
      ShRegParam1f rsg = 1.0 / (lvv | lvv);
      lvv *= sqrt(rsg);
      ShRegParam1f ct = max(0, (nv | lvv));
      ec = light_color * rsg * ct;
      ShRegVector3f vvv = -normalize(ShVector3f(pv));  // paper: ShVector3f(pd)
      hv = normalize(lvv + vvv);
    } SH_END_SHADER;
    phong1 = SH_BEGIN_SHADER(1) {
      ShInputVector3f hv;
      ShInputTexCoord2f u;
      ShInputNormal3f nv;
      ShInputColor3f ec;
      ShInputParam1f pdz;
      ShInputParam2us pdxy;

      ShOutputColor3f fc;
      ShOutputParam1f fpdz(pdz);
      ShOutputParam2us fpdxy(pdxy);

      fc = ec * phong(hv, nv, kd[u], ks, exp);  // paper: phong(hv,nv,ks[u],exp)
    } SH_END_SHADER;
  }
  void bind() {
    shBindShader(phong0);  // paper: ShBindShader
    shBindShader(phong1);
  }
  ShaderPair shaders() const { return {phong0, phong1}; }
};

// ---- 5.2: separable BRDFs and material mapping ------------------------------------
inline constexpr int M = 2;

struct Brdf {
  // Material maps t_m, factors p_m and q_m (parabolic maps for material 0,
  // cube maps for material 1), and the scale factors alpha_m.
  ShTextureParam1f hf_mat[M] = {ShTexture2DParam1f{"hf_mat0"}, ShTexture2DParam1f{"hf_mat1"}};
  ShTextureColor3f hf_p[M] = {ShTexture2DColor3f{"hf_p0"}, ShTextureCubeColor3f{"hf_p1"}};
  ShTextureColor3f hf_q[M] = {ShTexture2DColor3f{"hf_q0"}, ShTextureCubeColor3f{"hf_q1"}};
  // The scale factors alpha_m of the rescaled factors (one per channel:
  // the factor tool rescales each RGB channel of p and q to a maximum of 1).
  ShAttributeColor3f hf_alpha[M] = {ShAttributeColor3f{"hf_alpha0"}, ShAttributeColor3f{"hf_alpha1"}};
};

inline ShShader brdf_vertex(Globals& g) {
  auto& modelview = g.modelview;
  auto& perspective = g.perspective;
  auto& light_color = g.light_color;
  auto& light_position = g.light_position;
  ShShader hf0 = SH_BEGIN_SHADER(0) {
    // declare input vertex parameters
    // unpacked in order given
    ShInputTexCoord2f ui;   // texture coords
    ShInputVector3f t1;     // primary tangent
    ShInputVector3f t2;     // secondary tangent
    ShInputPoint3f pm;      // position (MCS)

    // declare output vertex parameters
    // packed in order given
    ShOutputVector3f vvs;       // view-vector (SCS)
    ShOutputVector3f hvs;       // half-vector (SCS)
    ShOutputVector3f lvs;       // light-vector (SCS)
    ShOutputTexCoord2f uo(ui);  // texture coords
    ShOutputColor3f ec;         // irradiance
    ShOutputPoint4f pd;         // position (HDCS)  (paper: fragment outputs pdz, pdxy; pd undeclared)

    // compute VCS position
    ShRegPoint3f pv = modelview * pm;
    // compute DCS position
    pd = perspective * pv;
    // transform and normalize tangents
    t1 = normalize(modelview * t1);
    t2 = normalize(modelview * t2);
    // compute normal via a cross product
    ShRegNormal3f nv = normalize(t1 & t2);
    // compute normalized VCS light vector
    ShRegVector3f lvv = light_position - pv;
    ShRegParam1f rsq = 1.0 / (lvv | lvv);
    lvv *= sqrt(rsq);
    // compute irradiance
    ShRegParam1f ct = max(0, (nv | lvv));
    ec = light_color * rsq * ct;
    // compute normalized VCS view vector
    ShRegVector3f vvv = -normalize(ShVector3f(pv));
    // compute normalized VCS half vector
    ShRegVector3f hv = norm(lvv + vvv);
    // project BRDF parameters onto SCS
    vvs = ShRegVector3f((vvv | t1), (vvv | t2), (vvv | nv));
    hvs = ShRegVector3f((hv | t1), (hv | t2), (hv | nv));  // paper: hvv
    lvs = ShRegVector3f((lvv | t1), (lvv | t2), (lvv | nv));
  } SH_END_SHADER;
  hf0.set_name("hf0");
  return hf0;
}

inline ShTexCoord3f parabolic(ShVector3f v) {
  ShTexCoord3f u;
  u(0) = (7.0 / 8.0) * v(0) + v(2) + 1;
  u(1) = (7.0 / 8.0) * v(1) + v(2) + 1;
  u(2) = 2.0 * (v(2) + 1);
  return u;
}

// 5.2.2: the host loop unrolls; isa() specializes.
inline ShShader brdf_fragment_unrolled(Brdf& b) {
  auto& hf_mat = b.hf_mat;
  auto& hf_p = b.hf_p;
  auto& hf_q = b.hf_q;
  auto& hf_alpha = b.hf_alpha;
  ShShader hf1 = SH_BEGIN_SHADER(1) {
    // declare input fragment parameters
    // unpacked in order given
    ShInputVector3f vv;     // view-vector (SCS)
    ShInputVector3f hv;     // half-vector (SCS)
    ShInputVector3f lv;     // light-vector (SCS)
    ShInputTexCoord2f u;    // texture coordinates
    ShInputColor3f ec;      // irradiance
    ShInputParam1f pdz;     // fragment depth (DCS)
    ShInputParam2us pdxy;   // fragment position (DCS)

    // declare output fragment parameters
    // packed in order given
    ShOutputColor3f fc;             // fragment color
    ShOutputParam1f fpdz(pdz);      // fragment depth
    ShOutputParam2us fpdxy(pdxy);   // fragment position

    // initialize total reflectance
    fc = ShColor3f(0.0, 0.0, 0.0);
    // sum up contribution from each material
    for (int m = 0; m < M; m++) {
      ShRegColor3f fm;
      if (hf_p[m].isa(SH_TEXTURE_2D)) {
        // is a parabolic map
        fm = hf_p[m][parabolic(vv)] * hf_p[m][parabolic(lv)];
      } else {
        // is a cube map
        fm = hf_p[m][vv] * hf_p[m][lv];
      }
      if (hf_q[m].isa(SH_TEXTURE_2D)) {
        // is a parabolic map
        fm *= hf_q[m][parabolic(hv)];
      } else {
        // is a cube map
        fm *= hf_q[m][hv];
      }
      // sum up weighted reflectance
      fc += hf_mat[m][u] * hf_alpha[m] * fm;
    }
    // multiply by irradiance
    fc *= ec;
  } SH_END_SHADER;
  hf1.set_name("hf1_unrolled");
  return hf1;
}

// 5.2.3: run-time conditional execution.
inline ShShader brdf_fragment_conditional(Brdf& b) {
  auto& hf_mat = b.hf_mat;
  auto& hf_p = b.hf_p;
  auto& hf_q = b.hf_q;
  auto& hf_alpha = b.hf_alpha;
  ShShader hf1 = SH_BEGIN_SHADER(1) {  // paper: shShader
    // declare input fragment parameters
    // unpacked in order given
    ShInputVector3f vv;     // view-vector (SCS)
    ShInputVector3f hv;     // half-vector (SCS)
    ShInputVector3f lv;     // light-vector (SCS)
    ShInputTexCoord2f u;    // texture coordinates
    ShInputColor3f ec;      // irradiance
    ShInputParam1f pdz;     // fragment depth (DCS)
    ShInputParam2us pdxy;   // fragment position (DCS)

    // declare output fragment parameters
    // packed in order given
    ShOutputColor3f fc;             // fragment color
    ShOutputParam1f fpdz(pdz);      // fragment depth
    ShOutputParam2us fpdxy(pdxy);   // fragment position

    // initialize total reflectance
    fc = ShColor3f(0.0, 0.0, 0.0);
    // sum up contribution from each material
    for (int m = 0; m < M; m++) {
      SH_IF(hf_mat[m][u] > 0.0) {  // paper: hf_mat[m][u](3), a 1-channel map has no component 3
        ShRegColor3f fm;
        if (hf_p[m].isa(SH_TEXTURE_2D)) {
          fm = hf_p[m][parabolic(vv)] * hf_p[m][parabolic(lv)];
        } else {
          fm = hf_p[m][vv] * hf_p[m][lv];
        }
        if (hf_q[m].isa(SH_TEXTURE_2D)) {
          fm *= hf_q[m][parabolic(hv)];
        } else {
          fm *= hf_q[m][hv];
        }
        fc += hf_mat[m][u] * hf_alpha[m] * fm;
      } SH_ENDIF
    }
    // multiply by irradiance
    fc *= ec;
  } SH_END_SHADER;
  hf1.set_name("hf1_conditional");
  return hf1;
}

// ---- 5.3: parameterized noise ---------------------------------------------------------
inline ShShader noise_vertex(Globals& g) {
  auto& modelview = g.modelview;
  auto& perspective = g.perspective;
  auto& light_color = g.light_color;
  auto& light_position = g.light_position;
  auto& quadric_coefficients = g.quadric_coefficients;
  ShShader pnm0 = SH_BEGIN_SHADER(0) {
    // declare input vertex parameters
    // unpacked in order given
    ShInputNormal3f nm;  // normal vector (MCS)
    ShInputPoint3f pm;   // position (MCS)

    // declare output vertex parameters
    // packed in order given
    ShOutputPoint4f ax;    // coeffs x MCS position
    ShOutputPoint4f x;     // position (MCS)
    ShOutputVector3f hv;   // half-vector (VCS)
    ShOutputNormal3f nv;   // normal (VCS)
    ShOutputColor3f ec;    // irradiance
    ShOutputPoint4f pd;    // position (HDCS)

    // transform position
    ShRegPoint3f pv = modelview * pm;
    pd = perspective * pv;
    // transform normal
    nv = normalize(nm * inverse(modelview));
    // compute normalized VCS light vector
    ShRegVector3f lvv = light_position - pv;
    ShRegParam1f rsq = 1.0 / (lvv | lvv);
    lvv *= sqrt(rsq);
    // compute irradiance
    ShRegParam1f ct = max(0, (nv | lvv));
    ec = light_color * rsq * ct;
    // compute normalized VCS view vector
    ShRegVector3f vvv = -normalize(ShVector3f(pv));
    // compute normalized VCS half vector
    hv = norm(lvv + vvv);
    // projectively normalize position
    x = projnorm(pm);
    // compute half of quadric
    ax = quadric_coefficients * x;
  } SH_END_SHADER;
  pnm0.set_name("pnm0");
  return pnm0;
}

// `octaves` 4 uses pnm_alpha; 8 uses the two 4-tuples of pnm_alpha8.
inline ShShader noise_fragment(Globals& g, int octaves) {
  auto& pnm_alpha = g.pnm_alpha;
  auto& pnm_alpha8 = g.pnm_alpha8;
  auto& pnm_cd = g.pnm_cd;
  auto& pnm_cs = g.pnm_cs;
  auto& phong_exp = g.phong_exp;
  ShShader pnm1 = SH_BEGIN_SHADER(1) {
    // declare input fragment parameters
    // unpacked in order given
    ShInputPoint4f ax;     // coeffs x MCS position
    ShInputPoint4f x;      // position (MCS)
    ShInputVector3f hv;    // half-vector (VCS)
    ShInputNormal3f nv;    // normal (VCS)
    ShInputColor3f ec;     // irradiance
    ShInputParam1f pdz;    // fragment depth (DCS)
    ShInputParam2us pdxy;  // fragment 2D position (DCS)

    // declare output fragment parameters
    // packed in order given
    ShOutputColor3f fc;            // fragment color
    ShOutputParam1f fpdz(pdz);     // fragment depth
    ShOutputParam2us fpdxy(pdxy);  // fragment 2D position

    // compute texture coordinates
    ShRegTexCoord1f u = (x | ax) + (octaves == 8 ? turbulence(pnm_alpha8, x) : turbulence(pnm_alpha, x));
    // compute Blinn-Phong lighting model
    fc = pnm_cd[u] + pnm_cs[u] * pow((normalize(hv) | normalize(nv)), phong_exp);
    // multiply by irradiance
    fc *= ec;
  } SH_END_SHADER;  // paper: a second, unmatched "} SH_END_SHADER;"
  pnm1.set_name(octaves == 8 ? "pnm1_8" : "pnm1");
  return pnm1;
}

// ---- 5.4: Julia set ----------------------------------------------------------------
inline ShaderPair julia(Globals& g) {
  auto& modelview = g.modelview;
  auto& perspective = g.perspective;
  auto& julia_max_iter = g.julia_max_iter;
  auto& julia_c = g.julia_c;
  auto& julia_scale = g.julia_scale;
  auto& julia_map = g.julia_map;
  ShShader julia0 = SH_BEGIN_SHADER(0) {
    // declare input vertex parameters
    // unpacked in order given
    ShInputTexCoord2f ui;  // texture coords
    ShInputPoint3f pm;     // position (MCS)

    // declare outputs vertex parameters
    // packed in order given
    ShOutputTexCoord2f uo(ui);  // texture coords
    ShOutputPoint4f pd;         // position (HDCS)

    // compute DCS position
    pd = (perspective * modelview) * pm;
  } SH_END_SHADER;

  ShShader julia1 = SH_BEGIN_SHADER(1) {
    // declare input fragment parameters
    // unpacked in order given
    ShInputTexCoord2f u;    // texture coordinates
    ShInputParam1f pdz;     // fragment depth (DCS)
    ShInputParam2us pdxy;   // fragment 2D position (DCS)

    // declare output fragment parameters
    // packed in order given
    ShOutputColor3f fc;            // fragment color
    ShOutputParam1f fpdz(pdz);     // fragment depth
    ShOutputParam2us fpdxy(pdxy);  // fragment 2D position

    ShRegParam1f i = 0.0;
    SH_WHILE((u | u) < 4.0 && i < julia_max_iter) {  // paper: (u*u) < 2.0
      ShRegParam1f re = u(0) * u(0) - u(1) * u(1) + julia_c(0);  // paper: assigned u(0) in place,
      u(1) = 2 * u(0) * u(1) + julia_c(1);                       // so this line read the new u(0)
      u(0) = re;
      i += 1;
    } SH_ENDWHILE;

    // send increment through lookup table
    fc = julia_map[julia_scale * i];
  } SH_END_SHADER;
  julia0.set_name("julia0");
  julia1.set_name("julia1");
  return {julia0, julia1};
}

}  // namespace listings
