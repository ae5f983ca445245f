// The native engine's code generator (emit.h). Each instruction becomes a
// block of loops over the gang's N lanes that computes through
// formats/semantics and writes under the execution mask; a run of
// instructions that each touch only their own lane (fusable below) becomes
// one loop over the lanes, so the compiler keeps the run's values in
// vector registers instead of storing and reloading every row between
// instructions (per lane the same operations in the same order, so the
// same bits); IF, LOOP and BRK
// become the interpreter's handlers (unit/control_handlers.h) for one gang,
// with gotos to the same targets the interpreter's decoder links
// (unit/decode.cpp), so both engines take the same path lane for lane.
#include "native/emit.h"

#include <algorithm>
#include <bit>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/isa.h"
#include "formats/native/abi.h"
#include "formats/text.h"
#include "unit/decoded_program.h"

namespace smash::native {

namespace {

using formats::Instruction;
using formats::Opcode;
using formats::OpClass;
using formats::RegFile;

// isa.def's enum names: ops.h names each function object after its opcode.
std::string_view opcode_name(Opcode op) {
  switch (op) {
#define SMASH_OPCODE(name, code, mnemonic, operands, flags, feature, cls, reads, fold) \
  case Opcode::name: return #name;
#include "formats/isa.def"
#undef SMASH_OPCODE
  }
  return "?";
}

// The ops.h function object of a PerComponent opcode in the generated
// code's mode M (MAD's depends on the mode).
std::string per_component_function(Opcode op) {
  if (op == Opcode::Mad) return "formats::ops::MadOf<M>";
  return "formats::ops::" + std::string(opcode_name(op));
}

// A comment may hold anything the disassembler prints, but never the end
// of a comment or a line break.
std::string comment_text(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  for (size_t at; (at = s.find("*/")) != std::string::npos;) s.replace(at, 2, "* /");
  return s;
}

class LevelEmitter {
 public:
  LevelEmitter(const formats::Module& m, const formats::Level& level, std::string name)
      : level_(level), decoded_(interpreter::decode(m, level, std::move(name))) {
    inputs_ = uint32_t(level.inputs.params.size());
    outputs_ = uint32_t(level.outputs.params.size());
    temps_ = level.program.temp_count;
    for (const Instruction& in : level.program.code)
      for (int k = 0; k < in.src_count(); ++k) {
        const formats::SrcOperand& o = in.src[size_t(k)];
        if (o.file == RegFile::Constant && !slot_.count(o.index)) {
          const uint32_t s = uint32_t(slot_.size());
          slot_[o.index] = s;
        }
      }
  }

  std::string function_name() const { return "run_level_" + std::to_string(level_.level); }

  void emit(std::ostream& out) {
    const auto& code = level_.program.code;
    const uint32_t rows = 4 * (inputs_ + outputs_ + temps_);
    const uint32_t frames = std::max<uint32_t>(decoded_.frame_depth, 1);
    collect_targets();
    out << "template <class M> int " << function_name()
        << "(const smash_native_runtime* runtime, smash_native_run* run) {\n"
           "  using T = typename M::T;\n"
           "  constexpr uint32_t N = "
        << kGang
        << ";\n"
           "  (void)runtime;\n"
           "  formats::native::Gang<M, N> g;\n"
           "  alignas(64) T R["
        << std::max<uint32_t>(rows, 1) << "][N];\n  T K[" << std::max<size_t>(4 * slot_.size(), 1)
        << "];\n  uint32_t fs[" << frames << "][N], fc[" << frames << "][N];\n  (void)fs;\n  (void)fc;\n  (void)K;\n";
    for (const auto& [index, s] : slot_)
      for (int c = 0; c < 4; ++c)
        out << "  K[" << 4 * s + uint32_t(c) << "] = M::load(static_cast<T>(run->constants[" << 4 * index + uint32_t(c)
            << "]));\n";
    out << "  const uint32_t count = run->count;\n"
           "  uint64_t instructions = 0, lane_instructions = 0, lookups = 0, kills = 0, gangs = 0;\n"
           "  for (uint32_t base = 0; base < count; base += N) {\n"
           "    const uint32_t n = count - base < N ? count - base : N;\n"
           "    uint64_t executed = 0;\n"
           "    formats::native::begin_gang<M, N, "
        << 4 * inputs_
        << ">(R, g, run, base, n);\n"
           // Inline, with constant bounds: out of line, the compiler made
           // it a call of memset per row, 2.5% more instructions on Julia.
           "    for (uint32_t r = "
        << 4 * inputs_ << "; r < " << rows
        << "; ++r)\n"
           "      for (uint32_t i = 0; i < N; ++i) R[r][i] = T(0);\n";
    for (size_t pc = 0; pc < code.size();) {
      if (const size_t close = lane_loop_end(pc); close != 0) {
        emit_lane_loop(out, pc, close);
        pc = close + 1;
        continue;
      }
      size_t end = pc;
      while (end < code.size() && fusable(end) && (end == pc || !targets_.count(end))) ++end;
      // A BRK after the run ends it, in its loop: the lanes leave in the
      // same pass over the lanes (it changes the mask, so nothing after it
      // can join).
      if (end > pc && end < code.size() && is_break(end) && !targets_.count(end)) ++end;
      if (end - pc >= 2) {
        emit_fused(out, pc, end);
        pc = end;
      } else {
        emit_instruction(out, pc++);
      }
    }
    if (targets_.count(code.size())) out << "  I" << code.size() << ":\n";
    out << "    if (executed > run->budget) {\n      run->fault_pc = " << (code.empty() ? 0 : code.size() - 1)
        << ";\n      return SMASH_NATIVE_BUDGET_EXCEEDED;\n    }\n"
           "    kills += formats::native::end_gang<M, N, "
        << 4 * outputs_ << ">(R + " << 4 * inputs_
        << ", g, run, base, n);\n"
           "    instructions += executed;\n"
           "    ++gangs;\n"
           "  }\n"
           "  run->gangs += gangs;\n"
           "  run->instructions += instructions;\n"
           "  run->lane_instructions += lane_instructions;\n"
           "  run->lanes_killed += kills;\n"
           "  run->texture_lookups += lookups;\n"
           "  return SMASH_NATIVE_OK;\n"
           "}\n\n";
  }

