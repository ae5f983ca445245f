// The attributes and textures the examples share (section 3 of the paper:
// they are declared once and bound by whichever shader uses them).
#pragma once

#include "paper_listings.h"

inline listings::Globals& globals() {
  static listings::Globals g;
  return g;
}
