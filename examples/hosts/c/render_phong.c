/*
 * render_phong ARTIFACT.smb MANIFEST.json OUT.png [SIZE] [THREADS]
 *
 * A C11 host of the SMASH C ABI (smash.h): renders the Phong sphere of
 * section 5.1 from the pair that `shc asm examples/asm/phong.sasm` writes,
 * with exactly the scene of examples/render/phong_scene.h (same matrices,
 * light, textures and sphere), so its image is the same bytes as the C++
 * example's (phong_sphere ARTIFACT OUT.png SIZE THREADS). MANIFEST may be
 * "-" to check the .json beside the .smb if there is one. SIZE defaults to
 * 512, THREADS to 0 (every core; the image does not depend on it).
 *
 * The matrices are computed as GLM computes them (glm::perspective,
 * glm::translate, glm::rotate and the matrix product, in float, in GLM's
 * order of operations), and the sphere as smash::make_sphere computes it
 * (libsmash/src/pipeline/geometry.cpp), so every value is the same float.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "smash/smash.h"

/* ---- matrices: column-major float[4][4] (m[column][row]), as GLM stores them */

typedef struct mat4 {
  float m[4][4];
} mat4;

static mat4 mat4_identity(void) {
  mat4 r;
  int c, k;
  for (c = 0; c < 4; ++c)
    for (k = 0; k < 4; ++k) r.m[c][k] = c == k ? 1.0f : 0.0f;
  return r;
}

/* glm::translate(m, v): Result[3] = m[0] * v[0] + m[1] * v[1] + m[2] * v[2] + m[3]. */
static mat4 mat4_translate(mat4 m, float x, float y, float z) {
  mat4 r = m;
  int k;
  for (k = 0; k < 4; ++k) r.m[3][k] = m.m[0][k] * x + m.m[1][k] * y + m.m[2][k] * z + m.m[3][k];
  return r;
}

/* glm::rotate(m, angle, axis). */
static mat4 mat4_rotate(mat4 m, float angle, float vx, float vy, float vz) {
  const float c = cosf(angle), s = sinf(angle);
  const float inv = 1.0f / sqrtf(vx * vx + vy * vy + vz * vz); /* glm::normalize */
  const float axis[3] = {vx * inv, vy * inv, vz * inv};
  const float temp[3] = {(1.0f - c) * axis[0], (1.0f - c) * axis[1], (1.0f - c) * axis[2]};
  float rot[3][3];
  mat4 r;
  int i, k;
  rot[0][0] = c + temp[0] * axis[0];
  rot[0][1] = temp[0] * axis[1] + s * axis[2];
  rot[0][2] = temp[0] * axis[2] - s * axis[1];
  rot[1][0] = temp[1] * axis[0] - s * axis[2];
  rot[1][1] = c + temp[1] * axis[1];
  rot[1][2] = temp[1] * axis[2] + s * axis[0];
  rot[2][0] = temp[2] * axis[0] + s * axis[1];
  rot[2][1] = temp[2] * axis[1] - s * axis[0];
  rot[2][2] = c + temp[2] * axis[2];
  for (i = 0; i < 3; ++i)
    for (k = 0; k < 4; ++k) r.m[i][k] = m.m[0][k] * rot[i][0] + m.m[1][k] * rot[i][1] + m.m[2][k] * rot[i][2];
  for (k = 0; k < 4; ++k) r.m[3][k] = m.m[3][k];
  return r;
}

/* glm::perspective (right-handed, clip z in -1..1), fovy in radians. */
static mat4 mat4_perspective(float fovy, float aspect, float znear, float zfar) {
  const float tan_half = tanf(fovy / 2.0f);
  mat4 r;
  memset(&r, 0, sizeof r);
  r.m[0][0] = 1.0f / (aspect * tan_half);
  r.m[1][1] = 1.0f / tan_half;
  r.m[2][2] = -(zfar + znear) / (zfar - znear);
  r.m[2][3] = -1.0f;
  r.m[3][2] = -(2.0f * zfar * znear) / (zfar - znear);
  return r;
}

/* glm's mat4 * mat4: Result[i] = A[0] * B[i][0] + A[1] * B[i][1] + A[2] * B[i][2] + A[3] * B[i][3]. */
static mat4 mat4_mul(mat4 a, mat4 b) {
  mat4 r;
  int i, k;
  for (i = 0; i < 4; ++i)
    for (k = 0; k < 4; ++k)
      r.m[i][k] = a.m[0][k] * b.m[i][0] + a.m[1][k] * b.m[i][1] + a.m[2][k] * b.m[i][2] + a.m[3][k] * b.m[i][3];
  return r;
}

