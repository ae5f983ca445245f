// .smb round trips and golden binaries, compared byte for byte.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "formats/manifest.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "test_util.h"

using namespace formats;
using test_util::source_path;

namespace {

struct GoldenCase {
  std::string text_path, smb_path;
};

std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> out;
  for (const std::string dir : {"tests/golden", "examples/asm"})
    for (const std::string& t : test_util::files_in(source_path(dir), ".sasm"))
      out.push_back({t, source_path("tests/golden/" + std::filesystem::path(t).stem().string() + ".smb")});
  return out;
}

}  // namespace

TEST(Golden, EveryTextProgramHasAGoldenBinary) {
  auto cases = golden_cases();
  EXPECT_GE(cases.size(), 3u);
  for (const GoldenCase& c : cases) EXPECT_TRUE(std::filesystem::exists(c.smb_path)) << c.smb_path;
}

TEST(Golden, AssemblingGivesTheGoldenBytes) {
  for (const GoldenCase& c : golden_cases()) {
    SCOPED_TRACE(c.text_path);
    std::vector<uint8_t> bytes = write_smb(assemble(test_util::read_text(c.text_path), c.text_path));
    std::vector<uint8_t> golden = test_util::read_bytes(c.smb_path);
    ASSERT_EQ(bytes.size(), golden.size()) << "regenerate with scripts/regen-golden.sh only if the change is intended";
    EXPECT_TRUE(bytes == golden);
  }
}

TEST(Golden, DisassemblingGivesTheCanonicalText) {
  for (const GoldenCase& c : golden_cases()) {
    SCOPED_TRACE(c.smb_path);
    ReadOptions o;
    o.source_name = c.smb_path;
    Module m = read_smb(test_util::read_bytes(c.smb_path), o);
    EXPECT_EQ(disassemble(m), test_util::read_text(c.text_path));
  }
}

TEST(Golden, ManifestsDescribeTheirBinaries) {
  for (const GoldenCase& c : golden_cases()) {
    SCOPED_TRACE(c.smb_path);
    std::string json_path = c.smb_path.substr(0, c.smb_path.size() - 4) + ".json";
    nlohmann::json j = parse_manifest(test_util::read_text(json_path), json_path);
    std::vector<uint8_t> bytes = test_util::read_bytes(c.smb_path);
    check_pair(j, bytes, json_path, c.smb_path);
    std::string file = std::filesystem::path(c.smb_path).filename().string();
    EXPECT_EQ(make_manifest(read_smb(bytes), bytes, file), j);
  }
}

TEST(RoundTrip, ReadThenWriteIsByteIdentical) {
  for (const GoldenCase& c : golden_cases()) {
    std::vector<uint8_t> golden = test_util::read_bytes(c.smb_path);
    EXPECT_TRUE(write_smb(read_smb(golden)) == golden) << c.smb_path;
  }
}

TEST(RoundTrip, WriterIsDeterministicAndModulesCompareEqual) {
  Module m = assemble(test_util::read_text(source_path("examples/asm/phong.sasm")));
  std::vector<uint8_t> a = write_smb(m), b = write_smb(m);
  EXPECT_TRUE(a == b);
  EXPECT_EQ(read_smb(a), m);  // phong has no NaN constants, so == is exact
}

TEST(Header, FieldsAreWhereTheSpecSays) {
  std::vector<uint8_t> b = test_util::read_bytes(source_path("tests/golden/all_opcodes.smb"));
  ASSERT_GT(b.size(), 24u);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 's');
  EXPECT_EQ(b[2], 'm');
  EXPECT_EQ(b[3], 'b');
  EXPECT_EQ(b[4] | (b[5] << 8), kFormatMajor);
  EXPECT_EQ(b[6] | (b[7] << 8), kFormatMinor);
  EXPECT_EQ(b[16], 3 + 2 * 2 + 1);  // CONSTANTS BINDINGS HOST, 2 x (LAYOUT CODE), DEBUG
  SmbHeaderInfo h = read_smb_header(b);
  EXPECT_EQ(h.producer.name, "golden");
  std::vector<std::string> expected = {"derivatives", "noise", "kill", "branching", "texture-3d", "texture-cube"};
  EXPECT_EQ(h.features, expected);
}

TEST(Header, FeaturesFollowTheCode) {
  Module m = assemble(test_util::read_text(source_path("examples/asm/phong.sasm")));
  EXPECT_TRUE(required_features(m).empty());
  m = assemble(test_util::read_text(source_path("examples/asm/julia.sasm")));
  EXPECT_EQ(required_features(m), std::vector<Feature>{Feature::Branching});
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  std::string s = "123456789";
  EXPECT_EQ(crc32(std::span(reinterpret_cast<const uint8_t*>(s.data()), s.size())), 0xCBF43926u);
}

TEST(FileIo, AtomicWriteReplacesAndLeavesNoTemporary) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("smb_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string path = (dir / "a.smb").string();
  std::vector<uint8_t> one = {1, 2, 3}, two = {4, 5};
  write_file_atomic(path, one);
  write_file_atomic(path, two);
  EXPECT_TRUE(read_file_bytes(path, 100) == two);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  auto e = test_util::expect_format_error([&] { read_file_bytes(path, 1); });
  EXPECT_EQ(e.rule(), "limit-exceeded");
  e = test_util::expect_format_error([&] { write_file_atomic((dir / "missing" / "x.smb").string(), one); });
  EXPECT_EQ(e.rule(), "file-write");
  e = test_util::expect_format_error([&] { read_file_bytes((dir / "nope").string(), 100); });
  EXPECT_EQ(e.rule(), "file-read");
  fs::remove_all(dir);
}
