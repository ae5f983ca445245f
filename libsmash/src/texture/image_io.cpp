// Texture files through OpenImageIO: Texture::load and Texture::save.
//
// load: the texel format follows the file (uint8 -> U8, uint16 -> U16, half
// -> F16, anything else -> F32, converted by OpenImageIO); channels 1 to 4
// are kept, a file with more keeps its first 4. Targets:
//   1D: a one-row image.  2D: any image (depth 1).
//   3D: a volume file (depth > 1, from OpenImageIO's volume readers).
//   Cube: six subimages of equal square size, or one vertical strip of six
//   square faces (height = 6 * width), faces +x -x +y -y +z -z from the top.
// Row 0 of the file (its top row) is texel row 0 (coordinate t = 0).
// Colour channels are read and written as stored: alpha is never
// premultiplied or divided out (oiio:UnassociatedAlpha).
//
// save: writes level 0 in the texture's texel type (OpenImageIO converts
// where the file format cannot hold it, e.g. float to PNG), cube maps as a
// vertical strip, 3D textures only to formats whose writer holds volumes
// (OpenImageIO 2.4's TIFF and OpenEXR writers do not: save throws). The
// image goes to a temporary file in the target's folder, renamed over the
// target once complete, so a failed save never leaves a partial file.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

#include "texture/texture_data.h"

namespace smash {

using formats::TextureTarget;

namespace {

constexpr int kMaxSize = 16384;

[[noreturn]] void fail_load(const std::string& path, const std::string& what, const std::string& todo) {
  throw TextureError("texture file '" + path + "': " + what + "; " + todo);
}

TexelFormat texel_format_of(OIIO::TypeDesc t) {
  if (t == OIIO::TypeDesc::UINT8) return TexelFormat::U8;
  if (t == OIIO::TypeDesc::UINT16) return TexelFormat::U16;
  if (t == OIIO::TypeDesc::HALF) return TexelFormat::F16;
  return TexelFormat::F32;
}

OIIO::TypeDesc type_of(TexelFormat f) {
  switch (f) {
    case TexelFormat::U8: return OIIO::TypeDesc::UINT8;
    case TexelFormat::U16: return OIIO::TypeDesc::UINT16;
    case TexelFormat::F16: return OIIO::TypeDesc::HALF;
    case TexelFormat::F32: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::FLOAT;
}

std::string oiio_error(OIIO::ImageInput* in) {
  std::string e = in ? in->geterror() : OIIO::geterror();
  if (e.empty()) e = OIIO::geterror();
  if (e.empty()) e = "unknown OpenImageIO error";
  while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
  return e;
}

void check_size(const std::string& path, int w, int h, int d) {
  if (w <= 0 || h <= 0 || d <= 0) {
    fail_load(path,
              "the image is empty (" + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(d) + ")",
              "write the image again with at least one texel");
  }
  if (w > kMaxSize || h > kMaxSize || d > kMaxSize) {
    fail_load(path,
              "the image is " + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(d) +
                  " texels, more than " + std::to_string(kMaxSize) + " on an axis",
              "resize it to at most " + std::to_string(kMaxSize) + " texels per axis");
  }
}

void read_into(const std::string& path, OIIO::ImageInput& in, int subimage, int channels, TexelFormat fmt,
               uint8_t* dst) {
  // OpenImageIO 2.4 can report success for a truncated file while recording
  // the read error, so any recorded error fails the load too.
  const bool ok = in.read_image(subimage, 0, 0, channels, type_of(fmt), dst);
  std::string err = in.geterror();
  if (!ok || !err.empty()) {
    if (err.empty()) err = oiio_error(&in);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    fail_load(path, "cannot read the texels: " + err, "check that the file is complete and not corrupt");
  }
}

}  // namespace

Texture Texture::load(const std::string& path, TextureTarget target) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    fail_load(path, "no such file", "check the path (relative paths start at the current directory)");
  }
  if (std::filesystem::is_directory(path, ec)) fail_load(path, "this is a folder, not an image", "name an image file");
  // Texels are data: keep colour channels as stored, never multiplied by
  // alpha (PNG and TIFF may hold unassociated alpha, which OpenImageIO
  // would otherwise premultiply on read).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    fail_load(path, "cannot open it as an image: " + oiio_error(nullptr),
              "check that it is an image format OpenImageIO reads (PNG, TIFF, EXR, HDR, JPEG, ...) and not corrupt");
  }
  const OIIO::ImageSpec spec = in->spec();  // copy: seek_subimage replaces it
  check_size(path, spec.width, spec.height, spec.depth);
  if (spec.nchannels < 1) fail_load(path, "the image has no channels", "write it with 1 to 4 channels");
  const int channels = std::min(spec.nchannels, 4);
  const TexelFormat fmt = texel_format_of(spec.format);
  const auto w = static_cast<uint32_t>(spec.width), h = static_cast<uint32_t>(spec.height);
  const auto d = static_cast<uint32_t>(spec.depth);
  const auto ch = static_cast<uint32_t>(channels);
  const std::string tname(formats::texture_target_name(target));

  auto make = [&](uint32_t tw, uint32_t th, uint32_t td) {
    try {
      return Texture::create(target, fmt, ch, tw, th, td);
    } catch (const TextureError& e) {
      fail_load(path, e.what(), "use a smaller image");
    }
  };

  switch (target) {
    case TextureTarget::Tex1D:
    case TextureTarget::Tex2D: {
      if (d != 1) fail_load(path, "the image is a volume (depth " + std::to_string(d) + ")", "load it as a 3D texture");
      if (target == TextureTarget::Tex1D && h != 1) {
        fail_load(path, "a 1D texture needs a one-row image, and this one has " + std::to_string(h) + " rows",
                  "write the texture as a W x 1 image, or load it as a 2D texture");
      }
      Texture t = make(w, h, 1);
      read_into(path, *in, 0, channels, fmt, t.data->base.bytes.data());
      return t;
    }
    case TextureTarget::Tex3D: {
      if (d == 1) {
        fail_load(path, "a 3D texture needs a volume file (depth > 1), and this image has depth 1",
                  "write the volume to a format that holds depth, or load it as a 2D texture");
      }
      Texture t = make(w, h, d);
      read_into(path, *in, 0, channels, fmt, t.data->base.bytes.data());
      return t;
    }
    case TextureTarget::Cube: {
      int subimages = 1;
      while (in->seek_subimage(subimages, 0)) ++subimages;
      (void)in->geterror();  // seeking past the last subimage records an error: drop it
      const char* shape =
          "a cube map file holds six square faces (+x -x +y -y +z -z) as six subimages or as one vertical strip "
          "of height 6 x width";
      if (subimages >= 6) {
        if (subimages != 6) {
          fail_load(path, "the file has " + std::to_string(subimages) + " subimages, not 6", shape);
        }
        if (w != h || d != 1) {
          fail_load(path, "the first face is " + std::to_string(w) + "x" + std::to_string(h) + ", not square", shape);
        }
        for (int f = 1; f < 6; ++f) {
          if (!in->seek_subimage(f, 0)) fail_load(path, "cannot read face " + std::to_string(f), shape);
          const OIIO::ImageSpec& fs = in->spec();
          if (fs.width != spec.width || fs.height != spec.height || fs.depth != 1) {
            fail_load(path,
                      "face " + std::to_string(f) + " is " + std::to_string(fs.width) + "x" +
                          std::to_string(fs.height) +
                          " but face 0 is " + std::to_string(w) + "x" + std::to_string(h),
                      shape);
          }
        }
        Texture t = make(w, w, 6);
        const size_t face_bytes = static_cast<size_t>(w) * w * ch * texel::bytes_per_channel(fmt);
        for (int f = 0; f < 6; ++f) {
          read_into(path, *in, f, channels, fmt, t.data->base.bytes.data() + face_bytes * static_cast<size_t>(f));
        }
        return t;
      }
      if (d != 1 || static_cast<uint64_t>(h) != 6u * static_cast<uint64_t>(w)) {
        fail_load(path,
                  "the image is " + std::to_string(w) + "x" + std::to_string(h) +
                      " with one subimage, which is not a vertical strip of six square faces",
                  shape);
      }
      // A w x 6w strip has the memory layout of six w x w slices.
      Texture t = make(w, w, 6);
      read_into(path, *in, 0, channels, fmt, t.data->base.bytes.data());
      return t;
    }
  }
  fail_load(path, "unknown texture target", "load it as 1D, 2D, 3D or CUBE");
}

