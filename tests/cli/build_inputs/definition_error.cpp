// shc_build_test.sh: a definition error (an attribute assigned inside a
// shader definition, line 13); the generator names this file and line.
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(assigns_attribute) {
  ShAttributeProjXform4x4f mvp{"mvp"};
  ShAttributeColor3f tint{"tint"};
  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputPoint3f pm;
    ShOutputPoint4f pd;
    pd = mvp * pm;
    tint = ShColor3f(1.0, 0.0, 0.0);
  } SH_END_SHADER;
  return {v};
}
