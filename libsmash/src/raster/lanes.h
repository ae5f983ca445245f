// Four lanes as one vector, for the loops over a quad's lanes (rasterizer)
// and over a batch's lanes (fragment stage) that GCC 12 at -O2 left scalar
// (its vectorizer there takes no loop that needs a remainder, and it did
// not combine the quads' loops of four either: docs/performance.md).
// GCC's and Clang's vector types: AVX2 or SSE2 instructions, each the IEEE
// operation (or conversion) per lane, so the scalar code's bits.
// (Internal to libsmash.)
#pragma once

#include <cstdint>

namespace smash::lanes {

using Lanes4d = double __attribute__((vector_size(32)));
using Lanes4f = float __attribute__((vector_size(16)));
using Lanes4i = int64_t __attribute__((vector_size(32)));  // masks of comparisons of Lanes4d
using Lanes4u16 = uint16_t __attribute__((vector_size(8)));

}  // namespace smash::lanes
