// Scenes: a JSON file that names an artifact and everything a render of it
// needs (attribute values, textures, geometry, render state), so that
// `shc render SCENE.json` can render an artifact without a host program.
// docs/scene.md documents every key.
//
// load_scene reads the file, the artifact (and its manifest beside it, when
// present, checked as a pair), loads or builds the textures and the meshes,
// and checks every name and value count against the artifact, so that a
// scene that loads renders. Every mistake is a SceneError that names the
// scene file, the JSON path at fault and what to do; unknown keys are
// errors, so a typo never goes unnoticed.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/limits.h"
#include "formats/module.h"
#include "smash/budget.h"
#include "smash/context.h"
#include "smash/geometry.h"
#include "smash/precision.h"
#include "smash/raster.h"
#include "smash/texture.h"

namespace smash {

// A user error in a scene. what() reads "FILE: PATH: DETAIL", where PATH is
// the JSON pointer of the value at fault ("/textures/phong_kd/sampler/wrap")
// or empty for the file as a whole.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::string json_path, std::string detail);
  const std::string& file() const { return file_; }
  const std::string& json_path() const { return path_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string file_, path_, detail_;
};

// One step of a matrix built by camera helpers. Steps compose left to right
// by post-multiplication (M = S0 * S1 * ... , as successive glTranslate /
// glRotate calls do), so the last step is the first applied to a vertex.
struct MatrixStep {
  enum class Kind : uint8_t { Matrix, LookAt, Rotate, Translate, Scale, Perspective };
  Kind kind = Kind::Matrix;
  std::array<float, 16> matrix{};      // Matrix: row-major (a 12-value affine matrix gets 0 0 0 1)
  std::array<float, 3> eye{}, center{}, up{};  // LookAt
  std::array<float, 3> axis{};          // Rotate
  float radians = 0;                    // Rotate
  std::array<float, 3> vector{};        // Translate, Scale
  float fovy_radians = 0;               // Perspective
  std::optional<float> aspect;          // Perspective; empty = width / height of the render
  float near_plane = 0, far_plane = 0;  // Perspective
};

// An attribute's value: plain values (a tuple, or 16 / 12 row-major matrix
// values), or matrix steps evaluated at render time (a perspective with
// "aspect": "auto" depends on the resolution).
struct SceneAttribute {
  std::string name;
  std::vector<float> values;      // when steps is empty
  std::vector<MatrixStep> steps;  // matrix helpers
};

// The row-major 4x4 matrix of `steps` for a render of width x height.
std::array<float, 16> evaluate_steps(const std::vector<MatrixStep>& steps, uint32_t width, uint32_t height);
// The values set_attribute receives for `a` in a render of width x height.
std::vector<float> attribute_values(const SceneAttribute& a, uint32_t width, uint32_t height);

struct SceneTexture {
  std::string name;
  Texture texture;
  Sampler sampler;
};

// The mesh arrays a level-0 input can read.
enum class MeshArray : uint8_t { Position, Normal, Tangent, Uv, Bitangent };
std::string_view mesh_array_name(MeshArray a);  // "position" "normal" "tangent" "uv" "bitangent"

struct SceneObject {
  std::string kind;  // "sphere" "plane" "quad" "cube" "torus" "obj"
  Mesh mesh;
};

// The optional "tolerance" object: the error against the reference render
// (fp64) the scene accepts, in colour values clamped to [0, 1]: the largest
// absolute difference of a channel, the RMS difference, the least PSNR (dB)
// and the most pixels differing by more than 1/255. shc bench --pick picks
// the fastest variant that meets every one given (docs/precision.md).
struct SceneTolerance {
  std::optional<double> max_abs, max_rms, min_psnr;
  std::optional<uint64_t> max_bad_pixels;
};

struct Scene {
  std::string file;           // the scene file as given
  std::string artifact;       // the .smb, resolved against the scene's folder
  std::string manifest;       // the manifest checked beside it, or empty
  formats::Module module;
  std::vector<SceneAttribute> attributes;  // in file order
  std::vector<SceneTexture> textures;      // in file order
  std::vector<SceneObject> geometry;
  std::vector<MeshArray> inputs;           // one per level-0 input parameter
  uint32_t width = 512, height = 512;
  std::array<float, 4> clear = {0, 0, 0, 1};
  DepthTest depth_test = DepthTest::Less;
  CullMode cull = CullMode::None;
  std::optional<Precision> precision;  // empty: the context's own
  std::optional<uint32_t> threads;     // empty: the context's own; 0 = the cores available
  std::string output;                  // resolved against the scene's folder; empty if not given
  std::optional<SceneTolerance> tolerance;
  SceneBudgets budgets;                // what it was read under; check_resolution uses them again
};

// Reads and checks a scene file. Throws SceneError.
// `limits` bound the artifact it reads (docs/limits.md).
// `budgets` bound what it makes in all (docs/limits.md, "Budgets").
Scene load_scene(const std::string& path, const formats::Limits& limits = {}, const SceneBudgets& budgets = {});
// The same from text already read; `path` names the file in messages and
// relative paths resolve against its folder.
Scene parse_scene(std::string_view text, const std::string& path, const formats::Limits& limits = {},
                  const SceneBudgets& budgets = {});

// Sets (or replaces) an attribute's value from "NAME=VALUE", as
// `shc render --set` gives it: VALUE is what the scene's "attributes" object
// would hold for NAME (JSON: a number, an array, rows, matrix helpers), or
// bare numbers separated by commas ("1,0.5,0" for [1, 0.5, 0]). Checked
// against the artifact by the scene reader's own rules; a mistake throws
// SceneError whose JSON path reads "--set NAME".
void set_scene_attribute(Scene& scene, std::string_view assignment);

// The rule of a scene's "output" (docs/scene.md, "Where a scene writes"): a
// scene writes only inside its own folder. Throws SceneError at /output when
// scene.output, after resolving "..", symbolic links and absolute paths,
// lies outside the folder of scene.file (shc render checks it unless -o or
// --allow-output-outside is given). An empty output passes.
void check_output_inside_scene_folder(const Scene& scene);

// Throws SceneError at /resolution when width x height is over the scene's
// budgets.pixels (docs/limits.md, "Budgets"); load_scene and render_scene call it.
void check_resolution(const Scene& scene);

// Binds the scene's program to `ctx` (with the scene's precision and
// threads, when given), sets the framebuffer, render state, attributes and
// textures, clears, and draws every object in order.
void render_scene(const Scene& scene, Context& ctx);

}  // namespace smash
