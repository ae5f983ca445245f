// Evaluation of SMASH opcodes in the compiler, with the machine's semantics
// (formats/SPEC.md 7): the definitions of formats/semantics, one lane.
//
// Used for constant folding (fold_alu: only what every precision mode
// computes alike, SPEC 7.9) and for expressions evaluated outside shader
// definitions (the paper: "expressions involving attributes are evaluated
// immediately"; eval_alu, in accurate mode, SPEC 7.10), and to compute
// default values of hidden attributes.
#pragma once

#include <array>
#include <cstdint>

#include "formats/isa.h"
#include "formats/module.h"

namespace sh {

using Vec4 = formats::Vec4;
using Mat4 = std::array<float, 16>;  // row-major

// `src` are the sources after swizzle, negate and abs. Returns all four
// components as accurate mode stores them; the caller applies the write
// mask. Defined for the ALU opcodes (MOV through NRM3) and NOISE (control
// = dimension); throws InternalError for others.
Vec4 eval_alu(formats::Opcode op, uint8_t control, const std::array<Vec4, 3>& src);

// The same in every precision mode: `value` (accurate mode's result) may
// replace component k of the instruction only where bit k of `agree` is set
// (every mode's register would hold exactly that value).
struct FoldResult {
  Vec4 value{};
  uint8_t agree = 0;
};
FoldResult fold_alu(formats::Opcode op, uint8_t control, const std::array<Vec4, 3>& src);

// Host-program matrix operations (SPEC 7.8), in double, each element
// rounded to float.
Mat4 mat_mul(const Mat4& a, const Mat4& b);
Mat4 mat_transpose(const Mat4& a);
Mat4 mat_adjoint(const Mat4& a);
float mat_det(const Mat4& a);
// The inverse with the machine's rule for a singular matrix (the zero
// matrix, SPEC 7.8).
Mat4 mat_inverse(const Mat4& a);

}  // namespace sh
