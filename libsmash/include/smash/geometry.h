// Procedural geometry for scenes, examples and tests.
#pragma once

#include <cstdint>
#include <vector>

namespace smash {

// An indexed triangle mesh; per-vertex arrays of 3 (positions, normals,
// tangents) and 2 (uvs) floats. Triangles are counter-clockwise seen from
// outside.
struct Mesh;
// Sets m.bitangents to normal x tangent at every vertex (a right-handed
// tangent frame: tangent, bitangent, normal); empty when either is missing.
void fill_bitangents(Mesh& m);

struct Mesh {
  std::vector<float> positions, normals, tangents, uvs;
  // normal x tangent per vertex, where both exist (fill_bitangents)
  std::vector<float> bitangents;
  std::vector<uint32_t> indices;
  uint32_t vertex_count() const { return uint32_t(positions.size() / 3); }
  uint32_t triangle_count() const { return uint32_t(indices.size() / 3); }
};

// A unit sphere at the origin: `slices` around the y axis, `stacks` from
// pole to pole (2 * slices * (stacks - 1) triangles). u runs with the
// longitude, v from the north pole (0) to the south pole (1); tangents
// point along increasing u.
Mesh make_sphere(uint32_t slices, uint32_t stacks);

// The square [-1, 1]^2 in the z = 0 plane facing +z, split into n x n cells.
Mesh make_plane(uint32_t n);

}  // namespace smash
