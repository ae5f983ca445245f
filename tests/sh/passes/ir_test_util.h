// Helpers for the pass tests: a small IR builder and a single-lane IR
// interpreter (the machine's opcode definitions, formats/semantics, in each
// precision mode) to check that a pass preserves what a program computes in
// every mode.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <functional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "formats/semantics/eval.h"
#include "sh/eval.h"
#include "sh/ir.h"
#include "sh/passes.h"

namespace ir_test {

using formats::Opcode;
using formats::Vec4;
using sh::ir::Block;
using sh::ir::Instr;
using sh::ir::Operand;
using sh::ir::Program;
using sh::ir::Stmt;
using sh::ir::StmtKind;
using sh::ir::ValueId;
using sh::ir::ValueKind;

// Operand from "value" and a swizzle string ("xyzw", "x" = "xxxx").
inline Operand op(ValueId v, const char* sw = "xyzw", bool neg = false, bool abs = false) {
  Operand o;
  o.value = v;
  std::string s = sw;
  while (s.size() < 4) s += s.back();
  for (size_t k = 0; k < 4; ++k) o.swizzle[k] = uint8_t(std::string("xyzw").find(s[k]));
  o.negate = neg;
  o.abs = abs;
  return o;
}
inline Operand neg(Operand o) {
  o.negate = !o.negate;
  return o;
}
inline uint8_t mask(const char* m) {
  uint8_t r = 0;
  for (const char* c = m; *c; ++c) r = uint8_t(r | (1u << std::string("xyzw").find(*c)));
  return r;
}

// Builds a program; statements go to the innermost open block.
class Builder {
 public:
  Program p;
  Builder() { stack_.push_back(&p.body); }

  ValueId input(uint8_t size = 4) {
    ValueId v = p.add_value(ValueKind::Input, size, uint32_t(p.inputs.size()));
    p.inputs.push_back(v);
    p.input_decls.push_back({});
    return v;
  }
  ValueId output(uint8_t size = 4) {
    ValueId v = p.add_value(ValueKind::Output, size, uint32_t(p.outputs.size()));
    p.outputs.push_back(v);
    p.output_decls.push_back({});
    return v;
  }
  ValueId temp(uint8_t size = 4) { return p.add_temp(size); }
  // Always a new literal, bit-exact (add_literal would merge -0 with +0).
  ValueId lit(Vec4 v) {
    p.literals.push_back(v);
    return p.add_value(ValueKind::Constant, 4, uint32_t(p.literals.size() - 1));
  }
  ValueId lit(float x) { return lit(Vec4{x, x, x, x}); }

  Instr& emit(Opcode o, ValueId dst, uint8_t m, std::initializer_list<Operand> srcs, uint8_t control = 0) {
    Stmt s;
    s.kind = StmtKind::Instr;
    s.instr.op = o;
    s.instr.dst = dst;
    s.instr.mask = m;
    s.instr.control = control;
    size_t n = 0;
    for (const Operand& x : srcs) s.instr.src[n++] = x;
    s.instr.src_count = uint8_t(n);
    stack_.back()->push_back(s);
    return stack_.back()->back().instr;
  }
  Instr& emit(Opcode o, ValueId dst, std::initializer_list<Operand> srcs) { return emit(o, dst, 0xF, srcs); }
  void kil(Operand a) { emit(Opcode::Kil, 0, 0, {a}); }
  void brk(Operand a) { emit(Opcode::Brk, 0, 0, {a}); }

  void if_(Operand cond, const std::function<void()>& then_, const std::function<void()>& else_ = {}) {
    Stmt s;
    s.kind = StmtKind::If;
    s.cond = cond;
    stack_.back()->push_back(std::move(s));
    Stmt& at = stack_.back()->back();
    stack_.push_back(&at.body);
    then_();
    stack_.pop_back();
    if (else_) {
      stack_.push_back(&at.else_body);
      else_();
      stack_.pop_back();
    }
  }
  void loop(const std::function<void()>& body) {
    Stmt s;
    s.kind = StmtKind::Loop;
    stack_.back()->push_back(std::move(s));
    Stmt& at = stack_.back()->back();
    stack_.push_back(&at.body);
    body();
    stack_.pop_back();
  }

