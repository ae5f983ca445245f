// compile_module: the backend pipeline.
//   eliminate_dead_outputs (both levels) -> optimize each level ->
//   lower_for_target -> legalize_io -> allocate_registers ->
//   generate_module -> write_smb + make_manifest.
#include "formats/manifest.h"
#include "formats/smb.h"
#include "backend_detail.h"
#include "sh/backend.h"
#include "sh/error.h"

namespace sh {
namespace {

std::string decl_text(const formats::ParamDecl& d) {
  std::string s = "'" + d.name + "' " + std::string(formats::storage_name(d.storage)) + "x" +
                  std::to_string(d.components);
  return s;
}

void check_program_shape(const ir::Program& p, const LevelTarget& lt, const Target& t) {
  if (p.inputs.size() != p.input_decls.size() || p.outputs.size() != p.output_decls.size())
    throw InternalError("level " + std::to_string(p.level) + " of '" + p.name +
                        "': inputs/outputs and their declarations differ in number");
  std::string on = "level " + std::to_string(p.level) + " of target '" + t.name + "'";
  if (p.input_decls.size() > lt.inputs)
    throw DefinitionError(p.loc, backend::describe(p) + " has " + std::to_string(p.input_decls.size()) +
                                     " inputs, but " + on + " takes at most " + std::to_string(lt.inputs));
  if (p.output_decls.size() > lt.outputs)
    throw DefinitionError(p.loc, backend::describe(p) + " has " + std::to_string(p.output_decls.size()) +
                                     " outputs, but " + on + " emits at most " + std::to_string(lt.outputs));
}

void check_interface(const ir::Program& v, const ir::Program& f) {
  const auto& out = v.output_decls;
  const auto& in = f.input_decls;
  auto fail = [&](const ir::Program& p, const std::string& what) {
    throw DefinitionError(p.loc, backend::describe(p) + ": " + what);
  };
  if (out.empty() || out.back().components != 4 || out.back().storage != formats::Storage::F32)
    fail(v, "the vertex shader's last output must be the position, an f32 4-tuple (it is " +
                (out.empty() ? std::string("missing") : decl_text(out.back())) + ")");
  if (in.size() != out.size() + 1)
    fail(f, "the fragment shader has " + std::to_string(in.size()) + " inputs; it must have the " +
                std::to_string(out.size() - 1) + " outputs of vertex shader '" + v.name +
                "' other than the position, then the depth and x,y (" + std::to_string(out.size() + 1) + " in all)");
  // A mismatch is the input's mistake as often as the output's; it is
  // reported where the input is declared, naming both declarations.
  auto declared_at = [](const ir::Program& p, const std::vector<ir::ValueId>& ids, size_t i) {
    return i < ids.size() && p.values[ids[i]].loc.known() ? p.values[ids[i]].loc : p.loc;
  };
  for (size_t i = 0; i + 1 < out.size(); ++i)
    if (in[i].components != out[i].components) {
      ir::SourceLoc out_loc = declared_at(v, v.outputs, i);
      throw DefinitionError(declared_at(f, f.inputs, i),
                            backend::describe(f) + ": fragment input " + std::to_string(i) + " " + decl_text(in[i]) +
                                " does not match vertex output " + std::to_string(i) + " " + decl_text(out[i]) +
                                (out_loc.known() ? " (declared at " + format_loc(out_loc) + ")" : std::string()) +
                                ": component counts differ; declare both with the same number of components");
    }
  if (in[in.size() - 2].components != 1 || in.back().components != 2)
    fail(f, "the fragment shader's inputs must end with the depth (1 component) and x,y (2 components)");
  const auto& fo = f.output_decls;
  if (fo.size() < 3 || fo[fo.size() - 2].components != 1 || fo.back().components != 2)
    fail(f, "the fragment shader's outputs must be the color, then the depth (1 component) and x,y (2 components)");
}

}  // namespace

Artifact compile_module(ir::ModuleIR m, const Target& t, const CompileOptions& options) {
  if (m.levels.size() > t.levels.size())
    throw DefinitionError(m.levels.back().loc, backend::describe(m.levels.back()) + ": target '" + t.name +
                                                   "' has only " + std::to_string(t.levels.size()) + " level(s)");
  for (size_t i = 0; i < m.levels.size(); ++i)
    if (m.levels[i].level != int(i))
      throw InternalError("ModuleIR level " + std::to_string(i) + " says it is level " +
                          std::to_string(m.levels[i].level));
  if (m.levels.size() == 2) passes::eliminate_dead_outputs(m.levels[0], m.levels[1]);
  if (m.levels.size() == 2) check_interface(m.levels[0], m.levels[1]);
  std::vector<backend::Allocation> allocs;
  for (size_t i = 0; i < m.levels.size(); ++i) {
    ir::Program& p = m.levels[i];
    const LevelTarget& lt = t.level(p.level);
    check_program_shape(p, lt, t);
    if (options.optimize) passes::optimize(p, options.observe);
    lower_for_target(m, int(i), t);
    backend::legalize_io(m.levels[i]);
    allocs.push_back(backend::allocate_registers(m.levels[i], lt.temps));
  }
  backend::Allocation host = backend::allocate_registers(m.host, 4096);

  Artifact a;
  a.name = m.name;
  std::vector<uint32_t> used_textures;
  a.module = backend::generate_module(m, allocs, host, t, options.debug_info, &used_textures);
  const std::string file = m.name + ".smb";
  try {
    a.smb = formats::write_smb(a.module, file);
  } catch (const formats::FormatError& e) {
    throw InternalError(std::string("the generated module is not valid: ") + e.what());
  }
  a.manifest = formats::make_manifest(a.module, a.smb, file);
  for (uint32_t id : used_textures) {
    const ir::TextureInfo& ti = m.textures[id];
    if (ti.generated.empty()) continue;
    GeneratedTexture g;
    g.name = ti.name;
    g.target = ti.target;
    g.width = ti.width;
    g.height = ti.height;
    g.depth = ti.depth;
    g.channels = ti.channels;
    g.texels = ti.generated;
    a.generated_textures.push_back(std::move(g));
  }
  return a;
}

}  // namespace sh