/* Row-major values, as smash_set_attribute takes them. */
static void mat4_rows(mat4 m, float out[16]) {
  int r, c;
  for (r = 0; r < 4; ++r)
    for (c = 0; c < 4; ++c) out[r * 4 + c] = m.m[c][r];
}

/* glm::radians(float). */
static float radians(float degrees) { return degrees * (float)0.01745329251994329576923690768489; }

/* ---- the sphere of smash::make_sphere -------------------------------------- */

typedef struct mesh {
  float *positions, *normals, *uvs;
  uint32_t *indices;
  uint32_t vertex_count;
  size_t index_count;
} mesh;

static void mesh_free(mesh* m) {
  free(m->positions);
  free(m->normals);
  free(m->uvs);
  free(m->indices);
  memset(m, 0, sizeof *m);
}

static int make_sphere(uint32_t slices, uint32_t stacks, mesh* m) {
  const double pi = 3.14159265358979323846; /* std::numbers::pi */
  uint32_t i, j, row = slices + 1;
  size_t v = 0, n = 0;
  memset(m, 0, sizeof *m);
  m->vertex_count = (stacks + 1) * (slices + 1);
  m->positions = malloc(sizeof(float) * 3 * m->vertex_count);
  m->normals = malloc(sizeof(float) * 3 * m->vertex_count);
  m->uvs = malloc(sizeof(float) * 2 * m->vertex_count);
  m->indices = malloc(sizeof(uint32_t) * 6 * (size_t)slices * stacks);
  if (!m->positions || !m->normals || !m->uvs || !m->indices) {
    mesh_free(m);
    return 0;
  }
  for (j = 0; j <= stacks; ++j) {
    double vv = (double)j / stacks, theta = vv * pi; /* from +y down */
    for (i = 0; i <= slices; ++i) {
      double u = (double)i / slices, phi = u * 2 * pi;
      double xyz[3];
      int k;
      xyz[0] = sin(theta) * sin(phi);
      xyz[1] = cos(theta);
      xyz[2] = sin(theta) * cos(phi);
      for (k = 0; k < 3; ++k) {
        m->positions[3 * v + (size_t)k] = (float)xyz[k];
        m->normals[3 * v + (size_t)k] = (float)xyz[k];
      }
      m->uvs[2 * v] = (float)u;
      m->uvs[2 * v + 1] = (float)vv;
      ++v;
    }
  }
  for (j = 0; j < stacks; ++j)
    for (i = 0; i < slices; ++i) {
      uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      if (j != 0) {
        m->indices[n++] = a;
        m->indices[n++] = c;
        m->indices[n++] = b;
      }
      if (j != stacks - 1) {
        m->indices[n++] = b;
        m->indices[n++] = c;
        m->indices[n++] = d;
      }
    }
  m->index_count = n;
  return 1;
}

/* ---- textures of phong_scene.h ------------------------------------------------ */

static smash_status checkerboard(uint32_t size, uint32_t squares, smash_texture** out) {
  static const float odd_color[3] = {0.8f, 0.25f, 0.15f}, even_color[3] = {0.9f, 0.85f, 0.7f};
  float* texels = malloc(sizeof(float) * 3 * size * size);
  uint32_t x, y;
  smash_status st;
  if (!texels) return SMASH_ERROR_INTERNAL;
  for (y = 0; y < size; ++y)
    for (x = 0; x < size; ++x) {
      uint32_t odd = ((x * squares / size) + (y * squares / size)) % 2;
      memcpy(&texels[3 * ((size_t)y * size + x)], odd ? odd_color : even_color, sizeof odd_color);
    }
  st = smash_texture_create(size, size, 3, SMASH_TEXEL_U8, texels, out);
  free(texels);
  return st;
}

/* ---- main ------------------------------------------------------------------------ */

static int check(smash_status st, smash_context* ctx, const char* what) {
  if (st == SMASH_OK) return 1;
  fprintf(stderr, "render_phong: %s failed (%s): %s\n", what, smash_status_name(st), smash_last_error(ctx));
  return 0;
}

