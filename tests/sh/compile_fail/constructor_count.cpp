// A 3-tuple built from two numbers.
// first error: sh: the arguments give 2 components to a 3-component tuple
// fix: Give one number per component, or parts whose sizes add up to the tuple's.
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

ShColor3f c(1.0, 0.5);
