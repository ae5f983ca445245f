// The modular Blinn-Phong of section 5.1.3: the `Phong` class builds a
// shader specialized per instance, with the exponent compiled in. Two
// instances, two programs.
#include <sh/stub.h>

#include "globals.h"

namespace {
listings::Phong& instance(double exponent, const char* kd, const char* ks) {
  static std::vector<std::unique_ptr<listings::Phong>> keep;
  keep.push_back(std::make_unique<listings::Phong>(globals(), exponent, kd, ks));
  return *keep.back();
}
}  // namespace

SH_MODULE(phong_class) {
  double exponent = sh::param<double>("exp", 32.0, "the Phong exponent compiled into the program");
  listings::ShaderPair s = instance(exponent, "kd", "ks").shaders();
  return {s.vertex, s.fragment};
}

SH_MODULE(phong_class_dull) {
  listings::ShaderPair s = instance(4.0, "kd", "ks").shaders();
  return {s.vertex, s.fragment};
}
