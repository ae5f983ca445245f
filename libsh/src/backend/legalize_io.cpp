// The machine's register-file rules: a level may not write its Input
// registers nor read its Output registers; the IR allows both.
//
//  - An input that is assigned somewhere is copied into a temp on entry and
//    the temp replaces it everywhere.
//  - An output that is read somewhere (including an IF/BRK condition) is
//    computed in a temp, copied to the output register at the end. Outputs
//    only written are written directly, also inside control flow (a write
//    touches only the active lanes; outputs start as 0 like the IR's).
#include <set>

#include "backend_detail.h"

namespace sh::backend {
namespace {

using namespace ir;

template <class F>
void for_each_operand(Block& b, F&& f) {
  for (Stmt& s : b) {
    if (s.kind == StmtKind::Instr) {
      for (int i = 0; i < s.instr.src_count; ++i) f(s.instr.src[size_t(i)]);
    } else {
      if (s.kind == StmtKind::If) f(s.cond);
      for_each_operand(s.body, f);
      for_each_operand(s.else_body, f);
    }
  }
}

void replace_value(Block& b, ValueId from, ValueId to) {
  for_each_instr(b, [&](Instr& in) {
    if (in.has_dst() && in.dst == from) in.dst = to;
  });
  for_each_operand(b, [&](Operand& o) {
    if (o.value == from) o.value = to;
  });
}

Stmt mov(ValueId dst, ValueId src, uint8_t size, SourceLoc loc) {
  Stmt s;
  s.kind = StmtKind::Instr;
  s.instr.op = formats::Opcode::Mov;
  s.instr.dst = dst;
  s.instr.mask = uint8_t((1u << size) - 1u);
  s.instr.src[0].value = src;
  s.instr.src_count = 1;
  s.instr.loc = loc;
  s.loc = loc;
  return s;
}

}  // namespace

void legalize_io(Program& p) {
  std::set<ValueId> written_inputs, read_outputs;
  for_each_instr(p.body, [&](Instr& in) {
    if (in.has_dst() && p.values[in.dst].kind == ValueKind::Input) written_inputs.insert(in.dst);
  });
  for_each_operand(p.body, [&](Operand& o) {
    if (p.values[o.value].kind == ValueKind::Output) read_outputs.insert(o.value);
  });
  Block prologue, epilogue;
  for (ValueId v : written_inputs) {
    const Value info = p.values[v];
    ValueId t = p.add_temp(info.size, info.name, info.loc);
    replace_value(p.body, v, t);
    prologue.push_back(mov(t, v, info.size, info.loc));
  }
  for (ValueId v : read_outputs) {
    const Value info = p.values[v];
    ValueId t = p.add_temp(info.size, info.name, info.loc);
    replace_value(p.body, v, t);
    epilogue.push_back(mov(v, t, info.size, info.loc));
  }
  if (!prologue.empty()) p.body.insert(p.body.begin(), prologue.begin(), prologue.end());
  p.body.insert(p.body.end(), epilogue.begin(), epilogue.end());
}

}  // namespace sh::backend
