// Evaluation of SMASH opcodes on the host, with the machine's semantics
// (formats/SPEC.md) in IEEE single precision.
//
// Used for constant folding and for expressions evaluated outside shader
// definitions (the paper: "expressions involving attributes are evaluated
// immediately"), and to compute default values of hidden attributes.
#pragma once

#include <array>

#include "formats/isa.h"
#include "formats/module.h"

namespace sh {

using Vec4 = formats::Vec4;
using Mat4 = std::array<float, 16>;  // row-major

// `src` are the sources after swizzle, negate and abs. Returns all four
// components; the caller applies the write mask. Defined for the ALU
// opcodes (MOV through NRM3) and NOISE (control = dimension); throws
// InternalError for others.
Vec4 eval_alu(formats::Opcode op, uint8_t control, const std::array<Vec4, 3>& src);

// Host-program matrix operations.
Mat4 mat_mul(const Mat4& a, const Mat4& b);
Mat4 mat_transpose(const Mat4& a);
Mat4 mat_adjoint(const Mat4& a);
float mat_det(const Mat4& a);
// The inverse with the machine's rule for a singular matrix (SPEC.md, INV).
Mat4 mat_inverse(const Mat4& a);

}  // namespace sh
