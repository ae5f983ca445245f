/*
 * render_scene SCENE.json [OUT.png]
 *
 * The smallest C host of the SMASH C ABI (smash.h): renders a scene file
 * (docs/scene.md) as `shc render SCENE.json` does, and writes the image to
 * OUT.png, or where `shc render` writes it (the scene's "output", else the
 * scene with .png). docs/c-host.md shows how to compile it against an
 * installed libsmash with pkg-config.
 */
#include <stdio.h>

#include "smash/smash.h"

int main(int argc, char** argv) {
  smash_context* ctx = NULL;
  smash_options options;
  smash_status status;
  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: %s SCENE.json [OUT.png]\n", argv[0]);
    return 2;
  }
  smash_options_init(&options);
  options.threads = 0; /* every core; the image does not depend on it */
  status = smash_context_create(&options, &ctx);
  if (status == SMASH_OK) status = smash_render_scene_to_file(ctx, argv[1], argc == 3 ? argv[2] : NULL);
  if (status != SMASH_OK) {
    fprintf(stderr, "%s: %s: %s\n", argv[0], smash_status_name(status), smash_last_global_error());
    smash_context_destroy(ctx);
    return 1;
  }
  printf("rendered %s with libsmash %s\n", argv[1], smash_version());
  smash_context_destroy(ctx);
  return 0;
}