 private:
  uint32_t row_of(RegFile file, uint32_t index) const {
    switch (file) {
      case RegFile::Input: return 4 * index;
      case RegFile::Output: return 4 * (inputs_ + index);
      case RegFile::Temp: return 4 * (inputs_ + outputs_ + index);
      default: break;
    }
    throw std::logic_error("native emitter: no register row for this operand");
  }

  // Source k's component c (after swizzle and modifiers) at lane i.
  std::string src(const Instruction& in, int k, int c) const {
    const formats::SrcOperand& o = in.src[size_t(k)];
    const uint32_t sc = uint32_t(formats::swizzle_component(o.swizzle, c));
    std::string v;
    if (o.file == RegFile::Constant) {
      v = "K[" + std::to_string(4 * slot_.at(o.index) + sc) + "]";
    } else {
      const uint32_t row = row_of(o.file, o.index) + sc;
      v = "R[" + std::to_string(row) + "][i]";
      if (const auto w = raw_.find(row); w != raw_.end()) v = "formats::native::reread<M>(" + w->second + ", " + v + ")";
    }
    if (o.abs || o.negate)
      v = std::string("formats::ops::modified(") + v + ", " + (o.abs ? "true" : "false") + ", " +
          (o.negate ? "true" : "false") + ")";
    return v;
  }
  // The register sources' indices (a texture-unit operand is not one).
  std::vector<int> register_sources(const Instruction& in) const {
    std::vector<int> ks;
    for (int k = 0; k < in.src_count(); ++k)
      if (in.src[size_t(k)].file != RegFile::TexUnit) ks.push_back(k);
    return ks;
  }
  static std::string label(size_t pc) { return "I" + std::to_string(pc); }

  void collect_targets() {
    const auto& d = decoded_.code;
    for (size_t pc = 0; pc < d.size(); ++pc) {
      const formats::OpInfo& info = level_.program.code[pc].info();
      if (info.has(formats::kIfOpen | formats::kIfElse | formats::kLoopClose)) targets_.insert(d[pc].jump);
      if (d[pc].if_exit != interpreter::kNoInstruction) targets_.insert(d[pc].if_exit);
      if (d[pc].loop_end != interpreter::kNoInstruction) targets_.insert(d[pc].loop_end);
    }
  }

  // Writes res[c] (c in the write mask) under the mask, or, where the
  // interpreter's analysis finds that no lane the mask excludes reads the
  // destination again (DecodedInstruction::unmasked), to every lane.
  void write_all(std::ostream& out, uint32_t dst, uint8_t mask) const {
    for (int c = 0; c < 4; ++c)
      if (mask >> c & 1) out << "      g." << writer() << "(R[" << dst + uint32_t(c) << "], res[" << c << "]);\n";
  }
  void write_replicated(std::ostream& out, uint32_t dst, uint8_t mask) const {
    for (int c = 0; c < 4; ++c)
      if (mask >> c & 1) out << "      g." << writer() << "(R[" << dst + uint32_t(c) << "], r);\n";
  }
  const char* writer() const { return decoded_.code[pc_].unmasked ? "write_all_lanes" : "write"; }
  // The four components of source k at lane i, as an array named `name`.
  std::string vec(const Instruction& in, int k, const std::string& name) const {
    return "const T " + name + "[4] = {" + src(in, k, 0) + ", " + src(in, k, 1) + ", " + src(in, k, 2) + ", " +
           src(in, k, 3) + "};";
  }

  void emit_skip_empty(std::ostream& out, const interpreter::DecodedInstruction& d) const {
    const std::string lf = std::to_string(d.loop_frame);
    if (d.if_exit != interpreter::kNoInstruction)
      out << "      if (formats::native::lanes_remain<N>(fs[" << lf << "], fc[" << lf << "])) goto "
          << label(d.if_exit) << ";\n";
    out << "      goto " << label(d.loop_end) << ";\n";
  }

