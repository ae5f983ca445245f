// Scenes (smash/scene.h): parsing and checking a scene file against its
// artifact, the procedural textures and meshes it names, and rendering it.
#include "smash/scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <tuple>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "formats/error.h"
#include "formats/file_io.h"
#include "formats/manifest.h"
#include "formats/printable.h"
#include "texture/texture_data.h"
#include "formats/smb.h"

// OBJ files through Debian's tinyobjloader (the library is linked; its
// header is not warning-clean under our flags).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-variable"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#include <tiny_obj_loader.h>
#pragma GCC diagnostic pop

namespace smash {

namespace fs = std::filesystem;
using json = nlohmann::json;

// The message is escaped (formats/printable.h): a scene's keys and values
// may hold control characters (an ESC, a NUL) that must not reach a terminal
// or cut the message.
SceneError::SceneError(std::string file, std::string json_path, std::string detail)
    : std::runtime_error(formats::printable(file + ": " + (json_path.empty() ? "" : json_path + ": ") + detail)),
      file_(std::move(file)),
      path_(std::move(json_path)),
      detail_(std::move(detail)) {}

std::string_view mesh_array_name(MeshArray a) {
  switch (a) {
    case MeshArray::Position: return "position";
    case MeshArray::Normal: return "normal";
    case MeshArray::Tangent: return "tangent";
    case MeshArray::Uv: return "uv";
    case MeshArray::Bitangent: return "bitangent";
  }
  return "?";
}

namespace {

// A path that cannot even be looked up (a component longer than the file
// system allows, a loop of links) counts as absent: the caller's "does not
// exist" error names it, where std::filesystem would throw its own error.
bool path_exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// ------------------------------------------------------------------ meshes

uint32_t mesh_array_components(MeshArray a) { return a == MeshArray::Uv ? 2 : 3; }

const std::vector<float>& mesh_array(const Mesh& m, MeshArray a) {
  switch (a) {
    case MeshArray::Position: return m.positions;
    case MeshArray::Normal: return m.normals;
    case MeshArray::Tangent: return m.tangents;
    case MeshArray::Bitangent: return m.bitangents;
    case MeshArray::Uv: break;
  }
  return m.uvs;
}

// The cube [-1, 1]^3: four vertices per face (flat normals), each face's uv
// (0, 0) at its top-left seen from outside, u along the tangent.
Mesh make_cube() {
  struct Face {
    glm::vec3 n, t, up;  // t x up = n: counter-clockwise seen from outside
  };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  Mesh m;
  for (const Face& f : faces) {
    uint32_t base = m.vertex_count();
    for (int v = 0; v < 2; ++v)
      for (int u = 0; u < 2; ++u) {
        glm::vec3 p = f.n + f.t * float(2 * u - 1) + f.up * float(1 - 2 * v);
        m.positions.insert(m.positions.end(), {p.x, p.y, p.z});
        m.normals.insert(m.normals.end(), {f.n.x, f.n.y, f.n.z});
        m.tangents.insert(m.tangents.end(), {f.t.x, f.t.y, f.t.z});
        m.uvs.insert(m.uvs.end(), {float(u), float(v)});
      }
    uint32_t a = base, b = base + 1, c = base + 2, d = base + 3;
    m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
  }
  return m;
}

// A torus around the y axis: tube centre radius `major`, tube radius
// `minor`; `slices` around the y axis (u), `stacks` around the tube (v,
// starting on the outer equator and going down first).
Mesh make_torus(double major, double minor, uint32_t slices, uint32_t stacks) {
  Mesh m;
  const double pi = std::numbers::pi;
  for (uint32_t j = 0; j <= stacks; ++j) {
    double v = double(j) / stacks, theta = v * 2 * pi;
    for (uint32_t i = 0; i <= slices; ++i) {
      double u = double(i) / slices, phi = u * 2 * pi;
      double rx = std::sin(phi), rz = std::cos(phi);
      double nx = std::cos(theta) * rx, ny = -std::sin(theta), nz = std::cos(theta) * rz;
      double ring = major + minor * std::cos(theta);
      for (double c : {ring * rx, minor * ny, ring * rz}) m.positions.push_back(float(c));
      for (double c : {nx, ny, nz}) m.normals.push_back(float(c));
      for (double c : {std::cos(phi), 0.0, -std::sin(phi)}) m.tangents.push_back(float(c));
      m.uvs.push_back(float(u));
      m.uvs.push_back(float(v));
    }
  }
  uint32_t row = slices + 1;
  for (uint32_t j = 0; j < stacks; ++j)
    for (uint32_t i = 0; i < slices; ++i) {
      uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

// ------------------------------------------------------------------ parsing

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

std::string join(const std::vector<std::string>& names, std::string_view sep = ", ") {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : std::string(sep)) + n;
  return out;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::vector<std::string> q;
  for (const auto& n : names) q.push_back("'" + n + "'");
  return q.empty() ? "(none)" : join(q);
}

// What one scene may make the runtime allocate, in all (SceneBudgets,
// docs/limits.md, "Budgets"), is checked before each allocation: the
// vertices of all its shapes, the bytes of all its textures with their MIP
// chains, and the pixels of its framebuffer (after shc render's --size).

// "N, M over the limit of L": by how much a budget is exceeded.
std::string over_budget(uint64_t n, uint64_t limit) {
  return std::to_string(n) + ", " + std::to_string(n - limit) + " over the limit of " + std::to_string(limit);
}

class Parser {
 public:
  Parser(std::string file, fs::path dir, SceneBudgets budgets = {})
      : file_(std::move(file)), dir_(std::move(dir)), budgets_(budgets) {}

  // Counts against the scene budgets; fails at `path` when one is exceeded.
  void charge_vertices(const std::string& path, uint64_t n) const {
    vertices_ += n;
    if (vertices_ > budgets_.vertices)
      fail(path, "the scene's shapes would have " + over_budget(vertices_, budgets_.vertices) +
                     " vertices in all (the scene budget scene_vertices, docs/limits.md); use fewer or coarser "
                     "shapes, or raise it (shc render --budget scene_vertices=N)");
  }
  void charge_texture(const std::string& path, uint64_t bytes) const {
    texture_bytes_ += bytes;
    if (texture_bytes_ > budgets_.texture_bytes)
      fail(path, "the scene's textures would need " + over_budget(texture_bytes_, budgets_.texture_bytes) +
                     " bytes in all with their MIP chains (the scene budget scene_texture_bytes, docs/limits.md); "
                     "use smaller or fewer textures, or raise it (shc render --budget scene_texture_bytes=N)");
  }

  [[noreturn]] void fail(const std::string& path, const std::string& detail) const {
    throw SceneError(file_, path, detail);
  }

  std::string resolve(const std::string& p) const {
    fs::path path(p);
    return (path.is_absolute() ? path : dir_ / path).lexically_normal().string();
  }

  void expect_object(const json& j, const std::string& path, const char* what) const {
    if (!j.is_object()) fail(path, std::string("expected ") + what + " (an object), found " + type_name(j));
  }

  // Refuses keys outside `allowed` (typos).
  void check_keys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::vector<std::string> names(allowed.begin(), allowed.end());
        fail(path + "/" + pointer_token(it.key()),
             "unknown key '" + it.key() + "'; the keys allowed here are " + quoted_list(names));
      }
    }
  }

