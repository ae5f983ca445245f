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

namespace detail {
// A coordinate of a texture whose target is part of its type (ShTexture2D,
// ...): a size the target takes no lookup with does not compile, and the
// first error names the target and the size (docs/language.md,
// "Compile-time errors"). A texture of type ShTexture<T> chooses its target
// at run time; its lookups are checked as they are defined (record.cpp's
// texture_lookup, a DefinitionError at the user's line).
template <ShTextureTarget kTarget>
struct TargetTexCoordArg : ShTexCoordArg {
  template <int K, Semantic S>
  TargetTexCoordArg(const ShGeneric<K, S>& u, std::source_location l = std::source_location::current())
      : ShTexCoordArg(u, l) {
    constexpr int kA = int(kTarget), kB = K;
#define SH_DETAIL_TEX_SIZE(TARGET, NAME, SIZE, TAKES)                                              \
  static_assert(!(kA == int(TARGET) && kB == SIZE),                                                \
                "sh: a " NAME " texture is looked up with a " #SIZE "-component coordinate; it takes " TAKES);
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_1D, "1D", 3, "1 (or 2, projective)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_1D, "1D", 4, "1 (or 2, projective)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_2D, "2D", 1, "2 (or 3, projective)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_2D, "2D", 4, "2 (or 3, projective)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_3D, "3D", 1, "3 (or 4, projective)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_3D, "3D", 2, "3 (or 4, projective)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_CUBE, "cube", 1, "3 (a direction; cube maps have no projective lookup)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_CUBE, "cube", 2, "3 (a direction; cube maps have no projective lookup)")
    SH_DETAIL_TEX_SIZE(SH_TEXTURE_CUBE, "cube", 4, "3 (a direction; cube maps have no projective lookup)")
#undef SH_DETAIL_TEX_SIZE
  }
};
}  // namespace detail

// A lookup with one coordinate more than the target's dimensions is
// projective (tx[c3] on a 2D texture: the paper's parabolic maps, 5.2.2),
// so it compiles.
#define SH_DETAIL_TEXTURE_CLASS(NAME, TARGET)                                                   \
  template <class T>                                                                            \
  class NAME : public ShTexture<T> {                                                            \
   public:                                                                                      \
    explicit NAME(const char* name = nullptr, std::source_location l = std::source_location::current()) \
        : ShTexture<T>(TARGET, name, l) {}                                                      \
    typename ShTexture<T>::Value operator[](const detail::TargetTexCoordArg<TARGET>& u) const { \
      return ShTexture<T>::operator[](u);                                                       \
    }                                                                                           \
  };
SH_DETAIL_TEXTURE_CLASS(ShTexture1D, SH_TEXTURE_1D)
SH_DETAIL_TEXTURE_CLASS(ShTexture2D, SH_TEXTURE_2D)
SH_DETAIL_TEXTURE_CLASS(ShTexture3D, SH_TEXTURE_3D)
SH_DETAIL_TEXTURE_CLASS(ShTextureCube, SH_TEXTURE_CUBE)
#undef SH_DETAIL_TEXTURE_CLASS

}  // namespace sh
