// figure1_independent_check SOURCE_DIR WORK_DIR
//
// An independent check of two Figure 1 panels (docs/figure1-tests.md), the
// Phong sphere (section 5.1) and the Julia set (section 5.4), and of the
// satin panel's ground truth (the analytic BRDF, issue 19), evaluated per
// pixel straight from the paper's equations with GLM, from the parameters of
// examples/scenes/figure1/{phong,julia}.json, and compared with the images
// that shc rendered into WORK_DIR/{phong,julia}.png (figure1_test.sh render).
// Nothing of libsh or libsmash is used: the scene files are read with
// nlohmann-json, the matrices built as docs/scene.md describes them, and the
// images read with OpenImageIO.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

// ---- The tolerances (docs/figure1-tests.md gives the measured values) ------
// Phong, on the pixels of the sphere's disc shrunk by 2 px, per channel in
// [0, 1]: the renderer interpolates the per-vertex half vector and irradiance
// across the triangles of a 96x48 tessellation, filters the checkerboard
// (trilinear mipmaps) and writes 8 bits; this check is exact per pixel.
constexpr double kPhongMeanMax = 0.006;  // mean absolute error
constexpr double kPhongP99Max = 0.04;    // 99th percentile of the absolute error
// Julia: a pixel agrees when every channel is within 2/255; iteration counts
// are chaotic near the set's boundary, so a few pixels may differ by much.
constexpr double kJuliaPixelTol = 2.0 / 255.0;
constexpr double kJuliaShareMin = 0.99;  // share of the pixels that agree
// Satin (the analytic ground truth of the factored panel, issue 19), on the
// pixels of the disc shrunk by 2 px whose 5x5 neighbourhood lies in one
// material square: the renderer interpolates the surface-frame view and light
// vectors and the irradiance per vertex and writes 8 bits.
constexpr double kSatinMeanMax = 0.003;
constexpr double kSatinP99Max = 0.012;

json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  return json::parse(f);
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;
  float at(int x, int y, int c) const { return pixels[(size_t(y) * size_t(width) + size_t(x)) * size_t(channels) + size_t(c)]; }
};

Image read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image im;
  im.width = spec.width;
  im.height = spec.height;
  im.channels = spec.nchannels;
  im.pixels.resize(size_t(im.width) * size_t(im.height) * size_t(im.channels));
  if (!in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::FLOAT, im.pixels.data()))
    throw std::runtime_error("cannot read " + path + ": " + in->geterror());
  if (im.channels < 3) throw std::runtime_error(path + ": expected an RGB image");
  return im;
}

glm::vec3 vec3_of(const json& v) { return {v.at(0).get<float>(), v.at(1).get<float>(), v.at(2).get<float>()}; }

// Matrix steps (docs/scene.md, "Attributes"): one object or an array composed
// in order by post-multiplication, in single precision with GLM.
glm::mat4 matrix_of(const json& steps, float aspect) {
  if (!steps.is_array()) return matrix_of(json::array({steps}), aspect);
  glm::mat4 m(1.0f);
  for (const json& step : steps) {
    if (step.contains("translate")) {
      m = glm::translate(m, vec3_of(step["translate"]));
    } else if (step.contains("rotate")) {
      const json& r = step["rotate"];
      float angle = r.contains("radians") ? r["radians"].get<float>() : glm::radians(r["degrees"].get<float>());
      m = glm::rotate(m, angle, glm::normalize(vec3_of(r["axis"])));
    } else if (step.contains("scale")) {
      const json& s = step["scale"];
      m = glm::scale(m, s.is_number() ? glm::vec3(s.get<float>()) : vec3_of(s));
    } else if (step.contains("lookat")) {
      const json& l = step["lookat"];
      m = m * glm::lookAt(vec3_of(l["eye"]), vec3_of(l["center"]), vec3_of(l["up"]));
    } else if (step.contains("perspective")) {
      const json& p = step["perspective"];
      float a = (!p.contains("aspect") || p["aspect"].is_string()) ? aspect : p["aspect"].get<float>();
      m = m * glm::perspective(glm::radians(p["fovy"].get<float>()), a, p["near"].get<float>(), p["far"].get<float>());
    } else if (step.contains("matrix")) {
      const json& v = step["matrix"];
      if (v.size() != 16) throw std::runtime_error("only 16-number matrices are supported here");
      glm::mat4 s;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) s[c][r] = v[size_t(r * 4 + c)].get<float>();  // row-major in the file
      m = m * s;
    } else {
      throw std::runtime_error("unsupported matrix step " + step.dump());
    }
  }
  return m;
}

