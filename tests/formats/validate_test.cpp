// The .smb validator, one rule at a time.
//
// (a) tests/error/*.sasm: text programs the assembler accepts but the reader
//     (and so the writer) must refuse; each names its rule on its first line
//     ("; expect: RULE").
// (b) byte-level cases for what the text form cannot express: a valid file
//     is patched and its checksums recomputed, so the intended rule fires and
//     not a checksum; each case also checks the byte offset the error names.
// (c) a guard that greps the reader and the validator for every rule id they
//     can raise and fails if one is covered by neither (a) nor (b).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "formats/error.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "test_util.h"

using namespace formats;
using test_util::source_path;

namespace {

// ------------------------------------------------------------------ helpers

using Bytes = std::vector<uint8_t>;

uint32_t get32(const Bytes& b, size_t at) {
  return uint32_t(b.at(at)) | (uint32_t(b.at(at + 1)) << 8) | (uint32_t(b.at(at + 2)) << 16) |
         (uint32_t(b.at(at + 3)) << 24);
}
void put32(Bytes& b, size_t at, uint32_t v) {
  for (size_t i = 0; i < 4; ++i) b.at(at + i) = uint8_t(v >> (8 * i));
}
void put16(Bytes& b, size_t at, uint16_t v) {
  b.at(at) = uint8_t(v);
  b.at(at + 1) = uint8_t(v >> 8);
}
void append32(Bytes& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
}
void append_string(Bytes& b, const std::string& s) {
  append32(b, uint32_t(s.size()));
  b.insert(b.end(), s.begin(), s.end());
  while (b.size() % 4) b.push_back(0);
}

uint32_t header_size(const Bytes& b) { return get32(b, 12); }
uint32_t section_count(const Bytes& b) { return get32(b, 16); }

// One section of a well-formed file: `at` is its 12-byte header (id, size,
// CRC), `payload` the first byte of its contents.
struct Section {
  uint32_t id = 0, size = 0;
  size_t at = 0, payload = 0;
  size_t end() const { return payload + size; }
};

std::vector<Section> sections(const Bytes& b) {
  std::vector<Section> out;
  size_t at = header_size(b);
  for (uint32_t i = 0; i < section_count(b); ++i) {
    Section s;
    s.at = at;
    s.id = get32(b, at);
    s.size = get32(b, at + 4);
    s.payload = at + 12;
    out.push_back(s);
    at = s.end();
  }
  return out;
}

// The nth section with the given id (levels repeat LAYOUT and CODE).
Section section(const Bytes& b, SectionId id, int nth = 0) {
  for (const Section& s : sections(b))
    if (s.id == uint32_t(id) && nth-- == 0) return s;
  ADD_FAILURE() << "no section " << section_name(uint32_t(id));
  return {};
}

void fix_section_crc(Bytes& b, const Section& s) {
  put32(b, s.at + 8, crc32(std::span<const uint8_t>(b).subspan(s.payload, s.size)));
}
void fix_header_crc(Bytes& b) {
  Bytes copy(b.begin(), b.begin() + header_size(b));
  std::fill(copy.begin() + 20, copy.begin() + 24, uint8_t(0));
  put32(b, 20, crc32(copy));
}

// The header's fields, to rebuild it with other contents (smb_write.cpp has
// the layout): magic, major, minor, flags, header size, section count, CRC,
// producer name and version, feature count and names, zero padding.
struct HeaderFields {
  uint16_t major = kFormatMajor, minor = kFormatMinor;
  uint32_t flags = 0;
  uint32_t sections = 0;
  Producer producer;
  std::vector<std::string> features;
  Bytes padding;  // appended after the features, inside the header
};

HeaderFields header_fields(const Bytes& b) {
  SmbHeaderInfo info = read_smb_header(b);
  HeaderFields h;
  h.major = info.major;
  h.minor = info.minor;
  h.flags = get32(b, 8);
  h.sections = section_count(b);
  h.producer = info.producer;
  h.features = info.features;
  return h;
}

// The file with its header replaced by one serialized from h (CRC correct).
Bytes with_header(const Bytes& b, const HeaderFields& h) {
  Bytes out = {0x00, 0x73, 0x6D, 0x62};
  out.push_back(uint8_t(h.major));
  out.push_back(uint8_t(h.major >> 8));
  out.push_back(uint8_t(h.minor));
  out.push_back(uint8_t(h.minor >> 8));
  append32(out, h.flags);
  append32(out, 0);  // header size
  append32(out, h.sections);
  append32(out, 0);  // CRC
  append_string(out, h.producer.name);
  append_string(out, h.producer.version);
  append32(out, uint32_t(h.features.size()));
  for (const std::string& f : h.features) append_string(out, f);
  out.insert(out.end(), h.padding.begin(), h.padding.end());
  put32(out, 12, uint32_t(out.size()));
  fix_header_crc(out);
  out.insert(out.end(), b.begin() + header_size(b), b.end());
  return out;
}

// Where the feature count lies: after the producer name and version.
size_t features_at(const Bytes& b) {
  size_t at = 24;
  for (int i = 0; i < 2; ++i) at += 4 + ((size_t(get32(b, at)) + 3) & ~size_t(3));
  return at;
}

// Appends a section (id, payload) to the file and updates the header.
Bytes append_section(Bytes b, uint32_t id, const Bytes& payload) {
  append32(b, id);
  append32(b, uint32_t(payload.size()));
  append32(b, crc32(payload));
  b.insert(b.end(), payload.begin(), payload.end());
  put32(b, 16, section_count(b) + 1);
  fix_header_crc(b);
  return b;
}

// The byte offset a FormatError names ("...: byte 0x1c (section ...)").
std::optional<size_t> error_offset(const FormatError& e) {
  const std::string& where = e.where();
  size_t at = where.find("byte 0x");
  if (at == std::string::npos) return std::nullopt;
  at += 7;
  size_t end = where.find_first_not_of("0123456789abcdef", at);
  if (end == at) return std::nullopt;
  return size_t(std::stoull(where.substr(at, end - at), nullptr, 16));
}

std::string hex(size_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%zx", v);
  return buf;
}

FormatError read_error(const Bytes& b, const ReadOptions& o = {}) {
  return test_util::expect_format_error([&] { read_smb(b, o); });
}

// Reading b must fail with `rule`, naming byte `offset` when given.
FormatError expect_rule(const Bytes& b, const std::string& rule, std::optional<size_t> offset,
                        const ReadOptions& o = {}) {
  FormatError e = read_error(b, o);
  EXPECT_EQ(e.rule(), rule) << e.what();
  std::optional<size_t> at = error_offset(e);
  EXPECT_TRUE(at.has_value()) << "the message names no byte offset: " << e.what();
  if (offset && at) {
    EXPECT_EQ(hex(*at), hex(*offset)) << e.what();
  }
  return e;
}

// Writing m must fail with `rule` (write_smb validates its own output).
FormatError expect_write_rule(const Module& m, const std::string& rule) {
  FormatError e = test_util::expect_format_error([&] { write_smb(m); });
  EXPECT_EQ(e.rule(), rule) << e.what();
  EXPECT_NE(std::string(e.what()).find("byte 0x"), std::string::npos) << e.what();
  return e;
}

// A small valid module with one of everything the byte cases patch: an
// attribute, a texture, a level-0 ADD, a level-1 TEX. Its bytes, relative to
// each section's payload (strings are a u32 length and zero-padded bytes):
//   BINDINGS  +0 attribute count, +4 "scale" (len, 8 bytes), +16 kind,
//             +17 semantic, +18 components, +19 flags, +20 slot,
//             +24 texture count, +28 "tex" (len, 4 bytes), +36 unit,
//             +40 target, +41 channels, +42 reserved u16
//   LAYOUT 0  +0 level, +4 input count, +8 semantic, +9 storage,
//             +10 components, +11 flags, +12 "pm", +20 output count ...
//   CODE 0    +0 level, +4 temps, +8 count, +12 ADD word 0, +16 dst,
//             +20 src a, +24 src b, +28 MOV word 0, +32 dst, +36 src
//   CODE 1    +12 TEX word 0, +16 dst, +20 coordinate, +24 unit, +28 MOV...
constexpr const char* kBase = R"(.smash 1.0
.producer "validate_test" "7"
.const c0 0 0 0 1
.attribute "scale" tuple param 4 c0
.texture "tex" 2D 4 t0

.host temps 0

.level 0 temps 1
.input "pm" point f32x4
.output "pd" point f32x4
  ADD r0, i0, c0
  MOV o0, r0

.level 1 temps 1
.input "pdz" param f32x1
.input "pdxy" param u16x2 int
.output "fc" color f32x4
.output "fpdz" param f32x1
.output "fpdxy" param u16x2 int
  TEX.2D r0, c0, t0
  MOV o0, r0
  MOV o1.x, i0
  MOV o2.xy, i1
)";

