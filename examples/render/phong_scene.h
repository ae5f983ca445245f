// The Phong sphere of section 5.1 rendered through the paper's sm* API from
// the hand-assembled artifact examples/asm/phong.sasm: a checkerboard kd
// texture, a constant ks texture, a point light. Shared by the example
// program and the tests, so both render exactly the same scene.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "smash/geometry.h"
#include "smash/sm.h"

namespace phong_scene {

// Row-major values of a GLM (column-major) matrix.
inline std::vector<float> rows(const glm::mat4& m) {
  std::vector<float> v(16);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v[size_t(r * 4 + c)] = m[c][r];
  return v;
}

inline smash::Texture checkerboard(uint32_t size, uint32_t squares) {
  smash::Texture t = smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::U8, 3, size, size);
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      bool odd = ((x * squares / size) + (y * squares / size)) % 2;
      t.set_texel(x, y, 0, odd ? std::array<float, 4>{0.8f, 0.25f, 0.15f, 1} : std::array<float, 4>{0.9f, 0.85f, 0.7f, 1});
    }
  return t;
}

inline glm::mat4 modelview() {
  return glm::translate(glm::mat4(1), glm::vec3(0, 0, -3)) * glm::rotate(glm::mat4(1), 0.4f, glm::vec3(1, 0, 0));
}
inline glm::mat4 perspective() { return glm::perspective(glm::radians(45.0f), 1.0f, 0.5f, 10.0f); }

// Sets attributes and textures, clears, and draws the sphere in immediate
// mode with the calls of section 3 (smNormal3fv, smTexCoord2fv, smVertex3fv
// in the order the vertex program declares its inputs: ui, nm, pm).
// Binds the scene's state (attributes, textures, framebuffer) without drawing.
inline void setup(smash::Context& ctx, uint32_t size, smash::Sampler kd_sampler = {}) {
  ctx.set_framebuffer(size, size);
  ctx.set_depth_test(smash::DepthTest::Less);
  ctx.set_cull(smash::CullMode::Back);
  ctx.clear({0.1f, 0.1f, 0.15f, 1.0f});
  ctx.set_attribute("modelview", rows(modelview()));
  ctx.set_attribute("perspective", rows(perspective()));
  ctx.set_attribute("light_position", std::vector<float>{3, 3, 0});
  ctx.set_attribute("light_color", std::vector<float>{18, 18, 18});
  ctx.set_attribute("phong_exp", std::vector<float>{32});
  ctx.bind_texture("phong_kd", checkerboard(256, 16), kd_sampler);
  smash::Texture ks = smash::Texture::create(formats::TextureTarget::Tex2D, smash::TexelFormat::U8, 3, 1, 1);
  ks.set_texel(0, 0, 0, {0.5f, 0.5f, 0.5f, 1});
  ctx.bind_texture("phong_ks", ks, smash::Sampler{});
}

inline void render(smash::Context& ctx, uint32_t size, uint32_t slices = 64, uint32_t stacks = 32,
                   smash::Sampler kd_sampler = {}) {
  setup(ctx, size, kd_sampler);
  smash::Mesh sphere = smash::make_sphere(slices, stacks);
  smash::smMakeCurrent(&ctx);
  smash::smBegin(smash::SM_TRIANGLES);
  for (uint32_t i : sphere.indices) {
    smash::smTexCoord2fv(&sphere.uvs[2 * i]);
    smash::smNormal3fv(&sphere.normals[3 * i]);
    smash::smVertex3fv(&sphere.positions[3 * i]);
  }
  smash::smEnd();
  smash::smMakeCurrent(nullptr);
}

}  // namespace phong_scene
