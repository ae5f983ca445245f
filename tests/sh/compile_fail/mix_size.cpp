// mix of a 3-tuple and a 4-tuple.
// first error: sh: the tuples have 3 and 4 components
// fix: Give both ends the same size (a swizzle selects components: `mix(a, b(0, 1, 2), t)`).
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

void f() {
  ShColor3f a(1.0, 0.5, 0.25);
  ShColor4f b(1.0, 0.5, 0.25, 1.0);
  ShColor3f c = mix(a, b, 0.5);
}