constexpr const char* kDebugTail = R"(
.debug
.debug.file "shader.cpp"
.debug.line 0 0 0 10
.debug.line 1 0 0 11
)";

Module base_module() { return assemble(kBase, "kBase"); }
Bytes base_bytes() { return write_smb(base_module()); }
Module example(const std::string& name) {
  std::string path = source_path("examples/asm/" + name + ".sasm");
  return assemble(test_util::read_text(path), path);
}

// Offsets of the base module's fields.
constexpr size_t kAttrName = 4, kAttrKind = 16, kTexCount = 24, kTexTarget = 40, kTexReserved = 42;
constexpr size_t kParam0 = 8, kIns0 = 12;

// Every rule the byte-level cases below check; the coverage guard adds the
// rules of tests/error/*.sasm.
const std::set<std::string> kCraftedRules = {
    "bad-magic", "unsupported-version", "header-flags", "header-size", "header-checksum", "nonzero-padding",
    "string-length", "string-nul", "unknown-feature", "feature-mismatch", "limit-exceeded", "truncated",
    "section-checksum", "section-size", "section-overrun", "section-order", "section-missing",
    "unknown-section", "section-trailing", "trailing-bytes", "unknown-opcode", "instruction-words",
    "reserved-bits", "control-field", "write-mask-empty", "operand-file", "operand-modifier",
    "texture-target-mismatch", "layout-semantic", "layout-storage", "layout-flags", "layout-components",
    "attribute-kind", "attribute-semantic", "attribute-flags", "texture-target", "level-order", "level-count",
    "texture-unit-bound", "texture-channels", "debug-reference",
};

// ------------------------------------------------------ (a) tests/error/*.sasm

struct ErrorCase {
  std::string path, rule, why;
};
void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.path << " (expect " << c.rule << ")"; }

std::vector<ErrorCase> error_cases() {
  std::vector<ErrorCase> out;
  for (const std::string& path : test_util::files_in(source_path("tests/error"), ".sasm")) {
    std::string text = test_util::read_text(path);
    ErrorCase c{path, "", ""};
    // "; expect: RULE" on the first line, an optional "; why" on the second.
    const std::string prefix = "; expect: ";
    if (text.rfind(prefix, 0) == 0) {
      size_t eol = text.find('\n');
      c.rule = text.substr(prefix.size(), eol - prefix.size());
      while (!c.rule.empty() && (c.rule.back() == ' ' || c.rule.back() == '\r')) c.rule.pop_back();
      if (c.rule.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos) c.rule.clear();
      if (eol != std::string::npos && text.compare(eol + 1, 2, "; ") == 0)
        c.why = text.substr(eol + 3, text.find('\n', eol + 1) - eol - 3);
    }
    out.push_back(c);
  }
  return out;
}

std::string case_name(const testing::TestParamInfo<ErrorCase>& info) {
  std::string n = std::filesystem::path(info.param.path).stem().string();
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

class ErrorFile : public testing::TestWithParam<ErrorCase> {};

TEST_P(ErrorFile, IsRefusedWithItsRule) {
  const ErrorCase& c = GetParam();
  ASSERT_FALSE(c.rule.empty()) << c.path << " must start with '; expect: RULE-ID'";
  Module m;
  try {
    m = assemble(test_util::read_text(c.path), c.path);
  } catch (const FormatError& e) {
    FAIL() << "the assembler refuses " << c.path << " (error files must assemble): " << e.what();
  }
  Bytes b = encode_smb_unchecked(m);
  ReadOptions o;
  o.source_name = std::filesystem::path(c.path).filename().string();
  FormatError e = read_error(b, o);
  EXPECT_EQ(e.rule(), c.rule) << c.path << " (" << c.why << "): " << e.what();
  EXPECT_NE(std::string(e.what()).find("byte 0x"), std::string::npos) << "no byte offset: " << e.what();
  EXPECT_NE(std::string(e.what()).find(o.source_name), std::string::npos) << "no source name: " << e.what();
  EXPECT_NE(std::string(e.what()).find("[" + c.rule + "]"), std::string::npos) << e.what();

  FormatError w = test_util::expect_format_error([&] { write_smb(m); });
  EXPECT_EQ(w.rule(), c.rule) << "write_smb: " << w.what();
}

INSTANTIATE_TEST_SUITE_P(Error, ErrorFile, testing::ValuesIn(error_cases()), case_name);

TEST(ErrorFiles, ThereAreEnough) { EXPECT_GE(error_cases().size(), 60u); }

// The modules the byte cases start from are valid, so each patch below
// introduces exactly the violation it names.
TEST(Base, ModulesAreValid) {
  EXPECT_EQ(read_smb(base_bytes()), base_module());
  Module d = assemble(std::string(kBase) + kDebugTail);
  EXPECT_EQ(read_smb(write_smb(d)), d);
  for (const char* name : {"phong", "julia"}) EXPECT_EQ(read_smb(write_smb(example(name))), example(name));
  // The minimal module every tests/error file is a variation of.
  Module minimal = assemble(R"(.smash 1.0
.const c0 0 0 0 1
.host temps 0
.level 0 temps 1
.input "pm" point f32x4
.output "pd" point f32x4
  MOV o0, i0
.level 1 temps 1
.input "pdz" param f32x1
.input "pdxy" param u16x2 int
.output "fc" color f32x4
.output "fpdz" param f32x1
.output "fpdxy" param u16x2 int
  MOV o0, c0
  MOV o1.x, i0
  MOV o2.xy, i1
)");
  EXPECT_EQ(read_smb(write_smb(minimal)), minimal);
}

TEST(Base, HelpersFindTheLayout) {
  Bytes b = base_bytes();
  std::vector<Section> s = sections(b);
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s.back().end(), b.size());
  EXPECT_EQ(features_at(b), 52u);  // 24 + "validate_test" (4 + 16) + "7" (4 + 4)
  EXPECT_EQ(get32(b, features_at(b)), 0u);
  EXPECT_TRUE(with_header(b, header_fields(b)) == b);
  Section bind = section(b, SectionId::Bindings);
  EXPECT_EQ(get32(b, bind.payload + kTexCount), 1u);
  EXPECT_EQ(b[bind.payload + kTexTarget], uint8_t(TextureTarget::Tex2D));
  Section code0 = section(b, SectionId::Code, 0), code1 = section(b, SectionId::Code, 1);
  EXPECT_EQ(b[code0.payload + kIns0], uint8_t(Opcode::Add));
  EXPECT_EQ(b[code1.payload + kIns0], uint8_t(Opcode::Tex));
}

