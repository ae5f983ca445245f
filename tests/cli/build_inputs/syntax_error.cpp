// shc_build_test.sh: a C++ syntax error on line 7; the compiler's
// diagnostic must reach the user pointing here.
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(broken) {
  ShShader v = SH_BEGIN_SHADER(0) { ShInputPoint3f pm  ShOutputPoint4f pd; } SH_END_SHADER;
  return {v};
}