// A u8 texel stores round(v * 255) (docs/scene.md, "Textures").
float u8(float v) { return std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f; }
glm::vec3 u8(glm::vec3 c) { return {u8(c.x), u8(c.y), u8(c.z)}; }

// Pixel (x, y) of a width x height image, row 0 at the top, to normalized
// device coordinates.
glm::vec2 ndc(double x, double y, int width, int height) {
  return {float(2.0 * x / width - 1.0), float(1.0 - 2.0 * y / height)};
}

struct Stats {
  std::vector<double> errors;  // per channel
  double mean() const {
    double s = 0;
    for (double e : errors) s += e;
    return errors.empty() ? 0 : s / double(errors.size());
  }
  double percentile(double p) const {
    if (errors.empty()) return 0;
    std::vector<double> e = errors;
    size_t k = std::min(e.size() - 1, size_t(p * double(e.size())));
    std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
    return e[k];
  }
  double max() const { return errors.empty() ? 0 : *std::max_element(errors.begin(), errors.end()); }
};

// Writes what this check computed beside the render (NAME_expected.png), for
// looking at a failure with idiff or an image viewer.
void write_image(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()) || !out->close())
    std::fprintf(stderr, "figure1_independent_check: cannot write %s\n", path.c_str());
}

// ---- Section 5.1: L = (kd + ks (n.h)^q) max(0, n.l) I / r^2 -----------------
bool check_phong(const std::string& scene_path, const std::string& image_path, const std::string& expected_path) {
  json scene = read_json(scene_path);
  Image im = read_image(image_path);
  const json& a = scene["attributes"];
  float aspect = float(im.width) / float(im.height);  // "aspect": "auto" follows --size
  glm::mat4 modelview = matrix_of(a["modelview"], aspect);
  glm::mat4 perspective = matrix_of(a["perspective"], aspect);
  glm::mat4 inv_modelview = glm::inverse(modelview), inv_perspective = glm::inverse(perspective);
  glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(modelview)));
  glm::vec3 light_position = vec3_of(a["light_position"]);  // view space, as the shader uses it
  glm::vec3 light_color = vec3_of(a["light_color"]);
  float q = a["phong_exp"].get<float>();
  const json& t = scene["textures"];
  const json& cb = t["phong_kd"]["checkerboard"];
  int squares = cb["squares"].get<int>();
  glm::vec3 check0 = u8(vec3_of(cb["colors"][0])), check1 = u8(vec3_of(cb["colors"][1]));
  glm::vec3 ks = u8(vec3_of(t["phong_ks"]["constant"]));
  if (scene["geometry"].size() != 1 || !scene["geometry"][0].contains("sphere"))
    throw std::runtime_error(scene_path + ": expected one sphere");

  // The camera ray through a point of the image, in model space (the unit
  // sphere at the origin): from the eye (the view-space origin) through the
  // point unprojected onto the near plane.
  struct Hit {
    bool hit = false;
    glm::vec3 p{0};  // model space, on the unit sphere (= its normal)
  };
  auto trace = [&](double x, double y) {
    glm::vec2 d = ndc(x, y, im.width, im.height);
    glm::vec4 near = inv_perspective * glm::vec4(d, -1.0f, 1.0f);
    glm::vec3 dir_view = glm::vec3(near) / near.w;
    glm::vec3 o = glm::vec3(inv_modelview * glm::vec4(0, 0, 0, 1));
    glm::vec3 dir = glm::normalize(glm::vec3(inv_modelview * glm::vec4(dir_view, 0.0f)));
    // |o + s dir|^2 = 1, the nearer root.
    float b = glm::dot(o, dir), c = glm::dot(o, o) - 1.0f, disc = b * b - c;
    Hit h;
    if (disc < 0) return h;
    float s = -b - std::sqrt(disc);
    if (s <= 0) return h;
    h.hit = true;
    h.p = o + s * dir;
    return h;
  };
  // The sphere's uv: u around the y axis, v from the north pole (docs/scene.md;
  // the angle phi of u runs from +z towards +x: (x, z) = sin(theta) (sin phi, cos phi)).
  const double pi = std::numbers::pi;
  auto checker = [&](glm::vec3 p) {
    double u = std::atan2(double(p.x), double(p.z)) / (2 * pi);
    if (u < 0) u += 1;
    double v = std::acos(std::clamp(double(p.y), -1.0, 1.0)) / pi;
    // The square at the top-left (u, v near 0) has colour 0.
    int i = std::min(squares - 1, int(u * squares)), j = std::min(squares - 1, int(v * squares));
    return ((i + j) % 2) ? check1 : check0;
  };

  // Which pixel centres see the sphere, and the disc shrunk by 2 px.
  const int w = im.width, h = im.height, margin = 2;
  std::vector<char> covered(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) covered[size_t(y) * size_t(w) + size_t(x)] = trace(x + 0.5, y + 0.5).hit;
  auto inside = [&](int x, int y) {
    for (int dy = -margin; dy <= margin; ++dy)
      for (int dx = -margin; dx <= margin; ++dx) {
        int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h || !covered[size_t(yy) * size_t(w) + size_t(xx)]) return false;
      }
    return true;
  };

  Stats stats;
  int pixels = 0;
  std::vector<float> expected(size_t(w) * size_t(h) * 3, 0.0f);  // black outside the pixels checked
  const int sub = 4;  // the checkerboard averaged over the pixel, sub x sub samples
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!inside(x, y)) continue;
      Hit centre = trace(x + 0.5, y + 0.5);
      // kd: the texture's colour averaged over the pixel's footprint (the
      // renderer filters it with trilinear mipmaps).
      glm::vec3 kd(0);
      int n = 0;
      for (int sy = 0; sy < sub; ++sy)
        for (int sx = 0; sx < sub; ++sx) {
          Hit s = trace(x + (sx + 0.5) / sub, y + (sy + 0.5) / sub);
          if (!s.hit) continue;
          kd += checker(s.p);
          ++n;
        }
      kd /= float(n);
      // Section 5.1, in view space.
      glm::vec3 pv = glm::vec3(modelview * glm::vec4(centre.p, 1.0f));
      glm::vec3 nv = glm::normalize(normal_matrix * centre.p);
      glm::vec3 lv = light_position - pv;
      float r2 = glm::dot(lv, lv);
      glm::vec3 l = lv / std::sqrt(r2);
      glm::vec3 v = -glm::normalize(pv);
      glm::vec3 hv = glm::normalize(l + v);
      glm::vec3 irradiance = light_color * std::max(0.0f, glm::dot(nv, l)) / r2;
      glm::vec3 L = (kd + ks * std::pow(std::max(0.0f, glm::dot(nv, hv)), q)) * irradiance;
      for (int c = 0; c < 3; ++c) {
        float e = std::clamp(L[c], 0.0f, 1.0f);
        expected[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = e;
        stats.errors.push_back(std::abs(double(e) - double(im.at(x, y, c))));
      }
      ++pixels;
    }
  write_image(expected_path, w, h, expected);
  double mean = stats.mean(), p99 = stats.percentile(0.99), mx = stats.max();
  bool ok = pixels > 0 && mean <= kPhongMeanMax && p99 <= kPhongP99Max;
  std::printf("%s: phong: %d pixels inside the silhouette (shrunk by %d px); |error| mean %.5f (<= %.4f), "
              "99th percentile %.5f (<= %.4f), max %.5f\n",
              ok ? "ok" : "FAILED", pixels, margin, mean, kPhongMeanMax, p99, kPhongP99Max, mx);
  return ok;
}

