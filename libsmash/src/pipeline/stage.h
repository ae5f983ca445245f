// What the pipeline's stages share: what the programs read besides their
// batch, the shader units of one level, and the storage round trip of a
// packet parameter. (Internal to libsmash.)
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "formats/packet.h"
#include "formats/module.h"
#include "smash/texture_units.h"
#include "unit/engine.h"

namespace smash::detail {

// The constant table (the module's, attributes updated, hidden ones
// computed) and the bound texture units.
struct ProgramInputs {
  std::span<const formats::Vec4> constants;
  TextureUnits* textures = nullptr;
};

// The engine of one level and one worker of it per thread of the pool:
// worker w runs the pool's work items of worker index w.
struct LevelUnits {
  std::unique_ptr<LevelEngine> engine;
  std::vector<std::unique_ptr<LevelWorker>> workers;
};

// Whether parameters [first, last) of `layout` are all stored as f32, so
// packing and unpacking them changes nothing but the missing components.
inline bool all_f32(const formats::PacketLayout& layout, size_t first, size_t last) {
  for (size_t i = first; i < last; ++i)
    if (layout.params[i].storage != formats::Storage::F32) return false;
  return true;
}

// Quantizes values through one parameter's storage, as packing them into a
// packet and unpacking them again would: each of its components through
// the storage, the missing ones (0, 0, 0, 1).
class StorageRoundTrip {
 public:
  explicit StorageRoundTrip(const formats::ParamDecl& p)
      : storage_(p.storage), normalized_(p.normalized), components_(p.components) {}
  formats::Vec4 operator()(const formats::Vec4& v) const {
    formats::Vec4 back{0, 0, 0, 1};
    for (uint32_t c = 0; c < components_ && c < 4; ++c) back[c] = formats::storage_round_trip(v[c], storage_, normalized_);
    return back;
  }

 private:
  formats::Storage storage_;
  bool normalized_;
  uint32_t components_;
};

}  // namespace smash::detail
