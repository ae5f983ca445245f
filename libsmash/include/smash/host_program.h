// The host program: recomputes hidden (dependent) attributes such as
// inverse(modelview) from the constant table, on the host, in fp64.
#pragma once

#include <string>
#include <vector>

#include "formats/module.h"

namespace smash {

struct HostProgramResult {
  // Conditions worth reporting that are not errors, e.g. "host instruction
  // #2 (INV c4, c0): the matrix is singular (determinant 0); the result is
  // its adjoint scaled by 0 (all zeros)".
  std::vector<std::string> warnings;
};

// Runs m.host over `constants` (the module's constant table, possibly with
// attributes updated since; it must hold at least m.constants.size()
// registers, else std::invalid_argument). Every operation is evaluated in
// double precision; registers are read as doubles and the results are
// rounded to float once, when the program ends. Matrices are four
// consecutive registers, one row each (row r = register base + r).
//
//  - MMUL P = Q0 * Q1 (row-major product), TRN, ADJ (the adjugate: the
//    transposed cofactor matrix), DET (determinant into every masked
//    component), INV = ADJ / DET.
//  - INV of a singular matrix (determinant exactly 0) gives the adjoint
//    scaled by 0, i.e. the zero matrix, and adds a warning; never NaN from
//    the division itself.
HostProgramResult run_host_program(const formats::Module& m, std::vector<formats::Vec4>& constants);

}  // namespace smash
