// The sm* calls: thin wrappers over the calling thread's current Context.
#include "smash/sm.h"

namespace smash {
namespace {
thread_local Context* current = nullptr;

void param(std::initializer_list<float> v, formats::Semantic s) {
  smCurrent()->param(std::span<const float>(v.begin(), v.size()), s);
}
void param_n(const float* v, size_t n, formats::Semantic s) {
  if (!v) throw ApiError("sm*fv: NULL pointer");
  smCurrent()->param(std::span<const float>(v, n), s);
}
}  // namespace

void smMakeCurrent(Context* context) { current = context; }

Context* smCurrent() {
  if (!current) throw ApiError("no current SMASH context on this thread; call smMakeCurrent first");
  return current;
}

void smBegin(SmPrimitive mode) {
  if (mode > SM_TRIANGLE_FAN) throw ApiError("smBegin: unknown primitive mode " + std::to_string(mode));
  smCurrent()->begin(formats::PrimitiveMode(mode));
}
void smEnd() { smCurrent()->end(); }

using formats::Semantic;
void smParam1f(float x) { param({x}, Semantic::Param); }
void smParam2f(float x, float y) { param({x, y}, Semantic::Param); }
void smParam3f(float x, float y, float z) { param({x, y, z}, Semantic::Param); }
void smParam4f(float x, float y, float z, float w) { param({x, y, z, w}, Semantic::Param); }
void smParam1fv(const float* v) { param_n(v, 1, Semantic::Param); }
void smParam2fv(const float* v) { param_n(v, 2, Semantic::Param); }
void smParam3fv(const float* v) { param_n(v, 3, Semantic::Param); }
void smParam4fv(const float* v) { param_n(v, 4, Semantic::Param); }
void smPoint3fv(const float* v) { param_n(v, 3, Semantic::Point); }
void smVector3fv(const float* v) { param_n(v, 3, Semantic::Vector); }
void smNormal3fv(const float* v) { param_n(v, 3, Semantic::Normal); }
void smColor3fv(const float* v) { param_n(v, 3, Semantic::Color); }
void smColor4fv(const float* v) { param_n(v, 4, Semantic::Color); }
void smTexCoord1fv(const float* v) { param_n(v, 1, Semantic::TexCoord); }
void smTexCoord2fv(const float* v) { param_n(v, 2, Semantic::TexCoord); }
void smTexCoord3fv(const float* v) { param_n(v, 3, Semantic::TexCoord); }
void smColor3ubv(const uint8_t* v) {
  if (!v) throw ApiError("smColor3ubv: NULL pointer");
  param({v[0] / 255.0f, v[1] / 255.0f, v[2] / 255.0f}, Semantic::Color);
}
void smColor4ubv(const uint8_t* v) {
  if (!v) throw ApiError("smColor4ubv: NULL pointer");
  param({v[0] / 255.0f, v[1] / 255.0f, v[2] / 255.0f, v[3] / 255.0f}, Semantic::Color);
}
void smTexCoord2usv(const uint16_t* v) {
  if (!v) throw ApiError("smTexCoord2usv: NULL pointer");
  param({v[0] / 65535.0f, v[1] / 65535.0f}, Semantic::TexCoord);
}
void smVertex3fv(const float* v) {
  if (!v) throw ApiError("smVertex3fv: NULL pointer");
  smCurrent()->vertex(std::span<const float>(v, 3));
}
void smVertex4fv(const float* v) {
  if (!v) throw ApiError("smVertex4fv: NULL pointer");
  smCurrent()->vertex(std::span<const float>(v, 4));
}

}  // namespace smash
