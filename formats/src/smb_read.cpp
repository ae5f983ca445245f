// The .smb decoder: reads the header and every section, calling the
// validation rules (validate.cpp) as it goes, so one pass both decodes and
// checks the artifact and every rejection knows its byte offset.
#include <zlib.h>

#include <algorithm>
#include <cstdio>

#include "byte_io.h"
#include "formats/printable.h"
#include "formats/smb.h"
#include "validate.h"

namespace formats {
namespace detail {

std::string hex_offset(size_t offset) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%zx", offset);
  return buf;
}

void ByteCursor::fail_at(size_t offset, const std::string& rule, const std::string& what) const {
  std::string where = source_ + ": byte " + hex_offset(offset);
  if (!section_.empty()) where += " (" + section_ + ")";
  throw FormatError(rule, where, what);
}

std::string ByteCursor::string(const char* what, const Limits& limits) {
  size_t at = pos_;
  uint32_t n = u32(what);
  if (n > limits.max_string_bytes)
    fail_at(at, "string-length", std::string(what) + " is " + std::to_string(n) + " bytes long; the limit is " +
                                     std::to_string(limits.max_string_bytes));
  size_t padded = (size_t(n) + 3) & ~size_t(3);
  if (padded > remaining())
    fail_at(at, "string-length", std::string(what) + " of " + std::to_string(n) + " bytes runs past the end of the " +
                                     (section_.empty() ? "header" : "section"));
  std::string s(reinterpret_cast<const char*>(file_.data() + pos_), n);
  for (size_t i = n; i < padded; ++i)
    if (file_[pos_ + i] != 0) fail_at(pos_ + i, "nonzero-padding", std::string("padding after ") + what + " is not zero");
  if (s.find('\0') != std::string::npos) fail_at(at, "string-nul", std::string(what) + " contains a NUL byte");
  if (auto problem = text_problem(s))
    fail_at(at, "string-text", std::string(what) + " is not printable text: " + *problem +
                                   "; names and strings are UTF-8 without control characters (SPEC section 2)");
  pos_ += padded;
  return s;
}

uint32_t ByteCursor::count(const char* what, uint32_t min_bytes_each, uint32_t limit) {
  size_t at = pos_;
  uint32_t n = u32(what);
  if (n > limit)
    fail_at(at, "limit-exceeded", std::string(what) + " is " + std::to_string(n) + "; the limit is " +
                                      std::to_string(limit) + " (raise it in formats::Limits if this is intended)");
  if (uint64_t(n) * min_bytes_each > remaining())
    fail_at(at, "truncated", std::string(what) + " is " + std::to_string(n) + ", more than the remaining " +
                                 std::to_string(remaining()) + " bytes can hold");
  return n;
}

}  // namespace detail

uint32_t crc32(std::span<const uint8_t> bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths; feed large inputs in pieces.
  size_t off = 0;
  while (off < bytes.size()) {
    uInt n = uInt(std::min<size_t>(bytes.size() - off, 1u << 30));
    crc = ::crc32(crc, bytes.data() + off, n);
    off += n;
  }
  return uint32_t(crc);
}

std::string_view section_name(uint32_t id) {
  switch (SectionId(id)) {
    case SectionId::Constants: return "CONSTANTS";
    case SectionId::Bindings: return "BINDINGS";
    case SectionId::Host: return "HOST";
    case SectionId::Layout: return "LAYOUT";
    case SectionId::Code: return "CODE";
    case SectionId::Debug: return "DEBUG";
  }
  return "unknown";
}

