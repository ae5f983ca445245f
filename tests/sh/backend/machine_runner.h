// Runs compiled artifacts on libsmash's shader unit (tests only).
#pragma once

#include <array>
#include <vector>

#include "formats/smb.h"
#include "sh/backend.h"
#include "smash/host_program.h"
#include "smash/shader_unit.h"
#include "smash/texture.h"

namespace sh_test {

using Regs = std::vector<formats::Vec4>;  // one 4-tuple per register

// Reads the artifact's bytes back (so the reader validates them) and runs
// the host program, then level `level` over `lanes` (one Regs of inputs per lane).
inline std::vector<Regs> run_level(const sh::Artifact& a, uint32_t level, const std::vector<Regs>& lanes,
                                   smash::TextureUnits* tex = nullptr,
                                   smash::Precision precision = smash::Precision::Accurate,
                                   std::vector<uint8_t>* killed = nullptr) {
  formats::Module m = formats::read_smb(a.smb);
  smash::ShaderUnit unit(m, level, a.name, precision);
  smash::Batch b(uint32_t(lanes.size()), unit.input_count(), unit.output_count());
  for (uint32_t l = 0; l < lanes.size(); ++l)
    for (uint32_t r = 0; r < unit.input_count() && r < lanes[l].size(); ++r)
      for (uint32_t c = 0; c < 4; ++c) b.in(r, c, l) = lanes[l][r][c];
  std::vector<formats::Vec4> constants = m.constants;
  smash::run_host_program(m, constants);  // hidden attributes
  unit.run(b, constants, tex);
  std::vector<Regs> out(lanes.size(), Regs(unit.output_count()));
  for (uint32_t l = 0; l < lanes.size(); ++l)
    for (uint32_t r = 0; r < unit.output_count(); ++r)
      for (uint32_t c = 0; c < 4; ++c) out[l][r][c] = b.out(r, c, l);
  if (killed) *killed = b.killed;
  return out;
}

// Binds every generated texture of `a` (F32 texels) to its unit.
inline void bind_generated(const sh::Artifact& a, smash::TextureBindings& tb, smash::Sampler s = {}) {
  for (const sh::GeneratedTexture& g : a.generated_textures) {
    smash::Texture t = smash::Texture::create(g.target, smash::TexelFormat::F32, g.channels, g.width, g.height, g.depth);
    for (uint32_t z = 0; z < g.depth; ++z)
      for (uint32_t y = 0; y < g.height; ++y)
        for (uint32_t x = 0; x < g.width; ++x) {
          std::array<float, 4> v{0, 0, 0, 1};
          size_t base = ((size_t(z) * g.height + y) * g.width + x) * g.channels;
          for (uint32_t c = 0; c < g.channels; ++c) v[c] = g.texels[base + c];
          t.set_texel(x, y, z, v);
        }
    for (const formats::TextureBinding& b : a.module.textures)
      if (b.name == g.name) tb.bind(b.unit, t, s);
  }
}

}  // namespace sh_test
