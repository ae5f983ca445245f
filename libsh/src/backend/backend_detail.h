// Internal interfaces between the backend's files (not installed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/module.h"
#include "sh/ir.h"
#include "sh/target.h"

namespace sh::backend {

// A physical register for every Temp value (kNoRegister for temps that no
// instruction references), and the number of registers used.
inline constexpr uint32_t kNoRegister = 0xFFFFFFFFu;
struct Allocation {
  std::vector<uint32_t> reg;  // indexed by ValueId; meaningful for Temps only
  uint32_t temp_count = 0;
};

// legalize_io.cpp: after it, no instruction writes an Input value and no
// instruction reads an Output value (the machine's rules).
void legalize_io(ir::Program& p);

// lower_noise.cpp / lower_branches.cpp (called from lower_for_target).
void lower_noise(ir::ModuleIR& m, ir::Program& p);
void lower_branches(ir::Program& p, const std::string& target_name);
void check_target_features(const ir::ModuleIR& m, const ir::Program& p, const LevelTarget& t,
                           const std::string& target_name);

// regalloc.cpp: throws DefinitionError when more than `temps` registers
// would be live at once.
Allocation allocate_registers(const ir::Program& p, unsigned temps);

// codegen.cpp: the module of an allocated ModuleIR (levels legalized and
// lowered): constants (used attributes, then packed literals), bindings,
// host program, levels, debug info. `used_textures` receives the ModuleIR
// texture ids bound, in unit order. Throws DefinitionError where the module
// exceeds the target's constants or instructions.
formats::Module generate_module(const ir::ModuleIR& m, const std::vector<Allocation>& levels, const Allocation& host,
                                const Target& t, bool debug_info, std::vector<uint32_t>* used_textures);

// The program's name for messages: "shader 'phong' (file.cpp:12)".
std::string describe(const ir::Program& p);
std::string describe_value(const ir::Program& p, ir::ValueId v);

// Which components of source operand `s` of `in` the machine reads
// (bit k: component k after swizzle), for literal packing.
uint8_t components_read(const ir::Instr& in, int s);

}  // namespace sh::backend
