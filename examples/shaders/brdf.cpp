// Separable BRDFs with material mapping (section 5.2): two materials, the
// first with parabolic-map factors, the second with cube-map factors.
// brdf_unrolled is 5.2.2 (a host loop unrolls the sum); brdf_conditional is
// 5.2.3 (SH_IF skips a material where its map is zero).
#include <sh/stub.h>

#include "globals.h"
#include "satin_analytic.h"

namespace {
listings::Brdf& brdf() {
  static listings::Brdf b;
  return b;
}
}  // namespace

SH_MODULE(brdf_unrolled) {
  return {listings::brdf_vertex(globals()), listings::brdf_fragment_unrolled(brdf())};
}

SH_MODULE(brdf_conditional) {
  return {listings::brdf_vertex(globals()), listings::brdf_fragment_conditional(brdf())};
}

// The ground truth of the factored shaders (issue 19): the analytic satin
// BRDF evaluated per fragment, no BRDF textures (satin_analytic.h).
namespace {
listings::SatinAnalytic& satin() {
  static listings::SatinAnalytic s;
  return s;
}
}  // namespace

SH_MODULE(brdf_analytic) {
  return {listings::brdf_vertex(globals()), listings::satin_analytic_fragment(satin())};
}
