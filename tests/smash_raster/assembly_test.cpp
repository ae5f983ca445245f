// Primitive assembly for the three modes and small counts.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "smash/raster.h"

namespace {

using formats::PrimitiveMode;
using Tris = std::vector<std::array<uint32_t, 3>>;

TEST(RasterAssembly, Triangles) {
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 0), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 1), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 2), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 3), (Tris{{0, 1, 2}}));
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 5), (Tris{{0, 1, 2}}));
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 6), (Tris{{0, 1, 2}, {3, 4, 5}}));
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::Triangles, 8), (Tris{{0, 1, 2}, {3, 4, 5}}));
}

TEST(RasterAssembly, TriangleStrip) {
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleStrip, 0), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleStrip, 1), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleStrip, 2), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleStrip, 3), (Tris{{0, 1, 2}}));
  // Odd triangles swap their first two vertices to keep the winding.
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleStrip, 5), (Tris{{0, 1, 2}, {2, 1, 3}, {2, 3, 4}}));
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleStrip, 6),
            (Tris{{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {4, 3, 5}}));
}

TEST(RasterAssembly, TriangleFan) {
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleFan, 0), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleFan, 1), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleFan, 2), Tris{});
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleFan, 3), (Tris{{0, 1, 2}}));
  EXPECT_EQ(smash::assemble_triangles(PrimitiveMode::TriangleFan, 5), (Tris{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

// A strip of a quad row keeps one winding: every triangle of a zig-zag strip
// has the same signed area sign.
TEST(RasterAssembly, StripKeepsWinding) {
  // Vertices 0, 2, 4, ... on the top row, 1, 3, 5, ... on the bottom.
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i < 9; ++i) p.push_back({double(i / 2), double(i % 2)});
  int positive = 0, negative = 0;
  for (const auto& t : smash::assemble_triangles(PrimitiveMode::TriangleStrip, 9)) {
    const auto &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    (area > 0 ? positive : negative)++;
  }
  EXPECT_EQ(positive * negative, 0);
  EXPECT_EQ(positive + negative, 7);
}

}  // namespace
