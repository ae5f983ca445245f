// Textures: "grid-valued attributes" (section 3). Mentioning one in a
// shader binds it; t[u] is a filtered lookup; a 2D (1D, 3D) texture looked
// up with one coordinate more is projective (5.2.2's parabolic maps).
#pragma once

#include <memory>
#include <source_location>

#include "sh/generic.h"

namespace sh {

enum ShTextureTarget {
  SH_TEXTURE_1D = int(formats::TextureTarget::Tex1D),
  SH_TEXTURE_2D = int(formats::TextureTarget::Tex2D),
  SH_TEXTURE_3D = int(formats::TextureTarget::Tex3D),
  SH_TEXTURE_CUBE = int(formats::TextureTarget::Cube),
};

// A coordinate of any size; the lookup checks it against the target.
struct ShTexCoordArg {
  detail::Ref ref;
  int size;
  ir::SourceLoc loc;
  template <int K, Semantic S>
  ShTexCoordArg(const ShGeneric<K, S>& u, std::source_location l = std::source_location::current())
      : ref(u.ref()), size(K), loc(detail::to_loc(l)) {}
};

// T is the value type of a lookup (ShColor3f, ShColor4f, ShParam1f, ...).
// The target is chosen at construction, so arrays of textures may mix
// targets and shaders specialize on isa() (section 5.2.2).
template <class T>
class ShTexture {
 public:
  using Value = ShGeneric<T::size, T::semantic>;

  ShTexture(ShTextureTarget target, const char* name = nullptr,
            std::source_location l = std::source_location::current())
      : tex_(detail::declare_texture(formats::TextureTarget(target), uint8_t(T::size), name, detail::to_loc(l))) {}

  bool isa(ShTextureTarget t) const { return int(tex_->target) == int(t); }
  ShTextureTarget target() const { return ShTextureTarget(int(tex_->target)); }
  const std::string& name() const { return tex_->name; }
  void set_name(const std::string& n) { tex_->name = n; }

  Value operator[](const ShTexCoordArg& u) const {
    return Value(detail::texture_lookup(tex_, u.ref, u.size, u.loc));
  }

 protected:
  std::shared_ptr<detail::TexVar> tex_;
};

#define SH_DETAIL_TEXTURE_CLASS(NAME, TARGET)                                                   \
  template <class T>                                                                            \
  class NAME : public ShTexture<T> {                                                            \
   public:                                                                                      \
    explicit NAME(const char* name = nullptr, std::source_location l = std::source_location::current()) \
        : ShTexture<T>(TARGET, name, l) {}                                                      \
  };
SH_DETAIL_TEXTURE_CLASS(ShTexture1D, SH_TEXTURE_1D)
SH_DETAIL_TEXTURE_CLASS(ShTexture2D, SH_TEXTURE_2D)
SH_DETAIL_TEXTURE_CLASS(ShTexture3D, SH_TEXTURE_3D)
SH_DETAIL_TEXTURE_CLASS(ShTextureCube, SH_TEXTURE_CUBE)
#undef SH_DETAIL_TEXTURE_CLASS

}  // namespace sh
