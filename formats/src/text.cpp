// The text form of modules: a canonical printer and a line-based assembler.
//
// One directive or instruction per line; ';' starts a comment. The printer's
// output is the canonical form (SPEC.md, "Text form"): the assembler accepts
// it and a few looser spellings (any spacing, swizzles of 1 to 4 letters,
// comments), so hand-written programs need not be canonical.
#include <charconv>
#include <cstring>
#include <string>
#include <vector>

#include "formats/error.h"
#include "formats/limits.h"
#include "formats/text.h"

namespace formats {
namespace {

// ---------------------------------------------------------------- printing

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += char(ch);
    } else if (ch >= 0x20 && ch < 0x7F) {
      out += char(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", ch);
      out += buf;
    }
  }
  return out + "\"";
}

// Shortest text that reads back to the same bits: std::to_chars for finite
// values and infinities, raw bits for NaN (whose payload would be lost).
std::string format_float(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  if (f != f) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "nan:0x%08x", bits);
    return buf;
  }
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, f);
  return std::string(buf, r.ptr);
}

std::string format_swizzle(uint8_t swz) {
  if (swz == kIdentitySwizzle) return "";
  int len = 4;
  while (len > 1 && swizzle_component(swz, len - 1) == swizzle_component(swz, len - 2)) --len;
  std::string out = ".";
  for (int i = 0; i < len; ++i) out += "xyzw"[swizzle_component(swz, i)];
  return out;
}

std::string format_reg(RegFile f, uint16_t index) { return reg_file_letter(f) + std::to_string(index); }

std::string format_dst(const DstOperand& d) {
  std::string out = format_reg(d.file, d.index);
  if (d.mask != kFullMask) {
    out += '.';
    for (int i = 0; i < 4; ++i)
      if (d.mask & (1 << i)) out += "xyzw"[i];
  }
  return out;
}

std::string format_src(const SrcOperand& s) {
  std::string body = format_reg(s.file, s.index) + format_swizzle(s.swizzle);
  if (s.abs) body = "|" + body + "|";
  return (s.negate ? "-" : "") + body;
}

std::string format_storage(const ParamDecl& p) {
  std::string out = std::string(storage_name(p.storage)) + "x" + std::to_string(p.components);
  if (!p.normalized) out += " int";
  return out;
}

// Instructions are indented two spaces, and two more inside IF and LOOP.
void print_program(std::string& out, const Program& p) {
  int depth = 1;
  for (const Instruction& ins : p.code) {
    const OpInfo& info = ins.info();
    bool closes = info.has(kIfElse) || info.has(kIfClose) || info.has(kLoopClose);
    if (closes && depth > 1) --depth;
    out += std::string(size_t(2 * depth), ' ') + format_instruction(ins) + "\n";
    if (info.has(kIfOpen) || info.has(kLoopOpen) || info.has(kIfElse)) ++depth;
  }
}

// ----------------------------------------------------------------- parsing

class LineParser {
 public:
  LineParser(std::string_view line, std::string_view source, int line_no)
      : s_(line), source_(source), line_(line_no) {}

  [[noreturn]] void fail(const std::string& rule, const std::string& what) const {
    throw FormatError(rule, std::string(source_) + ":" + std::to_string(line_) + ":" + std::to_string(mark_ + 1),
                      what);
  }

