/* smash.h is plain C11: this file compiles it as C with -pedantic -Werror
 * (tests/capi/CMakeLists.txt) and uses a few of its types. */
#include "smash/smash.h"

int smash_header_c11_check(void);

int smash_header_c11_check(void) {
  smash_options options;
  smash_sampler sampler;
  smash_status st = SMASH_OK;
  /* The limit functions have the signatures smash.h documents. */
  smash_status (*set_limit)(smash_context*, const char*, uint64_t) = smash_set_limit;
  smash_status (*get_limit)(smash_context*, const char*, uint64_t*) = smash_get_limit;
  /* So do the engine functions, and the enum is int-sized like the others. */
  smash_status (*set_engine)(smash_context*, smash_engine) = smash_set_engine;
  smash_status (*last_engine)(smash_context*, uint32_t, smash_engine*) = smash_last_engine;
  smash_engine engine = SMASH_ENGINE_AUTO;
  uint64_t limit = 0;
  const char* first_limit = smash_limit_name(0);
  smash_options_init(&options);
  smash_sampler_init(&sampler);
  if (first_limit && set_limit(NULL, first_limit, 1) != SMASH_OK) st = get_limit(NULL, first_limit, &limit);
  if (set_engine(NULL, SMASH_ENGINE_NATIVE) != SMASH_OK) st = last_engine(NULL, 0, &engine);
  return (int)sizeof(char[sizeof(smash_engine) == sizeof(int) ? 1 : -1]) + (int)engine + (int)st + (int)options.threads + (int)sampler.mag + (int)(limit & 1u) + SMASH_ABI_VERSION;
}
