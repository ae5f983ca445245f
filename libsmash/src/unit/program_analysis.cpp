// The interpreter's analyses of a level program (program_analysis.h).
#include "unit/program_analysis.h"

#include <optional>

namespace smash::interpreter {

namespace {

using formats::Instruction;
using formats::RegFile;
using formats::SrcOperand;

bool opens_block(const Instruction& in) { return in.info().has(formats::kIfOpen | formats::kLoopOpen); }
bool closes_block(const Instruction& in) { return in.info().has(formats::kIfClose | formats::kLoopClose); }

// A set of temporary and output register components (inputs and constants
// are never written, so they never belong to one).
class ComponentSet {
 public:
  // Returns whether the component is new to the set.
  bool add(RegFile file, uint32_t index, int component) {
    const std::optional<size_t> k = key(file, index, component);
    if (!k || has(file, index, component)) return false;
    if (*k >= bits_.size()) bits_.resize(*k + 1, false);
    bits_[*k] = true;
    return true;
  }
  bool has(RegFile file, uint32_t index, int component) const {
    const std::optional<size_t> k = key(file, index, component);
    return k && *k < bits_.size() && bits_[*k];
  }
  // Every component, after swizzle, of every register source of `in`
  // (all four, whatever the instruction reads: an over-approximation is
  // always safe here).
  // Returns whether any is new to the set.
  bool add_sources(const Instruction& in, const ComponentSet* unless_in = nullptr) {
    bool grew = false;
    for (int i = 0; i < in.src_count(); ++i) {
      const SrcOperand& o = in.src[size_t(i)];
      for (int c = 0; c < 4; ++c) {
        const int comp = formats::swizzle_component(o.swizzle, c);
        if (!unless_in || !unless_in->has(o.file, o.index, comp)) grew = add(o.file, o.index, comp) || grew;
      }
    }
    return grew;
  }

