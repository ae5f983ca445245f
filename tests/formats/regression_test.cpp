// Every case in tests/regression/ is answered by its reader with success or a
// FormatError: never a crash, a hang or another exception.
#include <gtest/gtest.h>

#include <filesystem>

#include "formats/manifest.h"
#include "formats/smb.h"
#include "formats/text.h"
#include "test_util.h"

namespace {
void feed(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::string text = test_util::read_text(path);
  if (ext == ".smb") {
    formats::read_smb(test_util::read_bytes(path));
  } else if (ext == ".sasm") {
    formats::write_smb(formats::assemble(text, path));
  } else if (ext == ".json") {
    formats::parse_manifest(text, path);
  }
}
}  // namespace

TEST(Regression, EveryCaseIsAnsweredCleanly) {
  int cases = 0;
  for (const auto& e : std::filesystem::directory_iterator(test_util::source_path("tests/regression"))) {
    std::string path = e.path().string();
    if (e.path().extension() == ".md") continue;
    ++cases;
    try {
      feed(path);
    } catch (const formats::FormatError&) {
    } catch (const std::exception& ex) {
      ADD_FAILURE() << path << ": escaped as a non-FormatError: " << ex.what();
    }
  }
  EXPECT_GE(cases, 1);
}

TEST(Regression, ManifestNumberOverflowIsAManifestError) {
  auto e = test_util::expect_format_error([] {
    formats::parse_manifest(test_util::read_text(test_util::source_path("tests/regression/manifest-number-overflow.json")));
  });
  EXPECT_EQ(e.rule(), "manifest-json");
}
