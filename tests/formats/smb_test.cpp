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

TEST(FileIo, FilesWrittenTogetherAreStagedBeforeAnyRename) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("smb_test_pair_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string smb = (dir / "a.smb").string(), json = (dir / "a.json").string();
  std::vector<uint8_t> old_smb = {1, 2, 3}, old_json = {'{', '}'}, new_smb = {4, 5}, new_json = {'[', ']'};
  const FileToWrite first[] = {{smb, old_smb}, {json, old_json}};
  write_files_atomic(first);
  EXPECT_TRUE(read_file_bytes(smb, 100) == old_smb);
  EXPECT_TRUE(read_file_bytes(json, 100) == old_json);
  auto entries = [&] { return std::distance(fs::directory_iterator(dir), fs::directory_iterator()); };
  EXPECT_EQ(entries(), 2);

  // The second file cannot be staged (its directory is missing): the first
  // is not replaced, and no temporary is left.
  std::string elsewhere = (dir / "missing" / "a.json").string();
  const FileToWrite unstageable[] = {{smb, new_smb}, {elsewhere, new_json}};
  auto e = test_util::expect_format_error([&] { write_files_atomic(unstageable); });
  EXPECT_EQ(e.rule(), "file-write");
  EXPECT_TRUE(read_file_bytes(smb, 100) == old_smb);
  EXPECT_EQ(entries(), 2);

  // The second destination is a directory (its rename would fail after the
  // first one): refused before anything is written.
  fs::remove(json);
  fs::create_directory(json);
  const FileToWrite onto_directory[] = {{smb, new_smb}, {json, new_json}};
  e = test_util::expect_format_error([&] { write_files_atomic(onto_directory); });
  EXPECT_EQ(e.rule(), "file-write");
  EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  EXPECT_TRUE(read_file_bytes(smb, 100) == old_smb);
  EXPECT_EQ(entries(), 2);
  fs::remove(json);

  // One path twice would share a temporary.
  const FileToWrite twice[] = {{smb, new_smb}, {(dir / "." / "a.smb").string(), new_json}};
  e = test_util::expect_format_error([&] { write_files_atomic(twice); });
  EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos) << e.what();
  EXPECT_TRUE(read_file_bytes(smb, 100) == old_smb);

  // And a good pair replaces both.
  const FileToWrite second[] = {{smb, new_smb}, {json, new_json}};
  write_files_atomic(second);
  EXPECT_TRUE(read_file_bytes(smb, 100) == new_smb);
  EXPECT_TRUE(read_file_bytes(json, 100) == new_json);
  EXPECT_EQ(entries(), 2);
  fs::remove_all(dir);
}

TEST(Limits, EveryFieldByName) {
  // Each name sets its own field and no other.
  std::vector<std::string> names(limit_names().begin(), limit_names().end());
  ASSERT_EQ(names.size(), 9u);
  EXPECT_EQ(names.front(), "max_file_bytes");
  for (size_t i = 0; i < names.size(); ++i) {
    Limits l;
    set_limit(l, names[i], 7 + i);
    EXPECT_EQ(get_limit(l, names[i]), 7 + i) << names[i];
    Limits d;
    for (size_t j = 0; j < names.size(); ++j) {
      if (j != i) {
        EXPECT_EQ(get_limit(l, names[j]), get_limit(d, names[j])) << names[i] << " changed " << names[j];
      }
    }
  }
  Limits l;
  set_limit(l, "max_instructions", 5);
  EXPECT_EQ(l.max_instructions, 5u);
  set_limit(l, "max_file_bytes", uint64_t(1) << 40);
  EXPECT_EQ(l.max_file_bytes, uint64_t(1) << 40);
  EXPECT_EQ(get_limit(Limits{}, "max_temps"), 4096u);
  EXPECT_EQ(max_limit_value("max_temps"), 0xFFFFFFFFu);
  EXPECT_EQ(limit_names_list().substr(0, 32), "max_file_bytes, max_section_byte");
}

TEST(Limits, BadNamesAndValuesChangeNothing) {
  Limits l;
  try {
    set_limit(l, "bogus", 1);
    ADD_FAILURE() << "no error";
  } catch (const LimitError& e) {
    EXPECT_EQ(e.kind(), LimitError::Kind::UnknownName);
    EXPECT_NE(std::string(e.what()).find("unknown limit 'bogus'; the limits are max_file_bytes, "), std::string::npos)
        << e.what();
  }
  for (auto [name, value] : {std::pair<const char*, uint64_t>{"max_temps", 0},
                             {"max_temps", uint64_t(1) << 32},
                             {"max_file_bytes", (uint64_t(1) << 40) + 1}}) {
    try {
      set_limit(l, name, value);
      ADD_FAILURE() << name << "=" << value << ": no error";
    } catch (const LimitError& e) {
      EXPECT_EQ(e.kind(), LimitError::Kind::BadValue);
      EXPECT_NE(std::string(e.what()).find("must be a whole number from 1 to"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(get_limit(l, "max_temp"), LimitError);
  Limits d;
  for (std::string_view n : limit_names()) EXPECT_EQ(get_limit(l, n), get_limit(d, n)) << n;
}
