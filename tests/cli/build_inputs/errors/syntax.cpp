// docs/errors.md (shc build): a C++ syntax error, a missing ';' on line 7.
// The compiler's own diagnostic comes first; shc adds one line after it.
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(syntax) {
  ShShader v = SH_BEGIN_SHADER(0) { ShInputPoint4f p  ShOutputPoint4f pd; pd = p; } SH_END_SHADER;
  return {v};
}
