// The factored satin with both materials in one kind of map (issue 19, the
// speed-against-accuracy table of docs/bench/satin.md): brdf_parabolic reads
// parabolic maps for both materials, brdf_cube cube maps for both; otherwise
// the conditional shader of section 5.2.3 (brdf_conditional in brdf.cpp
// mixes them: material 0 parabolic, material 1 cube). Not part of Figure 1.
#include <sh/stub.h>

#include "globals.h"

namespace {
struct ParabolicMaps : listings::Brdf {
  ParabolicMaps() {
    hf_p[1] = ShTexture2DColor3f{"hf_p1"};
    hf_q[1] = ShTexture2DColor3f{"hf_q1"};
  }
};
struct CubeMaps : listings::Brdf {
  CubeMaps() {
    hf_p[0] = ShTextureCubeColor3f{"hf_p0"};
    hf_q[0] = ShTextureCubeColor3f{"hf_q0"};
  }
};
listings::Brdf& parabolic_maps() {
  static ParabolicMaps b;
  return b;
}
listings::Brdf& cube_maps() {
  static CubeMaps b;
  return b;
}
}  // namespace

SH_MODULE(brdf_parabolic) {
  return {listings::brdf_vertex(globals()), listings::brdf_fragment_conditional(parabolic_maps())};
}

SH_MODULE(brdf_cube) {
  return {listings::brdf_vertex(globals()), listings::brdf_fragment_conditional(cube_maps())};
}
