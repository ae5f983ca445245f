// The optimizer: one pass per file in libsh/src/passes/, each a function
// that rewrites a Program and returns whether it changed anything.
//
// Every pass preserves what the program computes: the values of all
// outputs at the end, KIL and BRK decisions, and the lanes that reach
// each instruction, bit for bit in every precision mode, except
// fuse_multiply_add in fast mode (fast's MAD is fused). The pipeline
// (optimize) is one straight-line function.
#pragma once

#include <functional>
#include <string>

#include "sh/ir.h"

namespace sh::passes {

// Evaluates instructions whose sources are all Constants into a literal
// (and MOV of it); folds If with a constant condition into its branch.
bool fold_constants(ir::Program& p);
// Only rewrites that give identical bits for every input: x*1, x*-1 into a
// negate, x+(-0), MIN/MAX(x,x), MOV x,x, ... Not x*0 or x-x (wrong for NaN
// and infinities) nor x+(+0) (wrong for -0); see the file.
bool simplify_algebra(ir::Program& p);
// Replaces reads of a temp that is a plain copy (MOV of a whole value
// without modifiers, or with a swizzle) by the copied source where the
// source is not redefined in between.
bool propagate_copies(ir::Program& p);
// Reuses the result of an identical earlier instruction on the same
// unchanged sources.
bool eliminate_common_subexpressions(ir::Program& p);
// Removes instructions (and components of write masks) whose results are
// never read and do not reach an output; removes If statements whose
// branches are both empty. Loops are never removed: one that never ends
// must still stop with the machine's instruction-budget error.
bool eliminate_dead_code(ir::Program& p);
// Merges an instruction writing some components of a temp, read only
// through a swizzle, into the reader; merges MOVs into separate components
// of one value into one masked instruction where the sources agree.
bool merge_swizzles(ir::Program& p);

// Turns a MUL whose only reader is an ADD in the same block into a MAD.
// Outside fast mode the same bits (SPEC 7.2's MAD stores its product as
// MUL does); in fast the MAD is fused, one rounding: the one rewrite that
// changes an image, and only fast's.
bool fuse_multiply_add(ir::Program& p);

// Removes level-0 outputs that level 1 never reads (and the matching level-1
// inputs), then whatever code computed them. `vertex` and `fragment` are
// the two levels of one module. Returns whether anything was removed.
bool eliminate_dead_outputs(ir::Program& vertex, ir::Program& fragment);

struct PassEvent {
  std::string pass;
  bool changed = false;
  double seconds = 0;
  const ir::Program* program = nullptr;  // after the pass
};
using PassObserver = std::function<void(const PassEvent&)>;

// Runs the passes above to a fixed point (bounded rounds), then
// fuse_multiply_add.
void optimize(ir::Program& p, const PassObserver& observe = {});

}  // namespace sh::passes
