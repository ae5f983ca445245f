// Damaged artifacts: every truncation, thousands of random byte corruptions
// and every bit flip of the header of the example programs are refused with
// a FormatError (never a crash, never another exception, never a Module).
// The rejections per rule are printed and recorded as test properties; they
// are informative, not checked.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "formats/error.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "test_util.h"

using namespace formats;
using test_util::source_path;

namespace {

using Bytes = std::vector<uint8_t>;

Bytes example_bytes(const std::string& name) {
  std::string path = source_path("examples/asm/" + name + ".sasm");
  return write_smb(assemble(test_util::read_text(path), path));
}

// Rejections by rule, and the cases that were not rejected as they should be.
struct Tally {
  std::map<std::string, int> rules;
  int accepted = 0, other = 0, total = 0;
  std::vector<std::string> failures;  // the first few, for the failure message

  void note(const std::string& what) {
    if (failures.size() < 10) failures.push_back(what);
  }
  void report(const std::string& title) const {
    std::cout << "[ rules    ] " << title << ": " << total << " cases\n";
    for (const auto& [rule, n] : rules) {
      std::cout << "[ rules    ]   " << rule << ": " << n << "\n";
      testing::Test::RecordProperty(title + "." + rule, n);
    }
    std::cout.flush();
  }
};

// Reads b and expects a FormatError; counts its rule.
void expect_refused(const Bytes& b, Tally& t, const std::string& what) {
  ++t.total;
  try {
    read_smb(b);
    ++t.accepted;
    t.note(what + ": accepted");
  } catch (const FormatError& e) {
    ++t.rules[e.rule()];
    // Every rejection of the reader names its place in the file.
    if (std::string(e.what()).find("byte 0x") == std::string::npos) t.note(what + ": no offset: " + e.what());
  } catch (const std::exception& e) {
    ++t.other;
    t.note(what + ": " + typeid(e).name() + ": " + e.what());
  } catch (...) {
    ++t.other;
    t.note(what + ": an exception of an unknown type");
  }
}

void check(const Tally& t, const std::string& title) {
  t.report(title);
  EXPECT_EQ(t.accepted, 0) << title;
  EXPECT_EQ(t.other, 0) << title;
  for (const std::string& f : t.failures) ADD_FAILURE() << title << ": " << f;
}

class Corruption : public testing::TestWithParam<std::string> {};

TEST_P(Corruption, TheExampleIsValid) {
  Bytes b = example_bytes(GetParam());
  EXPECT_NO_THROW(read_smb(b));
  EXPECT_GT(b.size(), 200u);
}

TEST_P(Corruption, EveryTruncationIsRefused) {
  Bytes good = example_bytes(GetParam());
  Tally t;
  for (size_t n = 0; n < good.size(); ++n) {
    Bytes b(good.begin(), good.begin() + long(n));
    expect_refused(b, t, "prefix of " + std::to_string(n) + " bytes");
  }
  EXPECT_EQ(size_t(t.total), good.size());
  check(t, GetParam() + ".truncation");
}

TEST_P(Corruption, RandomByteCorruptionsAreRefused) {
  Bytes good = example_bytes(GetParam());
  std::mt19937 rng(20240611u);
  std::uniform_int_distribution<size_t> where(0, good.size() - 1);
  std::uniform_int_distribution<int> xor_value(1, 255);
  Tally t;
  for (int i = 0; i < 3000; ++i) {
    Bytes b = good;
    size_t at = where(rng);
    auto x = uint8_t(xor_value(rng));
    b[at] ^= x;
    expect_refused(b, t, "byte " + std::to_string(at) + " ^= " + std::to_string(x));
  }
  check(t, GetParam() + ".random-byte");
}

TEST_P(Corruption, EveryBitFlipOfTheHeaderIsRefused) {
  Bytes good = example_bytes(GetParam());
  uint32_t header_size = uint32_t(good[12]) | (uint32_t(good[13]) << 8);
  ASSERT_LT(header_size, good.size());
  Tally t;
  for (size_t at = 0; at < header_size; ++at)
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = good;
      b[at] = uint8_t(b[at] ^ (1u << bit));
      expect_refused(b, t, "byte " + std::to_string(at) + " bit " + std::to_string(bit));
    }
  EXPECT_EQ(size_t(t.total), 8 * size_t(header_size));
  check(t, GetParam() + ".header-bit");
}

// Every byte of every section header (id, size, CRC: no checksum covers
// them) xored with each single bit and with 0xFF.
TEST_P(Corruption, EverySectionHeaderByteIsGuarded) {
  Bytes good = example_bytes(GetParam());
  uint32_t header_size = uint32_t(good[12]) | (uint32_t(good[13]) << 8);
  uint32_t count = good[16];  // 7: CONSTANTS BINDINGS HOST, 2 x (LAYOUT CODE)
  Tally t;
  size_t at = header_size;
  for (uint32_t s = 0; s < count; ++s) {
    uint32_t size = uint32_t(good[at + 4]) | (uint32_t(good[at + 5]) << 8) | (uint32_t(good[at + 6]) << 16) |
                    (uint32_t(good[at + 7]) << 24);
    for (size_t i = at; i < at + 12; ++i)
      for (uint8_t x : std::vector<uint8_t>{0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40, 0x80, 0xFF}) {
        Bytes b = good;
        b[i] ^= x;
        expect_refused(b, t, "section " + std::to_string(s) + " header byte " + std::to_string(i));
      }
    at += 12 + size;
  }
  EXPECT_EQ(at, good.size());
  check(t, GetParam() + ".section-header");
}

INSTANTIATE_TEST_SUITE_P(Examples, Corruption, testing::Values("phong", "julia"),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