  // Whether instruction pc computes each lane from that lane's registers
  // alone, inline: no control flow, no quad neighbours, no batch call (the
  // transcendentals' and noise's batch forms are vector code of their own).
  bool fusable(size_t pc) const {
    switch (level_.program.code[pc].info().cls) {
      case OpClass::PerComponent:
      case OpClass::Dot:
      case OpClass::Vec3:
      case OpClass::Effect: return true;
      default: return false;
    }
  }

  bool is_break(size_t pc) const { return level_.program.code[pc].info().has(formats::kLoopBreak); }

  // Instructions [first, end), all fusable but for a BRK that may end the
  // run, as one loop over the lanes (emit_lane_statements); after the
  // loop the gang's mask state is updated (lane by lane in the same loop:
  // the lanes still active counted as the loop goes) and an empty gang
  // leaves, as emit_instruction's BRK does.
  // The counters advance once for the run: no instruction before the BRK
  // changes the mask, and each instruction counts the lanes active when it
  // starts.
  void emit_fused(std::ostream& out, size_t first, size_t end) {
    if (targets_.count(first)) out << "  " << label(first) << ":\n";
    out << "    // #" << first << "-#" << end - 1 << ", one loop over the lanes\n"
        << "    executed += " << end - first << ";\n    lane_instructions += uint64_t(" << end - first
        << ") * g.active;\n"
        << (is_break(end - 1) ? "    {\n    uint32_t still0 = 0;  // lanes in the mask after the BRK\n" : "")
        << "    for (uint32_t i = 0; i < N; ++i) {\n";
    emit_lane_statements(out, first, end, true);
    out << "    }\n";
    if (is_break(end - 1)) {
      out << "    g.active = still0;\n    if (!g.active) {\n";
      emit_skip_empty(out, decoded_.code[end - 1]);
      out << "    }\n    }\n";
    }
  }

  // A loop whose lanes are independent and whose body only computes and
  // leaves: LOOP at `open`, a body of fusable instructions and BRKs (no
  // IF, no inner loop, no lookup, derivative or batch call), and no jump
  // from outside into it. Returns its ENDLOOP, or 0 where `open` does not
  // start such a loop.
  size_t lane_loop_end(size_t open) const {
    const auto& code = level_.program.code;
    if (!code[open].info().has(formats::kLoopOpen)) return 0;
    size_t close = open + 1;
    for (; close < code.size() && !code[close].info().has(formats::kLoopClose); ++close)
      if (!fusable(close) && !is_break(close)) return 0;
    if (close == code.size()) return 0;
    const auto& d = decoded_.code;
    auto inside = [&](uint32_t target) {
      return target != interpreter::kNoInstruction && target > open && target <= close;
    };
    for (size_t pc = 0; pc < d.size(); ++pc) {
      if (pc >= open && pc <= close) continue;
      const formats::OpInfo& info = code[pc].info();
      if ((info.has(formats::kIfOpen | formats::kIfElse | formats::kLoopClose) && inside(d[pc].jump)) ||
          inside(d[pc].if_exit) || inside(d[pc].loop_end))
        return 0;
    }
    return close;
  }

