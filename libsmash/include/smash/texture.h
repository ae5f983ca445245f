// Textures of the SMASH machine: images of 1D, 2D, 3D and cube targets with
// u8, u16, f16 or f32 texels of 1 to 4 channels, sampled with nearest,
// linear or MIP-mapped (trilinear) filtering and repeat, clamp or mirror
// wrap. Images load and save through OpenImageIO.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "formats/isa.h"
#include "smash/texture_units.h"

namespace smash {

enum class TexelFormat : uint8_t { U8, U16, F16, F32 };
enum class Filter : uint8_t { Nearest, Linear };
enum class MipFilter : uint8_t { None, Nearest, Linear };  // Linear + Linear = trilinear
enum class Wrap : uint8_t { Repeat, Clamp, Mirror };

struct Sampler {
  Filter mag = Filter::Linear;
  Filter min = Filter::Linear;
  MipFilter mip = MipFilter::None;
  std::array<Wrap, 3> wrap = {Wrap::Repeat, Wrap::Repeat, Wrap::Repeat};
};

// One image: width x height x depth texels (cube maps: six square faces in
// the order +x -x +y -y +z -z, stored as depth 6). Texels are normalized:
// u8/u16 read as 0..1. Row 0 is the top of the image, and texture
// coordinate (0, 0) is its top-left corner.
class Texture {
 public:
  static Texture create(formats::TextureTarget target, TexelFormat format, uint32_t channels, uint32_t width,
                        uint32_t height = 1, uint32_t depth = 1);
  // Loads a 1D/2D image (or a cube map from a 6-face file: a vertical strip
  // or six subimages) through OpenImageIO; throws TextureError naming the
  // file and what went wrong.
  static Texture load(const std::string& path, formats::TextureTarget target = formats::TextureTarget::Tex2D);

  formats::TextureTarget target() const;
  TexelFormat format() const;
  uint32_t channels() const;
  uint32_t width() const;
  uint32_t height() const;
  uint32_t depth() const;

  // Texel access at level 0 (x, y, z within range; face = z for cube maps).
  void set_texel(uint32_t x, uint32_t y, uint32_t z, const std::array<float, 4>& rgba);
  std::array<float, 4> texel(uint32_t x, uint32_t y, uint32_t z, uint32_t level = 0) const;

  // Builds the MIP chain (box filter) if it is not built yet; sample() does
  // this on first use by a sampler that needs it.
  void build_mips();
  uint32_t levels() const;  // 1 without a chain

  // Samples `lanes` lanes (LookupArgs semantics of texture_units.h).
  void sample(const Sampler& s, const LookupArgs& args) const;

  // Writes level 0 through OpenImageIO (format from the extension).
  void save(const std::string& path) const;

  struct Data;
  std::shared_ptr<Data> data;  // shared: copies of a Texture view the same image
};

class TextureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A lookup function specialized for one texture's static state and one
// sampler (sample.cpp); TextureBindings::bind chooses it once.
struct SamplePlan;

// The texture units of one render: unit -> (texture, sampler).
class TextureBindings : public TextureUnits {
 public:
  void bind(uint32_t unit, Texture texture, Sampler sampler);
  bool bound(uint32_t unit) const;
  // The sampler bound to `unit`, or nullptr.
  const Sampler* sampler(uint32_t unit) const;
  void sample(uint32_t unit, formats::TextureTarget target, const LookupArgs& args) override;

 private:
  struct Entry {
    Texture texture;
    Sampler sampler;
    std::shared_ptr<const SamplePlan> plan;  // chosen at bind for (texture, sampler)
  };
  std::vector<std::unique_ptr<Entry>> units_;
};

}  // namespace smash
