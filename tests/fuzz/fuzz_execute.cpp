// libFuzzer target: load, validate, then execute one batch of every level
// (and the host program) with inputs derived from the artifact. The harness
// repairs checksums first so that mutations get past them.
// Property: a program that passes validation runs to completion or stops
// with a reported MachineError within its instruction budget; nothing
// crashes, reads out of bounds or hangs.
#include <cmath>
#include <limits>

#include "formats/smb.h"
#include "smash/host_program.h"
#include "smash/shader_unit.h"

namespace {

// Lookups return the coordinate, so texture paths run without image data.
class EchoTextures : public smash::TextureUnits {
 public:
  void sample(uint32_t, formats::TextureTarget, const smash::LookupArgs& a) override {
    for (uint32_t l = 0; l < smash::kBatchWidth; ++l)
      for (int c = 0; c < 4; ++c)
        if (a.out[c]) a.out[c][l] = a.coord[c] ? a.coord[c][l] : 0.0f;
  }
};

float input_value(uint32_t i) {
  static const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 1e-40f, 3e38f,
                                  std::numeric_limits<float>::infinity(),
                                  -std::numeric_limits<float>::infinity(),
                                  std::numeric_limits<float>::quiet_NaN(), 1e7f, 255.0f};
  uint32_t h = i * 2654435761u;
  return (h >> 28) < 12 ? special[h >> 28] : float(int32_t(h) % 2000) / 100.0f;
}

uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}
void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}

// Rewrites the header and section checksums, so that mutations reach the
// validator's deeper rules and the interpreter instead of stopping at a CRC.
void fix_checksums(std::vector<uint8_t>& b) {
  if (b.size() < 24) return;
  uint32_t header_size = le32(b, 12);
  if (header_size < 24 || header_size > b.size()) return;
  put32(b, 20, 0);
  put32(b, 20, formats::crc32(std::span(b).first(header_size)));
  size_t at = header_size;
  while (at + 12 <= b.size()) {
    uint32_t n = le32(b, at + 4);
    if (n > b.size() - at - 12) return;
    put32(b, at + 8, formats::crc32(std::span(b).subspan(at + 12, n)));
    at += 12 + size_t(n);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  fix_checksums(bytes);
  formats::Module m;
  try {
    m = formats::read_smb(bytes);
  } catch (const formats::FormatError&) {
    return 0;
  }
  std::vector<formats::Vec4> constants = m.constants;
  smash::run_host_program(m, constants);
  EchoTextures textures;
  smash::UnitOptions options;
  options.instruction_budget = 1u << 14;
  for (const formats::Level& level : m.levels) {
    for (smash::Precision p : {smash::Precision::Accurate, smash::Precision::Reference, smash::Precision::Fast,
                               smash::Precision::Half}) {
      smash::ShaderUnit unit(m, level.level, "fuzz", p, options);
      smash::Batch batch(smash::kBatchWidth, unit.input_count(), unit.output_count());
      for (size_t i = 0; i < batch.inputs.size(); ++i) batch.inputs[i] = input_value(uint32_t(i + size));
      if (level.level > 0) {
        batch.live.assign(batch.count, 1);
        batch.live[1] = batch.live[6] = 0;
      }
      try {
        unit.run(batch, constants, &textures);
      } catch (const smash::MachineError&) {
      }
    }
  }
  return 0;
}
