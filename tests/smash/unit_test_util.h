// Helpers shared by the shader-unit tests: assemble text, round-trip it
// through the .smb codec (so programs are validated), run it.
#pragma once

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "formats/smb.h"
#include "formats/text.h"
#include "smash/shader_unit.h"

namespace smash_test {

using formats::Vec4;

inline formats::Module load(const std::string& text) {
  formats::Module m = formats::assemble(text, "test.sasm");
  std::vector<uint8_t> bytes = formats::write_smb(m);
  return formats::read_smb(bytes);
}

inline const smash::Precision kAllModes[] = {smash::Precision::Reference, smash::Precision::Accurate,
                                             smash::Precision::Fast, smash::Precision::Half};

// A vertex-level module: inputs i0..i2 (f32x4), outputs o0, o1 (f32x4) and
// o2 (the position).
inline std::string vertex_text(const std::string& consts, const std::string& code, int temps = 4,
                               const std::string& textures = "") {
  return ".smash 1.0\n" + consts + "\n" + textures + "\n.level 0 temps " + std::to_string(temps) +
         "\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n.input \"c\" param f32x4\n"
         ".output \"r\" param f32x4\n.output \"s\" param f32x4\n.output \"pd\" point f32x4\n" +
         code + "\n";
}

// A module whose fragment level (1) has inputs i0, i1 (f32x4), i2 depth,
// i3 x,y and outputs o0 (f32x4), o1 depth, o2 x,y.
inline std::string fragment_text(const std::string& consts, const std::string& code, int temps = 4,
                                 const std::string& textures = "") {
  return ".smash 1.0\n" + consts + "\n" + textures +
         "\n.level 0 temps 0\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n"
         ".output \"a\" param f32x4\n.output \"b\" param f32x4\n.output \"pd\" point f32x4\n"
         "  MOV o0, i0\n  MOV o1, i1\n  MOV o2, i0\n"
         "\n.level 1 temps " +
         std::to_string(temps) +
         "\n.input \"a\" param f32x4\n.input \"b\" param f32x4\n.input \"pdz\" param f32x1\n"
         ".input \"pdxy\" param f32x2\n.output \"fc\" color f32x4\n.output \"fpdz\" param f32x1\n"
         ".output \"fpdxy\" param f32x2\n" +
         code + "\n";
}

using Regs = std::vector<Vec4>;  // one 4-tuple per register

// Runs `lanes` (inputs per lane) and returns the outputs per lane.
inline std::vector<Regs> run(smash::ShaderUnit& unit, const formats::Module& m, const std::vector<Regs>& lanes,
                             smash::TextureUnits* tex = nullptr, smash::Stats* stats = nullptr,
                             const std::vector<uint8_t>& live = {}, std::vector<uint8_t>* killed = nullptr,
                             float fill = 0.0f) {
  smash::Batch b(uint32_t(lanes.size()), unit.input_count(), unit.output_count());
  for (uint32_t l = 0; l < lanes.size(); ++l)
    for (uint32_t r = 0; r < unit.input_count() && r < lanes[l].size(); ++r)
      for (uint32_t c = 0; c < 4; ++c) b.in(r, c, l) = lanes[l][r][c];
  std::fill(b.outputs.begin(), b.outputs.end(), fill);
  b.live = live;
  unit.run(b, m.constants, tex, stats);
  std::vector<Regs> out(lanes.size(), Regs(unit.output_count()));
  for (uint32_t l = 0; l < lanes.size(); ++l)
    for (uint32_t r = 0; r < unit.output_count(); ++r)
      for (uint32_t c = 0; c < 4; ++c) out[l][r][c] = b.out(r, c, l);
  if (killed) *killed = b.killed;
  return out;
}

// A texture that returns its (already projected) coordinate and records
// what it was given for the first `lanes` lanes.
class EchoTexture : public smash::TextureUnits {
 public:
  struct Call {
    uint32_t unit = 0;
    formats::TextureTarget target{};
    std::array<std::vector<float>, 4> coord, ddx, ddy;
    std::vector<float> bias;
    bool has_derivatives = false, explicit_derivatives = false, has_bias = false;
    std::vector<uint32_t> active;
    smash::Precision precision = smash::Precision::Reference;  // the mode the lookup was made in
  };
  std::vector<Call> calls;

  void sample(uint32_t unit, formats::TextureTarget target, const smash::LookupArgs& a) override {
    Call c;
    c.unit = unit;
    c.target = target;
    c.has_derivatives = a.ddx[0] != nullptr;
    c.explicit_derivatives = a.explicit_derivatives;
    c.has_bias = a.bias != nullptr;
    c.precision = a.precision;
    c.active.assign(a.active, a.active + a.lanes);
    for (int k = 0; k < 4; ++k) {
      c.coord[k].assign(a.coord[k], a.coord[k] + a.lanes);
      if (a.ddx[k]) c.ddx[k].assign(a.ddx[k], a.ddx[k] + a.lanes);
      if (a.ddy[k]) c.ddy[k].assign(a.ddy[k], a.ddy[k] + a.lanes);
      for (uint32_t l = 0; l < a.lanes; ++l) a.out[k][l] = a.coord[k][l] + float(unit) * 10.0f;
    }
    if (a.bias) c.bias.assign(a.bias, a.bias + a.lanes);
    calls.push_back(std::move(c));
  }
};

}  // namespace smash_test