// ---- Section 5.4: z <- z^2 + c while |z|^2 < 4 and i < max_iter -------------
bool check_julia(const std::string& scene_path, const std::string& image_path, const std::string& expected_path) {
  json scene = read_json(scene_path);
  Image im = read_image(image_path);
  const json& a = scene["attributes"];
  float aspect = float(im.width) / float(im.height);
  glm::mat4 mvp = matrix_of(a["perspective"], aspect) * matrix_of(a["modelview"], aspect);
  if (mvp != glm::mat4(1.0f)) throw std::runtime_error(scene_path + ": expected identity matrices (a full-screen quad)");
  glm::vec2 c(a["julia_c"][0].get<float>(), a["julia_c"][1].get<float>());
  float max_iter = a["julia_max_iter"].get<float>(), scale = a["julia_scale"].get<float>();
  const json& g = scene["textures"]["julia_map"]["gradient"];
  int n = g["size"].get<int>();
  glm::vec3 from = vec3_of(g["from"]), to = vec3_of(g["to"]);
  // The 1D gradient, texel i = from + (to - from) i / (n - 1), stored as u8.
  std::vector<glm::vec3> texels(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) texels[size_t(i)] = u8(from + (to - from) * (float(i) / float(n - 1)));
  // Linear filtering, clamp to the edge: texel centres at (i + 0.5) / n.
  auto lookup = [&](float s) {
    float tc = s * float(n) - 0.5f;
    float i0 = std::floor(tc), f = tc - i0;
    auto texel = [&](float i) { return texels[size_t(std::clamp(int(i), 0, n - 1))]; };
    return texel(i0) * (1.0f - f) + texel(i0 + 1.0f) * f;
  };
  // The quad: uv (u0, v0) at the top-left corner (-1, 1), (u1, v1) at the bottom-right.
  const json& quad = scene["geometry"][0]["quad"]["uv"];
  float u0 = quad[0].get<float>(), v0 = quad[1].get<float>(), u1 = quad[2].get<float>(), v1 = quad[3].get<float>();

  int agree = 0, total = 0;
  Stats stats;
  std::vector<float> expected;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      glm::vec2 d = ndc(x + 0.5, y + 0.5, im.width, im.height);
      float sx = (d.x + 1.0f) * 0.5f, sy = (1.0f - d.y) * 0.5f;  // 0 at the left / top edge
      glm::vec2 z(u0 + (u1 - u0) * sx, v0 + (v1 - v0) * sy);
      float i = 0;
      while (glm::dot(z, z) < 4.0f && i < max_iter) {
        z = glm::vec2(z.x * z.x - z.y * z.y + c.x, 2.0f * z.x * z.y + c.y);
        i += 1;
      }
      glm::vec3 colour = lookup(scale * i);
      double worst = 0;
      for (int ch = 0; ch < 3; ++ch) {
        double e = std::abs(double(colour[ch]) - double(im.at(x, y, ch)));
        stats.errors.push_back(e);
        expected.push_back(colour[ch]);
        worst = std::max(worst, e);
      }
      agree += worst <= kJuliaPixelTol + 1e-6 ? 1 : 0;
      ++total;
    }
  write_image(expected_path, im.width, im.height, expected);
  double share = double(agree) / double(total);
  bool ok = share >= kJuliaShareMin;
  std::printf("%s: julia: %d of %d pixels within 2/255 (%.2f%%, >= %.0f%%); |error| mean %.5f, max %.5f\n",
              ok ? "ok" : "FAILED", agree, total, 100 * share, 100 * kJuliaShareMin, stats.mean(), stats.max());
  return ok;
}


