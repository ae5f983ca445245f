// Primitive assembly (pipeline/primitive_assembly.h): the primitives of a
// host stream, element lists naming the vertices sent, and the triangles
// handed on in primitive order.
#include <gtest/gtest.h>

#include "pipeline/primitive_assembly.h"
#include "pipeline_test_util.h"

using namespace smash_test;
using formats::PrimitiveMode;
using smash::detail::Primitive;

namespace {

const formats::PacketLayout kOneParam{{formats::ParamDecl{"p", formats::Semantic::Point, formats::Storage::F32, 4, true}}};

std::vector<std::array<int, 3>> triangles(const std::vector<Primitive>& prims) {
  std::vector<std::array<int, 3>> out;
  smash::detail::assemble(prims, [&](uint32_t a, uint32_t b, uint32_t c) { out.push_back({int(a), int(b), int(c)}); });
  return out;
}

std::vector<Regs> any_vertices(uint32_t n) { return std::vector<Regs>(n, Regs{{0, 0, 0, 1}}); }

}  // namespace

TEST(PrimitiveAssembly, ReadsThePrimitivesOfTheStream) {
  smash::PacketStream s = host_stream(kOneParam, any_vertices(4), PrimitiveMode::TriangleStrip);
  smash::PacketStream second = host_stream(kOneParam, any_vertices(3), PrimitiveMode::TriangleFan);
  second.for_each([&](const formats::PacketHeader& h, std::span<const uint32_t> p) { s.push(h, p); });
  const std::vector<Primitive> prims = smash::detail::read_primitives(s, {});
  ASSERT_EQ(prims.size(), 2u);
  EXPECT_EQ(prims[0].mode, PrimitiveMode::TriangleStrip);
  EXPECT_EQ(prims[0].first, 0u);
  EXPECT_EQ(prims[0].count, 4u);
  EXPECT_EQ(prims[1].mode, PrimitiveMode::TriangleFan);
  EXPECT_EQ(prims[1].first, 4u);
  EXPECT_EQ(prims[1].count, 3u);
  EXPECT_EQ(prims[1].references(), 3u);
  // Strip (0 1 2) (2 1 3), then the fan of vertices 4..6.
  EXPECT_EQ(triangles(prims), (std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 1, 3}, {4, 5, 6}}));
}

TEST(PrimitiveAssembly, ElementsReferenceTheVerticesSent) {
  // A quad of two triangles sharing an edge: 4 vertices sent, 6 references.
  const std::vector<Primitive> prims =
      smash::detail::read_primitives(host_stream(kOneParam, any_vertices(4)), {0, 1, 2, 2, 1, 3});
  ASSERT_EQ(prims.size(), 1u);
  EXPECT_EQ(prims[0].count, 4u);
  EXPECT_EQ(prims[0].references(), 6u);
  EXPECT_EQ(triangles(prims), (std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 1, 3}}));
}

TEST(PrimitiveAssembly, ModesAssembleTheReferencesNotTheVertices) {
  // A strip over references 0 1 2 1: its second triangle swaps its first
  // two references (winding kept), whichever vertices they name.
  std::vector<Primitive> prims = smash::detail::read_primitives(
      host_stream(kOneParam, any_vertices(3), PrimitiveMode::TriangleStrip), {0, 1, 2, 1});
  EXPECT_EQ(triangles(prims), (std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 1, 1}}));
}

TEST(PrimitiveAssembly, AnElementPastTheVerticesSentIsRefused) {
  try {
    smash::detail::read_primitives(host_stream(kOneParam, any_vertices(3)), {0, 1, 3});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "read_primitives: element 3 names no vertex of the 3 the primitive sent");
  }
  EXPECT_THROW(smash::detail::read_primitives(smash::PacketStream{}, {0}), std::invalid_argument);
}

// The count the draw reports progress against (and reserves for) is the
// number of triangles assembled, for every mode and vertex count.
TEST(PrimitiveAssembly, TriangleCountIsTheNumberAssembled) {
  for (PrimitiveMode mode : {PrimitiveMode::Triangles, PrimitiveMode::TriangleStrip, PrimitiveMode::TriangleFan})
    for (uint32_t n = 0; n < 8; ++n) {
      const std::vector<Primitive> prims = {{mode, 0, n, {}}, {mode, n, 4, {0, 1, 2, 3}}};
      EXPECT_EQ(smash::detail::triangle_count(prims), triangles(prims).size()) << n;
      EXPECT_EQ(triangles(prims).size(),
                smash::assemble_triangles(mode, n).size() + smash::assemble_triangles(mode, 4).size())
          << n;
    }
}