int main(int argc, char** argv) {
  const char *smb, *json, *out_path;
  uint32_t size = 512, threads = 0;
  smash_options options;
  smash_context* ctx = NULL;
  smash_texture *kd = NULL, *ks = NULL;
  mesh sphere;
  int ok = 0;
  float modelview[16], perspective[16];
  static const float light_position[3] = {3, 3, 0}, light_color[3] = {18, 18, 18}, phong_exp[1] = {32};
  static const float clear_color[4] = {0.1f, 0.1f, 0.15f, 1.0f}, ks_texel[3] = {0.5f, 0.5f, 0.5f};

  if (argc < 4) {
    fprintf(stderr, "usage: render_phong ARTIFACT.smb MANIFEST.json|- OUT.png [SIZE] [THREADS]\n");
    return 2;
  }
  smb = argv[1];
  json = strcmp(argv[2], "-") == 0 ? NULL : argv[2];
  out_path = argv[3];
  if (argc > 4) size = (uint32_t)strtoul(argv[4], NULL, 10);
  if (argc > 5) threads = (uint32_t)strtoul(argv[5], NULL, 10);

  mat4_rows(mat4_mul(mat4_translate(mat4_identity(), 0, 0, -3), mat4_rotate(mat4_identity(), 0.4f, 1, 0, 0)),
            modelview);
  mat4_rows(mat4_perspective(radians(45.0f), 1.0f, 0.5f, 10.0f), perspective);
  if (!make_sphere(64, 32, &sphere)) {
    fprintf(stderr, "render_phong: out of memory\n");
    return 1;
  }

  smash_options_init(&options);
  options.threads = threads;
  if (!check(smash_context_create(&options, &ctx), NULL, "smash_context_create")) goto done;
  if (!check(smash_load(ctx, smb, json), ctx, "smash_load")) goto done;

  /* phong_scene::setup */
  if (!check(smash_set_framebuffer(ctx, size, size), ctx, "smash_set_framebuffer")) goto done;
  if (!check(smash_set_depth_test(ctx, SMASH_DEPTH_LESS), ctx, "smash_set_depth_test")) goto done;
  if (!check(smash_set_cull(ctx, SMASH_CULL_BACK), ctx, "smash_set_cull")) goto done;
  if (!check(smash_clear(ctx, clear_color), ctx, "smash_clear")) goto done;
  if (!check(smash_set_attribute(ctx, "modelview", modelview, 16), ctx, "set modelview")) goto done;
  if (!check(smash_set_attribute(ctx, "perspective", perspective, 16), ctx, "set perspective")) goto done;
  if (!check(smash_set_attribute(ctx, "light_position", light_position, 3), ctx, "set light_position")) goto done;
  if (!check(smash_set_attribute(ctx, "light_color", light_color, 3), ctx, "set light_color")) goto done;
  if (!check(smash_set_attribute(ctx, "phong_exp", phong_exp, 1), ctx, "set phong_exp")) goto done;
  if (!check(checkerboard(256, 16, &kd), NULL, "checkerboard")) goto done;
  if (!check(smash_bind_texture(ctx, "phong_kd", kd, NULL), ctx, "bind phong_kd")) goto done;
  if (!check(smash_texture_create(1, 1, 3, SMASH_TEXEL_U8, ks_texel, &ks), NULL, "ks texture")) goto done;
  if (!check(smash_bind_texture(ctx, "phong_ks", ks, NULL), ctx, "bind phong_ks")) goto done;

  /* The sphere, inputs in the vertex program's order: ui, nm, pm. */
  {
    const float* params[3];
    const uint32_t components[3] = {2, 3, 3};
    params[0] = sphere.uvs;
    params[1] = sphere.normals;
    params[2] = sphere.positions;
    if (!check(smash_draw_elements(ctx, SMASH_TRIANGLES, 3, params, components, sphere.vertex_count, sphere.indices,
                                   sphere.index_count),
               ctx, "smash_draw_elements"))
      goto done;
  }
  if (!check(smash_write_image(ctx, out_path), ctx, "smash_write_image")) goto done;
  printf("%s: %ux%u, %zu triangles\n", out_path, (unsigned)size, (unsigned)size, sphere.index_count / 3);
  ok = 1;

done:
  smash_texture_destroy(kd);
  smash_texture_destroy(ks);
  smash_context_destroy(ctx);
  mesh_free(&sphere);
  return ok ? 0 : 1;
}
