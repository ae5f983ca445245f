// libFuzzer target: the manifest reader and the pair check.
// Property: any text is rejected with a FormatError or accepted; an accepted
// manifest can be checked against any bytes without another exception.
#include "formats/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = formats::parse_manifest(text, "fuzz.json");
  } catch (const formats::FormatError&) {
    return 0;
  }
  try {
    formats::check_pair(j, std::span(data, size), "fuzz.json", "fuzz.smb");
  } catch (const formats::FormatError&) {
  }
  return 0;
}
