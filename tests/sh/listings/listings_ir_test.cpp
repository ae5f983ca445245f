#include <gtest/gtest.h>

#include <cstdio>

#include "paper_listings.h"

namespace {

TEST(ListingsIr, AllDefine) {
  listings::Globals g;
  auto phong = listings::phong(g);
  std::printf("%s\n%s\n", ir::print(phong.vertex.program()).c_str(), ir::print(phong.fragment.program()).c_str());
  listings::Phong p32(g, 32.0, "kd", "ks");
  listings::Brdf b;
  auto hf0 = listings::brdf_vertex(g);
  auto hf1u = listings::brdf_fragment_unrolled(b);
  auto hf1c = listings::brdf_fragment_conditional(b);
  std::printf("%s\n", ir::print(hf1c.program()).c_str());
  auto pnm0 = listings::noise_vertex(g);
  auto pnm1 = listings::noise_fragment(g, 4);
  auto pnm8 = listings::noise_fragment(g, 8);
  auto julia = listings::julia(g);
  std::printf("%s\n%s\n", ir::print(julia.vertex.program()).c_str(), ir::print(julia.fragment.program()).c_str());
}

}  // namespace
