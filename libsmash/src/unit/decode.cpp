// From formats::Instruction to the interpreter's decoded form
// (decoded_program.h).
#include <algorithm>
#include <bit>
#include <span>
#include <utility>

#include "unit/decoded_program.h"
#include "unit/program_analysis.h"

namespace smash::interpreter {

namespace {

using formats::Instruction;
using formats::RegFile;

// The first row of each register in the layout.
struct RowMap {
  const RegisterLayout& layout;
  const std::vector<uint32_t>& slot_of;  // constant register -> broadcast slot

  uint32_t of(RegFile file, uint32_t index) const {
    switch (file) {
      case RegFile::Input: return layout.input_row() + 4 * index;
      case RegFile::Output: return layout.output_row() + 4 * index;
      case RegFile::Temp: return layout.temp_row() + 4 * index;
      case RegFile::Constant: return layout.constant_row() + 4 * slot_of[index];
      case RegFile::TexUnit: break;
    }
    return layout.scratch_row();  // unreachable for a validated program
  }
};

// Only the constants the program reads get broadcast rows; returns each
// constant register's slot (UINT32_MAX: none).
std::vector<uint32_t> assign_broadcast_slots(size_t constants, std::span<const Instruction> code,
                                             std::vector<uint32_t>& slot_constants) {
  std::vector<uint32_t> slot_of(constants, UINT32_MAX);
  for (const Instruction& in : code)
    for (int i = 0; i < in.src_count(); ++i) {
      const formats::SrcOperand& o = in.src[size_t(i)];
      if (o.file == RegFile::Constant && slot_of[o.index] == UINT32_MAX) {
        slot_of[o.index] = uint32_t(slot_constants.size());
        slot_constants.push_back(o.index);
      }
    }
  return slot_of;
}

DecodedInstruction decode_operands(const Instruction& in, const RowMap& rows, bool fragment) {
  const formats::OpInfo& info = in.info();
  DecodedInstruction d;
  d.op = in.op;
  d.control = in.control;
  d.mask = in.dst.mask;
  if (std::popcount(unsigned(in.dst.mask)) == 1) d.single = int8_t(std::countr_zero(unsigned(in.dst.mask)));
  if (info.has_dst()) d.dst_row = rows.of(in.dst.file, in.dst.index);
  d.reads_quad = reads_quad(in, fragment);
  for (int i = 0; i < in.src_count(); ++i) {
    const formats::SrcOperand& o = in.src[size_t(i)];
    if (o.file == RegFile::TexUnit) {
      d.tex_unit = o.index;
      continue;
    }
    DecodedSource& s = d.src[d.source_count++];
    const uint32_t first = rows.of(o.file, o.index);
    for (int c = 0; c < 4; ++c) s.row[size_t(c)] = first + uint32_t(formats::swizzle_component(o.swizzle, c));
    s.negate = o.negate;
    s.abs = o.abs;
    if (s.negate || s.abs) d.plain = false;
    s.reads = source_components_read(in, i);
  }
  return d;
}

// The static frames of IF and LOOP, their jump targets, and where a BRK or
// an ENDIF that leaves no lane active goes. Returns the frame depth.
uint32_t link_control_flow(std::span<const Instruction> code, std::vector<DecodedInstruction>& ins) {
  struct Open {
    size_t pc;  // the IF (then its ELSE) or the LOOP
    bool loop;
    int32_t frame;
    int32_t loop_frame;
    std::vector<size_t> pending;  // instructions whose if_exit / loop_end this block sets
  };
  std::vector<Open> open;
  std::vector<int32_t> loop_frames;
  int32_t depth = 0, max_depth = 0;
  // The innermost open IF inside the innermost loop gives if_exit; the
  // innermost loop gives loop_end.
  auto wait_for_exit = [&](size_t pc) {
    for (size_t k = open.size(); k-- > 0;) {
      open[k].pending.push_back(pc);
      if (open[k].loop) break;
    }
  };
  auto set_if_exits = [&](Open& o, size_t pc) {
    for (size_t k : o.pending) ins[k].if_exit = uint32_t(pc);
    o.pending.clear();
  };
  for (size_t pc = 0; pc < code.size(); ++pc) {
    const formats::OpInfo& info = code[pc].info();
    DecodedInstruction& I = ins[pc];
    if (info.has(formats::kIfOpen | formats::kLoopOpen)) {
      const bool loop = info.has(formats::kLoopOpen);
      I.frame = depth;
      open.push_back({pc, loop, depth, loop_frames.empty() ? -1 : loop_frames.back(), {}});
      if (loop) loop_frames.push_back(depth);
      max_depth = std::max(max_depth, ++depth);
    } else if (info.has(formats::kIfElse | formats::kIfClose)) {
      Open& o = open.back();
      I.frame = o.frame;
      I.loop_frame = o.loop_frame;
      ins[o.pc].jump = uint32_t(pc);
      o.pc = pc;
      set_if_exits(o, pc);
      if (info.has(formats::kIfClose)) {
        open.pop_back();
        --depth;
        if (I.loop_frame >= 0) wait_for_exit(pc);
      }
    } else if (info.has(formats::kLoopBreak)) {
      I.frame = loop_frames.back();
      I.loop_frame = I.frame;
      wait_for_exit(pc);
    } else if (info.has(formats::kLoopClose)) {
      I.frame = open.back().frame;
      I.jump = uint32_t(open.back().pc + 1);
      for (size_t k : open.back().pending) ins[k].loop_end = uint32_t(pc);
      open.pop_back();
      loop_frames.pop_back();
      --depth;
    }
  }
  return uint32_t(max_depth);
}

}  // namespace

DecodedProgram decode(const formats::Module& m, const formats::Level& level, std::string name) {
  DecodedProgram p;
  p.name = std::move(name);
  p.level = level.level;
  p.fragment = level.level >= 1;
  p.source = level.program.code;
  const std::span<const Instruction> code = p.source;
  p.layout.inputs = uint32_t(level.inputs.params.size());
  p.layout.outputs = uint32_t(level.outputs.params.size());
  p.layout.temps = level.program.temp_count;
  const std::vector<uint32_t> slot_of = assign_broadcast_slots(m.constants.size(), code, p.broadcast_constants);
  p.layout.constants = uint32_t(p.broadcast_constants.size());
  const RowMap rows{p.layout, slot_of};

  const std::vector<bool> unmasked = unmasked_writes(code, p.fragment);
  const std::vector<bool> compact = compacting_loops(code, p.fragment);
  const std::vector<bool> live_only = lookups_for_live_lanes(code, p.fragment);
  p.code.reserve(code.size());
  for (size_t pc = 0; pc < code.size(); ++pc) {
    DecodedInstruction& d = p.code.emplace_back(decode_operands(code[pc], rows, p.fragment));
    d.unmasked = unmasked[pc];
    d.compact = compact[pc];
    d.live_lanes_only = live_only[pc];
    p.uses_textures = p.uses_textures || code[pc].info().has(formats::kTexture);
    p.compacts = p.compacts || d.compact;
  }
  p.frame_depth = link_control_flow(code, p.code);
  for (const RegisterComponent& rc : components_to_clear(code, p.layout.outputs, p.layout.temps))
    p.rows_to_clear.push_back(rows.of(rc.file, rc.index) + rc.component);
  return p;
}

}  // namespace smash::interpreter