  // Every token read starts here, so an error points at the token's column.
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r')) ++pos_;
    mark_ = pos_;
  }
  bool at_end() {
    skip_space();
    return pos_ >= s_.size() || s_[pos_] == ';';
  }
  void expect_end() {
    if (!at_end()) fail("asm-syntax", "unexpected text '" + std::string(s_.substr(pos_)) + "' at end of line");
  }
  bool accept(char ch) {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == ch) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char ch, const char* what) {
    if (!accept(ch)) fail("asm-syntax", std::string("expected ") + what);
  }
  // A run of letters, digits, '_', '.', '-', ':' (mnemonics, names, numbers).
  std::string word() {
    skip_space();
    size_t b = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || std::strchr("_.-+:", s_[pos_])))
      ++pos_;
    return std::string(s_.substr(b, pos_ - b));
  }
  std::string word(const char* what) {
    std::string w = word();
    if (w.empty()) fail("asm-syntax", std::string("expected ") + what);
    return w;
  }
  std::string quoted(const char* what) {
    skip_space();
    if (pos_ >= s_.size() || s_[pos_] != '"') fail("asm-syntax", std::string("expected ") + what + " in double quotes");
    ++pos_;
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) fail("asm-syntax", "unterminated string");
      char ch = s_[pos_++];
      if (ch == '"') break;
      if (ch == '\\') {
        if (pos_ >= s_.size()) fail("asm-syntax", "unterminated string");
        char e = s_[pos_++];
        if (e == 'x') {
          unsigned v = 0;
          auto r = std::from_chars(s_.data() + pos_, s_.data() + std::min(pos_ + 2, s_.size()), v, 16);
          if (r.ptr != s_.data() + pos_ + 2) fail("asm-syntax", "\\x needs two hex digits");
          pos_ += 2;
          out += char(v);
        } else if (e == '"' || e == '\\') {
          out += e;
        } else {
          fail("asm-syntax", std::string("unknown escape \\") + e);
        }
      } else {
        out += ch;
      }
    }
    return out;
  }
  uint32_t number(const char* what, uint32_t max) {
    std::string w = word(what);
    uint32_t v = 0;
    auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || v > max)
      fail("asm-number", std::string("expected ") + what + " (an integer from 0 to " + std::to_string(max) + "), got '" + w + "'");
    return v;
  }
  float real(const char* what) {
    std::string w = word(what);
    if (w.rfind("nan:0x", 0) == 0) {
      uint32_t bits = 0;
      auto r = std::from_chars(w.data() + 6, w.data() + w.size(), bits, 16);
      bool is_nan = (bits & 0x7F800000u) == 0x7F800000u && (bits & 0x007FFFFFu) != 0;
      if (r.ec == std::errc() && r.ptr == w.data() + w.size() && w.size() <= 14 && is_nan) {
        float f;
        std::memcpy(&f, &bits, 4);
        return f;
      }
    } else {
      float f = 0;
      auto r = std::from_chars(w.data(), w.data() + w.size(), f);
      if (r.ec == std::errc() && r.ptr == w.data() + w.size()) return f;
    }
    fail("asm-number", std::string("expected ") + what + " (a number, inf, -inf or nan:0xBITS with NaN bits), got '" + w + "'");
  }
  // A register "<letter><index>" of the given file.
  uint16_t reg(RegFile expected, const char* what) {
    skip_space();
    if (pos_ >= s_.size() || s_[pos_] != reg_file_letter(expected))
      fail("asm-operand", std::string("expected ") + what + " (" + reg_file_letter(expected) + "N)");
    ++pos_;
    size_t b = pos_;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    uint32_t v = 0;
    auto r = std::from_chars(s_.data() + b, s_.data() + pos_, v);
    if (b == pos_ || r.ec != std::errc() || v > kMaxRegisterIndex)
      fail("asm-operand", std::string("bad register number in ") + what);
    return uint16_t(v);
  }
  RegFile file_letter(const char* allowed) {
    skip_space();
    if (pos_ < s_.size() && std::strchr(allowed, s_[pos_]) && s_[pos_] != '\0') {
      const char* letters = "iocrt";
      return RegFile(std::strchr(letters, s_[pos_]) - letters);
    }
    fail("asm-operand", std::string("expected a register of file ") + allowed);
  }
  DstOperand dst() {
    DstOperand d;
    d.file = file_letter("iocrt");
    d.index = reg(d.file, "destination register");
    if (accept('.')) {
      d.mask = 0;
      int last = -1;
      size_t b = pos_;
      while (pos_ < s_.size() && std::strchr("xyzw", s_[pos_]) && s_[pos_] != '\0') {
        int c = int(std::strchr("xyzw", s_[pos_]) - "xyzw");
        if (c <= last) fail("asm-operand", "write mask components must be distinct and in xyzw order");
        last = c;
        d.mask = uint8_t(d.mask | (1 << c));
        ++pos_;
      }
      if (b == pos_) fail("asm-operand", "expected a write mask of x, y, z, w");
    }
    return d;
  }
  SrcOperand src() {
    SrcOperand s;
    s.negate = accept('-');
    s.abs = accept('|');
    s.file = file_letter("iocrt");
    s.index = reg(s.file, "source register");
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      int comps[4];
      int n = 0;
      while (pos_ < s_.size() && n < 5 && std::strchr("xyzw", s_[pos_]) && s_[pos_] != '\0') {
        if (n == 4) fail("asm-operand", "a swizzle has at most 4 components");
        comps[n++] = int(std::strchr("xyzw", s_[pos_]) - "xyzw");
        ++pos_;
      }
      if (n == 0) fail("asm-operand", "expected swizzle letters x, y, z, w");
      for (int i = n; i < 4; ++i) comps[i] = comps[n - 1];
      s.swizzle = uint8_t(comps[0] | (comps[1] << 2) | (comps[2] << 4) | (comps[3] << 6));
    }
    if (s.abs) expect('|', "closing '|' of an absolute value");
    return s;
  }

  size_t pos() const { return pos_; }

 private:
  std::string_view s_;
  std::string_view source_;
  int line_;
  size_t pos_ = 0;
  size_t mark_ = 0;  // start of the token being read
};

