// image_bits_equal A B [A B]...: exit 0 when the two images of each pair
// have the same size, the same channels and the same bits in every pixel
// value (read as 32-bit float, so an EXR's values are compared exactly: -0
// against +0 and one NaN against another count as different); 1 when a pair
// differs, with one line saying how for each; 2 when an image cannot be
// read. Many pairs in one run because loading OpenImageIO's libraries is
// most of the time of a run.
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

// Prints how A and B differ; true when they do not.
bool same(const char* pa, const Image& a, const char* pb, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    std::printf("%s is %dx%d with %d channels, %s is %dx%d with %d channels\n", pa, a.width, a.height,
                a.channels, pb, b.width, b.height, b.channels);
    return false;
  }
  size_t differ = 0, first = 0;
  double largest = 0.0;
  for (size_t i = 0; i < a.values.size(); ++i) {
    if (std::bit_cast<uint32_t>(a.values[i]) == std::bit_cast<uint32_t>(b.values[i])) continue;
    if (differ++ == 0) first = i;
    const double d = std::fabs(double(a.values[i]) - double(b.values[i]));
    if (d > largest) largest = d;  // NaN and signed-zero differences leave it as it is
  }
  if (differ == 0) return true;
  const size_t c = size_t(a.channels), px = first / c;
  std::printf("%s and %s: %zu of %zu values differ; the first at pixel (%zu, %zu) channel %zu: %.9g against "
              "%.9g; the largest difference %.9g\n",
              pa, pb, differ, a.values.size(), px % size_t(a.width), px / size_t(a.width), first % c,
              double(a.values[first]), double(b.values[first]), largest);
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc % 2 != 1) {
    std::fprintf(stderr, "usage: image_bits_equal A B [A B]... (exit 0: each pair has the same pixel values, "
                         "bit for bit)\n");
    return 2;
  }
  int status = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    Image a, b;
    if (!read(argv[i], a) || !read(argv[i + 1], b)) return 2;
    if (!same(argv[i], a, argv[i + 1], b)) status = 1;
  }
  return status;
}
