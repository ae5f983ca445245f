// The cross product of 4-tuples.
// first error: sh: the cross product (a & b, cross(a, b)) is defined for 3-component tuples only
// fix: Take the cross product of 3-component tuples (`a(0, 1, 2) & b(0, 1, 2)`).
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

void f() {
  ShVector4f a(1.0, 0.0, 0.0, 0.0), b(0.0, 1.0, 0.0, 0.0);
  ShVector3f c = cross(a, b);
}
