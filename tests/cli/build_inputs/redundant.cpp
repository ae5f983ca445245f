// shc_build_test.sh: a shader full of work the optimizer removes (each line
// names the rewrite it invites), so that `shc build -O0` must give a longer
// program than -O1 and, rendered by redundant.json in every precision mode,
// the same image. pow(x, 1) is there because rewriting it to x is wrong in
// fast mode (pow is exp2(log2 x) there).
#include <sh/sh.h>
#include <sh/stub.h>

SH_MODULE(redundant) {
  ShAttributeAffXform3x4f modelview{"modelview"};
  ShAttributeProjXform4x4f perspective{"perspective"};
  ShAttributeParam1f scale{"scale", 1.5};

  ShShader v = SH_BEGIN_SHADER(0) {
    ShInputTexCoord2f ui;
    ShInputPoint3f pm;
    ShOutputTexCoord2f uo(ui);
    ShOutputPoint4f pd;
    pd = (perspective * modelview) * pm;
  } SH_END_SHADER;

  ShShader f = SH_BEGIN_SHADER(1) {
    ShInputTexCoord2f u;
    ShInputParam1f pdz;
    ShInputParam2us pdxy;
    ShOutputColor3f fc;
    ShOutputParam1f fpdz(pdz);
    ShOutputParam2us fpdxy(pdxy);

    ShRegParam1f x = u(0) * 1.0;                     // MUL x, 1
    ShRegParam1f y = u(1) * -1.0;                    // MUL x, -1
    ShRegParam1f copy = x;                           // a copy to propagate
    ShRegParam1f a = copy * y + scale;               // the same expression twice: CSE
    ShRegParam1f b = x * y + scale;
    ShRegParam1f unused = sin(x) * cos(y);           // dead
    (void)unused;
    ShRegParam1f m = max(y, y);                      // MAX x, x
    ShRegParam1f p = pow(abs(sin(x * 5.0 + y * 3.0)) + 0.1, 1.0);  // POW x, 1: must stay a POW
    ShRegParam1f q = pow(abs(y) + 0.5, 3.0);
    ShRegParam1f s = sqrt(abs(a * b)) + frac(x * 7.0) * 0.25;
    fc(0) = p * 0.75 + m * -0.1;
    fc(1) = q + s * 0.3;
    fc(2) = abs(sin(x * 9.0 + y * 3.0)) * 0.5 + exp2(-abs(b)) * 0.5;
  } SH_END_SHADER;
  return {v, f};
}
