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
    std::string v = o.file == RegFile::Constant ? "K[" + std::to_string(4 * slot_.at(o.index) + sc) + "]"
                                                : "R[" + std::to_string(row_of(o.file, o.index) + sc) + "][i]";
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
  // run, as one loop over the lanes: each instruction reads its sources
  // into locals, then writes, as in emit_instruction; the BRK takes its
  // lanes out of the mask as emit_instruction's does, and after the loop
  // the gang's mask state is updated (lane by lane in the same loop: the
  // lanes still active counted as the loop goes) and an empty gang leaves,
  // as there.
  // The counters advance once for the run: no instruction before the BRK
  // changes the mask, and each instruction counts the lanes active when it
  // starts.
  void emit_fused(std::ostream& out, size_t first, size_t end) {
    if (targets_.count(first)) out << "  " << label(first) << ":\n";
    out << "    // #" << first << "-#" << end - 1 << ", one loop over the lanes\n"
        << "    executed += " << end - first << ";\n    lane_instructions += uint64_t(" << end - first
        << ") * g.active;\n"
        << (is_break(end - 1) ? "    {\n    uint32_t still = 0;  // lanes in the mask after the BRK\n" : "")
        << "    for (uint32_t i = 0; i < N; ++i) {\n";
    for (size_t pc = first; pc < end; ++pc) {
      pc_ = pc;
      const Instruction& in = level_.program.code[pc];
      const formats::OpInfo& info = in.info();
      const uint8_t mask = in.dst.mask;
      const uint32_t dst = info.has_dst() ? row_of(in.dst.file, in.dst.index) : 0;
      const std::vector<int> ks = register_sources(in);
      out << "      {  // #" << pc << " " << comment_text(formats::format_instruction(in)) << "\n";
      // v<c>: component c of the result, before the write.
      std::vector<std::string> value(4);
      switch (info.cls) {
        case OpClass::PerComponent:
          for (int c = 0; c < 4; ++c) {
            if (!(mask >> c & 1)) continue;
            out << "        const T v" << c << " = " << per_component_function(in.op) << "{}(";
            for (size_t j = 0; j < ks.size(); ++j) out << (j ? ", " : "") << src(in, ks[j], c);
            out << ");\n";
            value[size_t(c)] = "v" + std::to_string(c);
          }
          break;
        case OpClass::Dot: {
          const int n0 = std::popcount(unsigned(info.source_reads(0, formats::kFullMask, in.control)));
          const int n1 = std::popcount(unsigned(info.source_reads(1, formats::kFullMask, in.control)));
          out << "        " << vec(in, ks[0], "a") << "\n        " << vec(in, ks[1], "b")
              << "\n        const T v = formats::ops::dot<" << info.dot_length() << ", " << (n1 > n0 ? "true" : "false")
              << ">([&](int c) { return a[c]; }, [&](int c) { return b[c]; });\n";
          for (int c = 0; c < 4; ++c) value[size_t(c)] = "v";
          break;
        }
        case OpClass::Vec3: {
          const bool cross = in.op == Opcode::Xpd;
          out << "        " << vec(in, ks[0], "a") << "\n";
          if (cross) out << "        " << vec(in, ks[1], "b") << "\n";
          out << "        auto A = [&](int c) { return a[c]; };\n";
          if (cross) out << "        auto B = [&](int c) { return b[c]; };\n";
          for (int c = 0; c < 4; ++c) {
            if (!(mask >> c & 1)) continue;
            out << "        const T v" << c << " = "
                << (cross ? "formats::ops::cross(A, B, " : "formats::ops::normalize3<M>(A, ") << c << ");\n";
            value[size_t(c)] = "v" + std::to_string(c);
          }
          break;
        }
        case OpClass::Effect:
          out << "        g.killed[i] |= g.mask[i] & g.live[i] & (formats::ops::kills(" << src(in, ks[0], 0) << ", "
              << src(in, ks[0], 1) << ", " << src(in, ks[0], 2) << ", " << src(in, ks[0], 3) << ") ? 1u : 0u);\n";
          break;
        case OpClass::Control:
          if (pc + 1 == end && is_break(pc)) {
            const std::string f = std::to_string(decoded_.code[pc].frame);
            out << "        const uint32_t leave = g.mask[i] & (formats::ops::is_true(" << src(in, ks[0], 0)
                << ") ? 1u : 0u);\n        fc[" << f << "][i] |= leave;\n        g.mask[i] &= ~leave;\n"
                << "        still += g.lane_update(i);\n";
            break;
          }
          [[fallthrough]];
        default: throw std::logic_error("native emitter: fused an instruction that is not fusable");
      }
      if (info.has_dst())
        for (int c = 0; c < 4; ++c) {
          if (!(mask >> c & 1)) continue;
          const std::string d = "R[" + std::to_string(dst + uint32_t(c)) + "][i]";
          out << "        " << d << " = "
              << (decoded_.code[pc].unmasked ? "M::store(" + value[size_t(c)] + ")"
                                             : "g.put(i, " + value[size_t(c)] + ", " + d + ")")
              << ";\n";
        }
      out << "      }\n";
    }
    out << "    }\n";
    if (is_break(end - 1)) {
      out << "    g.active = still;\n    if (!g.active) {\n";
      emit_skip_empty(out, decoded_.code[end - 1]);
      out << "    }\n    }\n";
    }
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
           "      (void)bias;\n      lookups += g.active;\n      for (uint32_t i = 0; i < N; ++i) {\n";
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
        << (bias ? "      L.bias = bias;\n" : "") << "      L.active = g.mask;\n      if (runtime->sample(run->textures, "
        << d.tex_unit << ", " << int(in.control) << ", &L) != 0) return SMASH_NATIVE_SAMPLE_FAILED;\n"
        << "      T res[4][N];\n      for (int c = 0; c < 4; ++c)\n"
           "        for (uint32_t i = 0; i < N; ++i) res[c][i] = static_cast<T>(out[c][i]);\n";
    write_all(out, dst, in.dst.mask);
  }

  const formats::Level& level_;
  interpreter::DecodedProgram decoded_;
  uint32_t inputs_ = 0, outputs_ = 0, temps_ = 0;
  std::map<uint32_t, uint32_t> slot_;  // constant register -> slot in K
  std::set<size_t> targets_;           // instructions some goto names
  size_t pc_ = 0;                      // the instruction being written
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
