// The dot product of a 3-tuple and a 4-tuple.
// first error: sh: the operands have 3 and 4 components
// fix: Give both the same size (a swizzle selects components: dot(a, b(0, 1, 2))).
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

void f() {
  ShColor3f a(1.0, 0.5, 0.25);
  ShColor4f b(1.0, 0.5, 0.25, 1.0);
  ShParam1f d = dot(a, b);
}
