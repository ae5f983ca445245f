#include "smash/geometry.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace smash {

Mesh make_sphere(uint32_t slices, uint32_t stacks) {
  if (slices < 3 || stacks < 2 || slices > 4096 || stacks > 4096)
    throw std::invalid_argument("make_sphere: slices 3..4096 and stacks 2..4096");
  Mesh m;
  const double pi = std::numbers::pi;
  for (uint32_t j = 0; j <= stacks; ++j) {
    double v = double(j) / stacks, theta = v * pi;  // from +y down
    for (uint32_t i = 0; i <= slices; ++i) {
      double u = double(i) / slices, phi = u * 2 * pi;
      double x = std::sin(theta) * std::sin(phi), y = std::cos(theta), z = std::sin(theta) * std::cos(phi);
      for (double c : {x, y, z}) {
        m.positions.push_back(float(c));
        m.normals.push_back(float(c));
      }
      for (double c : {std::cos(phi), 0.0, -std::sin(phi)}) m.tangents.push_back(float(c));
      m.uvs.push_back(float(u));
      m.uvs.push_back(float(v));
    }
  }
  uint32_t row = slices + 1;
  for (uint32_t j = 0; j < stacks; ++j)
    for (uint32_t i = 0; i < slices; ++i) {
      uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      if (j != 0) m.indices.insert(m.indices.end(), {a, c, b});
      if (j != stacks - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  return m;
}

Mesh make_plane(uint32_t n) {
  if (n < 1 || n > 4096) throw std::invalid_argument("make_plane: n 1..4096");
  Mesh m;
  for (uint32_t j = 0; j <= n; ++j)
    for (uint32_t i = 0; i <= n; ++i) {
      float u = float(i) / float(n), v = float(j) / float(n);
      m.positions.insert(m.positions.end(), {2 * u - 1, 1 - 2 * v, 0});
      m.normals.insert(m.normals.end(), {0, 0, 1});
      m.tangents.insert(m.tangents.end(), {1, 0, 0});
      m.uvs.insert(m.uvs.end(), {u, v});
    }
  uint32_t row = n + 1;
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

void fill_bitangents(Mesh& m) {
  m.bitangents.clear();
  size_t n = m.vertex_count();
  if (m.normals.size() != 3 * n || m.tangents.size() != 3 * n) return;
  m.bitangents.resize(3 * n);
  for (size_t v = 0; v < n; ++v) {
    const float* a = &m.normals[3 * v];
    const float* b = &m.tangents[3 * v];
    m.bitangents[3 * v] = a[1] * b[2] - a[2] * b[1];
    m.bitangents[3 * v + 1] = a[2] * b[0] - a[0] * b[2];
    m.bitangents[3 * v + 2] = a[0] * b[1] - a[1] * b[0];
  }
}

}  // namespace smash