// ------------------------------------------------------------ (b) the header

TEST(Header, BadMagic) {
  Bytes b = base_bytes();
  b[1] = 'S';
  expect_rule(b, "bad-magic", 0);
  Bytes zeros(64, 0);
  expect_rule(zeros, "bad-magic", 0);
  Bytes text(kBase, kBase + 64);  // someone passed the text form
  expect_rule(text, "bad-magic", 0);
}

TEST(Header, ShorterThanTheFixedHeaderIsTruncated) {
  Bytes b = base_bytes();
  b.resize(23);
  expect_rule(b, "truncated", 0);
  expect_rule(Bytes{}, "truncated", 0);
}

TEST(Header, UnsupportedVersionNamesTheProducer) {
  Bytes b = base_bytes();
  put16(b, 4, 2);
  fix_header_crc(b);
  FormatError e = expect_rule(b, "unsupported-version", 4);
  EXPECT_NE(e.detail().find("2.0"), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find("produced by validate_test 7"), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find("upgrade the runtime"), std::string::npos) << e.what();
  // The fixed fields still read, so a tool can report on the file it refuses.
  SmbHeaderInfo h = read_smb_header(b);
  EXPECT_EQ(h.major, 2);
  EXPECT_EQ(h.producer.name, "validate_test");

  put16(b, 4, 0);
  fix_header_crc(b);
  e = expect_rule(b, "unsupported-version", 4);
  EXPECT_NE(e.detail().find("rebuild"), std::string::npos) << e.what();
  // The version is checked before the checksum: a newer file with a
  // different header layout is refused for its version, not as corrupt.
  put16(b, 4, 3);
  expect_rule(b, "unsupported-version", 4);
}

TEST(Header, Flags) {
  Bytes b = base_bytes();
  put32(b, 8, 1);
  fix_header_crc(b);
  expect_rule(b, "header-flags", 8);
  put32(b, 8, 0x80000000u);
  fix_header_crc(b);
  expect_rule(b, "header-flags", 8);
}

TEST(Header, Size) {
  Bytes good = base_bytes();
  for (uint32_t size : {0u, 20u, 22u, 53u, uint32_t(good.size() + 4), 0xFFFFFFFCu}) {
    SCOPED_TRACE(size);
    Bytes b = good;
    put32(b, 12, size);  // checked before the CRC, which it would invalidate
    expect_rule(b, "header-size", 12);
  }
}

TEST(Header, Checksum) {
  Bytes b = base_bytes();
  b[28] ^= 0x20;  // 'v' of the producer name
  expect_rule(b, "header-checksum", 20);
  b = base_bytes();
  b[21] ^= 1;  // the stored CRC itself
  expect_rule(b, "header-checksum", 20);
  b = base_bytes();
  put32(b, 16, section_count(b) + 1);  // the section count is covered too
  expect_rule(b, "header-checksum", 20);
}

TEST(Header, NonzeroPadding) {
  Bytes b = base_bytes();
  // "validate_test" is 13 bytes at 28..40; 41..43 pad it.
  b[42] = 1;
  fix_header_crc(b);
  expect_rule(b, "nonzero-padding", 42);
  // Padding after the feature list, inside the declared header size.
  HeaderFields h = header_fields(base_bytes());
  h.padding = {0, 0, 0, 0, 0, 9, 0, 0};
  b = with_header(base_bytes(), h);
  expect_rule(b, "nonzero-padding", 56 + 5);
  h.padding = {0, 0, 0, 0};  // zero padding is fine
  EXPECT_EQ(read_smb(with_header(base_bytes(), h)), base_module());
}

TEST(Header, StringLength) {
  Bytes b = base_bytes();
  put32(b, 24, 5000);  // over the default limit of 4096
  fix_header_crc(b);
  FormatError e = expect_rule(b, "string-length", 24);
  EXPECT_NE(e.detail().find("producer name"), std::string::npos) << e.what();
  put32(b, 24, 100);  // within the limit, but past the end of the header
  fix_header_crc(b);
  expect_rule(b, "string-length", 24);
  ReadOptions o;
  o.limits.max_string_bytes = 4;
  expect_rule(base_bytes(), "string-length", 24, o);
  // A producer name the writer would have to refuse.
  Module m = base_module();
  m.producer.name = std::string(5000, 'p');
  expect_write_rule(m, "string-length");
}

TEST(Header, StringNul) {
  Bytes b = base_bytes();
  b[30] = 0;  // "va\0idate_test"
  fix_header_crc(b);
  expect_rule(b, "string-nul", 24);
  Module m = base_module();
  m.producer.version = std::string("1\0", 2);
  expect_write_rule(m, "string-nul");
}

TEST(Header, UnknownFeature) {
  HeaderFields h = header_fields(base_bytes());
  h.features = {"teleportation"};
  Bytes b = with_header(base_bytes(), h);
  FormatError e = expect_rule(b, "unknown-feature", features_at(b));
  EXPECT_NE(e.detail().find("'teleportation'"), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find("produced by validate_test 7"), std::string::npos) << e.what();
  // "none" is the name of Feature::None, which is never a requirement.
  h.features = {"none"};
  expect_rule(with_header(base_bytes(), h), "unknown-feature", features_at(b));
}

TEST(Header, FeatureMismatch) {
  Bytes julia = write_smb(example("julia"));  // LOOP: needs "branching"
  HeaderFields h = header_fields(julia);
  ASSERT_EQ(h.features, std::vector<std::string>{"branching"});
  h.features = {};
  Bytes b = with_header(julia, h);
  FormatError e = expect_rule(b, "feature-mismatch", features_at(b));
  EXPECT_NE(e.detail().find("branching"), std::string::npos) << e.what();
  h.features = {"branching", "noise"};  // more than the code uses
  b = with_header(julia, h);
  expect_rule(b, "feature-mismatch", features_at(b));
  h.features = {"branching", "branching"};
  b = with_header(julia, h);
  expect_rule(b, "feature-mismatch", features_at(b));
  h = header_fields(base_bytes());
  h.features = {"kill"};
  b = with_header(base_bytes(), h);
  expect_rule(b, "feature-mismatch", features_at(b));
}

