// libFuzzer target: the .smb reader and validator.
// Property: any input is either rejected with a FormatError, or accepted; an
// accepted version-1.0 file is the canonical encoding of what was read (the
// writer reproduces it byte for byte) and survives the text round trip.
#include <cstdlib>

#include "formats/smb.h"
#include "formats/text.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::span<const uint8_t> in(data, size);
  formats::Module m;
  try {
    m = formats::read_smb(in);
  } catch (const formats::FormatError&) {
    return 0;
  }
  if (formats::read_smb_header(in).minor != formats::kFormatMinor) return 0;
  std::vector<uint8_t> out = formats::write_smb(m);
  if (out.size() != size || !std::equal(out.begin(), out.end(), data)) std::abort();
  std::vector<uint8_t> again = formats::write_smb(formats::assemble(formats::disassemble(m)));
  if (again != out) std::abort();
  return 0;
}