 private:
  std::vector<Block*> stack_;
};

// ---- single-lane interpreter, in each precision mode -----------------------
// Registers of mode M's type: inputs and literals loaded as the machine
// loads them, every ALU result through formats/semantics (the machine's own
// definitions) and stored as M stores it, KIL and BRK as SPEC 7.5 says.
struct Result {
  bool killed = false;
  bool budget_exceeded = false;
  std::vector<Vec4> outputs;  // in Program::outputs order, as binary32
};

template <class M>
class Interp {
  using T = typename M::T;
  using R4 = formats::semantics::Lane4<M>;

 public:
  Interp(const Program& p, const std::vector<Vec4>& inputs) : p_(p), r_(p.values.size(), R4{}) {
    for (ValueId id = 0; id < p.values.size(); ++id) {
      const auto& v = p.values[id];
      if (v.kind == ValueKind::Constant) r_[id] = formats::semantics::load<M>(p.literals[v.index]);
      if (v.kind == ValueKind::Input && v.index < inputs.size()) r_[id] = formats::semantics::load<M>(inputs[v.index]);
    }
  }
  Result run() {
    Result res;
    Flow f = block(p_.body);
    res.killed = f == Flow::Killed;
    res.budget_exceeded = f == Flow::Budget;
    for (ValueId v : p_.outputs) {
      Vec4 o{};
      for (size_t k = 0; k < 4; ++k) o[k] = static_cast<float>(r_[v][k]);
      res.outputs.push_back(o);
    }
    return res;
  }

 private:
  enum class Flow { Normal, Break, Killed, Budget };
  const Program& p_;
  std::vector<R4> r_;
  uint64_t budget_ = 100000;