template <typename Enum, typename Lookup>
Enum enum_word(LineParser& p, const char* what, Lookup lookup) {
  std::string w = p.word(what);
  auto v = lookup(w);
  if (!v) p.fail("asm-syntax", std::string("unknown ") + what + " '" + w + "'");
  return *v;
}

Instruction parse_instruction(LineParser& p, const std::string& head) {
  std::string mnemonic = head, control;
  if (size_t dot = head.find('.'); dot != std::string::npos) {
    mnemonic = head.substr(0, dot);
    control = head.substr(dot + 1);
  }
  const OpInfo* info = find_op_by_mnemonic(mnemonic);
  if (!info) p.fail("asm-unknown-mnemonic", "unknown instruction '" + mnemonic + "'");
  Instruction ins;
  ins.op = info->opcode;
  if (info->has(kTexture) || info->has(kNoiseDim)) {
    if (control.empty())
      p.fail("asm-syntax", std::string(info->mnemonic) + " needs a suffix: " +
                               (info->has(kTexture) ? ".1D, .2D, .3D or .CUBE" : ".1D, .2D or .3D"));
    auto t = texture_target_from_name(control);
    if (!t || (info->has(kNoiseDim) && *t == TextureTarget::Cube))
      p.fail("asm-syntax", "unknown suffix '." + control + "' for " + std::string(info->mnemonic));
    ins.control = info->has(kTexture) ? uint8_t(*t) : uint8_t(texture_target_dims(*t));
  } else if (!control.empty()) {
    p.fail("asm-syntax", std::string(info->mnemonic) + " takes no suffix");
  }
  int s = 0;
  for (int i = 0; i < info->operand_count; ++i) {
    if (i > 0) p.expect(',', "',' between operands");
    switch (info->operands[i]) {
      case OperandKind::Dst:
      case OperandKind::MatDst: ins.dst = p.dst(); break;
      case OperandKind::Src:
      case OperandKind::MatSrc: ins.src[s++] = p.src(); break;
      case OperandKind::TexUnit:
        ins.src[s].file = RegFile::TexUnit;
        ins.src[s++].index = p.reg(RegFile::TexUnit, "texture unit");
        break;
    }
  }
  p.expect_end();
  return ins;
}

}  // namespace

std::string format_instruction(const Instruction& ins) {
  const OpInfo& info = ins.info();
  std::string out(info.mnemonic);
  if (info.has(kTexture)) out += "." + std::string(texture_target_name(TextureTarget(ins.control & 3)));
  if (info.has(kNoiseDim)) out += "." + std::to_string(ins.control) + "D";
  int s = 0;
  for (int i = 0; i < info.operand_count; ++i) {
    out += i == 0 ? " " : ", ";
    switch (info.operands[i]) {
      case OperandKind::Dst:
      case OperandKind::MatDst: out += format_dst(ins.dst); break;
      case OperandKind::Src:
      case OperandKind::MatSrc: out += format_src(ins.src[s++]); break;
      case OperandKind::TexUnit: out += format_reg(RegFile::TexUnit, ins.src[s++].index); break;
    }
  }
  return out;
}