  // The single key of an object that names one choice among `kinds`.
  std::string one_of(const json& j, const std::string& path, std::initializer_list<const char*> kinds,
                     const char* what) const {
    std::vector<std::string> names(kinds.begin(), kinds.end());
    if (!j.is_object() || j.size() != 1)
      fail(path, std::string("expected ") + what + ": an object with exactly one of the keys " + quoted_list(names) +
                     ", found " + (j.is_object() ? "an object with " + std::to_string(j.size()) + " keys" : type_name(j)));
    const std::string& key = j.begin().key();
    if (std::find(names.begin(), names.end(), key) == names.end())
      fail(path + "/" + pointer_token(key), "unknown " + std::string(what) + " '" + key + "'; use one of " +
                                                quoted_list(names));
    return key;
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, found " + type_name(j));
    double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "expected a finite number");
    return v;
  }

  float number_f(const json& j, const std::string& path) const {
    double v = number(j, path);
    if (std::fabs(v) > 3.4e38) fail(path, "the number is out of the range of a float");
    return float(v);
  }

  uint32_t integer(const json& j, const std::string& path, uint32_t lo, uint32_t hi) const {
    double v = number(j, path);
    if (v != std::floor(v) || v < lo || v > hi)
      fail(path, "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", found " +
                     j.dump());
    return uint32_t(v);
  }

  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string, found " + type_name(j));
    return j.get<std::string>();
  }

  // An array of `lo`..`hi` numbers.
  std::vector<float> floats(const json& j, const std::string& path, size_t lo, size_t hi) const {
    auto count_text = [&] { return lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi); };
    if (!j.is_array()) fail(path, "expected an array of " + count_text() + " numbers, found " + type_name(j));
    if (j.size() < lo || j.size() > hi)
      fail(path, "expected " + count_text() + " numbers, found " + std::to_string(j.size()));
    std::vector<float> out;
    for (size_t i = 0; i < j.size(); ++i) out.push_back(number_f(j[i], path + "/" + std::to_string(i)));
    return out;
  }

  std::array<float, 3> vec3(const json& j, const std::string& path) const {
    std::vector<float> v = floats(j, path, 3, 3);
    return {v[0], v[1], v[2]};
  }

  template <typename E>
  E choice(const json& j, const std::string& path, const std::vector<std::pair<const char*, E>>& options,
           const char* what) const {
    std::vector<std::string> names;
    for (const auto& o : options) names.push_back(o.first);
    if (!j.is_string()) fail(path, std::string("expected ") + what + " (one of " + quoted_list(names) + "), found " + type_name(j));
    std::string s = j.get<std::string>();
    for (const auto& o : options)
      if (s == o.first) return o.second;
    fail(path, "'" + s + "' is not " + what + "; use one of " + quoted_list(names));
  }

  const std::string& file() const { return file_; }

  // The bytes of a file the scene names (through formats::open_input_file:
  // a regular file of at most max_bytes), or a SceneError at `path`.
  std::string read_file(const std::string& name, uint64_t max_bytes, const std::string& path, const char* what) const {
    try {
      std::vector<uint8_t> b = formats::open_input_file(name, max_bytes).read_all();
      return std::string(b.begin(), b.end());
    } catch (const formats::FormatError& e) {
      fail(path, std::string("the ") + what + " '" + name + "': " + e.detail() + " [" + e.rule() + "]");
    }
  }

 private:
  std::string file_;
  fs::path dir_;
  SceneBudgets budgets_;
  mutable uint64_t vertices_ = 0, texture_bytes_ = 0;
};

// -------------------------------------------------------------- attributes

MatrixStep parse_step(const Parser& p, const json& j, const std::string& path) {
  std::string kind = p.one_of(j, path, {"lookat", "rotate", "translate", "scale", "perspective", "matrix"},
                              "matrix step");
  const json& v = j.begin().value();
  std::string at = path + "/" + kind;
  MatrixStep s;
  if (kind == "lookat") {
    s.kind = MatrixStep::Kind::LookAt;
    p.expect_object(v, at, "a look-at camera");
    p.check_keys(v, at, {"eye", "center", "up"});
    for (const char* k : {"eye", "center", "up"})
      if (!v.contains(k)) p.fail(at, std::string("missing '") + k + "' (lookat needs eye, center and up)");
    s.eye = p.vec3(v["eye"], at + "/eye");
    s.center = p.vec3(v["center"], at + "/center");
    s.up = p.vec3(v["up"], at + "/up");
    glm::vec3 f = glm::vec3(s.center[0], s.center[1], s.center[2]) - glm::vec3(s.eye[0], s.eye[1], s.eye[2]);
    glm::vec3 u(s.up[0], s.up[1], s.up[2]);
    if (glm::length(f) == 0.0f) p.fail(at, "eye and center are the same point; the camera needs a direction");
    if (glm::length(glm::cross(f, u)) == 0.0f) p.fail(at + "/up", "up is parallel to the view direction (or zero)");
  } else if (kind == "rotate") {
    s.kind = MatrixStep::Kind::Rotate;
    p.expect_object(v, at, "a rotation");
    p.check_keys(v, at, {"axis", "degrees", "radians"});
    if (!v.contains("axis")) p.fail(at, "missing 'axis'");
    s.axis = p.vec3(v["axis"], at + "/axis");
    if (s.axis[0] == 0 && s.axis[1] == 0 && s.axis[2] == 0) p.fail(at + "/axis", "the axis is the zero vector");
    if (v.contains("degrees") == v.contains("radians")) p.fail(at, "give the angle as exactly one of 'degrees' or 'radians'");
    s.radians = v.contains("degrees") ? glm::radians(p.number_f(v["degrees"], at + "/degrees"))
                                      : p.number_f(v["radians"], at + "/radians");
  } else if (kind == "translate") {
    s.kind = MatrixStep::Kind::Translate;
    s.vector = p.vec3(v, at);
  } else if (kind == "scale") {
    s.kind = MatrixStep::Kind::Scale;
    if (v.is_number()) {
      float f = p.number_f(v, at);
      s.vector = {f, f, f};
    } else {
      s.vector = p.vec3(v, at);
    }
  } else if (kind == "perspective") {
    s.kind = MatrixStep::Kind::Perspective;
    p.expect_object(v, at, "a perspective projection");
    p.check_keys(v, at, {"fovy", "aspect", "near", "far"});
    for (const char* k : {"fovy", "near", "far"})
      if (!v.contains(k)) p.fail(at, std::string("missing '") + k + "' (perspective needs fovy, near and far)");
    float fovy = p.number_f(v["fovy"], at + "/fovy");
    if (!(fovy > 0 && fovy < 180)) p.fail(at + "/fovy", "the field of view is in degrees, between 0 and 180 (exclusive)");
    s.fovy_radians = glm::radians(fovy);
    if (v.contains("aspect") && !(v["aspect"].is_string() && v["aspect"] == "auto")) {
      if (v["aspect"].is_string()) p.fail(at + "/aspect", "expected a number or \"auto\" (width / height of the render)");
      float a = p.number_f(v["aspect"], at + "/aspect");
      if (!(a > 0)) p.fail(at + "/aspect", "the aspect ratio must be positive");
      s.aspect = a;
    }
    s.near_plane = p.number_f(v["near"], at + "/near");
    s.far_plane = p.number_f(v["far"], at + "/far");
    if (!(s.near_plane > 0)) p.fail(at + "/near", "the near plane distance must be positive");
    if (!(s.far_plane > s.near_plane)) p.fail(at + "/far", "the far plane must lie beyond the near plane");
  } else {
    s.kind = MatrixStep::Kind::Matrix;
    std::vector<float> m = p.floats(v, at, 12, 16);
    if (m.size() != 12 && m.size() != 16) p.fail(at, "a matrix has 16 values (or 12 for a 3x4 affine one), row-major");
    std::copy(m.begin(), m.end(), s.matrix.begin());
    if (m.size() == 12) {
      s.matrix[12] = s.matrix[13] = s.matrix[14] = 0;
      s.matrix[15] = 1;
    }
  }
  return s;
}

