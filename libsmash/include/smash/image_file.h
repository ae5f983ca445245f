// The one image writer of the toolchain (Texture::save,
// Framebuffer::write_image, shc bench's plot): never a partial file, never a
// predictable temporary.
#pragma once

#include <OpenImageIO/imageio.h>

#include <string>

namespace smash {

// Encodes `pixels` (in `type`, laid out as `spec` says) with `out`, the
// OpenImageIO writer for `path`'s extension, into memory, then writes the
// bytes to `path` with formats::write_file_atomic: a temporary beside it of
// unpredictable name, opened O_CREAT | O_EXCL | O_NOFOLLOW, renamed over
// `path` once complete. Returns "" on success, else what failed (the
// previous file, if any, is then unchanged).
std::string write_image_file(const std::string& path, OIIO::ImageOutput& out, const OIIO::ImageSpec& spec,
                             OIIO::TypeDesc type, const void* pixels);

}  // namespace smash
