// shc native's work, for shc build too (commands_native.cpp).
#pragma once

#include <string>
#include <vector>

namespace shc {

struct NativeOptions {
  std::string output;       // "" for the per-user cache
  std::string isa = "host";  // host, all, or one of smash::native::isas()
  bool verbose = false;
};

// Compiles each artifact's native code (throws Exit after reporting).
void build_native(const std::vector<std::string>& artifacts, const NativeOptions& o);

}  // namespace shc
