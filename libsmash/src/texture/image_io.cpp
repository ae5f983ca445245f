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
//
// Reading goes through formats::open_input_file (only regular files, of at
// most formats::kMaxTextureFileBytes), and OpenImageIO is asked only for the formats
// the project supports, chosen by the file's first bytes (its magic number),
// never its fallback readers: PNG, JPEG, TIFF, OpenEXR, Radiance HDR and the
// portable float map (PFM, which shc build writes for generated textures). It
// reads from the descriptor already checked, through an IOProxy.
//
// Writing (write_image_file, shared with Framebuffer::write_image): the
// image is encoded into memory, then written with formats::write_file_atomic
// (a temporary of unpredictable name, O_EXCL | O_NOFOLLOW, renamed).
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "formats/error.h"
#include "formats/file_io.h"
#include "formats/smb.h"
#include "smash/image_file.h"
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

// The formats OpenImageIO is asked to read, by the first bytes of the file.
struct ImageMagic {
  const char* format;  // OpenImageIO's name of the reader
  std::string_view bytes;
};
constexpr ImageMagic kMagics[] = {
    {"png", std::string_view("\x89PNG\r\n\x1a\n", 8)},
    {"jpeg", std::string_view("\xff\xd8\xff", 3)},
    {"tiff", std::string_view("II*\0", 4)},
    {"tiff", std::string_view("MM\0*", 4)},
    {"tiff", std::string_view("II+\0", 4)},  // BigTIFF
    {"tiff", std::string_view("MM\0+", 4)},
    {"openexr", std::string_view("\x76\x2f\x31\x01", 4)},
    {"hdr", std::string_view("#?", 2)},  // Radiance: "#?RADIANCE", "#?RGBE"
    {"pnm", std::string_view("PF\n", 3)},  // Portable float map (colour): shc build's generated textures
    {"pnm", std::string_view("Pf\n", 3)},  // (grey)
};

const char* reader_for(const std::vector<uint8_t>& head) {
  for (const ImageMagic& m : kMagics)
    if (head.size() >= m.bytes.size() && std::memcmp(head.data(), m.bytes.data(), m.bytes.size()) == 0)
      return m.format;
  return nullptr;
}

// The texture file, open and checked (regular, size), and the OpenImageIO
// reader of its format reading from it.
struct OpenImage {
  formats::InputFile file;
  FILE* stream = nullptr;
  std::unique_ptr<OIIO::Filesystem::IOFile> proxy;
  std::unique_ptr<OIIO::ImageInput> in;  // destroyed first (declared last)

  const char* format = nullptr;  // OpenImageIO's name of the reader

  explicit OpenImage(formats::InputFile f) : file(std::move(f)) {}
  OpenImage(const OpenImage&) = delete;
  OpenImage& operator=(const OpenImage&) = delete;
  ~OpenImage() {
    in.reset();
    proxy.reset();
    if (stream) std::fclose(stream);
  }
};

std::unique_ptr<OpenImage> open_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    fail_load(path, "no such file", "check the path (relative paths start at the current directory)");
  std::unique_ptr<OpenImage> img;
  try {
    img = std::make_unique<OpenImage>(formats::open_input_file(path, formats::kMaxTextureFileBytes));
  } catch (const formats::FormatError& e) {
    fail_load(path, e.detail() + " [" + e.rule() + "]",
              e.rule() == "limit-exceeded" ? "use a smaller image (docs/limits.md)" : "name an image file");
  }
  const char* format = img->format = reader_for(img->file.read_prefix(8));
  if (!format) {
    fail_load(path, "not an image of a supported format (its first bytes are not those of a PNG, JPEG, TIFF, "
                    "OpenEXR, Radiance HDR or PFM file) [image-format]",
              "check that the file is not corrupt, or convert it to PNG, TIFF or OpenEXR");
  }
  int fd = ::dup(img->file.fd());
  if (fd >= 0) img->stream = ::fdopen(fd, "rb");
  if (!img->stream) {
    if (fd >= 0) ::close(fd);
    fail_load(path, std::string("cannot read it: ") + std::strerror(errno), "check the file");
  }
  img->proxy = std::make_unique<OIIO::Filesystem::IOFile>(img->stream, OIIO::Filesystem::IOProxy::Read);
  // Texels are data: keep colour channels as stored, never multiplied by
  // alpha (PNG and TIFF may hold unassociated alpha, which OpenImageIO
  // would otherwise premultiply on read).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  void* proxy = img->proxy.get();
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  img->in = OIIO::ImageInput::create(format, false, &config, img->proxy.get());
  OIIO::ImageSpec spec;
  if (!img->in || !img->in->open(path, spec, config)) {
    fail_load(path, "cannot open it as an image: " + oiio_error(img->in.get()),
              "check that the file is complete and not corrupt");
  }
  return img;
}

// A header that claims more image data than the file can hold: deflate
// expands at most 1032 times, so a PNG of S bytes decodes to at most about
// 1032 S bytes. Refused before any texel is allocated.
void check_plausible(const std::string& path, const OpenImage& img, const OIIO::ImageSpec& spec) {
  if (std::string_view(img.format) != "png") return;
  const uint64_t row = (uint64_t(spec.width) * uint64_t(spec.nchannels) * spec.format.size()) + 1;  // + filter byte
  const uint64_t raw = row * uint64_t(spec.height);
  const uint64_t can_hold = img.file.size() * 1032 + 65536;
  if (raw > can_hold) {
    fail_load(path,
              "the header claims " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " texels of " +
                  std::to_string(spec.nchannels) + " channels (" + std::to_string(raw) +
                  " bytes of image data), more than a PNG file of " + std::to_string(img.file.size()) +
                  " bytes can hold [image-truncated]",
              "the file is truncated or its header lies: write the image again");
  }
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
  std::unique_ptr<OpenImage> image = open_image(path);
  OIIO::ImageInput* in = image->in.get();
  const OIIO::ImageSpec spec = in->spec();  // copy: seek_subimage replaces it
  check_size(path, spec.width, spec.height, spec.depth);
  check_plausible(path, *image, spec);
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

  std::string e = write_image_file(path, *out, spec, type_of(data->format), b.bytes.data());
  if (!e.empty()) fail(e, "check that the folder exists and is writable, and its free space");
}

std::string write_image_file(const std::string& path, OIIO::ImageOutput& out, const OIIO::ImageSpec& spec,
                             OIIO::TypeDesc type, const void* pixels) {
  if (!out.supports("ioproxy")) return std::string("the ") + out.format_name() + " writer cannot write to memory";
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput vec(encoded);
  OIIO::ImageSpec s = spec;
  void* proxy = &vec;
  s.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  if (!out.set_ioproxy(&vec) || !out.open(path, s)) return "cannot encode the image: " + out.geterror();
  const bool ok = out.write_image(type, pixels);
  std::string e = ok ? std::string() : out.geterror();
  const bool closed = out.close();
  if (!ok || !closed) return "encoding the image failed: " + (e.empty() ? out.geterror() : e);
  try {
    formats::write_file_atomic(path, std::span<const uint8_t>(encoded.data(), encoded.size()));
  } catch (const formats::FormatError& fe) {
    return fe.detail() + " [" + fe.rule() + "]";
  }
  return {};
}

}  // namespace smash
