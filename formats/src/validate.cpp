// The validation rules (rule ids in brackets are listed in formats/SPEC.md).
#include "validate.h"

#include <algorithm>
#include <string>

namespace formats::detail {
namespace {

std::string reg_name(RegFile f, uint32_t index) { return reg_file_letter(f) + std::to_string(index); }

const char* file_word(RegFile f) {
  switch (f) {
    case RegFile::Input: return "input";
    case RegFile::Output: return "output";
    case RegFile::Constant: return "constant";
    case RegFile::Temp: return "temporary";
    case RegFile::TexUnit: return "texture-unit";
  }
  return "?";
}

uint32_t file_size(const ProgramContext& ctx, RegFile f) {
  switch (f) {
    case RegFile::Input: return ctx.inputs;
    case RegFile::Output: return ctx.outputs;
    case RegFile::Constant: return ctx.constants;
    case RegFile::Temp: return ctx.temps;
    case RegFile::TexUnit: return 0;
  }
  return 0;
}

// [operand-file] [register-bound]
void check_register(RegFile f, uint32_t index, uint32_t span, bool write, const ProgramContext& ctx,
                    const ByteCursor& c, size_t at, std::string_view mnemonic) {
  bool allowed;
  if (ctx.host)
    allowed = f == RegFile::Constant || f == RegFile::Temp;
  else if (write)
    allowed = f == RegFile::Output || f == RegFile::Temp;
  else
    allowed = f == RegFile::Input || f == RegFile::Constant || f == RegFile::Temp;
  if (!allowed)
    c.fail_at(at, "operand-file",
              std::string(mnemonic) + " " + (write ? "writes" : "reads") + (f == RegFile::Input || f == RegFile::Output ? " an " : " a ") + file_word(f) +
                  " register, which " + (ctx.host ? "the host program" : "a shader level") +
                  " may not " + (write ? "write" : "read"));
  uint32_t size = file_size(ctx, f);
  if (uint64_t(index) + span > size)
    c.fail_at(at, "register-bound",
              std::string(mnemonic) + " uses " + reg_name(f, index + span - 1) + ", but the program has " +
                  std::to_string(size) + " " + file_word(f) + (size == 1 ? " register" : " registers"));
}

}  // namespace

void validate_instruction(const Instruction& ins, const ProgramContext& ctx, const ByteCursor& c,
                          size_t at) {
  const OpInfo& info = ins.info();
  std::string_view mn = info.mnemonic;
  // [opcode-context]
  if (ctx.host && !info.has(kHost))
    c.fail_at(at, "opcode-context", std::string(mn) + " is not allowed in the host program");
  if (!ctx.host && !info.has(kLevel))
    c.fail_at(at, "opcode-context", std::string(mn) + " is only allowed in the host program");
  if (!ctx.host && info.has(kFragmentOnly) && ctx.level == 0)
    c.fail_at(at, "opcode-context",
              std::string(mn) + " needs a 2x2 fragment quad and is not allowed at level 0 (vertex)");
  // [control-field]
  if (info.has(kTexture)) {
    if (ins.control >= kTextureTargetCount)
      c.fail_at(at, "control-field", std::string(mn) + " has texture target " + std::to_string(ins.control) +
                                         "; targets are 0 (1D), 1 (2D), 2 (3D), 3 (CUBE)");
    if (info.has(kProjective) && TextureTarget(ins.control) == TextureTarget::Cube)
      c.fail_at(at, "control-field", "TXP cannot be used with a cube map (its coordinate is a direction)");
  } else if (info.has(kNoiseDim)) {
    if (ins.control < 1 || ins.control > 3)
      c.fail_at(at, "control-field",
                "NOISE has dimension " + std::to_string(ins.control) + "; it must be 1, 2 or 3");
  } else if (ins.control != 0) {
    c.fail_at(at, "control-field", std::string(mn) + " takes no control field, but it is " +
                                       std::to_string(ins.control));
  }
  int s = 0;
  for (int i = 0; i < info.operand_count; ++i) {
    size_t op_at = at + 4 * (i + 1);
    switch (info.operands[i]) {
      case OperandKind::Dst:
      case OperandKind::MatDst: {
        const DstOperand& d = ins.dst;
        bool matrix = info.operands[i] == OperandKind::MatDst;
        if (d.mask == 0) c.fail_at(op_at, "write-mask-empty", std::string(mn) + " has an empty write mask");
        if (matrix && d.mask != kFullMask)
          c.fail_at(op_at, "operand-modifier", std::string(mn) + " writes a whole matrix; its mask must be full");
        check_register(d.file, d.index, matrix ? 4 : 1, true, ctx, c, op_at, mn);
        if (ctx.host && d.file == RegFile::Constant && ctx.attributes) {
          // [host-writes-attribute] the host program computes hidden attributes only
          for (const AttributeBinding& a : *ctx.attributes) {
            uint32_t n = attribute_slot_count(a.kind);
            uint32_t lo = d.index, hi = d.index + (matrix ? 4 : 1);
            if (!a.hidden && lo < a.slot + n && a.slot < hi)
              c.fail_at(op_at, "host-writes-attribute",
                        std::string(mn) + " in the host program writes " + reg_name(d.file, d.index) +
                            ", which holds the named attribute '" + a.name +
                            "'; only hidden attributes may be computed");
          }
        }
        break;
      }
      case OperandKind::Src: {
        const SrcOperand& o = ins.src[s++];
        check_register(o.file, o.index, 1, false, ctx, c, op_at, mn);
        break;
      }
      case OperandKind::MatSrc: {
        const SrcOperand& o = ins.src[s++];
        if (o.swizzle != kIdentitySwizzle || o.negate || o.abs)
          c.fail_at(op_at, "operand-modifier",
                    std::string(mn) + " reads a matrix, which takes no swizzle, negate or absolute value");
        check_register(o.file, o.index, 4, false, ctx, c, op_at, mn);
        break;
      }
      case OperandKind::TexUnit: {
        const SrcOperand& o = ins.src[s++];
        if (o.file != RegFile::TexUnit)
          c.fail_at(op_at, "operand-file", std::string(mn) + " needs a texture unit (t) operand");
        if (o.swizzle != kIdentitySwizzle || o.negate || o.abs)
          c.fail_at(op_at, "operand-modifier",
                    std::string(mn) + " texture unit operand takes no swizzle, negate or absolute value");
        const TextureBinding* bound = nullptr;
        if (ctx.textures)
          for (const TextureBinding& t : *ctx.textures)
            if (t.unit == o.index) bound = &t;
        if (!bound)
          c.fail_at(op_at, "texture-unbound",
                    std::string(mn) + " reads texture unit t" + std::to_string(o.index) +
                        ", but no texture is bound to it in the BINDINGS section");
        if (bound->target != TextureTarget(ins.control))
          c.fail_at(op_at, "texture-target-mismatch",
                    std::string(mn) + "." + std::string(texture_target_name(TextureTarget(ins.control))) +
                        " reads t" + std::to_string(o.index) + " ('" + bound->name + "'), which is a " +
                        std::string(texture_target_name(bound->target)) + " texture");
        break;
      }
    }
  }
}

void ControlFlowChecker::step(const Instruction& ins, const ByteCursor& c, size_t at) {
  const OpInfo& info = ins.info();
  if (info.has(kIfOpen) || info.has(kLoopOpen)) {
    stack_.push_back({ins.op, false, at});
  } else if (info.has(kIfElse)) {
    if (stack_.empty() || stack_.back().op != Opcode::If)
      c.fail_at(at, "control-flow", "ELSE without a matching IF");
    if (stack_.back().seen_else) c.fail_at(at, "control-flow", "a second ELSE for the same IF");
    stack_.back().seen_else = true;
  } else if (info.has(kIfClose)) {
    if (stack_.empty() || stack_.back().op != Opcode::If)
      c.fail_at(at, "control-flow", "ENDIF without a matching IF");
    stack_.pop_back();
  } else if (info.has(kLoopClose)) {
    if (stack_.empty() || stack_.back().op != Opcode::Loop)
      c.fail_at(at, "control-flow", "ENDLOOP without a matching LOOP");
    stack_.pop_back();
  } else if (info.has(kLoopBreak)) {
    bool in_loop = std::any_of(stack_.begin(), stack_.end(), [](const Open& o) { return o.op == Opcode::Loop; });
    if (!in_loop) c.fail_at(at, "control-flow", "BRK outside any LOOP");
  }
}

void ControlFlowChecker::finish(const ByteCursor& c) const {
  if (!stack_.empty())
    c.fail_at(stack_.back().at, "control-flow",
              std::string(op_info(stack_.back().op).mnemonic) + " is never closed (missing " +
                  (stack_.back().op == Opcode::If ? "ENDIF" : "ENDLOOP") + ")");
}

void validate_param(const ParamDecl& p, const ByteCursor& c, size_t at) {
  if (p.components < 1 || p.components > 4)
    c.fail_at(at, "layout-components",
              "parameter '" + p.name + "' has " + std::to_string(p.components) + " components; 1 to 4 allowed");
}

void validate_layout(const PacketLayout& layout, const ByteCursor& c, size_t at) {
  try {
    plan_layout(layout);  // the packing rule lives there, with its own checks
  } catch (const FormatError& e) {
    c.fail_at(at, e.rule(), e.detail());
  }
}

void validate_level_interface(const Level& vertex, const Level& fragment, const ByteCursor& c, size_t at) {
  const auto& out = vertex.outputs.params;
  const auto& in = fragment.inputs.params;
  if (out.empty() || out.back().components != 4 || out.back().storage != Storage::F32)
    c.fail_at(at, "level-interface",
              "level 0 must end its outputs with the homogeneous position (4 components, f32), "
              "which the rasterizer reads");
  if (in.size() != out.size() + 1)
    c.fail_at(at, "level-interface",
              "level 1 has " + std::to_string(in.size()) + " inputs; it must have the " +
                  std::to_string(out.size() - 1) + " interpolated level-0 outputs plus depth and x,y (" +
                  std::to_string(out.size() + 1) + ")");
  for (size_t i = 0; i + 1 < out.size(); ++i)
    if (in[i].components != out[i].components)
      c.fail_at(at, "level-interface",
                "level 1 input " + std::to_string(i) + " ('" + in[i].name + "') has " +
                    std::to_string(in[i].components) + " components, but level 0 output " + std::to_string(i) +
                    " ('" + out[i].name + "') has " + std::to_string(out[i].components));
  if (in[in.size() - 2].components != 1 || in.back().components != 2)
    c.fail_at(at, "level-interface",
              "level 1 inputs must end with the fragment depth (1 component) and x,y (2 components)");
  const auto& fout = fragment.outputs.params;
  if (fout.size() < 3 || fout[fout.size() - 2].components != 1 || fout.back().components != 2)
    c.fail_at(at, "level-interface",
              "level 1 outputs must be the color, then depth (1 component) and x,y (2 components) "
              "for the compositor");
}

void validate_attribute(const AttributeBinding& a, uint32_t constants, const std::vector<AttributeBinding>& earlier,
                        const ByteCursor& c, size_t at) {
  if (a.name.empty()) c.fail_at(at, "name-empty", "an attribute has an empty name");
  if (a.kind == AttributeKind::Tuple ? (a.components < 1 || a.components > 4) : a.components != 4)
    c.fail_at(at, "attribute-components", "attribute '" + a.name + "' of kind " +
                                              std::string(attribute_kind_name(a.kind)) + " has " +
                                              std::to_string(a.components) + " components");
  uint32_t n = attribute_slot_count(a.kind);
  if (uint64_t(a.slot) + n > constants)
    c.fail_at(at, "attribute-slot", "attribute '" + a.name + "' occupies c" + std::to_string(a.slot) + "..c" +
                                        std::to_string(uint64_t(a.slot) + n - 1) + ", but there are " +
                                        std::to_string(constants) + " constant registers");
  for (const AttributeBinding& e : earlier) {
    if (e.name == a.name) c.fail_at(at, "name-duplicate", "attribute '" + a.name + "' is bound twice");
    uint32_t en = attribute_slot_count(e.kind);
    if (a.slot < e.slot + en && e.slot < a.slot + n)
      c.fail_at(at, "attribute-overlap", "attribute '" + a.name + "' overlaps the registers of '" + e.name + "'");
  }
}

void validate_texture(const TextureBinding& t, const Limits& limits, const std::vector<TextureBinding>& earlier,
                      const ByteCursor& c, size_t at) {
  if (t.name.empty()) c.fail_at(at, "name-empty", "a texture has an empty name");
  if (t.unit >= limits.max_texture_units)
    c.fail_at(at, "texture-unit-bound", "texture '" + t.name + "' is bound to unit " + std::to_string(t.unit) +
                                            "; units go up to " + std::to_string(limits.max_texture_units - 1));
  if (t.channels < 1 || t.channels > 4)
    c.fail_at(at, "texture-channels",
              "texture '" + t.name + "' has " + std::to_string(t.channels) + " channels; 1 to 4 allowed");
  for (const TextureBinding& e : earlier) {
    if (e.name == t.name) c.fail_at(at, "name-duplicate", "texture '" + t.name + "' is bound twice");
    if (e.unit == t.unit)
      c.fail_at(at, "texture-unit-duplicate", "textures '" + e.name + "' and '" + t.name + "' share unit " +
                                                  std::to_string(t.unit));
  }
}

void validate_debug(const DebugInfo& d, const Module& m, const ByteCursor& c, size_t at) {
  for (size_t i = 0; i < d.locations.size(); ++i) {
    const DebugLocation& l = d.locations[i];
    size_t entry_at = at + 16 * i;
    const Program* p = nullptr;
    if (l.level == kHostLevel)
      p = &m.host;
    else if (l.level < m.levels.size())
      p = &m.levels[l.level].program;
    if (!p) c.fail_at(entry_at, "debug-reference", "debug entry names level " + std::to_string(l.level) + ", which does not exist");
    if (l.instruction >= p->code.size())
      c.fail_at(entry_at, "debug-reference",
                "debug entry names instruction " + std::to_string(l.instruction) + " of " +
                    (l.level == kHostLevel ? std::string("the host program") : "level " + std::to_string(l.level)) +
                    ", which has " + std::to_string(p->code.size()) + " instructions");
    if (l.file >= d.files.size())
      c.fail_at(entry_at, "debug-reference", "debug entry names file " + std::to_string(l.file) + ", but " +
                                                 std::to_string(d.files.size()) + " files are listed");
  }
}

}  // namespace formats::detail