TEST(Header, TooManyFeatures) {
  HeaderFields h = header_fields(base_bytes());
  h.features.assign(65, "kill");
  Bytes b = with_header(base_bytes(), h);
  expect_rule(b, "limit-exceeded", features_at(b));
  // A feature count that the header cannot hold.
  b = base_bytes();
  put32(b, features_at(b), 2);
  fix_header_crc(b);
  expect_rule(b, "truncated", features_at(b));
}

// ---------------------------------------------------------- (b) the sections

TEST(Sections, Checksum) {
  Bytes b = base_bytes();
  Section code = section(b, SectionId::Code, 1);
  b[code.payload + 20] ^= 0x01;
  FormatError e = expect_rule(b, "section-checksum", code.at + 8);
  EXPECT_NE(e.detail().find("CODE"), std::string::npos) << e.what();
  b = base_bytes();
  b[code.at + 9] ^= 0x40;  // the stored checksum
  expect_rule(b, "section-checksum", code.at + 8);
}

TEST(Sections, Size) {
  Bytes b = base_bytes();
  Section host = section(b, SectionId::Host);
  put32(b, host.at + 4, host.size - 2);
  expect_rule(b, "section-size", host.at + 4);
}

TEST(Sections, Overrun) {
  Bytes b = base_bytes();
  Section code = section(b, SectionId::Code, 1);
  put32(b, code.at + 4, uint32_t(b.size() - code.payload + 4));
  expect_rule(b, "section-overrun", code.at + 4);
  b = base_bytes();
  Section consts = section(b, SectionId::Constants);
  put32(b, consts.at + 4, 0xFFFFFFF0u);
  ReadOptions o;
  o.limits.max_section_bytes = 0xFFFFFFFFu;
  expect_rule(b, "section-overrun", consts.at + 4, o);
  // A section header cut short.
  b.resize(consts.at + 6);
  put32(b, 16, 1);
  fix_header_crc(b);
  expect_rule(b, "truncated", consts.at + 4);
}

TEST(Sections, SizeLimit) {
  Bytes b = base_bytes();
  Section consts = section(b, SectionId::Constants);
  ReadOptions o;
  o.limits.max_section_bytes = 16;
  ASSERT_GT(consts.size, 16u);
  expect_rule(b, "limit-exceeded", consts.at + 4, o);
}

