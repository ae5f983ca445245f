// The fragment stage: rasterized fragments in (FragmentBatch: 2x2 quads of
// interpolated varyings, depth and pixel position), shaded lanes out (a
// Batch of level 1's outputs and killed flags, for the compositor). The
// rasterizer -> fragment stream is modelled, not packed: each varying goes
// through its storage as packing it would. (Internal to libsmash.)
#pragma once

#include <cstdint>

#include "formats/module.h"
#include "pipeline/stage.h"
#include "smash/context.h"
#include "smash/raster.h"
#include "smash/shader_unit.h"
#include "smash/texture.h"

namespace smash::detail {

// What the fragment stage and the compositor counted.
struct FragmentCounters {
  uint64_t shaded = 0, helpers = 0, killed = 0;  // lanes: live, not live, live and killed
  uint64_t written = 0;                          // by the compositor
  LevelStats level;                              // invocations = shaded + helpers
  StreamStats to_fragment, to_compositor;        // rasterizer -> fragment, fragment -> compositor
  FragmentCounters& operator+=(const FragmentCounters& o);
  // Adds these to `stats` as level `level`'s.
  void add_to(RenderStats& stats, uint32_t level) const;
};

// One batch on its way through the stage.
struct ShadedFragments {
  FragmentBatch frags;  // from the rasterizer
  Batch batch;          // level 1's lanes: inputs made from frags, then its outputs
  FragmentCounters counters;
  uint64_t lane_instructions = 0;  // of the last shade, counted always (the draw's work budget)
};

class FragmentStage {
 public:
  explicit FragmentStage(const formats::Level& level1);

  // Makes level 1's inputs from s.frags (varyings, then depth and pixel
  // position, each through its storage) and runs `worker` over them. The
  // framebuffer size places normalized pixel positions. Sets s.counters when
  // `count` (written is left to the compositor); s.lane_instructions always.
  void shade(ShadedFragments& s, LevelWorker& worker, const ProgramInputs& in, uint32_t width, uint32_t height,
             bool count) const;

  // Payload words of one rasterizer -> fragment and fragment -> compositor packet.
  uint32_t in_words() const { return in_words_; }
  uint32_t out_words() const { return out_words_; }

 private:
  formats::PacketLayout inputs_;
  uint32_t in_words_, out_words_;
};

// Whether fragment level `l1` writes the pixel position it was given, so
// every fragment lands on the pixel the rasterizer produced it for: then
// rows of the framebuffer can be rasterized, shaded and composited
// independently of each other.
bool position_passes_through(const formats::Level& l1);

// Whether fragment level `l1` needs whole 2x2 quads (helper lanes) with the
// samplers bound in `textures`: an instruction that reads its quad, unless
// it is a lookup whose sampler has no level of detail to choose.
bool needs_quads(const formats::Level& l1, const TextureBindings& textures);

}  // namespace smash::detail
