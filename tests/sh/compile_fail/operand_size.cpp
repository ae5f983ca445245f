// Operands of different sizes, neither a scalar.
// first error: sh: the operands have 3 and 4 components
// fix: Give both operands the same size (a swizzle selects components), or use a 1-component tuple or a number, which is broadcast.
// The headers shader code uses (sh/sh.h adds the compiler's, which only
// slow this test down).
#include <sh/library.h>
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

void f() {
  ShColor3f a(1.0, 0.5, 0.25);
  ShColor4f b(1.0, 0.5, 0.25, 1.0);
  ShColor3f c = a + b;
}
