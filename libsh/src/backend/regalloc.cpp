// Register allocation: linear scan over live intervals of the linearized
// structured program (one position per instruction and per IF, ELSE,
// ENDIF, LOOP and ENDLOOP marker).
//
// A Temp's interval runs from its first to its last reference, widened:
//  - to position 0 when its first reference reads it (or when its first
//    write is inside an IF and it is used after that IF): lanes that skip
//    the write must read the machine's initial 0, so no other value may
//    have used the register before;
//  - to a whole loop when the interval crosses the loop's boundary or its
//    first reference inside the loop is a read (the value is carried from
//    one iteration to the next), repeated to a fixed point for nested loops.
// Intervals are visited by start; a register is free again once the last
// reader of its value has read it (an instruction may write the register
// its last source lives in: the machine reads all sources first). Each
// value takes the lowest free register, so registers are reused as soon
// as possible. Whole registers only: no packing of small values.
#include <algorithm>
#include <set>

#include "backend_detail.h"
#include "sh/error.h"

namespace sh::backend {
namespace {

using namespace ir;

struct Event {
  uint32_t pos;
  bool read;  // else a write
};
struct Range {
  uint32_t begin, end;
};

struct Linearizer {
  const Program& p;
  std::vector<std::vector<Event>> events;
  std::vector<Range> ifs, loops;
  std::vector<SourceLoc> locs;  // per position
  uint32_t pos = 0;

  void touch(ValueId v, bool read) {
    if (p.values[v].kind == ValueKind::Temp) events[v].push_back({pos, read});
  }
  void walk(const Block& b) {
    for (const Stmt& s : b) {
      if (s.kind == StmtKind::Instr) {
        locs.push_back(s.instr.loc.known() ? s.instr.loc : s.loc);
        for (int i = 0; i < s.instr.src_count; ++i) touch(s.instr.src[size_t(i)].value, true);
        if (s.instr.has_dst()) touch(s.instr.dst, false);
        ++pos;
      } else if (s.kind == StmtKind::If) {
        uint32_t begin = pos;
        locs.push_back(s.loc);
        touch(s.cond.value, true);
        ++pos;
        walk(s.body);
        locs.push_back(s.loc);
        ++pos;  // ELSE
        walk(s.else_body);
        locs.push_back(s.loc);
        ifs.push_back({begin, pos++});
      } else {
        uint32_t begin = pos;
        locs.push_back(s.loc);
        ++pos;
        walk(s.body);
        locs.push_back(s.loc);
        loops.push_back({begin, pos++});
      }
    }
  }
};

struct Interval {
  ValueId value;
  uint32_t start, end;
};

}  // namespace

Allocation allocate_registers(const Program& p, unsigned temps) {
  Linearizer lin{p, std::vector<std::vector<Event>>(p.values.size()), {}, {}, {}, 0};
  lin.walk(p.body);
  std::vector<Interval> iv;
  for (ValueId v = 0; v < p.values.size(); ++v) {
    const auto& ev = lin.events[v];
    if (ev.empty()) continue;
    Interval x{v, ev.front().pos, ev.back().pos};
    if (ev.front().read) x.start = 0;
    auto first_write = std::find_if(ev.begin(), ev.end(), [](const Event& e) { return !e.read; });
    if (first_write != ev.end())
      for (const Range& r : lin.ifs)
        if (r.begin < first_write->pos && first_write->pos < r.end && x.end > r.end) x.start = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (const Range& r : lin.loops) {
        if (x.end < r.begin || x.start > r.end) continue;        // no overlap
        if (x.start <= r.begin && x.end >= r.end) continue;      // covers it already
        bool carried = x.start < r.begin || x.end > r.end;
        auto first_in = std::find_if(ev.begin(), ev.end(), [&](const Event& e) { return e.pos > r.begin; });
        if (first_in != ev.end() && first_in->pos < r.end && first_in->read) carried = true;
        if (carried) {
          x.start = std::min(x.start, r.begin);
          x.end = std::max(x.end, r.end);
          changed = true;
        }
      }
    }
    iv.push_back(x);
  }
  std::stable_sort(iv.begin(), iv.end(), [](const Interval& a, const Interval& b) { return a.start < b.start; });

  Allocation a;
  a.reg.assign(p.values.size(), kNoRegister);
  std::vector<const Interval*> active;
  std::set<uint32_t> free_regs;
  uint32_t next = 0;
  for (const Interval& x : iv) {
    for (auto it = active.begin(); it != active.end();) {
      const Interval* y = *it;
      if (y->end < x.start || (y->end == x.start && y->start < x.start)) {
        free_regs.insert(a.reg[y->value]);
        it = active.erase(it);
      } else {
        ++it;
      }
    }
    uint32_t r;
    if (!free_regs.empty()) {
      r = *free_regs.begin();
      free_regs.erase(free_regs.begin());
    } else if (next < temps) {
      r = next++;
    } else {
      SourceLoc at = x.start < lin.locs.size() ? lin.locs[x.start] : SourceLoc{};
      std::string live;
      for (const Interval* y : active) live += "\n  " + describe_value(p, y->value);
      live += "\n  " + describe_value(p, x.value) + " (the value that did not fit)";
      throw DefinitionError(
          p.loc, describe(p) + " needs more than the " + std::to_string(temps) +
                     " temporary registers its target level allows" +
                     (at.known() ? " at " + format_loc(at) : std::string()) + ", where these " +
                     std::to_string(active.size() + 1) + " values are live:" + live +
                     "\nShorten the lifetimes of values (compute them closer to where they are used) or use a "
                     "target with more temps");
    }
    a.reg[x.value] = r;
    active.push_back(&x);
  }
  a.temp_count = next;
  return a;
}

}  // namespace sh::backend