glm::mat4 step_matrix(const MatrixStep& s, uint32_t width, uint32_t height) {
  auto v3 = [](const std::array<float, 3>& a) { return glm::vec3(a[0], a[1], a[2]); };
  switch (s.kind) {
    case MatrixStep::Kind::LookAt: return glm::lookAt(v3(s.eye), v3(s.center), v3(s.up));
    case MatrixStep::Kind::Rotate: return glm::rotate(glm::mat4(1), s.radians, v3(s.axis));
    case MatrixStep::Kind::Translate: return glm::translate(glm::mat4(1), v3(s.vector));
    case MatrixStep::Kind::Scale: return glm::scale(glm::mat4(1), v3(s.vector));
    case MatrixStep::Kind::Perspective:
      return glm::perspective(s.fovy_radians, s.aspect ? *s.aspect : float(width) / float(height), s.near_plane,
                              s.far_plane);
    case MatrixStep::Kind::Matrix: break;
  }
  glm::mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = s.matrix[size_t(r * 4 + c)];
  return m;
}

}  // namespace

std::array<float, 16> evaluate_steps(const std::vector<MatrixStep>& steps, uint32_t width, uint32_t height) {
  glm::mat4 m(1);
  for (size_t i = 0; i < steps.size(); ++i) {
    glm::mat4 s = step_matrix(steps[i], width, height);
    m = i == 0 ? s : m * s;
  }
  std::array<float, 16> out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[size_t(r * 4 + c)] = m[c][r];
  return out;
}

std::vector<float> attribute_values(const SceneAttribute& a, uint32_t width, uint32_t height) {
  if (a.steps.empty()) return a.values;
  std::array<float, 16> m = evaluate_steps(a.steps, width, height);
  return std::vector<float>(m.begin(), m.end());
}

