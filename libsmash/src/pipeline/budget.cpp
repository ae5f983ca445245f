#include "smash/budget.h"

#include <cstdio>

#include "smash/context.h"

namespace smash {

const std::vector<BudgetInfo>& budget_table() {
  static const std::vector<BudgetInfo> table = {
      {"memory_bytes", true, 1, uint64_t(1) << 50, kDefaultMemoryBudget,
       "bytes one context may hold: framebuffer, depth, bound textures with their MIP chains, a draw's vertices"},
      {"draw_instructions", true, 1, uint64_t(1) << 62, kDefaultDrawInstructionBudget,
       "lane-instructions one draw may run, vertex and fragment levels together"},
      {"scene_vertices", false, 1, uint64_t(1) << 32, kDefaultSceneVertices, "vertices of all of a scene's shapes"},
      {"scene_texture_bytes", false, 1, uint64_t(1) << 50, kDefaultSceneTextureBytes,
       "bytes of all of a scene's textures, MIP chains included"},
      {"scene_pixels", false, 1, uint64_t(1) << 28, kDefaultScenePixels,
       "pixels of a scene's framebuffer (the resolution's width times height)"},
  };
  return table;
}

namespace {

uint64_t* field(ContextOptions* o, SceneBudgets* s, std::string_view name) {
  if (o && name == "memory_bytes") return &o->memory_budget;
  if (o && name == "draw_instructions") return &o->draw_instruction_budget;
  if (s && name == "scene_vertices") return &s->vertices;
  if (s && name == "scene_texture_bytes") return &s->texture_bytes;
  if (s && name == "scene_pixels") return &s->pixels;
  return nullptr;
}

[[noreturn]] void unknown(bool context, bool scene, std::string_view name) {
  std::string names;
  for (const BudgetInfo& b : budget_table())
    if ((b.context && context) || (!b.context && scene)) names += (names.empty() ? "" : ", ") + std::string(b.name);
  throw std::invalid_argument("'" + std::string(name) + "' is not a budget; the budgets are " + names +
                              " (docs/limits.md)");
}

const BudgetInfo& info(std::string_view name) {
  for (const BudgetInfo& b : budget_table())
    if (b.name == name) return b;
  throw std::logic_error("budget table");
}

}  // namespace

void set_budget(ContextOptions* options, SceneBudgets* scene, std::string_view name, uint64_t value) {
  uint64_t* f = field(options, scene, name);
  if (!f) unknown(options != nullptr, scene != nullptr, name);
  const BudgetInfo& b = info(name);
  if (value < b.min || value > b.max)
    throw std::invalid_argument("budget " + std::string(name) + " = " + std::to_string(value) + " is outside " +
                                std::to_string(b.min) + ".." + std::to_string(b.max));
  *f = value;
}

uint64_t get_budget(const ContextOptions* options, const SceneBudgets* scene, std::string_view name) {
  uint64_t* f = field(const_cast<ContextOptions*>(options), const_cast<SceneBudgets*>(scene), name);
  if (!f) unknown(options != nullptr, scene != nullptr, name);
  return *f;
}

std::string format_bytes(uint64_t bytes) {
  const double gib = double(bytes) / double(uint64_t(1) << 30), mib = double(bytes) / double(1 << 20);
  if (mib < 1) return std::to_string(bytes) + " bytes";
  char text[64];
  std::snprintf(text, sizeof text, gib >= 1 ? "%.1f GiB" : "%.1f MiB", gib >= 1 ? gib : mib);
  return std::string(text) + " (" + std::to_string(bytes) + " bytes)";
}

}  // namespace smash
