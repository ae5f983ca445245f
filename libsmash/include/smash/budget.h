// Budgets: what one context may hold in memory, what one draw may compute,
// and what one scene may make (docs/limits.md, "Budgets"). Each has a
// default and a name by which every front end raises or lowers it
// (ContextOptions and SceneBudgets in C++, smash_set_budget in the C ABI,
// shc render --budget NAME=VALUE); one table here holds the names, ranges
// and defaults for all of them.
//
// A budget is checked before the allocation or the work it bounds, so going
// over it is a clear error (BudgetExceeded, naming the budget and by how
// much), never an allocation without bound or a draw that runs for a day.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace smash {

struct ContextOptions;

// The defaults (docs/limits.md).
inline constexpr uint64_t kDefaultMemoryBudget = uint64_t(4) << 30;          // bytes per context
inline constexpr uint64_t kDefaultDrawInstructionBudget = uint64_t(1) << 36;  // lane-instructions per draw
inline constexpr uint64_t kDefaultSceneVertices = uint64_t(1) << 23;
inline constexpr uint64_t kDefaultSceneTextureBytes = uint64_t(2) << 30;
inline constexpr uint64_t kDefaultScenePixels = uint64_t(1) << 26;

// What one scene may make the runtime allocate, in all, checked by the scene
// reader before each allocation (smash/scene.h).
struct SceneBudgets {
  uint64_t vertices = kDefaultSceneVertices;            // of all its shapes
  uint64_t texture_bytes = kDefaultSceneTextureBytes;   // of all its textures, MIP chains included
  uint64_t pixels = kDefaultScenePixels;                // of its framebuffer
};

// A budget exceeded: what() says which (by name), how much was needed, the
// budget, by how much it is exceeded where that is known, and how to raise it.
class BudgetExceeded : public std::runtime_error {
 public:
  BudgetExceeded(std::string budget, const std::string& message)
      : std::runtime_error(message), budget_(std::move(budget)) {}
  const std::string& budget() const { return budget_; }  // "memory_bytes", "draw_instructions"

 private:
  std::string budget_;
};

// A draw stopped by its progress callback (ContextOptions::progress).
class DrawCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The budgets by name, in the order front ends list them.
struct BudgetInfo {
  std::string_view name;         // "memory_bytes" ...
  bool context;                  // a budget of ContextOptions (else of SceneBudgets)
  uint64_t min, max, default_value;
  std::string_view what;         // one line for help texts
};
const std::vector<BudgetInfo>& budget_table();

// Sets budget `name` to `value` in `options` (the context's budgets) or
// `scene` (the scene's); either may be null, and then that kind's names are
// unknown. Throws std::invalid_argument naming the valid names for an
// unknown name, or the range for a value outside it; nothing changes then.
void set_budget(ContextOptions* options, SceneBudgets* scene, std::string_view name, uint64_t value);
// Reads one back; throws like set_budget for an unknown name.
uint64_t get_budget(const ContextOptions* options, const SceneBudgets* scene, std::string_view name);

// "4.0 GiB (4294967296 bytes)", "1.5 MiB (1572864 bytes)", "512 bytes": a byte count for messages.
std::string format_bytes(uint64_t bytes);

}  // namespace smash