namespace {

SceneAttribute parse_attribute(const Parser& p, const formats::Module& module, const std::string& name,
                               const json& v, const std::string& path) {
  const formats::AttributeBinding* binding = nullptr;
  std::vector<std::string> settable;
  for (const auto& a : module.attributes) {
    if (a.name == name) binding = &a;
    if (!a.hidden) settable.push_back(a.name);
  }
  if (!binding) p.fail(path, "the program has no attribute named '" + name + "'; its attributes are " + quoted_list(settable));
  if (binding->hidden)
    p.fail(path, "'" + name + "' is computed by the artifact's host program from other attributes and cannot be set");
  bool tuple = binding->kind == formats::AttributeKind::Tuple;
  bool affine = binding->kind == formats::AttributeKind::AffineXform;
  std::string kind_text = std::string(formats::attribute_kind_name(binding->kind));
  SceneAttribute out;
  out.name = name;
  bool steps = v.is_object() || (v.is_array() && !v.empty() && v[0].is_object());
  if (steps) {
    if (tuple)
      p.fail(path, "'" + name + "' is a tuple of " + std::to_string(binding->components) +
                       " components; matrix helpers (lookat, rotate, ...) are for matrix attributes");
    if (v.is_object()) {
      out.steps.push_back(parse_step(p, v, path));
    } else {
      for (size_t i = 0; i < v.size(); ++i) out.steps.push_back(parse_step(p, v[i], path + "/" + std::to_string(i)));
    }
    return out;
  }
  if (v.is_number()) {
    out.values.push_back(p.number_f(v, path));
  } else if (v.is_array() && !v.empty() && v[0].is_array()) {
    // Rows of a matrix.
    for (size_t r = 0; r < v.size(); ++r) {
      std::vector<float> row = p.floats(v[r], path + "/" + std::to_string(r), 4, 4);
      out.values.insert(out.values.end(), row.begin(), row.end());
    }
  } else if (v.is_array()) {
    out.values = p.floats(v, path, 0, 16);
  } else {
    p.fail(path, "expected a number, an array of numbers or matrix helpers, found " + type_name(v));
  }
  size_t n = out.values.size();
  if (tuple && n != binding->components)
    p.fail(path, "'" + name + "' has " + std::to_string(binding->components) + " component" +
                     (binding->components == 1 ? "" : "s") + ", " + std::to_string(n) + " value" + (n == 1 ? "" : "s") +
                     " given");
  if (!tuple && n != 16 && !(affine && n == 12))
    p.fail(path, "'" + name + "' is a " + kind_text + " matrix: give 16 values row-major" +
                     (affine ? " (or 12 for its 3x4 part)" : "") + ", or matrix helpers; " + std::to_string(n) +
                     " values given");
  return out;
}

// ---------------------------------------------------------------- textures

std::array<float, 4> color(const Parser& p, const json& j, const std::string& path, uint32_t& channels) {
  std::vector<float> v = p.floats(j, path, 1, 4);
  if (channels == 0)
    channels = uint32_t(v.size());
  else if (v.size() != channels)
    p.fail(path, "expected " + std::to_string(channels) + " components like the other colors of this texture, found " +
                     std::to_string(v.size()));
  std::array<float, 4> c = {0, 0, 0, 1};
  std::copy(v.begin(), v.end(), c.begin());
  return c;
}

// Sizes of a procedural texture: a number (square, or a 1D width) or [w],
// [w, h], [w, h, d].
std::array<uint32_t, 3> texture_size(const Parser& p, const json* j, const std::string& path,
                                     formats::TextureTarget target, uint32_t fallback) {
  uint32_t dims = uint32_t(formats::texture_target_dims(target));
  if (target == formats::TextureTarget::Cube) dims = 2;
  std::array<uint32_t, 3> size = {fallback, dims >= 2 ? fallback : 1, dims >= 3 ? fallback : 1};
  if (!j) return size;
  if (j->is_number()) {
    uint32_t s = p.integer(*j, path, 1, 16384);
    return {s, dims >= 2 ? s : 1, dims >= 3 ? s : 1};
  }
  if (!j->is_array() || j->empty() || j->size() > 3)
    p.fail(path, "expected a size: a number or an array of 1 to 3 numbers (width, height, depth)");
  size = {1, 1, 1};
  for (size_t i = 0; i < j->size(); ++i) size[i] = p.integer((*j)[i], path + "/" + std::to_string(i), 1, 16384);
  return size;
}

Sampler parse_sampler(const Parser& p, const json& j, const std::string& path) {
  p.expect_object(j, path, "a sampler");
  p.check_keys(j, path, {"filter", "mag", "min", "mip", "wrap"});
  const std::vector<std::pair<const char*, Filter>> filters = {{"nearest", Filter::Nearest}, {"linear", Filter::Linear}};
  Sampler s;
  if (j.contains("filter")) s.mag = s.min = p.choice(j["filter"], path + "/filter", filters, "a filter");
  if (j.contains("mag")) s.mag = p.choice(j["mag"], path + "/mag", filters, "a filter");
  if (j.contains("min")) s.min = p.choice(j["min"], path + "/min", filters, "a filter");
  if (j.contains("mip"))
    s.mip = p.choice(j["mip"], path + "/mip",
                     std::vector<std::pair<const char*, MipFilter>>{
                         {"none", MipFilter::None}, {"nearest", MipFilter::Nearest}, {"linear", MipFilter::Linear}},
                     "a MIP filter");
  if (j.contains("wrap")) {
    const std::vector<std::pair<const char*, Wrap>> wraps = {
        {"repeat", Wrap::Repeat}, {"clamp", Wrap::Clamp}, {"mirror", Wrap::Mirror}};
    const json& w = j["wrap"];
    if (w.is_array()) {
      if (w.empty() || w.size() > 3) p.fail(path + "/wrap", "expected a wrap mode or an array of 1 to 3 (one per axis)");
      for (size_t i = 0; i < 3; ++i) {
        size_t k = std::min(i, w.size() - 1);
        s.wrap[i] = p.choice(w[k], path + "/wrap/" + std::to_string(k), wraps, "a wrap mode");
      }
    } else {
      Wrap all = p.choice(w, path + "/wrap", wraps, "a wrap mode");
      s.wrap = {all, all, all};
    }
  }
  return s;
}

Texture create_texture(const Parser& p, const std::string& path, formats::TextureTarget target, TexelFormat format,
                       uint32_t channels, const std::array<uint32_t, 3>& size) {
  const bool cube = target == formats::TextureTarget::Cube;
  p.charge_texture(path, texture_bytes_with_mips(target, format, channels, size[0], size[1], cube ? 6 : size[2]));
  try {
    return Texture::create(target, format, channels, size[0], size[1],
                           target == formats::TextureTarget::Cube ? 6 : size[2]);
  } catch (const TextureError& e) {
    p.fail(path, e.what());
  }
}

// Fills every face / slice with f(x, y, z) (cube faces all alike).
template <typename F>
void fill(Texture& t, F&& f) {
  bool cube = t.target() == formats::TextureTarget::Cube;
  for (uint32_t z = 0; z < t.depth(); ++z)
    for (uint32_t y = 0; y < t.height(); ++y)
      for (uint32_t x = 0; x < t.width(); ++x) t.set_texel(x, y, z, f(x, y, cube ? 0 : z));
}

SceneTexture parse_texture(const Parser& p, const formats::Module& module, const std::string& name, const json& v,
                           const std::string& path) {
  const formats::TextureBinding* binding = nullptr;
  std::vector<std::string> names;
  for (const auto& t : module.textures) {
    if (t.name == name) binding = &t;
    names.push_back(t.name);
  }
  if (!binding) p.fail(path, "the program has no texture named '" + name + "'; its textures are " + quoted_list(names));
  p.expect_object(v, path, "a texture");
  p.check_keys(v, path, {"file", "checkerboard", "gradient", "constant", "sampler", "target", "format"});
  SceneTexture out;
  out.name = name;
  formats::TextureTarget target = binding->target;
  if (v.contains("target")) {
    target = p.choice(v["target"], path + "/target",
                      std::vector<std::pair<const char*, formats::TextureTarget>>{
                          {"1D", formats::TextureTarget::Tex1D},
                          {"2D", formats::TextureTarget::Tex2D},
                          {"3D", formats::TextureTarget::Tex3D},
                          {"cube", formats::TextureTarget::Cube}},
                      "a texture target");
    if (target != binding->target)
      p.fail(path + "/target", "the program samples '" + name + "' as a " +
                                   std::string(formats::texture_target_name(binding->target)) + " texture, not " +
                                   std::string(formats::texture_target_name(target)));
  }
  TexelFormat format = TexelFormat::U8;
  if (v.contains("format"))
    format = p.choice(v["format"], path + "/format",
                      std::vector<std::pair<const char*, TexelFormat>>{
                          {"u8", TexelFormat::U8}, {"u16", TexelFormat::U16}, {"f16", TexelFormat::F16}, {"f32", TexelFormat::F32}},
                      "a texel format");
  int sources = 0;
  for (const char* k : {"file", "checkerboard", "gradient", "constant"}) sources += v.contains(k) ? 1 : 0;
  if (sources != 1)
    p.fail(path, "give exactly one source of texels: 'file', 'checkerboard', 'gradient' or 'constant'" +
                     std::string(sources ? " (found " + std::to_string(sources) + ")" : ""));
  if (v.contains("file")) {
    if (v.contains("format")) p.fail(path + "/format", "'format' is for procedural textures; a file keeps its own format");
    std::string at = path + "/file";
    std::string file = p.resolve(p.string(v["file"], at));
    if (!path_exists(file)) p.fail(at, "the image '" + file + "' does not exist (paths are relative to the scene file)");
    try {
      out.texture = Texture::load(file, target);  // itself bounded (kMaxTextureBytes)
    } catch (const std::exception& e) {
      p.fail(at, e.what());
    }
    const Texture& t = out.texture;
    p.charge_texture(at, texture_bytes_with_mips(t.target(), t.format(), t.channels(), t.width(), t.height(), t.depth()));
  } else if (v.contains("checkerboard")) {
    std::string at = path + "/checkerboard";
    const json& c = v["checkerboard"];
    p.expect_object(c, at, "a checkerboard");
    p.check_keys(c, at, {"size", "squares", "colors"});
    auto size = texture_size(p, c.contains("size") ? &c["size"] : nullptr, at + "/size", target, 256);
    uint32_t squares = c.contains("squares") ? p.integer(c["squares"], at + "/squares", 1, 16384) : 8;
    uint32_t channels = 0;
    std::array<std::array<float, 4>, 2> colors = {{{1, 1, 1, 1}, {0, 0, 0, 1}}};
    if (c.contains("colors")) {
      if (!c["colors"].is_array() || c["colors"].size() != 2)
        p.fail(at + "/colors", "expected two colors: the square at the top-left, then the other");
      for (size_t i = 0; i < 2; ++i) colors[i] = color(p, c["colors"][i], at + "/colors/" + std::to_string(i), channels);
    } else {
      channels = 3;
    }
    out.texture = create_texture(p, path, target, format, channels, size);
    uint32_t w = out.texture.width(), h = out.texture.height(), d = out.texture.target() == formats::TextureTarget::Cube ? 1 : out.texture.depth();
    fill(out.texture, [&](uint32_t x, uint32_t y, uint32_t z) {
      bool odd = ((x * squares / w) + (y * squares / h) + (z * squares / d)) % 2;
      return colors[odd ? 1 : 0];
    });
  } else if (v.contains("gradient")) {
    std::string at = path + "/gradient";
    const json& g = v["gradient"];
    p.expect_object(g, at, "a gradient");
    p.check_keys(g, at, {"size", "from", "to", "axis"});
    for (const char* k : {"from", "to"})
      if (!g.contains(k)) p.fail(at, std::string("missing '") + k + "' (a gradient needs from and to colors)");
    auto size = texture_size(p, g.contains("size") ? &g["size"] : nullptr, at + "/size", target, 256);
    uint32_t channels = 0;
    std::array<float, 4> from = color(p, g["from"], at + "/from", channels);
    std::array<float, 4> to = color(p, g["to"], at + "/to", channels);
    int axis = 0;
    if (g.contains("axis"))
      axis = p.choice(g["axis"], at + "/axis", std::vector<std::pair<const char*, int>>{{"x", 0}, {"y", 1}, {"z", 2}},
                      "an axis");
    out.texture = create_texture(p, path, target, format, channels, size);
    uint32_t n = axis == 0 ? out.texture.width() : axis == 1 ? out.texture.height() : out.texture.depth();
    if (out.texture.target() == formats::TextureTarget::Cube && axis == 2) p.fail(at + "/axis", "a cube map face has no z axis");
    fill(out.texture, [&](uint32_t x, uint32_t y, uint32_t z) {
      uint32_t i = axis == 0 ? x : axis == 1 ? y : z;
      float t = n > 1 ? float(i) / float(n - 1) : 0.0f;
      std::array<float, 4> c;
      for (size_t k = 0; k < 4; ++k) c[k] = from[k] + (to[k] - from[k]) * t;
      return c;
    });
  } else {
    std::string at = path + "/constant";
    uint32_t channels = 0;
    std::array<float, 4> c = color(p, v["constant"], at, channels);
    out.texture = create_texture(p, path, target, format, channels, {1, 1, 1});
    fill(out.texture, [&](uint32_t, uint32_t, uint32_t) { return c; });
  }
  if (v.contains("sampler")) out.sampler = parse_sampler(p, v["sampler"], path + "/sampler");
  return out;
}

// ---------------------------------------------------------------- geometry

Mesh load_obj(const Parser& p, const std::string& file, const std::string& path) {
  if (!path_exists(file)) p.fail(path, "the OBJ file '" + file + "' does not exist (paths are relative to the scene file)");
  std::string text = p.read_file(file, formats::kMaxMeshFileBytes, path, "OBJ file");
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  // From memory, with no material reader: an OBJ's mtllib names files that
  // are never opened (materials are not used).
  std::istringstream in(text);
  bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, true);
  if (!ok) p.fail(path, "cannot read the OBJ file '" + file + "': " + (err.empty() ? warn : err));
  Mesh m;
  bool normals = true, uvs = true;
  for (const auto& s : shapes)
    for (const auto& i : s.mesh.indices) {
      normals = normals && i.normal_index >= 0;
      uvs = uvs && i.texcoord_index >= 0;
    }
  std::map<std::tuple<int, int, int>, uint32_t> seen;
  auto fetch = [&](const std::vector<tinyobj::real_t>& a, int index, int n, std::vector<float>& out) {
    if (index < 0 || size_t(index + 1) * size_t(n) > a.size())
      p.fail(path, "the OBJ file '" + file + "' refers to a vertex attribute that does not exist");
    for (int k = 0; k < n; ++k) out.push_back(float(a[size_t(index) * size_t(n) + size_t(k)]));
  };
  for (const auto& s : shapes)
    for (const auto& i : s.mesh.indices) {
      auto key = std::make_tuple(i.vertex_index, normals ? i.normal_index : -1, uvs ? i.texcoord_index : -1);
      auto it = seen.find(key);
      if (it != seen.end()) {
        m.indices.push_back(it->second);
        continue;
      }
      uint32_t id = m.vertex_count();
      fetch(attrib.vertices, i.vertex_index, 3, m.positions);
      if (normals) fetch(attrib.normals, i.normal_index, 3, m.normals);
      if (uvs) {
        fetch(attrib.texcoords, i.texcoord_index, 2, m.uvs);
        m.uvs.back() = 1.0f - m.uvs.back();  // OBJ's v points up; texture rows go down
      }
      seen.emplace(key, id);
      m.indices.push_back(id);
    }
  if (m.indices.empty()) p.fail(path, "the OBJ file '" + file + "' holds no faces");
  return m;
}

