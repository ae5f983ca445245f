// docs/errors.md (shc build): a definition error, an attribute assigned
// inside a shader definition (line 11).
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(definition) {
  ShAttributeColor3f tint{"tint"};
  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputPoint4f p;
    ShOutputPoint4f pd;
    tint = ShColor3f(1.0, 0.0, 0.0);
    pd = p;
  } SH_END_SHADER;
  return {v};
}
