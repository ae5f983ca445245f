// A 3x4 matrix times a 2-tuple.
// first error: sh: a matrix times a tuple
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

ShAttributeAffXform3x4f m("m");

void f() {
  ShPoint2f p(1.0, 2.0);
  ShPoint3f q = m * p;
}
