// The floating-point environment the meaning of the ISA is defined in.
//
// Every opcode definition (formats/semantics/*.h) is IEEE 754 binary32 or
// binary64 arithmetic with round-to-nearest-even, denormals kept and no
// contraction of a*b+c into a fused multiply-add. The build pins the
// compiler's side (-ffp-contract=off, no fast-math: checked here at compile
// time); the thread's side (flush-to-zero, denormals-are-zero and the
// rounding mode, which a host application may change) is checked at run
// time by fp_environment_problem before the machine or the compiler computes.
#pragma once

#include <string>

#if defined(__FAST_MATH__)
#error "SMASH's opcode semantics need IEEE arithmetic: build without -ffast-math (and with -ffp-contract=off)"
#endif

namespace formats::math {

// "" when the calling thread computes as the semantics require, else what
// is wrong (for example "flush-to-zero is on (MXCSR 0x9fc0)") and what to
// do about it.
std::string fp_environment_problem();

}  // namespace formats::math