std::string disassemble(const Module& m) {
  std::string out = ".smash " + std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor) + "\n";
  out += ".producer " + quote(m.producer.name) + " " + quote(m.producer.version) + "\n";
  for (size_t i = 0; i < m.constants.size(); ++i) {
    out += ".const c" + std::to_string(i);
    for (float f : m.constants[i]) out += " " + format_float(f);
    out += "\n";
  }
  for (const AttributeBinding& a : m.attributes) {
    out += ".attribute " + quote(a.name) + " " + std::string(attribute_kind_name(a.kind)) + " " +
           std::string(semantic_name(a.semantic)) + " " + std::to_string(a.components) + " c" + std::to_string(a.slot);
    if (a.hidden) out += " hidden";
    out += "\n";
  }
  for (const TextureBinding& t : m.textures)
    out += ".texture " + quote(t.name) + " " + std::string(texture_target_name(t.target)) + " " +
           std::to_string(t.channels) + " t" + std::to_string(t.unit) + "\n";
  out += "\n.host temps " + std::to_string(m.host.temp_count) + "\n";
  print_program(out, m.host);
  for (const Level& l : m.levels) {
    out += "\n.level " + std::to_string(l.level) + " temps " + std::to_string(l.program.temp_count) + "\n";
    for (const ParamDecl& p : l.inputs.params)
      out += ".input " + quote(p.name) + " " + std::string(semantic_name(p.semantic)) + " " + format_storage(p) + "\n";
    for (const ParamDecl& p : l.outputs.params)
      out += ".output " + quote(p.name) + " " + std::string(semantic_name(p.semantic)) + " " + format_storage(p) + "\n";
    print_program(out, l.program);
  }
  if (m.debug) {
    out += "\n.debug\n";
    for (const std::string& f : m.debug->files) out += ".debug.file " + quote(f) + "\n";
    for (const DebugLocation& d : m.debug->locations)
      out += ".debug.line " + (d.level == kHostLevel ? std::string("host") : std::to_string(d.level)) + " " +
             std::to_string(d.instruction) + " " + std::to_string(d.file) + " " + std::to_string(d.line) + "\n";
  }
  return out;
}