  R4 read(const Operand& o) const {
    R4 v{};
    const R4& x = r_[o.value];
    for (size_t k = 0; k < 4; ++k) v[k] = formats::ops::modified(x[o.swizzle[k] & 3], o.abs, o.negate);
    return v;
  }
  Flow block(const Block& b) {
    for (const Stmt& s : b) {
      if (budget_-- == 0) return Flow::Budget;
      if (s.kind == StmtKind::If) {
        Flow f = formats::ops::is_true(read(s.cond)[0]) ? block(s.body) : block(s.else_body);
        if (f != Flow::Normal) return f;
        continue;
      }
      if (s.kind == StmtKind::Loop) {
        for (;;) {
          Flow f = block(s.body);
          if (f == Flow::Break) break;
          if (f != Flow::Normal) return f;
        }
        continue;
      }
      const Instr& in = s.instr;
      if (in.op == Opcode::Kil) {
        const R4 a = read(in.src[0]);
        if (formats::ops::kills(a[0], a[1], a[2], a[3])) return Flow::Killed;
        continue;
      }
      if (in.op == Opcode::Brk) {
        if (formats::ops::is_true(read(in.src[0])[0])) return Flow::Break;
        continue;
      }
      std::array<R4, 3> src{};
      for (int i = 0; i < in.src_count; ++i) src[size_t(i)] = read(in.src[size_t(i)]);
      const R4 d = formats::semantics::evaluate<M>(in.op, in.control, src[0], src[1], src[2]);
      for (size_t k = 0; k < 4; ++k)
        if (in.mask & (1u << k)) r_[in.dst][k] = M::store(d[k]);
    }
    return Flow::Normal;
  }
};

inline Result interpret(const Program& p, const std::vector<Vec4>& inputs,
                        formats::modes::Mode mode = formats::modes::Mode::Accurate) {
  return formats::modes::with_mode(mode, [&](auto m) { return Interp<decltype(m)>(p, inputs).run(); });
}

inline bool same_bits(const Vec4& a, const Vec4& b) { return std::memcmp(a.data(), b.data(), sizeof a) == 0; }

inline const char* mode_name(formats::modes::Mode m) {
  return formats::modes::with_mode(m, [](auto x) { return decltype(x)::kName; });
}

// Random inputs: mixes of small integers, halves, and (rarely) specials, so
// that branches go both ways and equalities occur.
inline std::vector<Vec4> random_inputs(std::mt19937& rng, size_t count, bool specials = true) {
  std::uniform_int_distribution<int> pick(0, 19);
  std::uniform_real_distribution<float> real(-4, 4);
  std::vector<Vec4> in(count);
  for (Vec4& v : in)
    for (float& x : v) {
      int k = pick(rng);
      if (k < 8) x = float(int(real(rng)));
      else if (k < 16) x = real(rng);
      else if (k == 16) x = 0.5f;
      else if (!specials) x = -0.0f;
      else if (k == 17) x = -0.0f;
      else if (k == 18) x = std::numeric_limits<float>::infinity();
      else x = std::numeric_limits<float>::quiet_NaN();
    }
  return in;
}

// The modes whose images no pass changes: all but fast, whose MAD is fused
// (fuse_multiply_add changes its bits, SPEC 7.9).
inline constexpr formats::modes::Mode kModesFusingKeeps[] = {
    formats::modes::Mode::Reference, formats::modes::Mode::Accurate, formats::modes::Mode::Half};

// Runs `before` and `after` on `trials` random inputs in every precision
// mode (the mode is chosen when rendering, so a pass must preserve all
// four; `modes` narrows them for fuse_multiply_add and the pipeline, which
// runs it): the kill decision and (where not killed) every output must
// match bit for bit (NaN == NaN).
inline void expect_same_behaviour(const Program& before, const Program& after, int trials = 300,
                                  unsigned seed = 1,
                                  std::span<const formats::modes::Mode> modes = formats::modes::kAllModes) {
  std::mt19937 rng(seed);
  for (int t = 0; t < trials; ++t) {
    std::vector<Vec4> in = random_inputs(rng, before.inputs.size());
    for (formats::modes::Mode mode : modes) {
      Result a = interpret(before, in, mode), b = interpret(after, in, mode);
      ASSERT_EQ(a.budget_exceeded, b.budget_exceeded) << "trial " << t << " " << mode_name(mode);
      ASSERT_EQ(a.killed, b.killed) << "trial " << t << " " << mode_name(mode) << "\n"
                                    << sh::ir::print(before) << sh::ir::print(after);
      if (a.killed || a.budget_exceeded) continue;
      ASSERT_EQ(a.outputs.size(), b.outputs.size());
      for (size_t o = 0; o < a.outputs.size(); ++o) {
        bool ok = true;
        for (size_t k = 0; k < 4; ++k) {
          const float x = a.outputs[o][k], y = b.outputs[o][k];
          ok = ok && ((std::isnan(x) && std::isnan(y)) || std::memcmp(&x, &y, 4) == 0);
        }
        ASSERT_TRUE(ok) << "trial " << t << " mode " << mode_name(mode) << " output " << o << ": "
                        << a.outputs[o][0] << " " << a.outputs[o][1] << " " << a.outputs[o][2] << " "
                        << a.outputs[o][3] << " vs " << b.outputs[o][0] << " " << b.outputs[o][1] << " "
                        << b.outputs[o][2] << " " << b.outputs[o][3] << "\nbefore:\n"
                        << sh::ir::print(before) << "after:\n"
                        << sh::ir::print(after);
      }
    }
  }
}

// Counts instructions with opcode `o` (recursively).
inline size_t count_op(const Program& p, Opcode o) {
  size_t n = 0;
  sh::ir::for_each_instr(p.body, [&](const Instr& in) { n += in.op == o; });
  return n;
}
inline size_t count_instrs(const Program& p) {
  size_t n = 0;
  sh::ir::for_each_instr(p.body, [&](const Instr&) { ++n; });
  return n;
}

}  // namespace ir_test
