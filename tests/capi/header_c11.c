/* smash.h is plain C11: this file compiles it as C with -pedantic -Werror
 * (tests/capi/CMakeLists.txt) and uses a few of its types. */
#include "smash/smash.h"

int smash_header_c11_check(void);

int smash_header_c11_check(void) {
  smash_options options;
  smash_sampler sampler;
  smash_status st = SMASH_OK;
  smash_options_init(&options);
  smash_sampler_init(&sampler);
  return (int)st + (int)options.threads + (int)sampler.mag + SMASH_ABI_VERSION;
}
