// Which handler runs an instruction: a table with one entry per opcode,
// expanded from isa.def's rows, so every opcode of the ISA has one and the
// choice follows the row (its class, flags, operands and reads columns)
// rather than lists of opcodes. An entry picks among the variants of its
// handler once, when a worker binds the program, by the instruction's
// write mask, modifiers and mask analysis.
#pragma once

#include <array>
#include <string_view>

#include "formats/isa.h"
#include "unit/arithmetic_handlers.h"
#include "unit/chunk_state.h"
#include "unit/control_handlers.h"
#include "unit/texture_handler.h"

namespace smash::interpreter {

// isa.def's columns as compile-time numbers (formats::op_info is a table
// built at run time).
constexpr int count_letter(std::string_view operands, char letter) {
  int n = 0;
  for (char c : operands) n += c == letter ? 1 : 0;
  return n;
}
// The length of word `k` of the reads column: for Dot rows, the components
// each source reads.
constexpr int read_word_length(std::string_view reads, int k) {
  for (; k > 0; --k) {
    const size_t space = reads.find(' ');
    if (space == std::string_view::npos) return 0;
    reads.remove_prefix(space + 1);
  }
  return int(reads.substr(0, reads.find(' ')).size());
}

// The ops.h function object of a PerComponent opcode: ops.h names each
// after its opcode.
template <formats::Opcode> struct PerComponentFunction;
#define SMASH_PER_COMPONENT_PerComponent(name) \
  template <> struct PerComponentFunction<formats::Opcode::name> { using type = formats::ops::name; };
#define SMASH_PER_COMPONENT_Scalar(name)
#define SMASH_PER_COMPONENT_Dot(name)
#define SMASH_PER_COMPONENT_Vec3(name)
#define SMASH_PER_COMPONENT_Quad(name)
#define SMASH_PER_COMPONENT_Texture(name)
#define SMASH_PER_COMPONENT_Noise(name)
#define SMASH_PER_COMPONENT_Effect(name)
#define SMASH_PER_COMPONENT_Control(name)
#define SMASH_PER_COMPONENT_Matrix(name)
#define SMASH_OPCODE(name, code, mnemonic, operands, flags, feature, cls, reads, fold) SMASH_PER_COMPONENT_##cls(name)
#include "formats/isa.def"
#undef SMASH_OPCODE
#undef SMASH_PER_COMPONENT_PerComponent
#undef SMASH_PER_COMPONENT_Scalar
#undef SMASH_PER_COMPONENT_Dot
#undef SMASH_PER_COMPONENT_Vec3
#undef SMASH_PER_COMPONENT_Quad
#undef SMASH_PER_COMPONENT_Texture
#undef SMASH_PER_COMPONENT_Noise
#undef SMASH_PER_COMPONENT_Effect
#undef SMASH_PER_COMPONENT_Control
#undef SMASH_PER_COMPONENT_Matrix

template <class P> using HandlerChoice = Handler<P> (*)(const BoundInstruction<P>&);

// The handler of one isa.def row: kSources register sources (S operands),
// kReads0/kReads1 the lengths of the first two words of the reads column.
template <class P, formats::Opcode op, formats::OpClass cls, uint32_t flags, int kSources, int kReads0, int kReads1>
Handler<P> choose_handler(const BoundInstruction<P>& I) {
  using formats::OpClass;
  if constexpr (cls == OpClass::PerComponent) {
    if constexpr (op == formats::Opcode::Mad)
      return per_component_handler<P, kSources, formats::ops::MadOf<P>>(I);  // fused in some modes
    else
      return per_component_handler<P, kSources, typename PerComponentFunction<op>::type>(I);
  } else if constexpr (cls == OpClass::Scalar) {
    return &scalar<P, kSources, op>;
  } else if constexpr (cls == OpClass::Dot) {
    // DPH's second source reads one component more: its w is added.
    return &dot<P, kReads0, (kReads1 > kReads0)>;
  } else if constexpr (cls == OpClass::Vec3) {
    return op == formats::Opcode::Xpd ? &cross<P> : &normalize<P>;
  } else if constexpr (cls == OpClass::Quad) {
    return &derivative<P, op == formats::Opcode::Ddx>;
  } else if constexpr (cls == OpClass::Texture) {
    return &lookup<P, (flags & formats::kProjective) != 0, kSources>;
  } else if constexpr (cls == OpClass::Noise) {
    return &noise<P>;
  } else if constexpr (cls == OpClass::Effect) {
    return &kill_lanes<P>;
  } else if constexpr (cls == OpClass::Control) {
    if constexpr ((flags & formats::kIfOpen) != 0) {
      return &take_if<P>;
    } else if constexpr ((flags & formats::kIfElse) != 0) {
      return &take_else<P>;
    } else if constexpr ((flags & formats::kIfClose) != 0) {
      return &close_if<P>;
    } else if constexpr ((flags & formats::kLoopOpen) != 0) {
      return &enter_loop<P>;
    } else if constexpr ((flags & formats::kLoopBreak) != 0) {
      return &break_loop<P>;
    } else {
      static_assert((flags & formats::kLoopClose) != 0, "a Control row opens, continues or closes an IF or LOOP");
      return &repeat_loop<P>;
    }
  } else {
    static_assert(cls == OpClass::Matrix);
    return &host_only<P>;
  }
}

// By opcode code; null for a code isa.def does not define.
template <class P> inline constexpr std::array<HandlerChoice<P>, 256> kHandlerChoices = [] {
  std::array<HandlerChoice<P>, 256> table{};
  using namespace formats;  // the flag names in isa.def's rows
#define SMASH_OPCODE(name, code, mnemonic, operands, flags, feature, cls, reads, fold)                       \
  table[code] = &choose_handler<P, Opcode::name, OpClass::cls, uint32_t(flags), count_letter(operands, 'S'), \
                                read_word_length(reads, 0), read_word_length(reads, 1)>;
#include "formats/isa.def"
#undef SMASH_OPCODE
  return table;
}();

}  // namespace smash::interpreter