  // Such a loop (LOOP at `open`, ENDLOOP at `close`) run by sub-gangs of
  // kLoopLanes lanes, one after the other, each to its own end. Each
  // iteration is one pass over the sub-gang's groups of kLoopGroup lanes
  // that still have a lane in the loop, so a group's lanes no longer go
  // round for a far lane of another group (Julia at 512x512: gangs of 64
  // lanes ran 2.70 times the lane-iterations their lanes need, groups of 8
  // lanes 1.68 times), and the passes of different groups are independent
  // work for the processor to overlap. The pass goes through the BRKs:
  // the instructions after a BRK run on every lane of the group, the lanes it
  // took out of the mask too, which changes nothing they keep (a masked
  // write leaves them, KIL needs the mask) but what an unmasked write
  // leaves, which no lane outside the mask reads again (the interpreter's
  // unmasked_writes). So per lane the same instructions under the same
  // mask in the same order, and the same bits.
  // The counters are the gang's: a lane counts each instruction it is
  // active for, as there, and the gang dispatches each instruction that
  // some sub-gang dispatches (after a BRK, those a sub-gang with lanes
  // left would dispatch); lanes only leave, so each sub-gang dispatches a
  // prefix of the gang's sequence, and the gang's count is the longest.
  // The budget is checked at each sub-gang's back edge against the count
  // the gang would have there, so the loop fails where the gang would.
  void emit_lane_loop(std::ostream& out, size_t open, size_t close) {
    const interpreter::DecodedInstruction& d = decoded_.code[open];
    const std::string f = std::to_string(d.frame);
    const uint32_t groups = kLoopLanes / kLoopGroup;
    if (targets_.count(open)) out << "  " << label(open) << ":\n";
    // The body's runs, each ended by a BRK but the last.
    std::vector<std::pair<size_t, size_t>> runs;
    for (size_t first = open + 1; first < close;) {
      size_t end = first;
      while (end < close && !is_break(end)) ++end;
      if (end < close) ++end;
      runs.push_back({first, end});
      first = end;
    }
    out << "    // #" << open << " LOOP ... #" << close << " ENDLOOP, by sub-gangs of " << kLoopLanes
        << " lanes\n    ++executed;\n    lane_instructions += g.active;\n"
        << "    for (uint32_t i = 0; i < N; ++i) fs[" << f << "][i] = g.mask[i];\n"
        << "    {\n    uint64_t longest = 0;  // instructions the gang dispatches in the loop\n"
        << "    for (uint32_t s = 0; s < N; s += " << kLoopLanes << ") {\n"
        << "      uint32_t lanes[" << groups << "];  // of each group, in the mask\n      uint32_t active = 0;\n"
        << "      for (uint32_t v = 0; v < " << groups << "; ++v) {\n        lanes[v] = 0;\n"
        << "        for (uint32_t j = 0; j < " << kLoopGroup << "; ++j) lanes[v] += g.mask[s + " << kLoopGroup
        << " * v + j];\n        active += lanes[v];\n      }\n      if (!active) continue;\n"
        << "      uint64_t ran = 0;\n      for (;;) {\n";
    size_t breaks = 0;
    for (const auto& r : runs) breaks += is_break(r.second - 1);
    for (size_t b = 0; b < breaks; ++b)
      out << "        uint32_t total" << b << " = 0;  // lanes in the mask after the body's BRK " << b << "\n";
    out << "        for (uint32_t v = 0; v < " << groups << "; ++v) {\n          if (!lanes[v]) continue;\n";
    for (size_t b = 0; b < breaks; ++b) out << "          uint32_t still" << b << " = 0;\n";
    out << "          for (uint32_t j = 0; j < " << kLoopGroup << "; ++j) {\n          const uint32_t i = s + "
        << kLoopGroup << " * v + j;\n";
    emit_lane_statements(out, open + 1, close, false);
    out << "          }\n";
    for (size_t b = 0; b < breaks; ++b) out << "          total" << b << " += still" << b << ";\n";
    if (breaks) out << "          lanes[v] = still" << breaks - 1 << ";\n";
    out << "        }\n";
    std::string lanes = "active";
    for (size_t k = 0, b = 0; k < runs.size(); ++k) {
      const auto [first, end] = runs[k];
      out << "        ran += " << end - first << ";  // #" << first << "-#" << end - 1
          << "\n        lane_instructions += uint64_t(" << end - first << ") * " << lanes << ";\n";
      if (is_break(end - 1)) {
        lanes = "total" + std::to_string(b++);
        out << "        if (!" << lanes << ") {\n          ++ran;  // the ENDLOOP\n          break;\n        }\n";
      }
    }
    out << "        active = " << lanes << ";\n        ++ran;  // #" << close
        << " ENDLOOP, going round\n        lane_instructions += active;\n"
        << "        if (executed + ran > run->budget) {\n          run->fault_pc = " << close
        << ";\n          return SMASH_NATIVE_BUDGET_EXCEEDED;\n        }\n      }\n"
        << "      longest = ran > longest ? ran : longest;\n    }\n    executed += longest;\n    }\n"
        << "    g.assign(fs[" << f << "]);\n";
  }

