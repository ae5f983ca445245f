// A 2D texture (ShTexture2D: its target in its type) looked up with a 4-tuple.
// (A 3-tuple is a projective lookup and compiles; a ShTexture<T>, whose
// target is chosen at run time, is checked when the shader is defined.)
// first error: sh: a 2D texture is looked up with a 4-component coordinate
// fix: Give the texture as many coordinates as its dimensions, one more for a projective lookup (t[u(0, 1)]).
#include <sh/shader.h>
#include <sh/texture.h>
#include <sh/types.h>

using namespace sh;

ShTexture2D<ShColor3f> image("image");

void f(const ShTexCoord4f& u) {
  ShColor3f c = image[u];
}
