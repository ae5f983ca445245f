// The texture interface of the SMASH shader unit.
//
// A shader unit does not sample textures itself: for every TEX, TXP, TXB and
// TXD it hands the whole batch to a TextureUnits implementation, in
// structure-of-arrays form, once per instruction.
#pragma once

#include <cstdint>

#include "formats/isa.h"
#include "smash/precision.h"

namespace smash {

// One lookup over a batch of `lanes` lanes (the unit's batch width). Every
// array holds `lanes` floats, one per lane.
struct LookupArgs {
  uint32_t lanes = 0;
  // Coordinates: the first texture_target_dims(target) components are the
  // coordinate (a direction for a cube map); TXP's are already divided by
  // the projective component. All four pointers are valid.
  const float* coord[4] = {};
  // Screen-space derivatives of the coordinate (d/dx, d/dy per component),
  // for LOD selection. Implicit (TEX, TXP, TXB in a fragment level): taken
  // within each 2x2 quad like DDX/DDY. Explicit (TXD): the instruction's
  // operands. nullptr where there are none (vertex level TEX/TXB: use the
  // base level).
  const float* ddx[4] = {};
  const float* ddy[4] = {};
  bool explicit_derivatives = false;  // TXD
  const float* bias = nullptr;        // TXB: LOD bias per lane; else nullptr
  // The draw's precision mode, which chooses the level-of-detail rule
  // (SPEC 7.6): the exact rule in double for reference, the binary32 rule
  // for accurate, fast and half. The shader units set it; a lookup made
  // outside a draw (Texture::sample) takes the exact rule unless told.
  Precision precision = Precision::Reference;
  // Lanes whose result is used (nonzero); other lanes may be left untouched.
  const uint32_t* active = nullptr;
  // Results: four components per lane (missing channels are (0, 0, 0, 1)).
  float* out[4] = {};
};

class TextureUnits {
 public:
  virtual ~TextureUnits() = default;
  // `unit` and `target` come from a validated program: a texture binding of
  // the module names this unit with this target.
  virtual void sample(uint32_t unit, formats::TextureTarget target, const LookupArgs& args) = 0;
};

}  // namespace smash
