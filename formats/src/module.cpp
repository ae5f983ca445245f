// Names of module enums and the features a module requires.
#include "formats/module.h"

#include <algorithm>

namespace formats {
namespace {
constexpr std::string_view kKindNames[kAttributeKindCount] = {"tuple", "affxform3x4", "projxform4x4",
                                                              "matrix4x4"};

void add_program_features(const Program& p, std::array<bool, kFeatureCount>& used) {
  for (const Instruction& ins : p.code) {
    const OpInfo& info = ins.info();
    used[int(info.feature)] = true;
    if (info.has(kTexture)) {
      auto target = TextureTarget(ins.control);
      if (target == TextureTarget::Tex3D) used[int(Feature::Texture3D)] = true;
      if (target == TextureTarget::Cube) used[int(Feature::TextureCube)] = true;
    }
  }
}
}  // namespace

std::string_view attribute_kind_name(AttributeKind k) { return kKindNames[int(k)]; }

std::optional<AttributeKind> attribute_kind_from_name(std::string_view name) {
  for (int i = 0; i < kAttributeKindCount; ++i)
    if (kKindNames[i] == name) return AttributeKind(i);
  return std::nullopt;
}

std::vector<Feature> required_features(const Module& m) {
  std::array<bool, kFeatureCount> used{};
  add_program_features(m.host, used);
  for (const Level& l : m.levels) add_program_features(l.program, used);
  std::vector<Feature> out;
  for (int i = 1; i < kFeatureCount; ++i)
    if (used[i]) out.push_back(Feature(i));
  return out;
}

}  // namespace formats
