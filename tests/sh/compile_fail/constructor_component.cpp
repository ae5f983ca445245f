// A 4-tuple built from a 3-tuple and a 2-tuple.
// first error: sh: the arguments give 5 components to a 4-component tuple
// fix: Give parts whose sizes add up to the tuple's, a number counting 1 (`ShPoint4f(p3, 1.0)`, `ShVector4f(v2, w(0, 1))`).
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

ShPoint3f p3(1.0, 2.0, 3.0);
ShVector2f v2(0.5, 0.5);
ShPoint4f p(p3, v2);
