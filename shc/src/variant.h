// Ways to render a scene that trade accuracy for speed, and the one
// `shc bench --pick` chose: the fastest whose error against the reference
// render meets the scene's "tolerance" (docs/precision.md, "Picking a
// variant"). `shc render --precision auto` renders with the cached pick.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include "formats/packet.h"
#include "smash/engine_kind.h"
#include "smash/precision.h"
#include "smash/scene.h"
#include "smash/texture.h"

namespace shc {

// A precision mode with the scene's textures stored as `textures` and the
// interpolated vertex parameters (level-0 outputs but the position, and the
// matching level-1 inputs) packed as `packets` (empty: as the scene has them).
struct Variant {
  std::string name;
  smash::Precision precision = smash::Precision::Accurate;
  std::optional<smash::TexelFormat> textures;
  std::optional<formats::Storage> packets;
};

// The scene with the variant's storage. The module is re-encoded and read
// back, so a variant the format refuses is an error, not a wrong render.
smash::Scene apply_variant(const smash::Scene& base, const Variant& v);

// The error of a render against the reference render, in colours clamped to
// [0, 1] as images store them.
struct ImageError {
  double max_abs = 0, rmse = 0, psnr = std::numeric_limits<double>::infinity();
  uint64_t bad_pixels = 0;  // pixels with a channel off by more than 1/255
};
// "u8", "u16", "f16", "f32".
std::string texel_format_name(smash::TexelFormat f);

bool meets(const smash::SceneTolerance& t, const ImageError& e);
std::string describe(const smash::SceneTolerance& t);  // {"psnr": 45, ...} as written

struct Pick {
  Variant variant;
  smash::EngineKind engine = smash::EngineKind::Auto;  // auto: it ran native code
};

// The per-user folder of picks: shc's cache ($SHC_CACHE_DIR, else
// $XDG_CACHE_HOME/shc, else ~/.cache/shc) / picks, trusted as the native
// code cache is (docs/native.md): created 0700, used only when it is not a
// symbolic link, belongs to the user and no one else may write it.
std::filesystem::path pick_cache_dir();
// The file of the pick for `scene` (loaded from `scene_file`, at its
// resolution): keyed by the SHA-256 of the scene file, the artifact, the
// textures' texels and the resolution, so any change needs a new pick.
std::filesystem::path pick_path(const std::string& scene_file, const smash::Scene& scene);
// Writes the pick atomically; returns where.
std::filesystem::path store_pick(const std::string& scene_file, const smash::Scene& scene, const Pick& pick,
                                 const ImageError& error, double median_ms);
// The cached pick; throws std::runtime_error saying what to do when there is
// none or it may not be trusted.
Pick load_pick(const std::string& scene_file, const smash::Scene& scene);

}  // namespace shc
