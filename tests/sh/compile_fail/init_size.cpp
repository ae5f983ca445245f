// A 3-tuple initialized from a 4-tuple.
// first error: sh: a 3-component tuple is initialized from a 4-component value
// fix: Make the sizes agree: take components with a swizzle (`c4(0, 1, 2)`), or build the tuple from parts whose sizes add up (`ShColor4f(c3, 1.0)`).
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

void f() {
  ShColor4f c4(1.0, 0.5, 0.25, 1.0);
  ShColor3f c = c4;
}