 private:
  static std::optional<size_t> key(RegFile file, uint32_t index, int component) {
    if (file != RegFile::Temp && file != RegFile::Output) return std::nullopt;
    return (size_t(index) * 4 + size_t(component)) * 2 + (file == RegFile::Output ? 1 : 0);
  }
  std::vector<bool> bits_;
};

// The components a write in the direct body of `loop` must leave as they
// are in the lanes it does not run for, because some lane can still read
// them there:
//  - those read after the loop before an unconditional write (a lane that
//    left the loop reads its own value);
//  - at a fragment level, everything a quad-reading instruction (DDX, DDY,
//    a lookup with implicit derivatives) reads from the loop on, whatever
//    is written in between. Such an instruction reads the register of every
//    lane of its quad, active or not (SPEC 7.4): inside the loop that
//    includes neighbours that have left it, which must still hold what they
//    last wrote; after it, neighbours that did not run an overwriting write
//    hold what the loop left (padding lanes of a partial quad; and killed
//    lanes, were KIL to stop a lane as SPEC 7.5 reads rather than demote it
//    as this machine does).
ComponentSet components_masks_keep(std::span<const Instruction> code, const LoopSpan& loop, bool fragment) {
  ComponentSet keep, overwritten;
  int depth = 0;
  for (size_t q = loop.end + 1; q < code.size(); ++q) {
    const Instruction& in = code[q];
    keep.add_sources(in, &overwritten);
    if (opens_block(in)) ++depth;
    if (closes_block(in)) --depth;
    if (depth == 0 && in.info().has_dst())
      for (int c = 0; c < 4; ++c)
        if (in.dst.mask >> c & 1) overwritten.add(in.dst.file, in.dst.index, c);
  }
  for (size_t q = loop.begin; q < code.size(); ++q)
    if (reads_quad(code[q], fragment)) keep.add_sources(code[q]);
  return keep;
}

}  // namespace

std::vector<LoopSpan> outermost_loops(std::span<const Instruction> code) {
  std::vector<LoopSpan> loops;
  int depth = 0;
  size_t begin = 0;
  for (size_t pc = 0; pc < code.size(); ++pc) {
    const formats::OpInfo& info = code[pc].info();
    if (opens_block(code[pc])) {
      if (info.has(formats::kLoopOpen) && depth == 0) begin = pc;
      ++depth;
    }
    if (closes_block(code[pc])) {
      --depth;
      if (info.has(formats::kLoopClose) && depth == 0) loops.push_back({begin, pc});
    }
  }
  return loops;
}

uint8_t source_components_read(const Instruction& in, int src) {
  const formats::OpInfo& info = in.info();
  // A lookup hands its coordinate (and TXD's derivatives) to the texture
  // unit whole: LookupArgs has four rows of each, whatever the target uses.
  const formats::ReadKind kind = info.reads[size_t(src)].kind;
  if (kind == formats::ReadKind::TexCoord || kind == formats::ReadKind::ProjCoord) return 0xF;
  return info.source_reads(src, in.dst.mask, in.control);
}

bool reads_quad(const Instruction& in, bool fragment) { return fragment && in.info().has(formats::kQuadRead); }

// A write directly in the body of a loop that is not itself inside an IF
// or LOOP runs with the lanes still in the loop active; the others have
// left it for good (or are padding beyond the batch). When no lane that is
// masked off can ever read what the write leaves in the written components
// (components_masks_keep), the write may store every lane of its groups: a
// plain store instead of a blend. In libsh's loops this holds for the
// body's temporaries, all but the loop-carried values read after the loop.
// Outputs are reported at the end, so their writes always keep the mask.
std::vector<bool> unmasked_writes(std::span<const Instruction> code, bool fragment) {
  std::vector<bool> unmasked(code.size(), false);
  for (const LoopSpan& loop : outermost_loops(code)) {
    const ComponentSet keep = components_masks_keep(code, loop, fragment);
    int depth = 1;
    for (size_t q = loop.begin + 1; q < loop.end; ++q) {
      const Instruction& in = code[q];
      if (opens_block(in)) ++depth;
      if (closes_block(in)) --depth;
      if (depth != 1 || !in.info().has_dst() || in.dst.file != RegFile::Temp) continue;
      bool free = true;
      for (int c = 0; c < 4; ++c)
        if (in.dst.mask >> c & 1 && keep.has(in.dst.file, in.dst.index, c)) free = false;
      unmasked[q] = free;
    }
  }
  return unmasked;
}

// Lanes that stay long in a loop are spread over many groups, and a group
// costs the same whether one lane or all are active, so the interpreter
// may move the lanes still in an outermost loop into as few groups as they
// fill (restoring the order when the loop ends). Lanes are independent
// except in a quad: a loop whose body reads quads keeps its lanes in place.
std::vector<bool> compacting_loops(std::span<const Instruction> code, bool fragment) {
  std::vector<bool> compact(code.size(), false);
  for (const LoopSpan& loop : outermost_loops(code)) {
    bool quads = false;
    for (size_t pc = loop.begin + 1; pc < loop.end; ++pc) quads = quads || reads_quad(code[pc], fragment);
    if (quads) continue;
    compact[loop.begin] = compact[loop.end] = true;
  }
  return compact;
}

std::vector<bool> lookups_for_live_lanes(std::span<const Instruction> code, bool fragment) {
  std::vector<bool> marked(code.size(), false);
  if (!fragment) return marked;  // level 0 has no helper lanes
  // What some helper lane may need: every source of the instructions that
  // read quads, steer control flow or kill (whatever they write), then
  // the sources of every instruction writing a needed component, to a
  // fixed point. Flow-insensitive and over all four components of each
  // source: an over-approximation only marks fewer lookups.
  ComponentSet needed;
  for (const Instruction& in : code)
    if (reads_quad(in, fragment) || !in.info().has_dst()) needed.add_sources(in);  // no dst: control flow, KIL
  const auto writes_needed = [&](const Instruction& in) {
    for (int c = 0; c < 4; ++c)
      if (in.dst.mask >> c & 1 && needed.has(in.dst.file, in.dst.index, c)) return true;
    return false;
  };
  for (bool grew = true; grew;) {
    grew = false;
    for (const Instruction& in : code) {
      if (in.info().has_dst() && writes_needed(in)) grew = needed.add_sources(in) || grew;
    }
  }
  int loops = 0;
  for (size_t pc = 0; pc < code.size(); ++pc) {
    const Instruction& in = code[pc];
    if (in.info().has(formats::kLoopOpen)) ++loops;
    if (in.info().has(formats::kLoopClose)) --loops;
    marked[pc] = loops == 0 && in.info().has(formats::kTexture) && in.info().has_dst() && !writes_needed(in);
  }
  return marked;
}

std::vector<RegisterComponent> components_to_clear(std::span<const Instruction> code, uint32_t outputs,
                                                   uint32_t temps) {
  ComponentSet written, read_first;
  int depth = 0;
  for (const Instruction& in : code) {
    for (int i = 0; i < in.src_count(); ++i) {
      const SrcOperand& o = in.src[size_t(i)];
      if (o.file != RegFile::Temp && o.file != RegFile::Output) continue;
      const uint8_t reads = source_components_read(in, i);
      for (int c = 0; c < 4; ++c) {
        const int comp = formats::swizzle_component(o.swizzle, c);
        if (reads >> c & 1 && !written.has(o.file, o.index, comp)) read_first.add(o.file, o.index, comp);
      }
    }
    // Outside IF and LOOP a write reaches every active lane.
    if (depth == 0 && in.info().has_dst())
      for (int c = 0; c < 4; ++c)
        if (in.dst.mask >> c & 1) written.add(in.dst.file, in.dst.index, c);
    if (opens_block(in)) ++depth;
    if (closes_block(in)) --depth;
  }
  std::vector<RegisterComponent> clear;
  for (uint32_t r = 0; r < outputs; ++r)
    for (uint32_t c = 0; c < 4; ++c)
      if (read_first.has(RegFile::Output, r, int(c)) || !written.has(RegFile::Output, r, int(c)))
        clear.push_back({RegFile::Output, r, c});
  for (uint32_t r = 0; r < temps; ++r)
    for (uint32_t c = 0; c < 4; ++c)
      if (read_first.has(RegFile::Temp, r, int(c))) clear.push_back({RegFile::Temp, r, c});
  return clear;
}

}  // namespace smash::interpreter
