// .smb round trips and golden binaries, compared byte for byte.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "formats/file_io.h"
#include "formats/manifest.h"
#include "formats/printable.h"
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

// Names are UTF-8 without control characters (SPEC section 2): what is not
// is described by byte, and escaped when it must be printed (issue 23).
TEST(Printable, TextProblemsAndEscapes) {
  EXPECT_FALSE(text_problem("light_color").has_value());
  EXPECT_FALSE(text_problem("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80").has_value());  // é, €, an emoji
  EXPECT_EQ(text_problem("caf\xe9").value(), "byte 3 (0xe9) is not part of a UTF-8 character");
  EXPECT_EQ(text_problem("a\x1b[31m").value(), "byte 1 is the control character U+001B");
  EXPECT_EQ(text_problem("\xc2\x85").value(), "byte 0 is the control character U+0085");  // C1 (NEL)
  EXPECT_TRUE(text_problem("\xc0\xaf").has_value());          // overlong '/'
  EXPECT_TRUE(text_problem("\xed\xa0\x80").has_value());     // a surrogate
  EXPECT_TRUE(text_problem("\xf4\x90\x80\x80").has_value()); // above U+10FFFF
  EXPECT_TRUE(text_problem("\xe2\x82").has_value());          // cut short
  EXPECT_EQ(printable("a\x1b[31mb\x07"), "a\\x1b[31mb\\x07");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("caf\xe9 caf\xc3\xa9"), "caf\\xe9 caf\xc3\xa9");
  EXPECT_EQ(printable("one\ntwo"), "one\\x0atwo");
  EXPECT_EQ(printable("one\ntwo", true), "one\ntwo");
}

// Only regular files are read, and a FIFO with no writer does not block the
// open (issue 23): each kind is refused with file-not-regular.
TEST(FileIo, OnlyRegularFilesAreRead) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("smb_test_regular_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::path fifo = dir / "fifo.smb";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& p : {fifo.string(), std::string("/dev/zero"), std::string("/dev/null"), dir.string()}) {
    auto e = test_util::expect_format_error([&] { read_file_bytes(p, 1u << 20); });
    EXPECT_EQ(e.rule(), "file-not-regular") << e.what();
    EXPECT_EQ(e.where(), p);
  }
  // The size is checked on the open file before anything is read.
  fs::path big = dir / "big.smb";
  { std::ofstream(big.string()).flush(); }
  fs::resize_file(big, uint64_t(1) << 32);  // sparse
  auto e = test_util::expect_format_error([&] { read_file_bytes(big.string(), 1u << 20); });
  EXPECT_EQ(e.rule(), "limit-exceeded");
  InputFile f = open_input_file(big.string(), uint64_t(1) << 33, "max_file_bytes");
  EXPECT_EQ(f.size(), uint64_t(1) << 32);
  EXPECT_EQ(f.read_prefix(4), std::vector<uint8_t>(4, 0));
  fs::remove_all(dir);
}

// The temporary of an atomic write has an unpredictable name and is created
// with O_EXCL | O_NOFOLLOW: a symbolic link planted at the names the writer
// used to use (PATH.tmp.PID) redirects nothing, and two temporaries beside
// one target differ.
TEST(FileIo, TemporariesCannotBeRedirected) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("smb_test_tmp_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::path victim = dir / "victim.txt";
  { std::ofstream(victim.string()) << "important"; }
  std::string path = (dir / "a.smb").string();
  fs::create_symlink(victim, path + ".tmp." + std::to_string(::getpid()));
  std::vector<uint8_t> bytes = {1, 2, 3};
  write_file_atomic(path, bytes);
  EXPECT_TRUE(read_file_bytes(path, 100) == bytes);
  EXPECT_TRUE(read_file_bytes(victim.string(), 100) == std::vector<uint8_t>({'i', 'm', 'p', 'o', 'r', 't', 'a', 'n', 't'}));
  TemporaryFile a = create_temporary_beside(path), b = create_temporary_beside(path);
  EXPECT_NE(a.path, b.path);
  EXPECT_EQ(fs::path(a.path).parent_path(), dir);
  ::close(a.fd);
  ::close(b.fd);
  fs::remove_all(dir);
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
