// A Blinn-Phong module in the style of section 5.1 of "Shader
// Metaprogramming", built by sh_add_shaders (see CMakeLists.txt here and
// docs/shc-build.md). The Phong exponent is a parameter of the generator:
// a host value, so each -p exp=N specializes the fragment program.
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(phong) {
  double exponent = sh::param<double>("exp", 32.0, "Phong exponent (specular sharpness)");

  ShAttributeAffXform3x4f modelview{"modelview"};
  ShAttributeProjXform4x4f perspective{"perspective"};
  ShAttributeColor3f light_color{"light_color", 1.0, 1.0, 1.0};
  ShAttributePoint3f light_position{"light_position", 2.0, 3.0, 4.0};
  ShAttributeColor3f kd{"kd", 0.6, 0.3, 0.2};
  ShAttributeColor3f ks{"ks", 0.4, 0.4, 0.4};

  ShShader phong0 = SH_BEGIN_SHADER(0) {
    ShInputNormal3f nm;       // normal vector (MCS)
    ShInputPoint3f pm;        // position (MCS)
    ShOutputVector3f hv;      // half-vector (VCS)
    ShOutputNormal3f nv;      // normal (VCS)
    ShOutputColor3f ec;       // irradiance
    ShOutputPoint4f pd;       // position (HDCS)

    ShRegPoint3f pv = modelview * pm;
    pd = perspective * pv;
    nv = normalize(nm * inverse(modelview));
    ShRegVector3f lvv = light_position - pv;
    ShRegParam1f rsq = 1.0 / (lvv | lvv);
    lvv *= sqrt(rsq);
    ShRegParam1f ct = max(0, (nv | lvv));
    ec = light_color * rsq * ct;
    ShRegVector3f vvv = -normalize(ShVector3f(pv));
    hv = normalize(lvv + vvv);
  } SH_END_SHADER;

  ShShader phong1 = SH_BEGIN_SHADER(1) {
    ShInputVector3f hv;       // half-vector (VCS)
    ShInputNormal3f nv;       // normal (VCS)
    ShInputColor3f ec;        // irradiance
    ShInputParam1f pdz;       // fragment depth (DCS)
    ShInputParam2us pdxy;     // fragment 2D position (DCS)
    ShOutputColor3f fc;            // fragment color
    ShOutputParam1f fpdz(pdz);     // fragment depth
    ShOutputParam2us fpdxy(pdxy);  // fragment 2D position

    fc = kd + ks * pow((normalize(hv) | normalize(nv)), exponent);
    fc *= ec;
  } SH_END_SHADER;
  return {phong0, phong1};
}