// ---- The satin ground truth: Ashikhmin-Shirley with Schlick's Fresnel and
// the model's diffuse term, per material, weighted by the material maps ------
// (docs/brdf-factorization.md; examples/shaders/satin_analytic.h evaluates
// the same formula in the shader language.)
glm::dvec3 ashikhmin_shirley(double nu, double nv, glm::dvec3 rs, glm::dvec3 rd, glm::dvec3 v, glm::dvec3 l) {
  const double pi = std::numbers::pi;
  glm::dvec3 h = glm::normalize(v + l);
  double hk = std::max(glm::dot(h, v), 1e-6), hz = std::max(h.z, 1e-6);
  double s2 = h.x * h.x + h.y * h.y;
  double e = s2 > 0 ? (nu * h.x * h.x + nv * h.y * h.y) / s2 : 0.5 * (nu + nv);
  double vz = std::max(v.z, 0.0), lz = std::max(l.z, 0.0);
  double spec = std::sqrt((nu + 1) * (nv + 1)) / (8 * pi) * std::pow(hz, e) / (hk * std::max(std::max(vz, lz), 1e-6));
  double schlick = std::pow(1 - hk, 5);
  double diffuse = 28.0 / (23.0 * pi) * (1 - std::pow(1 - vz / 2, 5)) * (1 - std::pow(1 - lz / 2, 5));
  glm::dvec3 f;
  for (int c = 0; c < 3; ++c) f[c] = spec * (rs[c] + (1 - rs[c]) * schlick) + diffuse * rd[c] * (1 - rs[c]);
  return f;
}