Module assemble(std::string_view text, std::string_view source_name) {
  Module m;
  Program* current = nullptr;
  Level* level = nullptr;
  bool seen_header = false, seen_host = false;
  int line_no = 0;
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_no;
    LineParser p(line, source_name, line_no);
    if (p.at_end()) {
      if (end == text.size()) break;
      continue;
    }
    std::string head = p.word("a directive or an instruction");
    if (!seen_header && head != ".smash") p.fail("asm-directive", "a program must start with '.smash 1.0'");
    if (head == ".smash") {
      if (seen_header) p.fail("asm-directive", "'.smash' appears twice");
      std::string v = p.word("a version");
      if (v != std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor))
        p.fail("asm-directive", "this assembler writes version 1.0, not '" + v + "'");
      seen_header = true;
    } else if (head == ".producer") {
      m.producer.name = p.quoted("the producer name");
      m.producer.version = p.quoted("the producer version");
    } else if (head == ".const") {
      uint16_t index = p.reg(RegFile::Constant, "constant register");
      if (index != m.constants.size())
        p.fail("asm-order", "constants are listed in order: expected c" + std::to_string(m.constants.size()));
      Vec4 v;
      for (float& f : v) f = p.real("a constant component");
      m.constants.push_back(v);
    } else if (head == ".attribute") {
      AttributeBinding a;
      a.name = p.quoted("the attribute name");
      a.kind = enum_word<AttributeKind>(p, "attribute kind", attribute_kind_from_name);
      a.semantic = enum_word<Semantic>(p, "semantic", semantic_from_name);
      a.components = uint8_t(p.number("the component count", 255));
      a.slot = p.reg(RegFile::Constant, "constant register");
      if (!p.at_end()) {
        if (p.word() != "hidden") p.fail("asm-syntax", "expected 'hidden' or the end of the line");
        a.hidden = true;
      }
      m.attributes.push_back(std::move(a));
    } else if (head == ".texture") {
      TextureBinding t;
      t.name = p.quoted("the texture name");
      t.target = enum_word<TextureTarget>(p, "texture target", texture_target_from_name);
      t.channels = uint8_t(p.number("the channel count", 255));
      t.unit = p.reg(RegFile::TexUnit, "texture unit");
      m.textures.push_back(std::move(t));
    } else if (head == ".host" || head == ".level") {
      Program* prog;
      if (head == ".host") {
        if (seen_host) p.fail("asm-order", "'.host' appears twice");
        if (!m.levels.empty()) p.fail("asm-order", "'.host' must come before the first '.level'");
        seen_host = true;
        prog = &m.host;
        level = nullptr;
      } else {
        uint32_t n = p.number("the level number", 255);
        if (n != m.levels.size())
          p.fail("asm-order", "levels are listed in order: expected level " + std::to_string(m.levels.size()));
        m.levels.emplace_back();
        level = &m.levels.back();
        level->level = n;
        prog = &level->program;
      }
      if (p.word("'temps'") != "temps") p.fail("asm-syntax", "expected 'temps N'");
      prog->temp_count = p.number("the temporary count", 0xFFFFFFFFu);
      current = prog;
    } else if (head == ".input" || head == ".output") {
      if (!level || current != &level->program) p.fail("asm-order", head + " must follow a '.level' directive");
      if (!current->code.empty()) p.fail("asm-order", head + " must come before the level's instructions");
      ParamDecl d;
      d.name = p.quoted("the parameter name");
      d.semantic = enum_word<Semantic>(p, "semantic", semantic_from_name);
      std::string type = p.word("a storage type such as f32x3");
      size_t x = type.find('x');
      auto storage = x == std::string::npos ? std::nullopt : storage_from_name(type.substr(0, x));
      uint32_t comps = 0;
      if (storage) {
        auto r = std::from_chars(type.data() + x + 1, type.data() + type.size(), comps);
        if (r.ec != std::errc() || r.ptr != type.data() + type.size() || comps > 255) storage.reset();
      }
      if (!storage) p.fail("asm-syntax", "expected a storage type such as f32x3, u16x2 or u8x4, got '" + type + "'");
      d.storage = *storage;
      d.components = uint8_t(comps);
      if (!p.at_end()) {
        if (p.word() != "int") p.fail("asm-syntax", "expected 'int' or the end of the line");
        d.normalized = false;
      }
      (head == ".input" ? level->inputs : level->outputs).params.push_back(std::move(d));
    } else if (head == ".debug") {
      if (m.debug) p.fail("asm-order", "'.debug' appears twice");
      m.debug.emplace();
      current = nullptr;
      level = nullptr;
    } else if (head == ".debug.file" || head == ".debug.line") {
      if (!m.debug) p.fail("asm-order", head + " must follow '.debug'");
      if (head == ".debug.file") {
        m.debug->files.push_back(p.quoted("the file name"));
      } else {
        DebugLocation d;
        std::string lv = p.word("a level number or 'host'");
        if (lv == "host") {
          d.level = kHostLevel;
        } else {
          auto r = std::from_chars(lv.data(), lv.data() + lv.size(), d.level);
          if (r.ec != std::errc() || r.ptr != lv.data() + lv.size())
            p.fail("asm-number", "expected a level number or 'host', got '" + lv + "'");
        }
        d.instruction = p.number("the instruction index", 0xFFFFFFFFu);
        d.file = p.number("the file index", 0xFFFFFFFFu);
        d.line = p.number("the line number", 0xFFFFFFFFu);
        m.debug->locations.push_back(d);
      }
    } else if (head[0] == '.') {
      p.fail("asm-directive", "unknown directive '" + head + "'");
    } else {
      if (!current) p.fail("asm-order", "instructions must follow '.host' or '.level'");
      current->code.push_back(parse_instruction(p, head));
      continue;
    }
    p.expect_end();
  }
  if (!seen_header) {
    LineParser p("", source_name, line_no);
    p.fail("asm-directive", "empty program: it must start with '.smash 1.0'");
  }
  return m;
}

}  // namespace formats
