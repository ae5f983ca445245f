// image_bits_equal A B: exit 0 when the two images have the same size, the
// same channels and the same bits in every pixel value (read as 32-bit
// float, so an EXR's values are compared exactly: -0 against +0 and one NaN
// against another count as different); 1 when they differ, with how; 2 when
// one cannot be read.
//
// Why not cmp: OpenImageIO stamps an EXR with the time it was written
// (capDate), so two renders of the same pixels are different files. Why not
// idiff: it compares differences against a threshold, and a difference of
// 0 between -0 and +0, or a NaN on both sides, passes it.
#include <OpenImageIO/imageio.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> values;
};

bool read(const char* path, Image& img) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "image_bits_equal: cannot read %s: %s\n", path, OIIO::geterror().c_str());
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
  img.values.resize(size_t(img.width) * size_t(img.height) * size_t(img.channels));
  if (!in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, img.values.data())) {
    std::fprintf(stderr, "image_bits_equal: cannot read the pixels of %s: %s\n", path, in->geterror().c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: image_bits_equal A B (exit 0: the same pixel values, bit for bit)\n");
    return 2;
  }
  Image a, b;
  if (!read(argv[1], a) || !read(argv[2], b)) return 2;
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    std::printf("%s is %dx%d with %d channels, %s is %dx%d with %d channels\n", argv[1], a.width, a.height,
                a.channels, argv[2], b.width, b.height, b.channels);
    return 1;
  }
  size_t differ = 0, first = 0;
  double largest = 0.0;
  for (size_t i = 0; i < a.values.size(); ++i) {
    if (std::bit_cast<uint32_t>(a.values[i]) == std::bit_cast<uint32_t>(b.values[i])) continue;
    if (differ++ == 0) first = i;
    const double d = std::fabs(double(a.values[i]) - double(b.values[i]));
    if (d > largest) largest = d;  // NaN and signed-zero differences leave it as it is
  }
  if (differ == 0) return 0;
  const size_t c = size_t(a.channels), px = first / c;
  std::printf("%zu of %zu values differ; the first at pixel (%zu, %zu) channel %zu: %.9g against %.9g; "
              "the largest difference %.9g\n",
              differ, a.values.size(), px % size_t(a.width), px / size_t(a.width), first % c,
              double(a.values[first]), double(b.values[first]), largest);
  return 1;
}
