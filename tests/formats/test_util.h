// Helpers shared by the formats tests: read repository files, expect a rule.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "formats/error.h"

namespace test_util {

inline std::string source_path(const std::string& rel) { return std::string(SH_SOURCE_DIR) + "/" + rel; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<uint8_t> read_bytes(const std::string& path) {
  std::string s = read_text(path);
  return {s.begin(), s.end()};
}

// Files matching dir/*ext, sorted, as paths.
inline std::vector<std::string> files_in(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ext) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Runs f and returns the FormatError it throws; fails the test otherwise.
inline formats::FormatError expect_format_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const formats::FormatError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a FormatError, got another exception: " << e.what();
    return formats::FormatError("other-exception", "", e.what());
  }
  ADD_FAILURE() << "expected a FormatError, nothing was thrown";
  return formats::FormatError("no-error", "", "");
}

}  // namespace test_util