// Procedural meshes are bounded in total, not only per axis, so a scene
// cannot ask for 4096 x 4096 segments (docs/limits.md).
constexpr uint64_t kMaxProceduralVertices = uint64_t(1) << 22;
void check_vertex_count(const Parser& p, const std::string& at, uint32_t a, uint32_t b) {
  if (uint64_t(a + 1) * (b + 1) > kMaxProceduralVertices)
    p.fail(at, std::to_string(a) + " x " + std::to_string(b) + " segments make more than " +
                   std::to_string(kMaxProceduralVertices) + " vertices; use fewer segments or an OBJ file");
  p.charge_vertices(at, uint64_t(a + 1) * (b + 1));  // before the mesh is made
}

SceneObject parse_object(const Parser& p, const json& j, const std::string& path) {
  std::string kind = p.one_of(j, path, {"sphere", "plane", "quad", "cube", "torus", "obj"}, "shape");
  const json& v = j.begin().value();
  std::string at = path + "/" + kind;
  SceneObject o;
  o.kind = kind;
  if (kind == "obj") {
    o.mesh = load_obj(p, p.resolve(p.string(v, at)), at);  // itself bounded by the file's size limit
    p.charge_vertices(at, o.mesh.vertex_count());
    return o;
  }
  p.expect_object(v, at, "the shape's parameters");
  if (kind == "sphere") {
    p.check_keys(v, at, {"slices", "stacks"});
    uint32_t slices = v.contains("slices") ? p.integer(v["slices"], at + "/slices", 3, 4096) : 32;
    uint32_t stacks = v.contains("stacks") ? p.integer(v["stacks"], at + "/stacks", 2, 4096) : 16;
    check_vertex_count(p, at, slices, stacks);
    o.mesh = make_sphere(slices, stacks);
  } else if (kind == "plane") {
    p.check_keys(v, at, {"n"});
    uint32_t n = v.contains("n") ? p.integer(v["n"], at + "/n", 1, 4096) : 1;
    check_vertex_count(p, at, n, n);
    o.mesh = make_plane(n);
  } else if (kind == "quad") {
    p.check_keys(v, at, {"uv"});
    std::vector<float> uv = {0, 0, 1, 1};
    if (v.contains("uv")) uv = p.floats(v["uv"], at + "/uv", 4, 4);
    p.charge_vertices(at, 4);
    o.mesh = make_plane(1);
    for (size_t i = 0; i < o.mesh.uvs.size(); i += 2) {
      float u = o.mesh.uvs[i], t = o.mesh.uvs[i + 1];
      o.mesh.uvs[i] = u == 0 ? uv[0] : uv[2];
      o.mesh.uvs[i + 1] = t == 0 ? uv[1] : uv[3];
    }
  } else if (kind == "cube") {
    p.check_keys(v, at, {});
    p.charge_vertices(at, 24);
    o.mesh = make_cube();
  } else {
    p.check_keys(v, at, {"major", "minor", "slices", "stacks"});
    double major = v.contains("major") ? p.number(v["major"], at + "/major") : 1.0;
    double minor = v.contains("minor") ? p.number(v["minor"], at + "/minor") : 0.25;
    if (!(minor > 0 && major > minor)) p.fail(at, "a torus needs 0 < minor < major");
    uint32_t slices = v.contains("slices") ? p.integer(v["slices"], at + "/slices", 3, 4096) : 32;
    uint32_t stacks = v.contains("stacks") ? p.integer(v["stacks"], at + "/stacks", 3, 4096) : 16;
    check_vertex_count(p, at, slices, stacks);
    o.mesh = make_torus(major, minor, slices, stacks);
  }
  return o;
}

