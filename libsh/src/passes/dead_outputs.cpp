// eliminate_dead_outputs: removes the level-0 outputs that level 1 never
// reads, across the level interface (SPEC.md section 12).
//
// Level 0 has outputs V[0..n-1], V[n-1] the position (always kept). Level 1
// has inputs F[0..n]: F[k] is V[k] interpolated for k < n-1, then depth and
// x,y from the rasterizer (always kept). For k < n-1, if no operand in level
// 1 reads the value of F[k], then V[k] and F[k] are erased from outputs /
// output_decls and inputs / input_decls, the Input/Output values left are
// renumbered (Value::index = their new packet position), and every Value
// that named the erased output or input becomes a Temp, so writes to it
// (and level 0's own reads of it, outputs being variables) now go to a
// fresh register; eliminate_dead_code then removes the code that computed it
// (run here on both levels when anything was erased).
//
// Deliberately not done: nothing when the two programs' interfaces do not
// line up (wrong counts); outputs of level 1 are never touched; a level-1
// input that is only written (never read) counts as unread.
#include <vector>

#include "passes/pass_util.h"
#include "sh/passes.h"

namespace sh::passes {
namespace {

using ir::Program;
using ir::ValueKind;

void count_reads(const ir::Block& b, std::vector<bool>& read) {
  for (const ir::Stmt& s : b) {
    if (s.kind == ir::StmtKind::Instr) {
      for (int i = 0; i < s.instr.src_count; ++i)
        if (s.instr.src[size_t(i)].value < read.size()) read[s.instr.src[size_t(i)].value] = true;
      continue;
    }
    if (s.kind == ir::StmtKind::If && s.cond.value < read.size()) read[s.cond.value] = true;
    count_reads(s.body, read);
    count_reads(s.else_body, read);
  }
}

// Erases the packet entries whose position is in `dead` from `ids`/`decls`
// and renumbers / demotes the Values of `kind`.
template <class Decl>
void erase_positions(Program& p, ValueKind kind, std::vector<ir::ValueId>& ids, std::vector<Decl>& decls,
                     const std::vector<bool>& dead) {
  std::vector<int64_t> remap(dead.size(), -1);
  std::vector<ir::ValueId> kept_ids;
  std::vector<Decl> kept_decls;
  for (size_t k = 0; k < dead.size(); ++k) {
    if (dead[k]) continue;
    remap[k] = int64_t(kept_ids.size());
    kept_ids.push_back(ids[k]);
    if (k < decls.size()) kept_decls.push_back(decls[k]);
  }
  for (ir::Value& v : p.values) {
    if (v.kind != kind || v.index >= dead.size()) continue;
    if (remap[v.index] < 0) {
      v.kind = ValueKind::Temp;
      v.index = 0;
    } else {
      v.index = uint32_t(remap[v.index]);
    }
  }
  ids = std::move(kept_ids);
  decls = std::move(kept_decls);
}

}  // namespace

bool eliminate_dead_outputs(Program& vertex, Program& fragment) {
  const size_t n = vertex.outputs.size();
  if (n < 1 || fragment.inputs.size() != n + 1) return false;
  // Decls, where present, must line up with the values.
  if (!vertex.output_decls.empty() && vertex.output_decls.size() != n) return false;
  if (!fragment.input_decls.empty() && fragment.input_decls.size() != n + 1) return false;
  std::vector<bool> read(fragment.values.size(), false);
  count_reads(fragment.body, read);
  std::vector<bool> dead_out(n, false), dead_in(n + 1, false);
  bool any = false;
  for (size_t k = 0; k + 1 < n; ++k) {
    const ir::ValueId f = fragment.inputs[k];
    if (f < read.size() && !read[f]) {
      // Any other Value naming the same input position counts too.
      bool aliased_read = false;
      for (ir::ValueId id = 0; id < fragment.values.size(); ++id)
        if (fragment.values[id].kind == ValueKind::Input && fragment.values[id].index == k && read[id])
          aliased_read = true;
      if (aliased_read) continue;
      dead_out[k] = dead_in[k] = true;
      any = true;
    }
  }
  if (!any) return false;
  erase_positions(vertex, ValueKind::Output, vertex.outputs, vertex.output_decls, dead_out);
  erase_positions(fragment, ValueKind::Input, fragment.inputs, fragment.input_decls, dead_in);
  eliminate_dead_code(vertex);
  eliminate_dead_code(fragment);
  return true;
}

}  // namespace sh::passes
