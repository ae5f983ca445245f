// Runs compiled artifacts on the SMASH simulator, one level at a time, for
// the listing tests: the .smb is read back (and so validated), attributes
// are set by name, the host program recomputes hidden attributes, and a
// batch of random lanes runs through one level.
#pragma once

#include <gtest/gtest.h>

#include <formats/smb.h>
#include <sh/sh.h>
#include <smash/host_program.h>
#include <smash/shader_unit.h>
#include <smash/texture.h>

#include <array>
#include <random>
#include <string>
#include <vector>

namespace shtest {

struct MachineRun {
  formats::Module module;
  std::vector<formats::Vec4> constants;
  smash::TextureBindings textures;
  smash::Stats stats;

  explicit MachineRun(const sh::Artifact& a) : module(formats::read_smb(a.smb)), constants(module.constants) {}

  const formats::AttributeBinding* attribute(const std::string& name) const {
    for (const auto& b : module.attributes)
      if (b.name == name) return &b;
    return nullptr;
  }
  // Tuples take 1..4 values; matrices 16, row-major.
  void set(const std::string& name, const std::vector<float>& v) {
    const formats::AttributeBinding* b = attribute(name);
    ASSERT_NE(b, nullptr) << "no attribute " << name;
    for (size_t i = 0; i < v.size(); ++i) constants[b->slot + i / 4][i % 4] = v[i];
  }
  void bind(const std::string& name, smash::Texture t, smash::Sampler s = {}) {
    for (const auto& b : module.textures)
      if (b.name == name) {
        textures.bind(b.unit, std::move(t), s);
        return;
      }
    ADD_FAILURE() << "no texture " << name;
  }
  void run_host() { smash::run_host_program(module, constants); }

  // Runs `lanes` lanes through `level`; `inputs[p][lane]` is parameter p.
  smash::Batch run(uint32_t level, const std::vector<std::vector<std::array<float, 4>>>& inputs, uint32_t lanes) {
    smash::ShaderUnit unit(module, level, "test", smash::Precision::Reference);
    smash::Batch b(lanes, unit.input_count(), unit.output_count());
    for (uint32_t p = 0; p < unit.input_count(); ++p)
      for (uint32_t l = 0; l < lanes; ++l)
        for (uint32_t c = 0; c < 4; ++c) b.in(p, c, l) = inputs[p][l][c];
    unit.run(b, constants, &textures, &stats);
    return b;
  }
};

// A texture of constant value.
inline smash::Texture solid(formats::TextureTarget target, std::array<float, 4> v, uint32_t channels = 3) {
  smash::Texture t = smash::Texture::create(target, smash::TexelFormat::F32, channels, 1, 1, 1);
  uint32_t faces = target == formats::TextureTarget::Cube ? 6 : 1;
  for (uint32_t f = 0; f < faces; ++f) t.set_texel(0, 0, f, v);
  return t;
}

// A ramp: texel k holds (k + 0.5) / n in every channel along x (or y), so a
// linear lookup at s in [0.5/n, 1 - 0.5/n] returns s exactly.
inline smash::Texture ramp(formats::TextureTarget target, uint32_t n, bool along_y = false, uint32_t channels = 3) {
  uint32_t w = along_y ? 1 : n, h = target == formats::TextureTarget::Tex1D ? 1 : (along_y ? n : 1);
  smash::Texture t = smash::Texture::create(target, smash::TexelFormat::F32, channels, w, h, 1);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      float s = (float((along_y ? y : x)) + 0.5f) / float(n);
      t.set_texel(x, y, 0, {s, s, s, 1.0f});
    }
  return t;
}

inline smash::Sampler clamped_linear() {
  smash::Sampler s;
  s.wrap = {smash::Wrap::Clamp, smash::Wrap::Clamp, smash::Wrap::Clamp};
  return s;
}

}  // namespace shtest