std::vector<MeshArray> parse_inputs(const Parser& p, const formats::Module& module, const json* j) {
  const formats::PacketLayout& in = module.levels.at(0).inputs;
  std::vector<MeshArray> out;
  if (!j || (j->is_string() && *j == "auto")) {
    for (size_t i = 0; i < in.params.size(); ++i) {
      const formats::ParamDecl& d = in.params[i];
      switch (d.semantic) {
        case formats::Semantic::TexCoord: out.push_back(MeshArray::Uv); break;
        case formats::Semantic::Normal: out.push_back(MeshArray::Normal); break;
        case formats::Semantic::Vector: out.push_back(MeshArray::Tangent); break;
        case formats::Semantic::Point: out.push_back(MeshArray::Position); break;
        default:
          p.fail("/inputs", "level-0 input " + std::to_string(i) + " ('" + d.name + "', a " +
                                std::string(formats::semantic_name(d.semantic)) +
                                ") has no mesh array of its semantic; give \"inputs\" as a list naming position, "
                                "normal, tangent, bitangent or uv for each input");
      }
    }
    return out;
  }
  if (!j->is_array())
    p.fail("/inputs", "expected \"auto\" or an array naming the mesh array of each level-0 input, found " + type_name(*j));
  if (j->size() != in.params.size()) {
    std::vector<std::string> names;
    for (const auto& d : in.params) names.push_back(d.name);
    p.fail("/inputs", "the vertex program has " + std::to_string(in.params.size()) + " inputs (" + quoted_list(names) +
                          "), " + std::to_string(j->size()) + " mapped");
  }
  for (size_t i = 0; i < j->size(); ++i)
    out.push_back(p.choice((*j)[i], "/inputs/" + std::to_string(i),
                           std::vector<std::pair<const char*, MeshArray>>{{"position", MeshArray::Position},
                                                                          {"normal", MeshArray::Normal},
                                                                          {"tangent", MeshArray::Tangent},
                                                                          {"bitangent", MeshArray::Bitangent},
                                                                          {"uv", MeshArray::Uv}},
                           "a mesh array"));
  return out;
}