namespace {

using detail::ByteCursor;
using detail::ProgramContext;

constexpr uint8_t kMagic[4] = {0x00, 0x73, 0x6D, 0x62};
constexpr uint32_t kFixedHeaderBytes = 24;

struct Header {
  SmbHeaderInfo info;
  uint32_t flags = 0, header_size = 0, section_count = 0, crc = 0;
  size_t features_at = 0;
};

// Reads the fixed header and the producer; these keep their layout in every
// format version, so a refusal of a newer file can still name its producer.
Header read_header_fields(std::span<const uint8_t> bytes, const ReadOptions& o, ByteCursor& c) {
  Header h;
  c.need(kFixedHeaderBytes, "the fixed header");
  if (!std::equal(kMagic, kMagic + 4, bytes.begin()))
    c.fail("bad-magic", "not a SMASH artifact: the file does not start with the bytes 00 73 6D 62 (\"\\0smb\")");
  c.u32("magic");
  h.info.major = c.u16("major version");
  h.info.minor = c.u16("minor version");
  h.flags = c.u32("flags");
  size_t size_at = c.pos();
  h.header_size = c.u32("header size");
  h.section_count = c.u32("section count");
  h.crc = c.u32("header checksum");
  if (h.header_size < kFixedHeaderBytes || h.header_size % 4 != 0 || h.header_size > bytes.size())
    c.fail_at(size_at, "header-size", "header size " + std::to_string(h.header_size) +
                                          " is invalid: it must be a multiple of 4, at least 24, and within the file (" +
                                          std::to_string(bytes.size()) + " bytes); the file is truncated or corrupt");
  ByteCursor hc(bytes, c.pos(), h.header_size, o.source_name, "header");
  h.info.producer.name = hc.string("producer name", o.limits);
  h.info.producer.version = hc.string("producer version", o.limits);
  h.features_at = hc.pos();
  // Past the producer, the header's layout belongs to the major version.
  if (h.info.major != kFormatMajor) return h;
  uint32_t nf = hc.count("feature count", 4, 64);
  for (uint32_t i = 0; i < nf; ++i) h.info.features.push_back(hc.string("feature name", o.limits));
  for (size_t i = hc.pos(); i < h.header_size; ++i)
    if (bytes[i] != 0) hc.fail_at(i, "nonzero-padding", "header padding is not zero");
  c = ByteCursor(bytes, h.header_size, bytes.size(), o.source_name, "");
  return h;
}

std::string produced_by(const SmbHeaderInfo& h) {
  return "produced by " + h.producer.name + " " + h.producer.version;
}

void check_header(std::span<const uint8_t> bytes, const Header& h, const ByteCursor& at0) {
  if (h.info.major != kFormatMajor)
    at0.fail_at(4, "unsupported-version",
                "format version " + std::to_string(h.info.major) + "." + std::to_string(h.info.minor) + " (" +
                    produced_by(h.info) + ") is not readable by this reader, which reads " +
                    std::to_string(kFormatMajor) + ".x; " +
                    (h.info.major > kFormatMajor ? "upgrade the runtime" : "rebuild the artifact with this shc"));
  std::vector<uint8_t> copy(bytes.begin(), bytes.begin() + h.header_size);
  std::fill(copy.begin() + 20, copy.begin() + 24, uint8_t(0));
  if (crc32(copy) != h.crc)
    at0.fail_at(20, "header-checksum", "header checksum does not match its contents: the file is corrupt");
  if (h.flags != 0)
    at0.fail_at(8, "header-flags", "reserved header flags are set (" + detail::hex_offset(h.flags) + ")");
  for (const std::string& f : h.info.features)
    if (!feature_from_name(f))
      at0.fail_at(h.features_at, "unknown-feature",
                  "needs feature '" + f + "', which this runtime does not know; " + produced_by(h.info) +
                      ": upgrade the runtime");
}

Instruction read_instruction(ByteCursor& c, const ProgramContext& ctx) {
  size_t at = c.pos();
  uint32_t w0 = c.u32("instruction");
  const OpInfo* info = find_op(uint8_t(w0 & 0xFF));
  if (!info) c.fail_at(at, "unknown-opcode", "unknown opcode " + detail::hex_offset(w0 & 0xFF));
  uint32_t words = (w0 >> 8) & 0xFF;
  if (words != info->word_count())
    c.fail_at(at, "instruction-words", std::string(info->mnemonic) + " is " + std::to_string(info->word_count()) +
                                           " words long, but its word count field says " + std::to_string(words));
  if (w0 & encoding::kWord0Reserved) c.fail_at(at, "reserved-bits", "reserved bits 24-31 of word 0 are set");
  c.need(4 * (words - 1), "instruction operands");
  Instruction ins;
  ins.op = info->opcode;
  ins.control = uint8_t((w0 >> 16) & 0xFF);
  int s = 0;
  for (int i = 0; i < info->operand_count; ++i) {
    size_t op_at = c.pos();
    uint32_t w = c.u32("operand");
    uint32_t file = (w >> encoding::kFileShift) & encoding::kFileMask;
    if (file >= uint32_t(kRegFileCount))
      c.fail_at(op_at, "operand-file", "operand names register file " + std::to_string(file) + ", which does not exist");
    OperandKind k = info->operands[i];
    if (k == OperandKind::Dst || k == OperandKind::MatDst) {
      if (w & encoding::kDstReserved) c.fail_at(op_at, "reserved-bits", "reserved bits of a destination operand are set");
      ins.dst = {RegFile(file), uint16_t(w & encoding::kIndexMask), uint8_t((w >> encoding::kMaskShift) & 0xF)};
    } else {
      if (w & encoding::kSrcReserved) c.fail_at(op_at, "reserved-bits", "reserved bits of a source operand are set");
      ins.src[s++] = {RegFile(file), uint16_t(w & encoding::kIndexMask), uint8_t((w >> encoding::kSwizzleShift) & 0xFF),
                      (w & encoding::kNegateBit) != 0, (w & encoding::kAbsBit) != 0};
    }
  }
  detail::validate_instruction(ins, ctx, c, at);
  return ins;
}

Program read_program(ByteCursor& c, ProgramContext ctx, const Limits& limits) {
  Program p;
  size_t temps_at = c.pos();
  p.temp_count = c.u32("temporary count");
  if (p.temp_count > limits.max_temps)
    c.fail_at(temps_at, "limit-exceeded", "the program declares " + std::to_string(p.temp_count) +
                                              " temporaries; the limit is " + std::to_string(limits.max_temps));
  ctx.temps = p.temp_count;
  uint32_t n = c.count("instruction count", 4, limits.max_instructions);
  p.code.reserve(n);
  detail::ControlFlowChecker flow;
  std::string section = c.section();
  for (uint32_t i = 0; i < n; ++i) {
    c.set_section(section + ", instruction " + std::to_string(i));
    size_t at = c.pos();
    p.code.push_back(read_instruction(c, ctx));
    flow.step(p.code.back(), c, at);
  }
  c.set_section(section);
  flow.finish(c);
  return p;
}

PacketLayout read_layout(ByteCursor& c, const Limits& limits, const char* which) {
  PacketLayout layout;
  size_t at = c.pos();
  uint32_t n = c.count(which, 8, kMaxPacketWords);
  for (uint32_t i = 0; i < n; ++i) {
    size_t p_at = c.pos();
    ParamDecl p;
    uint8_t semantic = c.u8("semantic"), storage = c.u8("storage");
    p.components = c.u8("components");
    uint8_t flags = c.u8("parameter flags");
    p.name = c.string("parameter name", limits);
    if (semantic >= kSemanticCount) c.fail_at(p_at, "layout-semantic", "unknown semantic " + std::to_string(semantic));
    if (storage >= kStorageCount) c.fail_at(p_at + 1, "layout-storage", "unknown storage " + std::to_string(storage));
    if (flags > 1) c.fail_at(p_at + 3, "layout-flags", "reserved parameter flags are set");
    p.semantic = Semantic(semantic);
    p.storage = Storage(storage);
    p.normalized = (flags & 1) == 0;
    if (!p.normalized && p.storage == Storage::F32)
      c.fail_at(p_at + 3, "layout-flags", "parameter '" + p.name + "' is f32 but marked integer (flag bit 0)");
    detail::validate_param(p, c, p_at);
    layout.params.push_back(std::move(p));
  }
  detail::validate_layout(layout, c, at);
  return layout;
}

// The order known sections must come in; levels repeat LAYOUT, CODE.
enum class Stage { Start, Constants, Bindings, Host, Layout, Code, Debug };

}  // namespace

