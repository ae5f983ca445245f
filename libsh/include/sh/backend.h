// From optimized IR to a SMASH artifact: lowering for the target,
// register allocation, code generation into formats::Module, and the .smb
// bytes and manifest.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/module.h"
#include "sh/ir.h"
#include "sh/passes.h"
#include "sh/target.h"

namespace sh {

struct CompileOptions {
  // Runs the optimizer (passes::optimize: constant folding, algebraic
  // simplification, copy propagation, CSE, swizzle merging, dead code) on
  // each level before lowering. It never changes an image in any precision
  // mode (reference, accurate, fast, half): the draw picks the mode, not the
  // compiler, so a rewrite is allowed only where every mode gives the same
  // bits, and folding evaluates only what every mode computes alike
  // (formats/SPEC.md 7.9). false (`shc build -O0`, sh_add_shaders OPTIMIZE
  // OFF) compiles without it: to check exactly that on a user's shaders, and
  // to test the backend alone. Outputs one level writes and the other never
  // reads are removed either way (the interface, not the optimizer).
  bool optimize = true;
  bool debug_info = true;  // source lines in the debug section
  passes::PassObserver observe;  // called after each pass of each level
};

// A texture the compiler generated (for example the noise hash table); the
// runtime must bind it under `name`.
struct GeneratedTexture {
  std::string name;
  formats::TextureTarget target = formats::TextureTarget::Tex1D;
  uint32_t width = 0, height = 1, depth = 1, channels = 1;
  std::vector<float> texels;
};

struct Artifact {
  std::string name;
  formats::Module module;
  std::vector<uint8_t> smb;   // write_smb(module)
  nlohmann::json manifest;    // make_manifest(module, smb, name + ".smb")
  std::vector<GeneratedTexture> generated_textures;
};

// Target lowering of one level (before allocation): NOISE without the
// opcode, IF without branching, machine rules on inputs and outputs.
// Throws DefinitionError where the target cannot run the program.
void lower_for_target(ir::ModuleIR& m, int level_index, const Target& t);

// Compiles a module: cross-level dead outputs, optimize each level, lower,
// allocate registers, generate code, encode. Throws DefinitionError when
// the program does not fit the target.
Artifact compile_module(ir::ModuleIR m, const Target& t, const CompileOptions& options = {});

}  // namespace sh