  // The body of a loop over lanes i for instructions [first, end), all
  // fusable or BRK: each instruction computes its result from its sources,
  // then writes it, as in emit_instruction; BRK number b of the body takes
  // its lanes out of the mask and adds the lanes that stay to `still<b>`
  // (declared by the caller). keep_frame: a BRK also records the lanes
  // that left in its frame (fc), which only the IF and ENDIF of its loop
  // read.
  // A later instruction that reads a register an earlier one wrote without
  // the mask reads that value before its store (formats::native::reread):
  // in a mode whose store only makes a NaN canonical, the canonical NaN
  // select is then left out of the chain of dependent operations, and
  // where nothing reads the stored value before the next write, out of
  // the code (Julia's loop: 5 of 9 selects per 8 lanes remain). No fusable
  // instruction's result depends on a NaN's sign or payload, only on
  // whether it is one (modes.h, Fast), and its own store makes its result
  // canonical, so the bits are the same.
  void emit_lane_statements(std::ostream& out, size_t first, size_t end, bool keep_frame) {
    raw_.clear();
    size_t breaks = 0;
    for (size_t pc = first; pc < end; ++pc) {
      pc_ = pc;
      const Instruction& in = level_.program.code[pc];
      const formats::OpInfo& info = in.info();
      const uint8_t mask = in.dst.mask;
      const uint32_t dst = info.has_dst() ? row_of(in.dst.file, in.dst.index) : 0;
      const std::vector<int> ks = register_sources(in);
      const std::string p = std::to_string(pc);
      out << "          // #" << pc << " " << comment_text(formats::format_instruction(in)) << "\n";
      // Component c of the result, before the write.
      std::vector<std::string> value(4);
      switch (info.cls) {
        case OpClass::PerComponent:
          for (int c = 0; c < 4; ++c) {
            if (!(mask >> c & 1)) continue;
            value[size_t(c)] = "v" + p + "_" + std::to_string(c);
            out << "          const T " << value[size_t(c)] << " = " << per_component_function(in.op) << "{}(";
            for (size_t j = 0; j < ks.size(); ++j) out << (j ? ", " : "") << src(in, ks[j], c);
            out << ");\n";
          }
          break;
        case OpClass::Dot: {
          const int n0 = std::popcount(unsigned(info.source_reads(0, formats::kFullMask, in.control)));
          const int n1 = std::popcount(unsigned(info.source_reads(1, formats::kFullMask, in.control)));
          out << "          " << vec(in, ks[0], "a" + p) << "\n          " << vec(in, ks[1], "b" + p)
              << "\n          const T v" << p << " = formats::ops::dot<" << info.dot_length() << ", "
              << (n1 > n0 ? "true" : "false") << ">([&](int c) { return a" << p << "[c]; }, [&](int c) { return b" << p
              << "[c]; });\n";
          for (int c = 0; c < 4; ++c) value[size_t(c)] = "v" + p;
          break;
        }
        case OpClass::Vec3: {
          const bool cross = in.op == Opcode::Xpd;
          out << "          " << vec(in, ks[0], "a" + p) << "\n";
          if (cross) out << "          " << vec(in, ks[1], "b" + p) << "\n";
          out << "          auto A" << p << " = [&](int c) { return a" << p << "[c]; };\n";
          if (cross) out << "          auto B" << p << " = [&](int c) { return b" << p << "[c]; };\n";
          for (int c = 0; c < 4; ++c) {
            if (!(mask >> c & 1)) continue;
            value[size_t(c)] = "v" + p + "_" + std::to_string(c);
            out << "          const T " << value[size_t(c)] << " = "
                << (cross ? "formats::ops::cross(A" + p + ", B" + p + ", "
                          : "formats::ops::normalize3<M>(A" + p + ", ")
                << c << ");\n";
          }
          break;
        }
        case OpClass::Effect:
          out << "          g.killed[i] |= g.mask[i] & g.live[i] & (formats::ops::kills(" << src(in, ks[0], 0)
              << ", " << src(in, ks[0], 1) << ", " << src(in, ks[0], 2) << ", " << src(in, ks[0], 3)
              << ") ? 1u : 0u);\n";
          break;
        case OpClass::Control:
          if (is_break(pc)) {
            const std::string f = std::to_string(decoded_.code[pc].frame);
            out << "          {\n            const uint32_t leave = g.mask[i] & (formats::ops::is_true("
                << src(in, ks[0], 0) << ") ? 1u : 0u);\n"
                << (keep_frame ? "            fc[" + f + "][i] |= leave;\n" : std::string())
                << "            g.mask[i] &= ~leave;\n            still" << breaks++
                << " += g.lane_update(i);\n          }\n";
            break;
          }
          [[fallthrough]];
        default: throw std::logic_error("native emitter: fused an instruction that is not fusable");
      }
      if (info.has_dst())
        for (int c = 0; c < 4; ++c) {
          if (!(mask >> c & 1)) continue;
          const uint32_t row = dst + uint32_t(c);
          const std::string d = "R[" + std::to_string(row) + "][i]";
          const bool unmasked = decoded_.code[pc].unmasked;
          out << "          " << d << " = "
              << (unmasked ? "M::store(" + value[size_t(c)] + ")" : "g.put(i, " + value[size_t(c)] + ", " + d + ")")
              << ";\n";
          if (unmasked)
            raw_[row] = value[size_t(c)];
          else
            raw_.erase(row);
        }
    }
    raw_.clear();
  }

