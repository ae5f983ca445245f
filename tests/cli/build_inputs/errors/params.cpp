// docs/errors.md (shc build): a module with one parameter, built with an
// unknown -p name, a malformed -p value, and an -o that cannot be created.
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(params) {
  double scale = sh::param<double>("scale", 1.0, "scale of the position");
  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputPoint4f p;
    ShOutputPoint4f pd;
    pd = p * scale;
  } SH_END_SHADER;
  return {v};
}
