// image_psnr A B [--background R,G,B] [--skip-black] [--label TEXT]: the PSNR
// of image B against image A (values as stored, per channel clamped to
// [0, 1]) over the pixels where A does not show the background colour, i.e.
// the pixels a rendered object covers (issue 19: the factored satin panel
// against the analytic one, over the sphere's pixels). --skip-black also
// leaves out the pixels black (0) in both images (a material switched off,
// or unlit). Prints one line:
//   LABEL: PSNR P dB over N pixels (RMSE E, max abs M)
// Exit status 0, or 1 on a bad argument or an unreadable image.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

bool read(const std::string& path, int& w, int& h, std::vector<float>& rgb) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "image_psnr: cannot read %s: %s\n", path.c_str(), OIIO::geterror().c_str());
    return false;
  }
  const OIIO::ImageSpec& s = in->spec();
  if (s.nchannels < 3) {
    std::fprintf(stderr, "image_psnr: %s: expected an RGB image\n", path.c_str());
    return false;
  }
  w = s.width, h = s.height;
  std::vector<float> all(size_t(w) * size_t(h) * size_t(s.nchannels));
  if (!in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, all.data())) {
    std::fprintf(stderr, "image_psnr: cannot read %s: %s\n", path.c_str(), in->geterror().c_str());
    return false;
  }
  rgb.resize(size_t(w) * size_t(h) * 3);
  for (size_t p = 0; p < size_t(w) * size_t(h); ++p)
    for (size_t c = 0; c < 3; ++c) rgb[p * 3 + c] = std::clamp(all[p * size_t(s.nchannels) + c], 0.0f, 1.0f);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  float bg[3] = {0.08f, 0.08f, 0.1f};
  std::string label;
  bool skip_black = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--background" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%f,%f,%f", &bg[0], &bg[1], &bg[2]) != 3) {
        std::fprintf(stderr, "image_psnr: --background takes R,G,B\n");
        return 1;
      }
    } else if (a == "--skip-black") {
      skip_black = true;
    } else if (a == "--label" && i + 1 < argc) {
      label = argv[++i];
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 2) {
    std::fprintf(stderr, "usage: image_psnr A B [--background R,G,B] [--skip-black] [--label TEXT]\n");
    return 1;
  }
  int wa = 0, ha = 0, wb = 0, hb = 0;
  std::vector<float> a, b;
  if (!read(pos[0], wa, ha, a) || !read(pos[1], wb, hb, b)) return 1;
  if (wa != wb || ha != hb) {
    std::fprintf(stderr, "image_psnr: %s is %dx%d, %s is %dx%d\n", pos[0].c_str(), wa, ha, pos[1].c_str(), wb, hb);
    return 1;
  }
  // The background as an 8-bit image stores it.
  float bg8[3];
  for (int c = 0; c < 3; ++c) bg8[c] = std::round(std::clamp(bg[c], 0.0f, 1.0f) * 255.0f) / 255.0f;
  double sum = 0, max_abs = 0;
  size_t n = 0;
  for (size_t p = 0; p < size_t(wa) * size_t(ha); ++p) {
    bool background = true;
    for (size_t c = 0; c < 3; ++c) background &= std::fabs(a[p * 3 + c] - bg8[c]) < 0.5f / 255.0f;
    if (background) continue;
    if (skip_black && a[p * 3] == 0 && a[p * 3 + 1] == 0 && a[p * 3 + 2] == 0 && b[p * 3] == 0 && b[p * 3 + 1] == 0 &&
        b[p * 3 + 2] == 0)
      continue;
    for (size_t c = 0; c < 3; ++c) {
      double d = double(b[p * 3 + c]) - double(a[p * 3 + c]);
      sum += d * d;
      max_abs = std::max(max_abs, std::fabs(d));
    }
    ++n;
  }
  double rmse = n ? std::sqrt(sum / double(3 * n)) : 0.0;
  double psnr = rmse > 0 ? 20.0 * std::log10(1.0 / rmse) : INFINITY;
  std::printf("%s%sPSNR %.2f dB over %zu pixels (RMSE %.5f, max abs %.4f)\n", label.c_str(), label.empty() ? "" : ": ",
              psnr, n, rmse, max_abs);
  return 0;
}