// What json::parse accepts silently and a scene refuses, found in a first
// pass over the text: a key given twice in one object (the last would win
// without a word) and a key holding a NUL or another control character.
// Throws SceneError at the JSON pointer of the key; a syntax error is left to
// json::parse, which describes it.
class KeyChecker : public nlohmann::json_sax<json> {
 public:
  explicit KeyChecker(const std::string& file) : file_(file) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    const std::string at = path() + "/" + pointer_token(k);
    if (k.find('\0') != std::string::npos)
      throw SceneError(file_, at, "the key holds a NUL byte; keys are the names of the scene format, without NUL");
    if (auto problem = formats::text_problem(k))
      throw SceneError(file_, at, "the key is not printable text (" + *problem + "); write it without control characters");
    if (!f.keys.insert(k).second)
      throw SceneError(file_, at, "the key '" + k + "' is given twice in this object; the first would be ignored "
                                  "without a word: keep one");
    f.last_key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Frame {
    bool array = false;
    size_t index = 0;
    std::string token;  // this container's token in its parent
    std::set<std::string> keys;
    std::string last_key;
  };
  std::string path() const {
    std::string p;
    for (size_t i = 1; i < stack_.size(); ++i) p += "/" + stack_[i].token;
    return p;
  }
  bool open(bool array) {
    Frame f;
    f.array = array;
    if (!stack_.empty())
      f.token = stack_.back().array ? std::to_string(stack_.back().index) : pointer_token(stack_.back().last_key);
    stack_.push_back(std::move(f));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  std::string file_;
  std::vector<Frame> stack_;
};

std::string read_text(const std::string& file) {
  try {
    std::vector<uint8_t> b = formats::open_input_file(file, formats::kMaxSceneBytes).read_all();
    return std::string(b.begin(), b.end());
  } catch (const formats::FormatError& e) {
    throw SceneError(file, "", "cannot read the scene file: " + e.detail() + " [" + e.rule() + "]");
  }
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& path, const formats::Limits& limits,
                  const SceneBudgets& budgets) {
  {
    KeyChecker keys(path);
    try {
      json::sax_parse(text.begin(), text.end(), &keys);
    } catch (const json::exception&) {
      // json::parse below reports it
    }
  }
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    if (size_t k = msg.find("] "); msg.rfind("[json.exception", 0) == 0 && k != std::string::npos) msg = msg.substr(k + 2);
    throw SceneError(path, "", "malformed JSON: " + msg);
  } catch (const json::exception& e) {
    // Valid syntax the library still refuses, such as a number too large for
    // a double (found by fuzzing: tests/regression/scene-number-overflow.json).
    throw SceneError(path, "", std::string("unreadable JSON: ") + e.what());
  }
  fs::path dir = fs::path(path).parent_path();
  Parser p(path, dir, budgets);
  p.expect_object(j, "", "a scene");
  p.check_keys(j, "", {"description", "artifact", "attributes", "textures", "geometry", "inputs", "resolution", "clear",
                       "depth_test", "cull", "precision", "threads", "output", "tolerance"});
  Scene s;
  s.file = path;
  s.budgets = budgets;
  if (j.contains("description")) p.string(j["description"], "/description");

  // The artifact, and its manifest when one lies beside it.
  if (!j.contains("artifact")) p.fail("", "missing 'artifact': the path of the .smb to render, relative to the scene file");
  s.artifact = p.resolve(p.string(j["artifact"], "/artifact"));
  if (!path_exists(s.artifact))
    p.fail("/artifact", "the artifact '" + s.artifact +
                            "' does not exist (paths are relative to the scene file; build it first, e.g. with shc asm)");
  std::vector<uint8_t> bytes;
  try {
    formats::ReadOptions ro;
    ro.limits = limits;
    ro.source_name = s.artifact;
    bytes = formats::read_file_bytes(s.artifact, ro.limits.max_file_bytes);
    s.module = formats::read_smb(bytes, ro);
  } catch (const std::exception& e) {
    p.fail("/artifact", e.what());
  }
  if (s.module.levels.size() < 2) p.fail("/artifact", "the artifact '" + s.artifact + "' has no fragment level to render");
  fs::path manifest = fs::path(s.artifact).replace_extension(".json");
  std::error_code ec;
  if (path_exists(manifest) && !fs::equivalent(manifest, fs::path(path), ec)) {
    s.manifest = manifest.string();
    try {
      std::vector<uint8_t> m = formats::read_file_bytes(s.manifest, formats::kMaxManifestBytes);
      json mj = formats::parse_manifest(std::string_view(reinterpret_cast<const char*>(m.data()), m.size()), s.manifest);
      formats::check_manifest_matches(mj, s.module, bytes, s.manifest, s.artifact);
    } catch (const std::exception& e) {
      p.fail("/artifact", e.what());
    }
  }

  if (j.contains("attributes")) {
    const json& a = j["attributes"];
    p.expect_object(a, "/attributes", "attribute values by name");
    for (auto it = a.begin(); it != a.end(); ++it)
      s.attributes.push_back(parse_attribute(p, s.module, it.key(), it.value(), "/attributes/" + pointer_token(it.key())));
  }

  if (j.contains("textures")) {
    const json& t = j["textures"];
    p.expect_object(t, "/textures", "textures by name");
    for (auto it = t.begin(); it != t.end(); ++it)
      s.textures.push_back(parse_texture(p, s.module, it.key(), it.value(), "/textures/" + pointer_token(it.key())));
  }
  for (const auto& t : s.module.textures) {
    bool given = std::any_of(s.textures.begin(), s.textures.end(), [&](const SceneTexture& st) { return st.name == t.name; });
    if (!given)
      p.fail("/textures", "the program samples the " + std::string(formats::texture_target_name(t.target)) +
                              " texture '" + t.name + "', which the scene does not give; add \"" + t.name +
                              "\": {\"file\": ...} (or a procedural texture) to \"textures\"");
  }

  s.inputs = parse_inputs(p, s.module, j.contains("inputs") ? &j["inputs"] : nullptr);

  if (!j.contains("geometry")) p.fail("", "missing 'geometry': a list of shapes to draw, e.g. [{\"sphere\": {}}]");
  const json& g = j["geometry"];
  if (!g.is_array()) p.fail("/geometry", "expected a list of shapes, found " + type_name(g));
  for (size_t i = 0; i < g.size(); ++i) {
    std::string at = "/geometry/" + std::to_string(i);
    s.geometry.push_back(parse_object(p, g[i], at));
    fill_bitangents(s.geometry.back().mesh);
    const Mesh& m = s.geometry.back().mesh;
    const formats::PacketLayout& in = s.module.levels[0].inputs;
    for (size_t k = 0; k < s.inputs.size(); ++k)
      if (mesh_array(m, s.inputs[k]).size() != size_t(m.vertex_count()) * mesh_array_components(s.inputs[k]))
        p.fail(at, "the " + s.geometry.back().kind + " has no " + std::string(mesh_array_name(s.inputs[k])) +
                       " array, which input '" + in.params[k].name + "' reads");
  }

