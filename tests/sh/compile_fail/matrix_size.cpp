// A 3x4 matrix times a 2-tuple.
// first error: sh: a matrix times a tuple
// fix: Multiply by a tuple with as many components as the matrix has columns, or one fewer (extended with w).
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