bool check_satin(const std::string& scene_path, const std::string& image_path, const std::string& expected_path) {
  json scene = read_json(scene_path);
  Image im = read_image(image_path);
  const json& a = scene["attributes"];
  float aspect = float(im.width) / float(im.height);
  glm::mat4 modelview = matrix_of(a["modelview"], aspect);
  glm::mat4 perspective = matrix_of(a["perspective"], aspect);
  glm::mat4 inv_modelview = glm::inverse(modelview), inv_perspective = glm::inverse(perspective);
  glm::dmat3 mv3 = glm::dmat3(glm::mat3(modelview));
  glm::dvec3 light_position = glm::dvec3(vec3_of(a["light_position"]));
  glm::dvec3 light_color = glm::dvec3(vec3_of(a["light_color"]));
  struct Material {
    double nu, nv;
    glm::dvec3 rs, rd;
    int size, squares;
    float colors[2];
  } mats[2];
  for (int m = 0; m < 2; ++m) {
    const std::string k = std::to_string(m);
    mats[m].nu = a["as_n" + k][0].get<double>();
    mats[m].nv = a["as_n" + k][1].get<double>();
    mats[m].rs = glm::dvec3(vec3_of(a["as_rs" + k]));
    mats[m].rd = glm::dvec3(vec3_of(a["as_rd" + k]));
    const json& t = scene["textures"]["hf_mat" + k];
    if (!t.contains("checkerboard") || t["sampler"]["filter"] != "nearest")
      throw std::runtime_error(scene_path + ": expected nearest-filtered checkerboard material maps");
    const json& cb = t["checkerboard"];
    mats[m].size = cb["size"].get<int>();
    mats[m].squares = cb["squares"].get<int>();
    for (int i = 0; i < 2; ++i) mats[m].colors[i] = u8(cb["colors"][size_t(i)][0].get<float>());
  }
  // As the renderer fills a checkerboard: texel x is in square x * squares / size.
  const double pi = std::numbers::pi;
  auto uv_of = [&](glm::dvec3 p) {
    double u = std::atan2(p.x, p.z) / (2 * pi);
    if (u < 0) u += 1;
    return glm::dvec2(u, std::acos(std::clamp(p.y, -1.0, 1.0)) / pi);
  };
  auto weight = [&](const Material& mt, glm::dvec2 uv) {
    int tx = std::clamp(int(std::floor(uv.x * mt.size)), 0, mt.size - 1);
    int ty = std::clamp(int(std::floor(uv.y * mt.size)), 0, mt.size - 1);
    return mt.colors[(tx * mt.squares / mt.size + ty * mt.squares / mt.size) % 2];
  };
  auto trace = [&](double x, double y, glm::dvec3& p) {
    glm::vec2 d = ndc(x, y, im.width, im.height);
    glm::vec4 nr = inv_perspective * glm::vec4(d, -1.0f, 1.0f);
    glm::dvec3 dir_view = glm::dvec3(glm::vec3(nr) / nr.w);
    glm::dvec3 o = glm::dvec3(glm::vec3(inv_modelview * glm::vec4(0, 0, 0, 1)));
    glm::dvec3 dir = glm::normalize(glm::dvec3(glm::vec3(inv_modelview * glm::vec4(glm::vec3(dir_view), 0.0f))));
    double b = glm::dot(o, dir), c = glm::dot(o, o) - 1.0, disc = b * b - c;
    if (disc < 0) return false;
    double s = -b - std::sqrt(disc);
    if (s <= 0) return false;
    p = o + s * dir;
    return true;
  };
  const int w = im.width, h = im.height, margin = 2;
  // Per pixel centre: covered, and which square (-1 outside).
  std::vector<int> square(size_t(w) * size_t(h), -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      glm::dvec3 p;
      if (!trace(x + 0.5, y + 0.5, p)) continue;
      glm::dvec2 uv = uv_of(p);
      const Material& mt = mats[0];
      int tx = std::clamp(int(std::floor(uv.x * mt.size)), 0, mt.size - 1);
      int ty = std::clamp(int(std::floor(uv.y * mt.size)), 0, mt.size - 1);
      square[size_t(y) * size_t(w) + size_t(x)] = (ty * mt.squares / mt.size) * 65536 + tx * mt.squares / mt.size;
    }
  auto inside = [&](int x, int y) {
    int s0 = square[size_t(y) * size_t(w) + size_t(x)];
    if (s0 < 0) return false;
    for (int dy = -margin; dy <= margin; ++dy)
      for (int dx = -margin; dx <= margin; ++dx) {
        int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h || square[size_t(yy) * size_t(w) + size_t(xx)] != s0) return false;
      }
    return true;
  };
  Stats stats;
  int pixels = 0;
  std::vector<float> expected(size_t(w) * size_t(h) * 3, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!inside(x, y)) continue;
      glm::dvec3 p;
      trace(x + 0.5, y + 0.5, p);
      // The sphere's tangent along increasing u, (cos phi, 0, -sin phi), the
      // bitangent normal x tangent (docs/scene.md), to view space as the
      // vertex shader of 5.2.1 does; its normal is t1 x t2.
      double phi = std::atan2(p.x, p.z);
      glm::dvec3 n = glm::normalize(p), t1m(std::cos(phi), 0.0, -std::sin(phi));
      glm::dvec3 t2m = glm::cross(n, t1m);
      glm::dvec3 t1 = glm::normalize(mv3 * t1m), t2 = glm::normalize(mv3 * t2m);
      glm::dvec3 nv = glm::normalize(glm::cross(t1, t2));
      glm::dvec3 pv = glm::dvec3(modelview * glm::vec4(glm::vec3(p), 1.0f));
      glm::dvec3 lvv = light_position - pv;
      double rsq = 1.0 / glm::dot(lvv, lvv);
      lvv *= std::sqrt(rsq);
      glm::dvec3 ec = light_color * rsq * std::max(0.0, glm::dot(nv, lvv));
      glm::dvec3 vvv = -glm::normalize(pv);
      glm::dvec3 vs(glm::dot(vvv, t1), glm::dot(vvv, t2), glm::dot(vvv, nv));
      glm::dvec3 ls(glm::dot(lvv, t1), glm::dot(lvv, t2), glm::dot(lvv, nv));
      glm::dvec2 uv = uv_of(p);
      glm::dvec3 L(0.0);
      for (const Material& mt : mats) L += double(weight(mt, uv)) * ashikhmin_shirley(mt.nu, mt.nv, mt.rs, mt.rd, vs, ls);
      L *= ec;
      for (int c = 0; c < 3; ++c) {
        float e = float(std::clamp(L[c], 0.0, 1.0));
        expected[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = e;
        stats.errors.push_back(std::abs(double(e) - double(im.at(x, y, c))));
      }
      ++pixels;
    }
  write_image(expected_path, w, h, expected);
  double mean = stats.mean(), p99 = stats.percentile(0.99), mx = stats.max();
  bool ok = pixels > 0 && mean <= kSatinMeanMax && p99 <= kSatinP99Max;
  std::printf("%s: satin (analytic): %d pixels inside the silhouette and a material square (shrunk by %d px); "
              "|error| mean %.5f (<= %.4f), 99th percentile %.5f (<= %.4f), max %.5f\n",
              ok ? "ok" : "FAILED", pixels, margin, mean, kSatinMeanMax, p99, kSatinP99Max, mx);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR WORK_DIR\n", argv[0]);
    return 2;
  }
  std::string src = argv[1], work = argv[2];
  try {
    bool ok = check_phong(src + "/examples/scenes/figure1/phong.json", work + "/phong.png", work + "/phong_expected.png");
    ok = check_julia(src + "/examples/scenes/figure1/julia.json", work + "/julia.png", work + "/julia_expected.png") && ok;
    ok = check_satin(work + "/scenes/brdf_analytic.json", work + "/brdf_analytic.png", work + "/brdf_analytic_expected.png") &&
         ok;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "figure1_independent_check: %s\n", e.what());
    return 1;
  }
}
