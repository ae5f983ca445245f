// A 2-tuple given where one component is expected.
// first error: sh: each argument of a tuple constructor is one component
// fix: Pass one component per argument: a number or a 1-component tuple (`uv(0), uv(1)`).
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

ShTexCoord2f uv(0.5, 0.5);
ShColor3f c(uv, 1.0, 0.0);