// Swaps sections i and j (whole, with their headers).
Bytes swap_sections(const Bytes& b, size_t i, size_t j) {
  std::vector<Section> s = sections(b);
  std::vector<Bytes> parts;
  for (const Section& x : s) parts.emplace_back(b.begin() + long(x.at), b.begin() + long(x.end()));
  std::swap(parts[i], parts[j]);
  Bytes out(b.begin(), b.begin() + header_size(b));
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

TEST(Sections, Order) {
  Bytes b = base_bytes();
  std::vector<Section> s = sections(b);
  // BINDINGS first.
  Bytes x = swap_sections(b, 0, 1);
  FormatError e = expect_rule(x, "section-order", header_size(b));
  EXPECT_NE(e.detail().find("BINDINGS"), std::string::npos) << e.what();
  // CODE before its LAYOUT: CODE 0 now sits where LAYOUT 0 was.
  x = swap_sections(b, 3, 4);
  expect_rule(x, "section-order", s[3].at);
  // HOST after a level.
  x = swap_sections(b, 2, 3);
  expect_rule(x, "section-order", s[2].at);
  // A repeated CONSTANTS section.
  x = b;
  x.insert(x.begin() + long(s[1].at), b.begin() + long(s[0].at), b.begin() + long(s[0].end()));
  put32(x, 16, section_count(b) + 1);
  fix_header_crc(x);
  expect_rule(x, "section-order", s[1].at);
  // DEBUG before the levels.
  Bytes d = write_smb(assemble(std::string(kBase) + kDebugTail));
  std::vector<Section> ds = sections(d);
  x = swap_sections(d, 6, 7);
  expect_rule(x, "section-order", ds[6].at);
}

// The file cut after `n` sections, the header announcing n.
Bytes keep_sections(const Bytes& b, uint32_t n) {
  Bytes out(b.begin(), b.begin() + long(n == 0 ? header_size(b) : sections(b)[n - 1].end()));
  put32(out, 16, n);
  fix_header_crc(out);
  return out;
}

TEST(Sections, Missing) {
  Bytes b = base_bytes();
  for (uint32_t n : {0u, 1u, 2u}) {
    SCOPED_TRACE(n);
    expect_rule(keep_sections(b, n), "section-missing", 16);
  }
  // A LAYOUT without its CODE: named at the end of the file.
  Bytes x = keep_sections(b, 6);
  expect_rule(x, "section-missing", x.size());
  x = keep_sections(b, 4);
  expect_rule(x, "section-missing", x.size());
  // CONSTANTS BINDINGS HOST and no level.
  x = keep_sections(b, 3);
  expect_rule(x, "level-count", 16);
}

TEST(Sections, UnknownSectionIsRefusedInA10File) {
  Bytes b = append_section(base_bytes(), 99, {1, 2, 3, 4});
  FormatError e = expect_rule(b, "unknown-section", base_bytes().size());
  EXPECT_NE(e.detail().find("99"), std::string::npos) << e.what();
  b = append_section(base_bytes(), 0, {});
  expect_rule(b, "unknown-section", base_bytes().size());
}

TEST(Sections, UnknownSectionIsSkippedInA11File) {
  Bytes good = base_bytes();
  Bytes b = append_section(good, 99, {1, 2, 3, 4, 5, 6, 7, 8});
  put16(b, 6, 1);  // minor version 1
  fix_header_crc(b);
  EXPECT_EQ(read_smb(b), base_module());
  // Also between two known sections.
  Section host = section(good, SectionId::Host);
  Bytes mid(good.begin(), good.begin() + long(host.end()));
  Bytes rest(good.begin() + long(host.end()), good.end());
  mid = append_section(mid, 1234, {0xAA, 0xBB, 0xCC, 0xDD});
  mid.insert(mid.end(), rest.begin(), rest.end());
  put32(mid, 16, section_count(good) + 1);
  put16(mid, 6, 1);
  fix_header_crc(mid);
  EXPECT_EQ(read_smb(mid), base_module());
  // Its checksum is still checked.
  mid[host.end() + 12] ^= 1;
  expect_rule(mid, "section-checksum", host.end() + 8);
}

TEST(Sections, Trailing) {
  Bytes good = base_bytes();
  Section host = section(good, SectionId::Host);
  Bytes b(good.begin(), good.begin() + long(host.end()));
  b.insert(b.end(), {0, 0, 0, 0});
  b.insert(b.end(), good.begin() + long(host.end()), good.end());
  put32(b, host.at + 4, host.size + 4);
  fix_section_crc(b, sections(b)[2]);
  FormatError e = expect_rule(b, "section-trailing", host.end());
  EXPECT_NE(e.where().find("HOST"), std::string::npos) << e.what();
}

TEST(Sections, TrailingBytes) {
  Bytes good = base_bytes();
  Bytes b = good;
  b.insert(b.end(), {0, 0, 0, 0});
  expect_rule(b, "trailing-bytes", good.size());
  b = good;
  b.push_back(0);
  expect_rule(b, "trailing-bytes", good.size());
  // The header announcing one section fewer leaves the last as trailing bytes.
  b = good;
  put32(b, 16, section_count(b) - 1);
  fix_header_crc(b);
  expect_rule(b, "trailing-bytes", sections(good).back().at);
}

TEST(Sections, Truncated) {
  Bytes good = base_bytes();
  Bytes b = good;
  b.resize(b.size() - 4);
  FormatError e = read_error(b);
  EXPECT_EQ(e.rule(), "section-overrun") << e.what();  // the last section's size says more
  // A count the section cannot hold.
  b = good;
  Section consts = section(b, SectionId::Constants);
  put32(b, consts.payload, 1000);
  fix_section_crc(b, consts);
  expect_rule(b, "truncated", consts.payload);
  b = good;
  Section code = section(b, SectionId::Code, 0);
  put32(b, code.payload + 8, 1000);
  fix_section_crc(b, code);
  expect_rule(b, "truncated", code.payload + 8);
  // A count it can hold at 4 bytes an instruction, but not the instructions.
  b = good;
  put32(b, code.payload + 8, 3);
  fix_section_crc(b, code);
  expect_rule(b, "truncated", code.end());
}

// ------------------------------------------------------ (b) the instructions

// The base file with byte `at` of section (id, nth) replaced, CRC fixed.
Bytes patch(SectionId id, int nth, size_t rel, uint8_t value, Bytes b = base_bytes()) {
  Section s = section(b, id, nth);
  b.at(s.payload + rel) = value;
  fix_section_crc(b, s);
  return b;
}
size_t offset(SectionId id, int nth, size_t rel) { return section(base_bytes(), id, nth).payload + rel; }

TEST(Instructions, UnknownOpcode) {
  for (uint8_t code : std::vector<uint8_t>{0x00, 0x2C, 0x2F, 0x35, 0xFF}) {
    SCOPED_TRACE(int(code));
    FormatError e = expect_rule(patch(SectionId::Code, 0, kIns0, code), "unknown-opcode", offset(SectionId::Code, 0, kIns0));
    EXPECT_NE(e.where().find("instruction 0"), std::string::npos) << e.what();
  }
  // The second instruction of level 1.
  expect_rule(patch(SectionId::Code, 1, 28, 0x7F), "unknown-opcode", offset(SectionId::Code, 1, 28));
}

TEST(Instructions, WordCount) {
  for (uint8_t words : std::vector<uint8_t>{0, 1, 3, 5, 255}) {
    SCOPED_TRACE(int(words));
    expect_rule(patch(SectionId::Code, 0, kIns0 + 1, words), "instruction-words", offset(SectionId::Code, 0, kIns0));
  }
}

TEST(Instructions, ReservedBits) {
  // Word 0, bits 24-31.
  expect_rule(patch(SectionId::Code, 0, kIns0 + 3, 0x80), "reserved-bits", offset(SectionId::Code, 0, kIns0));
  expect_rule(patch(SectionId::Code, 0, kIns0 + 3, 0x01), "reserved-bits", offset(SectionId::Code, 0, kIns0));
  // Destination: bits 24-31 and bit 19.
  Bytes b = base_bytes();
  size_t dst = offset(SectionId::Code, 0, 16);
  expect_rule(patch(SectionId::Code, 0, 16 + 3, 0x01), "reserved-bits", dst);
  expect_rule(patch(SectionId::Code, 0, 16 + 2, uint8_t(b[dst + 2] | 0x08)), "reserved-bits", dst);
  // Source: bits 30, 31 and 19.
  size_t src = offset(SectionId::Code, 0, 24);
  expect_rule(patch(SectionId::Code, 0, 24 + 3, uint8_t(b[src + 3] | 0x80)), "reserved-bits", src);
  expect_rule(patch(SectionId::Code, 0, 24 + 3, uint8_t(b[src + 3] | 0x40)), "reserved-bits", src);
  expect_rule(patch(SectionId::Code, 0, 24 + 2, uint8_t(b[src + 2] | 0x08)), "reserved-bits", src);
  // The reserved u16 of a texture binding.
  expect_rule(patch(SectionId::Bindings, 0, kTexReserved + 1, 1), "reserved-bits", offset(SectionId::Bindings, 0, kTexReserved));
}

TEST(Instructions, ControlField) {
  size_t tex = offset(SectionId::Code, 1, kIns0);
  // TEX target 7 (targets are 0..3).
  FormatError e = expect_rule(patch(SectionId::Code, 1, kIns0 + 2, 7), "control-field", tex);
  EXPECT_NE(e.detail().find("texture target 7"), std::string::npos) << e.what();
  expect_rule(patch(SectionId::Code, 1, kIns0 + 2, 4), "control-field", tex);
  // TXP with CUBE: TEX -> TXP (same operands), control 3.
  Bytes b = patch(SectionId::Code, 1, kIns0, uint8_t(Opcode::Txp));
  expect_rule(patch(SectionId::Code, 1, kIns0 + 2, 3, b), "control-field", tex);
  // NOISE dimension 0 and 4: MOV (DS) -> NOISE (DS).
  size_t mov = offset(SectionId::Code, 0, 28);
  b = patch(SectionId::Code, 0, 28, uint8_t(Opcode::Noise));
  e = expect_rule(b, "control-field", mov);
  EXPECT_NE(e.detail().find("dimension 0"), std::string::npos) << e.what();
  expect_rule(patch(SectionId::Code, 0, 28 + 2, 4, b), "control-field", mov);
  // Dimension 2 is valid, but the header does not list "noise".
  b = patch(SectionId::Code, 0, 28 + 2, 2, b);
  expect_rule(b, "feature-mismatch", features_at(b));
  // A control value on an opcode that takes none (ADD).
  expect_rule(patch(SectionId::Code, 0, kIns0 + 2, 1), "control-field", offset(SectionId::Code, 0, kIns0));
  expect_rule(patch(SectionId::Code, 0, 28 + 2, 0xFF), "control-field", mov);
}

TEST(Instructions, ControlFieldInModules) {
  Module m = base_module();
  m.levels[0].program.code[1] = {Opcode::Noise, 0, {RegFile::Output, 0, kFullMask}, {SrcOperand{RegFile::Temp, 0}}};
  expect_write_rule(m, "control-field");
  m.levels[0].program.code[1].control = 3;
  m.levels[0].program.code[1].dst.mask = 0x3;
  EXPECT_NO_THROW(write_smb(m));  // NOISE.3D is fine
  m = base_module();
  m.levels[1].program.code[0].op = Opcode::Txp;
  m.levels[1].program.code[0].control = uint8_t(TextureTarget::Cube);
  m.textures[0].target = TextureTarget::Cube;
  expect_write_rule(m, "control-field");
  m = base_module();
  m.levels[0].program.code[0].control = 2;
  expect_write_rule(m, "control-field");
}

TEST(Instructions, WriteMaskEmpty) {
  Bytes b = base_bytes();
  size_t dst = offset(SectionId::Code, 0, 16);
  expect_rule(patch(SectionId::Code, 0, 16 + 2, uint8_t(b[dst + 2] & 0x0F)), "write-mask-empty", dst);
  Module m = base_module();
  m.levels[1].program.code[2].dst.mask = 0;
  expect_write_rule(m, "write-mask-empty");
  // A matrix destination too (MMUL in the host program).
  m = example("julia");
  m.host.code[0].dst.mask = 0;
  expect_write_rule(m, "write-mask-empty");
}

TEST(Instructions, OperandFile) {
  Bytes b = base_bytes();
  size_t src = offset(SectionId::Code, 0, 20), dst = offset(SectionId::Code, 0, 16);
  for (uint8_t file : std::vector<uint8_t>{5, 6, 7}) {
    SCOPED_TRACE(int(file));
    FormatError e = expect_rule(patch(SectionId::Code, 0, 20 + 2, uint8_t((b[src + 2] & ~7) | file)), "operand-file", src);
    EXPECT_NE(e.detail().find("register file " + std::to_string(file)), std::string::npos) << e.what();
    expect_rule(patch(SectionId::Code, 0, 16 + 2, uint8_t((b[dst + 2] & ~7) | file)), "operand-file", dst);
  }
  // The texture operand of TEX names a temporary instead of a unit.
  size_t unit = offset(SectionId::Code, 1, 24);
  expect_rule(patch(SectionId::Code, 1, 24 + 2, uint8_t((b[unit + 2] & ~7) | 3)), "operand-file", unit);
  Module m = base_module();
  m.levels[1].program.code[0].src[1].file = RegFile::Constant;
  expect_write_rule(m, "operand-file");
}

TEST(Instructions, OperandModifier) {
  // The texture unit operand takes no negate, abs or swizzle.
  Bytes b = base_bytes();
  size_t unit = offset(SectionId::Code, 1, 24);
  expect_rule(patch(SectionId::Code, 1, 24 + 3, uint8_t(b[unit + 3] | 0x10)), "operand-modifier", unit);
  expect_rule(patch(SectionId::Code, 1, 24 + 3, uint8_t(b[unit + 3] | 0x20)), "operand-modifier", unit);
  expect_rule(patch(SectionId::Code, 1, 24 + 2, uint8_t(b[unit + 2] ^ 0x10)), "operand-modifier", unit);
  Module m = base_module();
  m.levels[1].program.code[0].src[1].swizzle = 0;
  expect_write_rule(m, "operand-modifier");
  // A matrix source with a swizzle, in bytes: julia's host MMUL c0, c4, c8.
  Bytes j = write_smb(example("julia"));
  Section host = section(j, SectionId::Host);
  size_t q0 = host.payload + 12, q1 = q0 + 8;
  j[q1 + 2] = uint8_t(j[q1 + 2] ^ 0x30);
  fix_section_crc(j, host);
  expect_rule(j, "operand-modifier", q1);
}

TEST(Instructions, TextureTargetMismatchInBytes) {
  // TEX.CUBE reading the 2D texture on t0.
  size_t unit = offset(SectionId::Code, 1, 24);
  FormatError e = expect_rule(patch(SectionId::Code, 1, kIns0 + 2, 3), "texture-target-mismatch", unit);
  EXPECT_NE(e.detail().find("'tex'"), std::string::npos) << e.what();
}

// ---------------------------------------------------------- (b) the layouts

TEST(Layouts, Fields) {
  size_t p = offset(SectionId::Layout, 0, kParam0);
  expect_rule(patch(SectionId::Layout, 0, kParam0, 6), "layout-semantic", p);
  expect_rule(patch(SectionId::Layout, 0, kParam0, 0xFF), "layout-semantic", p);
  expect_rule(patch(SectionId::Layout, 0, kParam0 + 1, 3), "layout-storage", p + 1);
  expect_rule(patch(SectionId::Layout, 0, kParam0 + 3, 2), "layout-flags", p + 3);
  FormatError e = expect_rule(patch(SectionId::Layout, 0, kParam0 + 3, 1), "layout-flags", p + 3);
  EXPECT_NE(e.detail().find("f32 but marked integer"), std::string::npos) << e.what();
  expect_rule(patch(SectionId::Layout, 0, kParam0 + 2, 0), "layout-components", p);
  expect_rule(patch(SectionId::Layout, 0, kParam0 + 2, 200), "layout-components", p);
  // u16 integer parameters are fine: level 1's "pdxy".
  Module m = base_module();
  EXPECT_FALSE(m.levels[1].inputs.params[1].normalized);
  // A parameter count over 255 (a packet's words).
  expect_rule(patch(SectionId::Layout, 0, 4 + 1, 1), "limit-exceeded", offset(SectionId::Layout, 0, 4));
  // The parameter name runs past the section.
  Bytes b = base_bytes();
  Section l = section(b, SectionId::Layout, 0);
  put32(b, l.payload + 12, 1000);
  fix_section_crc(b, l);
  expect_rule(b, "string-length", l.payload + 12);
}

TEST(Layouts, TooLongIsNamedAtTheLayout) {
  // 64 f32x4 inputs: 256 words; the error names the layout's input count.
  Module m = base_module();
  m.levels[0].inputs.params.assign(64, ParamDecl{"p", Semantic::Param, Storage::F32, 4, true});
  Bytes b = encode_smb_unchecked(m);
  Section l = section(b, SectionId::Layout, 0);
  expect_rule(b, "layout-too-long", l.payload + 4);
  // 255 f32x1 outputs fill the packet exactly: the layout itself is fine,
  // so the reader gets as far as the level interface.
  m = base_module();
  m.levels[1].outputs.params.insert(m.levels[1].outputs.params.begin(), 249,
                                    ParamDecl{"c", Semantic::Color, Storage::F32, 1, true});
  EXPECT_EQ(plan_layout(m.levels[1].outputs).words, 255u);
  EXPECT_NO_THROW(write_smb(m));
  m.levels[1].outputs.params[0].components = 2;  // 256 words
  b = encode_smb_unchecked(m);
  // LAYOUT 1: +0 level, +4 input count, +8 "pdz" (4 + 8 bytes), +20 "pdxy"
  // (4 + 8), +32 output count.
  expect_rule(b, "layout-too-long", section(b, SectionId::Layout, 1).payload + 32);
}

TEST(Layouts, Level) {
  FormatError e = expect_rule(patch(SectionId::Layout, 0, 0, 1), "level-order", offset(SectionId::Layout, 0, 0));
  EXPECT_NE(e.detail().find("level 0 was expected"), std::string::npos) << e.what();
  expect_rule(patch(SectionId::Code, 0, 0, 1), "level-order", offset(SectionId::Code, 0, 0));
  expect_rule(patch(SectionId::Layout, 1, 0, 0), "level-order", offset(SectionId::Layout, 1, 0));
  expect_rule(patch(SectionId::Code, 1, 0, 7), "level-order", offset(SectionId::Code, 1, 0));
  // A third level, appended as bytes: LAYOUT 1 and CODE 1 again, numbered 2.
  Bytes b = base_bytes();
  std::vector<Section> s = sections(b);
  for (size_t i : {5u, 6u}) {
    Bytes payload(b.begin() + long(s[i].payload), b.begin() + long(s[i].end()));
    put32(payload, 0, 2);
    b = append_section(b, s[i].id, payload);
  }
  expect_rule(b, "level-count", s.back().end() + 12);
}

// ---------------------------------------------------------- (b) the bindings

TEST(Bindings, AttributeFields) {
  size_t k = offset(SectionId::Bindings, 0, kAttrKind);
  expect_rule(patch(SectionId::Bindings, 0, kAttrKind, 4), "attribute-kind", k);
  expect_rule(patch(SectionId::Bindings, 0, kAttrKind + 1, 6), "attribute-semantic", k + 1);
  expect_rule(patch(SectionId::Bindings, 0, kAttrKind + 3, 2), "attribute-flags", k + 3);
  expect_rule(patch(SectionId::Bindings, 0, kAttrKind + 3, 0x80), "attribute-flags", k + 3);
  // Hidden (flag 1) is fine.
  Bytes b = patch(SectionId::Bindings, 0, kAttrKind + 3, 1);
  EXPECT_TRUE(read_smb(b).attributes[0].hidden);
  // The components byte goes through the same rule as the text form.
  expect_rule(patch(SectionId::Bindings, 0, kAttrKind + 2, 9), "attribute-components", offset(SectionId::Bindings, 0, kAttrName));
}

TEST(Bindings, Strings) {
  size_t name = offset(SectionId::Bindings, 0, kAttrName);
  expect_rule(patch(SectionId::Bindings, 0, kAttrName + 4 + 1, 0), "string-nul", name);
  expect_rule(patch(SectionId::Bindings, 0, kAttrName + 4 + 6, 0x20), "nonzero-padding", name + 4 + 6);
  Module m = base_module();
  m.textures[0].name = std::string("t\0x", 3);
  expect_write_rule(m, "string-nul");
}

TEST(Bindings, TextureFields) {
  size_t t = offset(SectionId::Bindings, 0, kTexTarget);
  expect_rule(patch(SectionId::Bindings, 0, kTexTarget, 4), "texture-target", t);
  expect_rule(patch(SectionId::Bindings, 0, kTexTarget, 0xFF), "texture-target", t);
  size_t tex = offset(SectionId::Bindings, 0, 28);
  expect_rule(patch(SectionId::Bindings, 0, kTexTarget + 1, 0), "texture-channels", tex);
  // The unit field is a u32: a unit far out of range.
  expect_rule(patch(SectionId::Bindings, 0, 36 + 3, 0x80), "texture-unit-bound", tex);
  ReadOptions o;
  o.limits.max_texture_units = 1;
  Module m = base_module();
  m.textures[0].unit = 1;
  m.levels[1].program.code[0].src[1].index = 1;
  expect_rule(write_smb(m), "texture-unit-bound", tex, o);
}

// ------------------------------------------------------------ (b) the debug

TEST(Debug, References) {
  std::string text = std::string(kBase) + kDebugTail;
  Bytes good = write_smb(assemble(text));
  Section d = section(good, SectionId::Debug);
  // +0 file count, +4 "shader.cpp" (4 + 12), +20 entry count, +24 entries.
  size_t entries = d.payload + 24;
  ASSERT_EQ(get32(good, d.payload + 20), 2u);
  struct Case {
    size_t field;  // 0 level, 4 instruction, 8 file
    uint32_t value;
  };
  for (Case c : {Case{0, 2}, Case{0, 0xFFFFFFFEu}, Case{4, 4}, Case{8, 1}}) {
    SCOPED_TRACE(c.field);
    Bytes b = good;
    put32(b, entries + 16 + c.field, c.value);  // the second entry
    fix_section_crc(b, d);
    expect_rule(b, "debug-reference", entries + 16);
  }
  // The host program's entries use level 0xFFFFFFFF; the host is empty.
  Bytes b = good;
  put32(b, entries, kHostLevel);
  fix_section_crc(b, d);
  expect_rule(b, "debug-reference", entries);
  // Too many entries for the limit, and for the section.
  ReadOptions o;
  o.limits.max_debug_entries = 1;
  expect_rule(good, "limit-exceeded", d.payload + 20, o);
  b = good;
  put32(b, d.payload + 20, 3);
  fix_section_crc(b, d);
  expect_rule(b, "truncated", d.payload + 20);
}

// ----------------------------------------------------------- (b) the limits

TEST(Limits, EachIsEnforcedWhereItsCountLies) {
  Bytes b = base_bytes();
  ReadOptions o;
  o.limits.max_file_bytes = b.size() - 1;
  expect_rule(b, "limit-exceeded", 0, o);
  o.limits.max_file_bytes = b.size();
  EXPECT_NO_THROW(read_smb(b, o));

  o = {};
  o.limits.max_temps = 0;  // the host has 0, level 0 has 1
  expect_rule(b, "limit-exceeded", offset(SectionId::Code, 0, 4), o);
  o = {};
  o.limits.max_instructions = 1;  // level 0 has 2
  expect_rule(b, "limit-exceeded", offset(SectionId::Code, 0, 8), o);
  o = {};
  o.limits.max_constants = 0;
  expect_rule(b, "limit-exceeded", offset(SectionId::Constants, 0, 0), o);
  o = {};
  o.limits.max_attributes = 0;
  expect_rule(b, "limit-exceeded", offset(SectionId::Bindings, 0, 0), o);
  o = {};
  o.limits.max_texture_units = 0;
  expect_rule(b, "limit-exceeded", offset(SectionId::Bindings, 0, kTexCount), o);
  // The default limits, from a Module: 33 textures.
  Module m = base_module();
  for (uint32_t i = 1; i <= 32; ++i) m.textures.push_back({"t" + std::to_string(i), i, TextureTarget::Tex2D, 4});
  expect_write_rule(m, "limit-exceeded");
  // 4096 temporaries are fine, 4097 are not.
  m = base_module();
  m.levels[0].program.temp_count = 4096;
  EXPECT_NO_THROW(write_smb(m));
  m.levels[0].program.temp_count = 4097;
  expect_write_rule(m, "limit-exceeded");
}

// ---------------------------------------------------- (c) the coverage guard

struct RuleUse {
  std::string file, rule;
  int line;
};

// The rule ids raised in one source text: the string literal given to
// fail(...) or as the second argument of fail_at(...), and the first argument
// of a FormatError thrown directly. Calls whose rule is not a literal go to
// `unparsed`, so a rule passed through a variable cannot escape the guard.
bool is_ident(char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }

// The text of the call's argument `n` (0-based) starting at `at` (just past
// the opening parenthesis), trimmed; nullopt when the call has fewer.
std::optional<std::string> argument(const std::string& text, size_t at, int n) {
  int depth = 0, index = 0;
  bool in_string = false;
  size_t begin = at;
  for (size_t i = at; i < text.size(); ++i) {
    char ch = text[i];
    if (in_string) {
      if (ch == '\\') ++i;
      else if (ch == '"') in_string = false;
      continue;
    }
    if (ch == '"') in_string = true;
    else if (ch == '(' || ch == '[' || ch == '{') ++depth;
    else if ((ch == ')' || ch == ']' || ch == '}') && depth > 0) --depth;
    else if ((ch == ',' || ch == ')') && depth == 0) {
      if (index == n) {
        std::string arg = text.substr(begin, i - begin);
        size_t b = arg.find_first_not_of(" \t\r\n"), e = arg.find_last_not_of(" \t\r\n");
        return b == std::string::npos ? std::string() : arg.substr(b, e - b + 1);
      }
      if (ch == ')') return std::nullopt;
      ++index;
      begin = i + 1;
    } else if (ch == ';' && depth == 0) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// The rule ids raised in one source text: the string literal given to
// fail(...) or as the second argument of fail_at(...), and the first argument
// of a FormatError thrown directly. Calls whose rule is not a literal go to
// `unparsed`, so a rule passed through a variable cannot escape the guard.
std::vector<RuleUse> rules_in(const std::string& text, const std::string& file, std::vector<std::string>& unparsed) {
  std::vector<RuleUse> out;
  for (const std::string name : {"fail_at", "fail", "FormatError"}) {
    for (size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
      if (at > 0 && is_ident(text[at - 1])) continue;
      size_t open = text.find_first_not_of(" \t", at + name.size());
      if (open == std::string::npos || text[open] != '(') continue;  // fail_at's name inside fail_atx etc.
      int line = 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
      std::string first = argument(text, open + 1, 0).value_or("");
      // Declarations and definitions take parameters, not rule ids.
      if (first.rfind("const ", 0) == 0 || first.rfind("std::string", 0) == 0 || first.rfind("size_t ", 0) == 0)
        continue;
      std::optional<std::string> arg = argument(text, open + 1, name == "fail_at" ? 1 : 0);
      // ByteCursor::fail and fail_at pass on the rule they were given, and
      // validate_layout re-raises plan_layout's (raised_rules scans that).
      if (arg && (*arg == "rule" || *arg == "e.rule()")) continue;
      bool literal = arg && arg->size() > 2 && arg->front() == '"' && arg->back() == '"' &&
                     arg->substr(1, arg->size() - 2).find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") ==
                         std::string::npos;
      if (literal)
        out.push_back({file, arg->substr(1, arg->size() - 2), line});
      else
        unparsed.push_back(file + ":" + std::to_string(line) + ": " + text.substr(at, 60));
    }
  }
  std::sort(out.begin(), out.end(), [](const RuleUse& a, const RuleUse& b) { return a.line < b.line; });
  return out;
}

// Every rule id raised by the reader and the validator.
std::vector<RuleUse> raised_rules(std::vector<std::string>& unparsed) {
  std::vector<RuleUse> out;
  for (const char* rel : {"formats/src/smb_read.cpp", "formats/src/validate.cpp", "formats/src/byte_io.h"}) {
    std::string text = test_util::read_text(source_path(rel));
    EXPECT_FALSE(text.empty()) << rel;
    for (RuleUse& u : rules_in(text, rel, unparsed)) out.push_back(std::move(u));
  }
  // The packing rules of plan_layout (packet.cpp), which validate_layout
  // calls and re-raises with the layout's offset.
  std::string packet = test_util::read_text(source_path("formats/src/packet.cpp"));
  size_t begin = packet.find("LayoutPlan plan_layout(");
  size_t end = packet.find("\n}\n", begin);
  EXPECT_NE(begin, std::string::npos) << "plan_layout moved: update the coverage guard";
  if (begin != std::string::npos) {
    size_t line0 = size_t(std::count(packet.begin(), packet.begin() + long(begin), '\n'));
    for (RuleUse& u : rules_in(packet.substr(begin, end - begin), "formats/src/packet.cpp", unparsed)) {
      u.line += int(line0);
      out.push_back(std::move(u));
    }
  }
  return out;
}

TEST(Coverage, TheScanFindsEveryFormOfCall) {
  std::vector<std::string> unparsed;
  std::vector<RuleUse> uses = rules_in(R"(
    c.fail_at(sec_at + 4, "rule-one", "x");
    s.fail_at(stack_.back().at,
              "rule-two", std::string("y") + z);
    if (x) c.fail("rule-three", "z");
    throw FormatError("rule-four", where, what);
    [[noreturn]] void fail(const std::string& rule, const std::string& what) const;
    c.fail_at(at, rule_variable, "w");
    } catch (const FormatError& e) { c.fail_at(at, e.rule(), e.detail()); }
    void fail(const std::string& what) const { fail_at(pos_, rule, what); }
  )", "snippet", unparsed);
  std::vector<std::string> rules;
  for (const RuleUse& u : uses) rules.push_back(u.rule);
  EXPECT_EQ(rules, (std::vector<std::string>{"rule-one", "rule-two", "rule-three", "rule-four"}));
  ASSERT_EQ(unparsed.size(), 1u);
  EXPECT_NE(unparsed[0].find("rule_variable"), std::string::npos);
}

TEST(Coverage, EveryRuleTheReaderRaisesIsTested) {
  std::vector<std::string> unparsed;
  std::vector<RuleUse> uses = raised_rules(unparsed);
  // A rule passed through a variable would escape the guard.
  for (const std::string& u : unparsed) ADD_FAILURE() << "cannot read the rule id of the call at " << u;
  std::set<std::string> raised;
  for (const RuleUse& u : uses) raised.insert(u.rule);
  EXPECT_GE(raised.size(), 45u) << "the source scan finds too few rules: did the files move?";
  RecordProperty("rules_raised", int(raised.size()));
  RecordProperty("raise_sites", int(uses.size()));

  std::set<std::string> covered = kCraftedRules;
  for (const ErrorCase& c : error_cases()) covered.insert(c.rule);
  for (const RuleUse& u : uses)
    EXPECT_TRUE(covered.count(u.rule)) << u.file << ":" << u.line << " raises '" << u.rule
                                       << "', which no tests/error file and no byte case checks";
  // Each rule of kCraftedRules is checked by some case of this file, not
  // only listed: its literal appears again, in an expect_rule call.
  std::string self = test_util::read_text(source_path("tests/formats/validate_test.cpp"));
  for (const std::string& r : kCraftedRules) {
    std::string lit = "\"" + r + "\"";
    size_t first = self.find(lit);
    EXPECT_NE(self.find(lit, first + 1), std::string::npos) << "'" << r << "' is listed but no case checks it";
  }
  // And nothing is listed as covered that the reader cannot raise.
  for (const std::string& r : covered) EXPECT_TRUE(raised.count(r)) << "'" << r << "' is tested but never raised";
}

}  // namespace
