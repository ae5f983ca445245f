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