  void emit_instruction(std::ostream& out, size_t pc) {
    pc_ = pc;
    const Instruction& in = level_.program.code[pc];
    const interpreter::DecodedInstruction& d = decoded_.code[pc];
    const formats::OpInfo& info = in.info();
    if (targets_.count(pc)) out << "  " << label(pc) << ":\n";
    out << "    // #" << pc << " " << comment_text(formats::format_instruction(in)) << "\n"
        << "    ++executed;\n    lane_instructions += g.active;\n    {\n";
    const uint8_t mask = in.dst.mask;
    const uint32_t dst = info.has_dst() ? row_of(in.dst.file, in.dst.index) : 0;
    const std::vector<int> ks = register_sources(in);
    const std::string f = std::to_string(d.frame);
    switch (info.cls) {
      case OpClass::PerComponent: {
        out << "      T res[4][N];\n      for (uint32_t i = 0; i < N; ++i) {\n";
        for (int c = 0; c < 4; ++c) {
          if (!(mask >> c & 1)) continue;
          out << "        res[" << c << "][i] = " << per_component_function(in.op) << "{}(";
          for (size_t j = 0; j < ks.size(); ++j) out << (j ? ", " : "") << src(in, ks[j], c);
          out << ");\n";
        }
        out << "      }\n";
        write_all(out, dst, mask);
        break;
      }
      case OpClass::Scalar: {
        out << "      T a0[N], a1[N], r[N];\n      (void)a1;\n      for (uint32_t i = 0; i < N; ++i) {\n";
        for (size_t j = 0; j < ks.size(); ++j) out << "        a" << j << "[i] = " << src(in, ks[j], 0) << ";\n";
        out << "      }\n      const T* a[2] = {a0, a1};\n      formats::ops::scalar_rows<formats::Opcode::"
            << opcode_name(in.op) << ", M>(a, r, N);\n";
        write_replicated(out, dst, mask);
        break;
      }
      case OpClass::Dot: {
        const int n0 = std::popcount(unsigned(info.source_reads(0, formats::kFullMask, in.control)));
        const int n1 = std::popcount(unsigned(info.source_reads(1, formats::kFullMask, in.control)));
        out << "      T r[N];\n      for (uint32_t i = 0; i < N; ++i) {\n        " << vec(in, ks[0], "a") << "\n        "
            << vec(in, ks[1], "b") << "\n        r[i] = formats::ops::dot<" << info.dot_length() << ", "
            << (n1 > n0 ? "true" : "false")
            << ">([&](int c) { return a[c]; }, [&](int c) { return b[c]; });\n      }\n";
        write_replicated(out, dst, mask);
        break;
      }
      case OpClass::Vec3: {
        const bool cross = in.op == Opcode::Xpd;
        out << "      T res[4][N];\n      for (uint32_t i = 0; i < N; ++i) {\n        " << vec(in, ks[0], "a") << "\n";
        if (cross) out << "        " << vec(in, ks[1], "b") << "\n";
        out << "        auto A = [&](int c) { return a[c]; };\n";
        if (cross) out << "        auto B = [&](int c) { return b[c]; };\n";
        for (int c = 0; c < 4; ++c)
          if (mask >> c & 1)
            out << "        res[" << c << "][i] = "
                << (cross ? "formats::ops::cross(A, B, " : "formats::ops::normalize3<M>(A, ") << c << ");\n";
        out << "      }\n";
        write_all(out, dst, mask);
        break;
      }
      case OpClass::Quad: {
        out << "      T res[4][N];\n";
        for (int c = 0; c < 4; ++c) {
          if (!(mask >> c & 1)) continue;
          out << "      {\n        T a[N];\n        for (uint32_t i = 0; i < N; ++i) a[i] = " << src(in, ks[0], c)
              << ";\n        formats::ops::" << (in.op == Opcode::Ddx ? "quad_ddx" : "quad_ddy") << "<N>(a, res[" << c
              << "]);\n      }\n";
        }
        write_all(out, dst, mask);
        break;
      }
      case OpClass::Noise: {
        out << "      T res[4][N];\n";
        for (int c = 0; c < 4; ++c) {
          if (!(mask >> c & 1)) continue;
          out << "      {\n        T x[N], y[N], z[N];\n        for (uint32_t i = 0; i < N; ++i) {\n"
                 "          const formats::ops::NoisePoint<T> q = formats::ops::noise_point("
              << int(in.control) << ", " << c << ", " << src(in, ks[0], 0) << ", " << src(in, ks[0], 1) << ", "
              << src(in, ks[0], 2)
              << ");\n          x[i] = q.x;\n          y[i] = q.y;\n          z[i] = q.z;\n        }\n"
                 "        M::noise(x, y, z, res["
              << c << "], N);\n      }\n";
        }
        write_all(out, dst, mask);
        break;
      }
      case OpClass::Texture: emit_lookup(out, in, d, dst); break;
      case OpClass::Effect:
        out << "      for (uint32_t i = 0; i < N; ++i)\n        g.killed[i] |= g.mask[i] & g.live[i] & "
               "(formats::ops::kills("
            << src(in, ks[0], 0) << ", " << src(in, ks[0], 1) << ", " << src(in, ks[0], 2) << ", " << src(in, ks[0], 3)
            << ") ? 1u : 0u);\n";
        break;
      case OpClass::Control:
        if (info.has(formats::kIfOpen)) {
          out << "      for (uint32_t i = 0; i < N; ++i) {\n        fs[" << f << "][i] = g.mask[i];\n        fc[" << f
              << "][i] = g.mask[i] & (formats::ops::is_true(" << src(in, ks[0], 0) << ") ? 1u : 0u);\n      }\n"
              << "      g.assign(fc[" << f << "]);\n      if (!g.active) goto " << label(d.jump) << ";\n";
        } else if (info.has(formats::kIfElse)) {
          out << "      uint32_t m[N];\n      for (uint32_t i = 0; i < N; ++i) m[i] = fs[" << f << "][i] & ~fc[" << f
              << "][i]" << (d.loop_frame >= 0 ? " & ~fc[" + std::to_string(d.loop_frame) + "][i]" : "")
              << " & 1u;\n      g.assign(m);\n      if (!g.active) goto " << label(d.jump) << ";\n";
        } else if (info.has(formats::kIfClose)) {
          if (d.loop_frame < 0) {
            out << "      g.assign(fs[" << f << "]);\n";
          } else {
            out << "      uint32_t m[N];\n      for (uint32_t i = 0; i < N; ++i) m[i] = fs[" << f << "][i] & ~fc["
                << d.loop_frame << "][i] & 1u;\n      g.assign(m);\n      if (!g.active) {\n";
            emit_skip_empty(out, d);
            out << "      }\n";
          }
        } else if (info.has(formats::kLoopOpen)) {
          out << "      for (uint32_t i = 0; i < N; ++i) {\n        fs[" << f << "][i] = g.mask[i];\n        fc[" << f
              << "][i] = 0;\n      }\n";
        } else if (info.has(formats::kLoopBreak)) {
          out << "      for (uint32_t i = 0; i < N; ++i) {\n        const uint32_t leave = g.mask[i] & "
                 "(formats::ops::is_true("
              << src(in, ks[0], 0) << ") ? 1u : 0u);\n        fc[" << f
              << "][i] |= leave;\n        g.mask[i] &= ~leave;\n      }\n      g.update();\n      if (!g.active) {\n";
          emit_skip_empty(out, d);
          out << "      }\n";
        } else {  // ENDLOOP
          out << "      if (g.active) {\n        if (executed > run->budget) {\n          run->fault_pc = " << pc
              << ";\n          return SMASH_NATIVE_BUDGET_EXCEEDED;\n        }\n        goto " << label(d.jump)
              << ";\n      }\n      g.assign(fs[" << f << "]);\n";
        }
        break;
      case OpClass::Matrix: throw std::invalid_argument("native emitter: a level program holds a host-program opcode");
    }
    out << "    }\n";
  }

