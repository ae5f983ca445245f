// optimize: the straight-line pipeline. Rounds of
//   fold_constants, simplify_algebra, propagate_copies,
//   eliminate_common_subexpressions, merge_swizzles, eliminate_dead_code
// until a whole round changes nothing, at most 8 rounds (each pass is
// correct on its own, so stopping early only leaves work undone), then
// fuse_multiply_add once: after copy propagation, CSE and dead code have
// settled which products have a single reader (fusing earlier would hide a
// MUL from CSE), and before register allocation, so that the product needs
// no register. Nothing the rounds do is made possible by a fused MAD. Every
// pass run is timed and reported to `observe` (when set) with the program
// after it.
//
// Deliberately not here: eliminate_dead_outputs (needs both levels; the
// caller runs it between optimizing the levels).
#include <chrono>

#include "sh/passes.h"

namespace sh::passes {

void optimize(ir::Program& p, const PassObserver& observe) {
  struct Pass {
    const char* name;
    bool (*run)(ir::Program&);
  };
  static constexpr Pass kPasses[] = {
      {"fold_constants", fold_constants},
      {"simplify_algebra", simplify_algebra},
      {"propagate_copies", propagate_copies},
      {"eliminate_common_subexpressions", eliminate_common_subexpressions},
      {"merge_swizzles", merge_swizzles},
      {"eliminate_dead_code", eliminate_dead_code},
  };
  const auto run = [&](const Pass& pass) {
    const auto start = std::chrono::steady_clock::now();
    const bool changed = pass.run(p);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (observe) observe(PassEvent{pass.name, changed, seconds, &p});
    return changed;
  };
  constexpr int kMaxRounds = 8;
  for (int round = 0; round < kMaxRounds; ++round) {
    bool any = false;
    for (const Pass& pass : kPasses) any |= run(pass);
    if (!any) break;
  }
  run(Pass{"fuse_multiply_add", fuse_multiply_add});
}

}  // namespace sh::passes
