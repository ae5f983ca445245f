// The Julia set (section 5.4): a loop with SH_WHILE.
#include <sh/stub.h>

#include "globals.h"

SH_MODULE(julia) {
  listings::ShaderPair s = listings::julia(globals());
  return {s.vertex, s.fragment};
}
