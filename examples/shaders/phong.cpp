// Blinn-Phong with texture-mapped kd and ks (sections 5.1.1 and 5.1.2).
//   shc build examples/shaders/phong.cpp -o out
#include <sh/stub.h>

#include "globals.h"

SH_MODULE(phong) {
  listings::ShaderPair s = listings::phong(globals());
  return {s.vertex, s.fragment};
}
