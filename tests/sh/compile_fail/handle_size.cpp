// A 3-component handle (`ShGeneric<3, S>`) made from a 4-tuple
// (a handle is what templates over semantics take).
// first error: sh: a 3-component tuple is initialized from a 4-component value
// fix: Make the sizes agree: take components with a swizzle (`c4(0, 1, 2)`), or give the handle the tuple's size.
#include <sh/shader.h>
#include <sh/types.h>

using namespace sh;

template <formats::Semantic S>
void f(const ShTuple<4, S>& c4) {
  ShGeneric<3, S> h = c4;
}
template void f(const ShColor4f&);