  void emit_lookup(std::ostream& out, const Instruction& in, const interpreter::DecodedInstruction& d,
                   uint32_t dst) const {
    const formats::OpInfo& info = in.info();
    const auto target = formats::TextureTarget(in.control);
    const int dims = formats::texture_target_dims(target);
    const std::vector<int> ks = register_sources(in);
    const bool projective = info.has(formats::kProjective);
    const bool explicit_d = ks.size() == 3, bias = ks.size() == 2;
    out << "      float coord[4][N], dx[4][N], dy[4][N], bias[N], out[4][N] = {};\n      (void)dx;\n      (void)dy;\n"
           "      (void)bias;\n";
    // The lanes looked up (as the interpreter's lookup): the mask, or of it
    // the live lanes not killed (live_lanes_only), whose result is 0 elsewhere.
    if (d.live_lanes_only)
      out << "      uint32_t used[N];\n      uint32_t used_count = 0;\n      for (uint32_t i = 0; i < N; ++i) {\n"
             "        used[i] = g.mask[i] & g.live[i] & ~g.killed[i] & 1u;\n        used_count += used[i];\n      }\n"
             "      lookups += used_count;\n";
    else
      out << "      lookups += g.active;\n";
    out << "      for (uint32_t i = 0; i < N; ++i) {\n";
    for (int c = 0; c < 4; ++c) {
      if (projective && c < dims)
        out << "        coord[" << c << "][i] = static_cast<float>(formats::ops::project(" << src(in, ks[0], c) << ", "
            << src(in, ks[0], dims) << "));\n";
      else
        out << "        coord[" << c << "][i] = static_cast<float>(" << src(in, ks[0], c) << ");\n";
    }
    if (explicit_d)
      for (int c = 0; c < 4; ++c)
        out << "        dx[" << c << "][i] = static_cast<float>(" << src(in, ks[1], c) << ");\n        dy[" << c
            << "][i] = static_cast<float>(" << src(in, ks[2], c) << ");\n";
    if (bias) out << "        bias[i] = static_cast<float>(" << src(in, ks[1], 0) << ");\n";
    out << "      }\n";
    const bool derivatives = explicit_d || d.reads_quad;
    if (!explicit_d && d.reads_quad)
      out << "      for (int c = 0; c < 4; ++c) {\n        formats::ops::quad_ddx<N>(coord[c], dx[c]);\n"
             "        formats::ops::quad_ddy<N>(coord[c], dy[c]);\n      }\n";
    out << "      smash_native_lookup L{};\n      L.lanes = N;\n      L.explicit_derivatives = "
        << (explicit_d ? 1 : 0) << ";\n      for (int c = 0; c < 4; ++c) {\n        L.coord[c] = coord[c];\n"
        << (derivatives ? "        L.ddx[c] = dx[c];\n        L.ddy[c] = dy[c];\n" : "")
        << "        L.out[c] = out[c];\n      }\n"
        << (bias ? "      L.bias = bias;\n" : "") << "      L.active = " << (d.live_lanes_only ? "used" : "g.mask")
        << ";\n      if (runtime->sample(run->textures, "
        << d.tex_unit << ", " << int(in.control) << ", &L) != 0) return SMASH_NATIVE_SAMPLE_FAILED;\n"
        << "      T res[4][N];\n      for (int c = 0; c < 4; ++c)\n"
           "        for (uint32_t i = 0; i < N; ++i) res[c][i] = "
        << (d.live_lanes_only ? "used[i] ? static_cast<T>(out[c][i]) : T(0)" : "static_cast<T>(out[c][i])") << ";\n";
    write_all(out, dst, in.dst.mask);
  }