SmbHeaderInfo read_smb_header(std::span<const uint8_t> bytes, const ReadOptions& options) {
  ByteCursor c(bytes, 0, bytes.size(), options.source_name, "header");
  return read_header_fields(bytes, options, c).info;
}

Module read_smb(std::span<const uint8_t> bytes, const ReadOptions& o) {
  const Limits& limits = o.limits;
  ByteCursor c(bytes, 0, bytes.size(), o.source_name, "header");
  if (bytes.size() > limits.max_file_bytes)
    c.fail_at(0, "limit-exceeded", "the file is " + std::to_string(bytes.size()) + " bytes; the limit is " +
                                       std::to_string(limits.max_file_bytes));
  ByteCursor at0 = c;
  Header h = read_header_fields(bytes, o, c);
  check_header(bytes, h, at0);

  Module m;
  m.producer = h.info.producer;
  Stage stage = Stage::Start;
  size_t level1_layout_at = 0;
  for (uint32_t si = 0; si < h.section_count; ++si) {
    c.set_section("section " + std::to_string(si) + " header");
    size_t sec_at = c.pos();
    uint32_t id = c.u32("section id");
    uint32_t size = c.u32("section size");
    uint32_t crc = c.u32("section checksum");
    if (size % 4 != 0) c.fail_at(sec_at + 4, "section-size", "section size " + std::to_string(size) + " is not a multiple of 4");
    if (size > limits.max_section_bytes)
      c.fail_at(sec_at + 4, "limit-exceeded", "section size " + std::to_string(size) + " exceeds the limit of " +
                                                  std::to_string(limits.max_section_bytes) + " bytes");
    if (size > c.remaining())
      c.fail_at(sec_at + 4, "section-overrun", "section of " + std::to_string(size) + " bytes runs past the end of the file (" +
                                                   std::to_string(c.remaining()) + " bytes left)");
    size_t begin = c.pos(), end = begin + size;
    if (crc32(bytes.subspan(begin, size)) != crc)
      c.fail_at(sec_at + 8, "section-checksum",
                std::string(section_name(id)) + " section checksum does not match its contents: the file is corrupt");
    ByteCursor s(bytes, begin, end, o.source_name, "section " + std::string(section_name(id)));
    auto expect = [&](Stage required, const char* after) {
      if (stage != required)
        c.fail_at(sec_at, "section-order",
                  std::string(section_name(id)) + " section must come after " + after);
    };
    switch (SectionId(id)) {
      case SectionId::Constants: {
        expect(Stage::Start, "the header, first of all sections");
        uint32_t n = s.count("constant count", 16, limits.max_constants);
        m.constants.resize(n);
        for (Vec4& v : m.constants)
          for (float& f : v) f = s.f32("constant");
        stage = Stage::Constants;
        break;
      }
      case SectionId::Bindings: {
        expect(Stage::Constants, "CONSTANTS");
        uint32_t na = s.count("attribute count", 12, limits.max_attributes);
        for (uint32_t i = 0; i < na; ++i) {
          size_t a_at = s.pos();
          AttributeBinding a;
          a.name = s.string("attribute name", limits);
          size_t k_at = s.pos();
          uint8_t kind = s.u8("attribute kind"), semantic = s.u8("attribute semantic");
          a.components = s.u8("attribute components");
          uint8_t flags = s.u8("attribute flags");
          a.slot = s.u32("attribute slot");
          if (kind >= kAttributeKindCount) s.fail_at(k_at, "attribute-kind", "unknown attribute kind " + std::to_string(kind));
          if (semantic >= kSemanticCount) s.fail_at(k_at + 1, "attribute-semantic", "unknown semantic " + std::to_string(semantic));
          if (flags > 1) s.fail_at(k_at + 3, "attribute-flags", "reserved attribute flags are set");
          a.kind = AttributeKind(kind);
          a.semantic = Semantic(semantic);
          a.hidden = flags & 1;
          detail::validate_attribute(a, uint32_t(m.constants.size()), m.attributes, s, a_at);
          m.attributes.push_back(std::move(a));
        }
        uint32_t nt = s.count("texture count", 12, limits.max_texture_units);
        for (uint32_t i = 0; i < nt; ++i) {
          size_t t_at = s.pos();
          TextureBinding t;
          t.name = s.string("texture name", limits);
          t.unit = s.u32("texture unit");
          size_t tg_at = s.pos();
          uint8_t target = s.u8("texture target");
          t.channels = s.u8("texture channels");
          if (s.u16("texture reserved") != 0) s.fail_at(tg_at + 2, "reserved-bits", "reserved texture field is not zero");
          if (target >= kTextureTargetCount) s.fail_at(tg_at, "texture-target", "unknown texture target " + std::to_string(target));
          t.target = TextureTarget(target);
          detail::validate_texture(t, limits, m.textures, s, t_at);
          m.textures.push_back(std::move(t));
        }
        stage = Stage::Bindings;
        break;
      }
      case SectionId::Host: {
        expect(Stage::Bindings, "BINDINGS");
        ProgramContext ctx;
        ctx.host = true;
        ctx.constants = uint32_t(m.constants.size());
        ctx.attributes = &m.attributes;
        ctx.textures = &m.textures;
        m.host = read_program(s, ctx, limits);
        stage = Stage::Host;
        break;
      }
      case SectionId::Layout: {
        if (stage != Stage::Host && stage != Stage::Code) expect(Stage::Host, "HOST or a level's CODE");
        size_t l_at = s.pos();
        Level l;
        l.level = s.u32("level");
        s.set_section("section LAYOUT level " + std::to_string(l.level));
        if (l.level != m.levels.size())
          s.fail_at(l_at, "level-order", "LAYOUT of level " + std::to_string(l.level) + " where level " +
                                             std::to_string(m.levels.size()) + " was expected (levels ascend from 0)");
        if (l.level >= kMaxLevels)
          s.fail_at(l_at, "level-count", "level " + std::to_string(l.level) + " is beyond the " +
                                             std::to_string(kMaxLevels) + " levels of format 1 (vertex, fragment)");
        l.inputs = read_layout(s, limits, "input count");
        l.outputs = read_layout(s, limits, "output count");
        if (l.level == 1) level1_layout_at = l_at;
        m.levels.push_back(std::move(l));
        stage = Stage::Layout;
        break;
      }
      case SectionId::Code: {
        expect(Stage::Layout, "its level's LAYOUT");
        size_t l_at = s.pos();
        Level& l = m.levels.back();
        uint32_t level = s.u32("level");
        if (level != l.level)
          s.fail_at(l_at, "level-order", "CODE of level " + std::to_string(level) + " follows the LAYOUT of level " +
                                             std::to_string(l.level));
        s.set_section("section CODE level " + std::to_string(level));
        ProgramContext ctx;
        ctx.level = level;
        ctx.inputs = uint32_t(l.inputs.params.size());
        ctx.outputs = uint32_t(l.outputs.params.size());
        ctx.constants = uint32_t(m.constants.size());
        ctx.textures = &m.textures;
        ctx.attributes = &m.attributes;
        l.program = read_program(s, ctx, limits);
        stage = Stage::Code;
        break;
      }
      case SectionId::Debug: {
        expect(Stage::Code, "the last level's CODE");
        DebugInfo d;
        uint32_t nf = s.count("debug file count", 4, limits.max_debug_entries);
        for (uint32_t i = 0; i < nf; ++i) d.files.push_back(s.string("debug file name", limits));
        uint32_t ne = s.count("debug entry count", 16, limits.max_debug_entries);
        size_t entries_at = s.pos();
        d.locations.resize(ne);
        for (DebugLocation& l : d.locations) {
          l.level = s.u32("debug level");
          l.instruction = s.u32("debug instruction");
          l.file = s.u32("debug file");
          l.line = s.u32("debug line");
        }
        detail::validate_debug(d, m, s, entries_at);
        m.debug = std::move(d);
        stage = Stage::Debug;
        break;
      }
      default:
        if (h.info.minor > kFormatMinor) break;  // a newer minor version's section: skip it
        c.fail_at(sec_at, "unknown-section",
                  "unknown section id " + std::to_string(id) + " in a version " + std::to_string(h.info.major) + "." +
                      std::to_string(h.info.minor) + " file");
    }
    bool known = id >= uint32_t(SectionId::Constants) && id <= uint32_t(SectionId::Debug);
    if (known && s.remaining()) s.fail("section-trailing", "the section has bytes after its contents");
    c = ByteCursor(bytes, end, bytes.size(), o.source_name, "");
  }
  if (c.remaining())
    c.fail("trailing-bytes", std::to_string(c.remaining()) + " bytes follow the last of the " +
                                 std::to_string(h.section_count) + " sections the header announces");
  c.set_section("");
  if (stage < Stage::Host)
    c.fail_at(16, "section-missing", "the file lacks the CONSTANTS, BINDINGS and HOST sections every artifact has");
  if (stage == Stage::Layout)
    c.fail_at(bytes.size(), "section-missing", "level " + std::to_string(m.levels.size() - 1) + " has a LAYOUT but no CODE");
  if (m.levels.empty()) c.fail_at(16, "level-count", "the artifact has no pipeline level");
  if (m.levels.size() == 2) {
    ByteCursor lc(bytes, level1_layout_at, bytes.size(), o.source_name, "section LAYOUT level 1");
    detail::validate_level_interface(m.levels[0], m.levels[1], lc, level1_layout_at);
  }
  // [feature-mismatch] the header lists exactly what the code needs
  std::vector<std::string> needed;
  for (Feature f : required_features(m)) needed.emplace_back(feature_name(f));
  if (needed != h.info.features) {
    std::string list;
    for (const std::string& f : needed) list += (list.empty() ? "" : ", ") + f;
    at0.fail_at(h.features_at, "feature-mismatch",
                "the header's feature list does not match what the code uses (" + (list.empty() ? "none" : list) + ")");
  }
  return m;
}

}  // namespace formats