  if (j.contains("resolution")) {
    const json& r = j["resolution"];
    if (!r.is_array() || r.size() != 2) p.fail("/resolution", "expected [width, height]");
    s.width = p.integer(r[0], "/resolution/0", 1, 16384);
    s.height = p.integer(r[1], "/resolution/1", 1, 16384);
    check_resolution(s);
  }
  if (j.contains("clear")) {
    std::vector<float> c = p.floats(j["clear"], "/clear", 3, 4);
    std::copy(c.begin(), c.end(), s.clear.begin());
  }
  if (j.contains("depth_test"))
    s.depth_test = p.choice(j["depth_test"], "/depth_test",
                            std::vector<std::pair<const char*, DepthTest>>{{"less", DepthTest::Less},
                                                                           {"lequal", DepthTest::LessEqual},
                                                                           {"always", DepthTest::Always},
                                                                           {"off", DepthTest::Off}},
                            "a depth test");
  if (j.contains("cull"))
    s.cull = p.choice(j["cull"], "/cull",
                      std::vector<std::pair<const char*, CullMode>>{
                          {"back", CullMode::Back}, {"front", CullMode::Front}, {"none", CullMode::None}},
                      "a cull mode");
  if (j.contains("precision")) {
    std::string name = p.string(j["precision"], "/precision");
    s.precision = precision_from_name(name);
    if (!s.precision) p.fail("/precision", "'" + name + "' is not a precision mode; use 'reference', 'accurate', 'fast' or 'half'");
  }
  if (j.contains("threads")) s.threads = p.integer(j["threads"], "/threads", 0, 64);
  if (j.contains("output")) s.output = p.resolve(p.string(j["output"], "/output"));
  if (j.contains("tolerance")) {
    const json& t = j["tolerance"];
    p.expect_object(t, "/tolerance", "tolerances");
    p.check_keys(t, "/tolerance", {"max_abs", "max_rms", "max_bad_pixels", "psnr"});
    SceneTolerance tol;
    auto non_negative = [&](const char* key) {
      const std::string where = std::string("/tolerance/") + key;
      const double v = p.number(t[key], where);
      if (v < 0) p.fail(where, "expected a number >= 0 (an error the render may have), found " + t[key].dump());
      return v;
    };
    if (t.contains("max_abs")) tol.max_abs = non_negative("max_abs");
    if (t.contains("max_rms")) tol.max_rms = non_negative("max_rms");
    if (t.contains("psnr")) tol.min_psnr = non_negative("psnr");
    if (t.contains("max_bad_pixels")) tol.max_bad_pixels = p.integer(t["max_bad_pixels"], "/tolerance/max_bad_pixels", 0, 0xFFFFFFFFu);
    s.tolerance = tol;
  }
  return s;
}

Scene load_scene(const std::string& path, const formats::Limits& limits, const SceneBudgets& budgets) {
  return parse_scene(read_text(path), path, limits, budgets);
}

void set_scene_attribute(Scene& s, std::string_view assignment) {
  const size_t eq = assignment.find('=');
  const std::string name(assignment.substr(0, eq == std::string_view::npos ? assignment.size() : eq));
  const std::string where = "--set " + name;
  if (eq == std::string_view::npos || eq == 0)
    throw SceneError(s.file, where, "expected NAME=VALUE, e.g. --set kd=[1,0.5,0] or --set kd=1,0.5,0");
  const std::string_view text = assignment.substr(eq + 1);
  json v = json::parse(text.begin(), text.end(), nullptr, false);
  if (v.is_discarded()) {
    // Bare numbers: "1,0.5,0" is [1, 0.5, 0].
    const std::string wrapped = "[" + std::string(text) + "]";
    v = json::parse(wrapped, nullptr, false);
    if (v.is_discarded())
      throw SceneError(s.file, where,
                       "'" + std::string(text) + "' is neither JSON nor numbers separated by commas; give what the "
                       "scene's \"attributes\" would hold, e.g. 0.5, [1,0,0] or {\"rotate\": ...}");
  }
  Parser p(s.file, fs::path(s.file).parent_path(), s.budgets);
  SceneAttribute a = parse_attribute(p, s.module, name, v, where);
  for (SceneAttribute& old : s.attributes)
    if (old.name == name) {
      old = std::move(a);
      return;
    }
  s.attributes.push_back(std::move(a));
}

void check_output_inside_scene_folder(const Scene& s) {
  if (s.output.empty()) return;
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(fs::absolute(fs::path(s.file)).parent_path(), ec);
  if (ec) throw SceneError(s.file, "/output", "cannot resolve the scene's folder: " + ec.message());
  const fs::path out = fs::weakly_canonical(fs::absolute(fs::path(s.output)), ec);
  if (ec) throw SceneError(s.file, "/output", "cannot resolve '" + s.output + "': " + ec.message());
  // Inside: the folder's components are a prefix of the output's, and the
  // output is not the folder itself.
  auto f = folder.begin(), o = out.begin();
  for (; f != folder.end() && o != out.end() && *f == *o; ++f, ++o) {
  }
  const bool inside = (f == folder.end() || (std::next(f) == folder.end() && f->empty())) && o != out.end();
  if (!inside)
    throw SceneError(s.file, "/output",
                     "'" + s.output + "' is outside the scene's folder '" + folder.string() +
                         "' (after resolving '..' and symbolic links); a scene writes only inside its own folder: "
                         "name the image on the command line (shc render -o OUT), or pass --allow-output-outside "
                         "if you trust this scene");
}

void check_resolution(const Scene& s) {
  const uint64_t pixels = uint64_t(s.width) * s.height;
  if (pixels > s.budgets.pixels)
    throw SceneError(s.file, "/resolution",
                     std::to_string(s.width) + "x" + std::to_string(s.height) + " is " +
                         over_budget(pixels, s.budgets.pixels) +
                         " pixels (the scene budget scene_pixels, docs/limits.md; by default 8192 x 8192); render a "
                         "smaller image, or raise it (shc render --budget scene_pixels=N)");
}

void render_scene(const Scene& s, Context& ctx) {
  check_resolution(s);  // again: shc render's --size may have changed it
  if (s.precision) ctx.options().precision = *s.precision;
  if (s.threads) ctx.options().threads = *s.threads;
  ctx.bind_program(s.module, s.artifact);
  ctx.set_depth_test(s.depth_test);
  ctx.set_cull(s.cull);
  ctx.set_framebuffer(s.width, s.height);
  ctx.clear(s.clear);
  for (const auto& a : s.attributes) ctx.set_attribute(a.name, attribute_values(a, s.width, s.height));
  for (const auto& t : s.textures) ctx.bind_texture(t.name, t.texture, t.sampler);
  for (const auto& o : s.geometry) {
    Context::VertexArrays arrays;
    for (MeshArray a : s.inputs) {
      arrays.params.push_back(mesh_array(o.mesh, a));
      arrays.components.push_back(mesh_array_components(a));
    }
    ctx.draw_elements(formats::PrimitiveMode::Triangles, arrays, o.mesh.indices);
  }
}

}  // namespace smash
