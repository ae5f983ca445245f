// A 4-tuple assigned to a 3-tuple output.
// first error: sh: a 4-component value is assigned to a 3-component tuple
// fix: Make the sizes agree: take components with a swizzle (`c(0, 1, 2)`) or build the tuple from its components.
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

ShShader f() {
  ShShader s = SH_BEGIN_SHADER(1) {
    ShInputColor4f c;
    ShInputParam1f pdz;
    ShInputParam2us pdxy;
    ShOutputColor3f fc;
    ShOutputParam1f fpdz(pdz);
    ShOutputParam2us fpdxy(pdxy);
    fc = c;
  } SH_END_SHADER;
  return s;
}
