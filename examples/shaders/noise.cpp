// Parameterized noise (section 5.3): one shader for marble and wood, which
// differ only in their attributes (quadric, turbulence weights, colour
// tables). -p octaves=8 synthesizes 8 octaves of turbulence from two NOISE
// instructions; --target examples/targets/no-noise.json builds noise from a
// hash texture instead of the NOISE opcode.
#include <sh/stub.h>

#include "globals.h"

SH_MODULE(noise) {
  int octaves = sh::param<int>("octaves", 4, "octaves of turbulence: 4 or 8");
  if (octaves != 4 && octaves != 8) throw sh::stub::ParamError("octaves must be 4 or 8");
  return {listings::noise_vertex(globals()), listings::noise_fragment(globals(), octaves)};
}
