// Evaluation of SMASH opcodes in the compiler (sh/eval.h): one lane,
// through the opcode definitions of formats/semantics, the same the machine
// computes with. Nothing here defines arithmetic.
#include <stdexcept>

#include "formats/semantics/eval.h"
#include "formats/semantics/matrix.h"
#include "sh/error.h"
#include "sh/eval.h"

namespace sh {
namespace {

using formats::Opcode;
namespace mx = formats::matrix;

// The compiler only evaluates what evaluate() defines; anything else is a
// bug of the caller.
void require_evaluable(Opcode op, uint8_t control, const char* who) {
  if (!formats::semantics::evaluable(op))
    throw InternalError(std::string(who) + ": opcode " + std::string(formats::op_info(op).mnemonic) +
                        " is not an ALU opcode");
  if (op == Opcode::Noise && (control < 1 || control > 3))
    throw InternalError(std::string(who) + ": NOISE dimension " + std::to_string(control) + " (must be 1..3)");
}

mx::Mat widen(const Mat4& a) {
  mx::Mat m{};
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) m[r][c] = double(a[r * 4 + c]);
  return m;
}
Mat4 narrow(const mx::Mat& m) {
  Mat4 a{};
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) a[r * 4 + c] = static_cast<float>(m[r][c]);
  return a;
}

}  // namespace

Vec4 eval_alu(Opcode op, uint8_t control, const std::array<Vec4, 3>& src) {
  require_evaluable(op, control, "eval_alu");
  return formats::semantics::evaluate_stored<formats::modes::Accurate>(op, control, src);
}

FoldResult fold_alu(Opcode op, uint8_t control, const std::array<Vec4, 3>& src) {
  require_evaluable(op, control, "fold_alu");
  const formats::semantics::EveryMode r = formats::semantics::evaluate_in_every_mode(op, control, src);
  return {r.value, r.agree};
}

Mat4 mat_mul(const Mat4& a, const Mat4& b) { return narrow(mx::multiply(widen(a), widen(b))); }
Mat4 mat_transpose(const Mat4& a) { return narrow(mx::transpose(widen(a))); }
Mat4 mat_adjoint(const Mat4& a) { return narrow(mx::adjugate(widen(a))); }
float mat_det(const Mat4& a) { return static_cast<float>(mx::determinant(widen(a))); }
Mat4 mat_inverse(const Mat4& a) { return narrow(mx::inverse(widen(a))); }

}  // namespace sh
