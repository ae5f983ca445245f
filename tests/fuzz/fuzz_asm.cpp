// libFuzzer target: the assembler.
// Property: any text is rejected with a FormatError or assembles; a module
// the writer accepts round-trips through the canonical text exactly.
#include <cstdlib>

#include "formats/smb.h"
#include "formats/text.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<uint8_t> bytes;
  try {
    bytes = formats::write_smb(formats::assemble(text, "fuzz.sasm"));
  } catch (const formats::FormatError&) {
    return 0;
  }
  std::string canonical = formats::disassemble(formats::read_smb(bytes));
  if (formats::write_smb(formats::assemble(canonical)) != bytes) std::abort();
  if (formats::disassemble(formats::assemble(canonical)) != canonical) std::abort();
  return 0;
}
