// Builds ModuleIR programs by hand for the backend tests, and runs compiled
// artifacts on libsmash (for tests linked with it).
#pragma once

#include <array>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "sh/ir.h"

namespace sh_test {

using namespace sh::ir;
using formats::Opcode;

inline constexpr const char* kFile = "backend_test_source.cpp";
inline SourceLoc at(uint32_t line) { return SourceLoc{kFile, line}; }

inline Operand o(ValueId v, const char* swz = "xyzw", bool neg = false) {
  Operand r;
  r.value = v;
  for (int i = 0; i < 4; ++i) {
    char c = swz[std::strlen(swz) > size_t(i) ? i : std::strlen(swz) - 1];
    r.swizzle[size_t(i)] = uint8_t(c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : 3);
  }
  r.negate = neg;
  return r;
}
inline Operand neg(Operand x) {
  x.negate = !x.negate;
  return x;
}

inline uint8_t mask_of(const char* m) {
  uint8_t r = 0;
  for (const char* c = m; *c; ++c) r |= uint8_t(1u << (*c == 'x' ? 0 : *c == 'y' ? 1 : *c == 'z' ? 2 : 3));
  return r;
}

struct ProgramBuilder {
  Program p;
  Block* cur;
  std::vector<Block*> stack;

  ProgramBuilder(int level, std::string name, uint32_t line = 1) {
    p.level = level;
    p.name = std::move(name);
    p.loc = at(line);
    cur = &p.body;
  }
  ValueId input(const char* name, uint8_t comps, formats::Semantic sem = formats::Semantic::Param,
                formats::Storage st = formats::Storage::F32, bool normalized = true) {
    ValueId v = p.add_value(ValueKind::Input, comps, uint32_t(p.inputs.size()), name);
    p.inputs.push_back(v);
    p.input_decls.push_back({name, sem, st, comps, normalized});
    return v;
  }
  ValueId output(const char* name, uint8_t comps, formats::Semantic sem = formats::Semantic::Param,
                 formats::Storage st = formats::Storage::F32, bool normalized = true) {
    ValueId v = p.add_value(ValueKind::Output, comps, uint32_t(p.outputs.size()), name);
    p.outputs.push_back(v);
    p.output_decls.push_back({name, sem, st, comps, normalized});
    return v;
  }
  ValueId lit(float x) { return p.add_literal({x, x, x, x}, 1); }
  ValueId lit(float x, float y, float z, float w) { return p.add_literal({x, y, z, w}, 4); }
  ValueId temp(uint8_t size, const char* name = "", uint32_t line = 0) {
    return p.add_temp(size, name, line ? at(line) : SourceLoc{});
  }
  ValueId uniform(uint32_t attr, uint8_t row = 0, uint8_t size = 4) { return p.add_uniform({attr, row}, size); }

  Instr& op(Opcode code, ValueId dst, const char* mask, std::initializer_list<Operand> srcs, uint32_t line = 0,
            uint8_t control = 0, uint32_t texture = 0) {
    Stmt s;
    s.instr.op = code;
    s.instr.dst = dst;
    s.instr.mask = mask_of(mask);
    s.instr.control = control;
    s.instr.texture = texture;
    for (const Operand& x : srcs) s.instr.src[s.instr.src_count++] = x;
    s.instr.loc = line ? at(line) : SourceLoc{};
    s.loc = s.instr.loc;
    cur->push_back(s);
    return cur->back().instr;
  }
  // op with dst = a new temp
  ValueId def(Opcode code, uint8_t size, std::initializer_list<Operand> srcs, uint32_t line = 0, const char* name = "") {
    ValueId t = temp(size, name, line);
    const char* masks[] = {"", "x", "xy", "xyz", "xyzw"};
    op(code, t, masks[size], srcs, line);
    return t;
  }
  uint32_t tex(uint32_t id) { return p.add_texture({id}); }

  void begin_if(Operand cond, uint32_t line = 0) {
    Stmt s;
    s.kind = StmtKind::If;
    s.cond = cond;
    s.loc = line ? at(line) : SourceLoc{};
    cur->push_back(s);
    stack.push_back(cur);
    cur = &cur->back().body;
  }
  void begin_else() { cur = &stack.back()->back().else_body; }
  void end_if() {
    cur = stack.back();
    stack.pop_back();
  }
  void begin_loop(uint32_t line = 0) {
    Stmt s;
    s.kind = StmtKind::Loop;
    s.loc = line ? at(line) : SourceLoc{};
    cur->push_back(s);
    stack.push_back(cur);
    cur = &cur->back().body;
  }
  void end_loop() { end_if(); }
  void brk(Operand cond, uint32_t line = 0) {
    Stmt s;
    s.instr.op = Opcode::Brk;
    s.instr.src[0] = cond;
    s.instr.src_count = 1;
    s.instr.loc = line ? at(line) : SourceLoc{};
    s.loc = s.instr.loc;
    cur->push_back(s);
  }
};

inline AttributeInfo tuple_attr(const char* name, uint8_t comps, std::array<float, 4> v,
                                formats::Semantic sem = formats::Semantic::Param) {
  AttributeInfo a;
  a.name = name;
  a.kind = formats::AttributeKind::Tuple;
  a.semantic = sem;
  a.components = comps;
  for (size_t i = 0; i < 4; ++i) a.value[i] = v[i];
  return a;
}

}  // namespace sh_test
