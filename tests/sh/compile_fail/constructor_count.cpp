// A 3-tuple built from two components.
// first error: sh: a tuple is built from as many arguments as it has components
// fix: Give one argument per component.
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

ShColor3f c(1.0, 0.5);