  const formats::Level& level_;
  interpreter::DecodedProgram decoded_;
  uint32_t inputs_ = 0, outputs_ = 0, temps_ = 0;
  std::map<uint32_t, uint32_t> slot_;  // constant register -> slot in K
  std::set<size_t> targets_;           // instructions some goto names
  size_t pc_ = 0;                      // the instruction being written
  // In a loop over lanes (emit_lane_statements): register rows an earlier
  // instruction of it wrote without the mask -> that value before its store.
  std::map<uint32_t, std::string> raw_;
};

}  // namespace

namespace {

const char* const kModes[4] = {"Reference", "Accurate", "Fast", "Half"};

// The explicit instantiation of a level's run function for a mode (an
// "extern" before it makes it a declaration): the parameters are those of
// LevelEmitter::emit's template.
std::string instantiation(const std::string& function, int mode) {
  return "template int " + function + "<formats::modes::" + kModes[mode] +
         ">(const smash_native_runtime*, smash_native_run*);\n";
}

}  // namespace

std::string emit_prologue() {
  return std::string("// Generated by ") + std::string(kEmitterVersion) +
         ": edit the shader, not this file.\n#include \"formats/native/gang.h\"\n\n";
}

std::string emit_program(const formats::Module& m, std::string_view program_sha256, std::string_view isa,
                         std::string_view name, const EmitOptions& options) {
  std::ostringstream out;
  const std::string ns = "program" + options.entry_suffix;
  out << "// Native code for the SMASH program '" << comment_text(std::string(name)) << "' (SHA-256 " << program_sha256
      << "), for " << isa << ".\nnamespace " << ns << " {\n\n";
  std::vector<std::string> functions;
  std::vector<const formats::Level*> levels;
  for (const formats::Level& l : m.levels) {
    if (l.level >= 32 || !(options.levels >> l.level & 1)) continue;
    LevelEmitter e(m, l, std::string(name));
    e.emit(out);
    functions.push_back(e.function_name());
    levels.push_back(&l);
  }
  for (const std::string& f : functions)
    for (int mode = 0; mode < 4; ++mode)
      if (options.modes & options.modes_elsewhere >> mode & 1) out << "extern " << instantiation(f, mode);
  out << "const smash_native_level kLevels[" << std::max<size_t>(levels.size(), 1) << "] = {\n";
  for (size_t k = 0; k < levels.size(); ++k) {
    out << "    {" << levels[k]->level << ", " << levels[k]->inputs.params.size() << ", "
        << levels[k]->outputs.params.size() << ", " << m.constants.size() << ", {";
    for (int mode = 0; mode < 4; ++mode) {
      out << (mode ? ", " : "");
      if (options.modes >> mode & 1)
        out << "&" << functions[k] << "<formats::modes::" << kModes[mode] << ">";
      else
        out << "nullptr";
    }
    out << "}},\n";
  }
  if (levels.empty()) out << "    {},\n";
  out << "};\n\nconst smash_native_program kProgram = {SMASH_NATIVE_ABI_VERSION, " << kGang << ", \"" << kEmitterVersion
      << "\", \"" << program_sha256 << "\", \"" << isa << "\", " << levels.size()
      << ", kLevels};\n\n}  // namespace " << ns << "\n\n"
      << "extern \"C\" __attribute__((visibility(\"default\"))) const smash_native_program* " SMASH_NATIVE_ENTRY
      << options.entry_suffix
      << "(\n    const smash_native_runtime* runtime) {\n"
         "  if (!runtime || runtime->abi_version != SMASH_NATIVE_ABI_VERSION || runtime->size < sizeof(smash_native_runtime))\n"
         "    return nullptr;\n"
         "  formats::native::g_runtime.store(runtime, std::memory_order_relaxed);\n"
         "  return &" << ns << "::kProgram;\n}\n\n";
  return out.str();
}

std::string emit_instantiations(const formats::Module& m, std::string_view name, uint32_t modes,
                                const EmitOptions& options) {
  std::ostringstream out;
  const std::string ns = "program" + options.entry_suffix;
  out << "// Run functions of the SMASH program '" << comment_text(std::string(name)) << "' for the table of another unit.\n"
      << "namespace " << ns << " {\n\n";
  for (const formats::Level& l : m.levels) {
    if (l.level >= 32 || !(options.levels >> l.level & 1)) continue;
    LevelEmitter e(m, l, std::string(name));
    e.emit(out);
    for (int mode = 0; mode < 4; ++mode)
      if (modes >> mode & 1) out << instantiation(e.function_name(), mode);
    out << "\n";
  }
  out << "}  // namespace " << ns << "\n";
  return out.str();
}

std::string emit_source(const formats::Module& m, std::string_view program_sha256, std::string_view isa,
                        std::string_view name) {
  return emit_prologue() + emit_program(m, program_sha256, isa, name);
}

std::vector<std::string> emit_sources(const formats::Module& m, std::string_view program_sha256, std::string_view isa,
                                      std::string_view name, uint32_t parts) {
  // Modes by part, paired so that two parts cost about the same to compile
  // (marble's AVX2 object, GCC 12, each mode alone past the headers:
  // reference 0.5 s, accurate 0.4 s, fast 0.8 s, half 0.9 s; docs/native.md).
  static const uint32_t kPartModes[4][4] = {
      {0xF}, {0x9, 0x6}, {0x9, 0x2, 0x4}, {0x1, 0x2, 0x4, 0x8}};  // bits: reference, accurate, fast, half
  parts = std::clamp<uint32_t>(parts, 1, 4);
  EmitOptions first;
  first.modes_elsewhere = 0xF & ~kPartModes[parts - 1][0];
  std::vector<std::string> sources{emit_prologue() + emit_program(m, program_sha256, isa, name, first)};
  for (uint32_t k = 1; k < parts; ++k)
    sources.push_back(emit_prologue() + emit_instantiations(m, name, kPartModes[parts - 1][k]));
  return sources;
}

}  // namespace smash::native
