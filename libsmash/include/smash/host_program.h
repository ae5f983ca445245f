// The host program: recomputes hidden (dependent) attributes such as
// inverse(modelview) from the constant table, on the host, in the mode of the draw.
#pragma once

#include <string>
#include <vector>

#include "formats/module.h"
#include "smash/precision.h"

namespace smash {

struct HostProgramResult {
  // Conditions worth reporting that are not errors, e.g. "host instruction
  // #2 (INV c4, c0): the matrix is singular (determinant 0); the result is
  // its adjoint scaled by 0 (all zeros)".
  std::vector<std::string> warnings;
};

// Runs m.host over `constants` (the module's constant table, possibly with
// attributes updated since; it must hold at least m.constants.size()
// registers, else std::invalid_argument) in the precision mode's
// arithmetic, the same a level program computes with (formats/SPEC.md
// 7.10): registers of the mode's type (double in reference, float else),
// constants loaded and results stored as the mode loads and stores them,
// every ALU opcode through the shared definitions. The registers it writes
// are converted to float in the table when it ends. Matrices are four
// consecutive registers, one row each (row r = register base + r), and are
// computed in double, each element converted to the register type once:
//
//  - MMUL P = Q0 * Q1 (row-major product), TRN, ADJ (the adjugate: the
//    transposed cofactor matrix), DET (determinant into every masked
//    component), INV = ADJ * (1 / DET).
//  - INV of a singular matrix (determinant exactly 0) gives the adjoint
//    scaled by 0, i.e. the zero matrix, and adds a warning; never NaN from
//    the division itself.
// Throws MachineError when the calling thread's floating-point environment
// is not the one the semantics need (flush-to-zero on, for example).
HostProgramResult run_host_program(const formats::Module& m, std::vector<formats::Vec4>& constants,
                                   Precision precision = Precision::Accurate);

}  // namespace smash