void Texture::save(const std::string& path) const {
  auto fail = [&](const std::string& what, const std::string& todo) {
    throw TextureError("texture: cannot save '" + path + "': " + what + "; " + todo);
  };
  if (!data) fail("the texture is empty", "create or load one first");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    std::string e = OIIO::geterror();
    fail("no image format for this file name" + (e.empty() ? std::string() : " (" + e + ")"),
         "use an extension OpenImageIO writes, such as .png, .tif, .exr or .hdr");
  }
  const Level& b = data->base;
  const bool cube = data->target == TextureTarget::Cube;
  const bool volume = data->target == TextureTarget::Tex3D && b.depth > 1;
  if (volume && !out->supports("volumes")) {
    fail("the " + std::string(out->format_name()) + " writer cannot hold a 3D texture (no volume support)",
         "save each slice as a 2D image, or use a format whose OpenImageIO writer supports volumes");
  }
  OIIO::ImageSpec spec(static_cast<int>(b.width), static_cast<int>(cube ? b.height * 6 : b.height),
                       static_cast<int>(data->channels), type_of(data->format));
  if (volume) spec.depth = spec.full_depth = static_cast<int>(b.depth);
  // The texels are written as they are: alpha (if any) is not associated,
  // so formats with unassociated alpha (PNG, TIFF) store colours unchanged.
  spec.attribute("oiio:UnassociatedAlpha", 1);

  namespace fs = std::filesystem;
  const fs::path target(path);
  std::random_device rd;
  const std::string tag = std::to_string(rd()) + std::to_string(rd());
  const fs::path tmp =
      target.parent_path() / ("." + target.stem().string() + ".tmp" + tag + target.extension().string());
  std::error_code ec;
  if (!out->open(tmp.string(), spec)) {
    std::string e = out->geterror();
    fs::remove(tmp, ec);
    fail("cannot create the file: " + e, "check that the folder exists and is writable");
  }
  const bool ok = out->write_image(type_of(data->format), b.bytes.data());
  std::string e = ok ? std::string() : out->geterror();
  const bool closed = out->close();
  if (!ok || !closed) {
    if (e.empty()) e = out->geterror();
    fs::remove(tmp, ec);
    fail("writing failed: " + e, "check the free space and permissions of the folder");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    fail("cannot move the finished file into place: " + why, "check the permissions of the folder");
  }
}

}  // namespace smash
