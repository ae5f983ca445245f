// shc_build_test.sh: a module using noise; built for a target without the
// NOISE opcode (no_noise.json), the compiler generates a hash texture that
// the generator writes next to the artifact.
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(marble) {
  ShAttributeProjXform4x4f mvp{"mvp"};
  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputPoint3f pm;
    ShOutputPoint3f po(pm);
    ShOutputPoint4f pd;
    pd = mvp * pm;
  } SH_END_SHADER;
  ShShader f = SH_BEGIN_SHADER(1) {
    ShInputPoint3f p;
    ShInputParam1f pdz;
    ShInputParam2us pdxy;
    ShOutputColor3f fc;
    ShOutputParam1f fpdz(pdz);
    ShOutputParam2us fpdxy(pdxy);
    ShRegParam1f n = noise(p);
    fc = ShColor3f(n, n, n);
  } SH_END_SHADER;
  return {v, f};
}
