// Compiling defined shaders into an artifact: .smb bytes and a manifest,
// in memory.
#pragma once

#include <string>
#include <vector>

#include "sh/backend.h"
#include "sh/shader.h"

namespace sh {

// The module the shaders form: their programs, the attributes and textures
// they use (and nothing else), and the host program for hidden attributes.
// Shaders are given in level order (0, then 1).
ir::ModuleIR assemble_module(const std::string& name, const std::vector<ShShader>& shaders);

Artifact compile(const std::string& name, const std::vector<ShShader>& shaders,
                 const Target& target = current_target(), const CompileOptions& options = {});

// The shaders bound with shBindShader, in level order.
std::vector<ShShader> bound_shaders();
Artifact compile_bound(const std::string& name, const Target& target = current_target(),
                       const CompileOptions& options = {});

}  // namespace sh
