// The paper's low-level API (section 3): sm* calls on the current context.
//
//   smBegin(SM_TRIANGLES);
//     smVector3fv(tangent[0]); smNormal3fv(normal[0]); smTexCoord2fv(uv[0]);
//     smVertex3fv(position[0]);
//     ...
//   smEnd();
//
// Each thread has its own current context (smMakeCurrent), so contexts on
// different threads never interfere. The typed calls (smNormal3fv, ...) are
// checked against the program's declarations only in debug mode
// (ContextOptions::debug); otherwise the types are trusted, as the paper's
// high-performance mode does. Errors throw smash::ApiError; the C ABI
// (later) turns them into status codes.
#pragma once

#include <cstdint>

#include "smash/context.h"

namespace smash {

enum SmPrimitive : uint32_t { SM_TRIANGLES = 0, SM_TRIANGLE_STRIP = 1, SM_TRIANGLE_FAN = 2 };

void smMakeCurrent(Context* context);
Context* smCurrent();  // throws ApiError when none is current

void smBegin(SmPrimitive mode);
void smEnd();

void smParam1f(float x);
void smParam2f(float x, float y);
void smParam3f(float x, float y, float z);
void smParam4f(float x, float y, float z, float w);
void smParam1fv(const float* v);
void smParam2fv(const float* v);
void smParam3fv(const float* v);
void smParam4fv(const float* v);

void smPoint3fv(const float* v);
void smVector3fv(const float* v);
void smNormal3fv(const float* v);
void smColor3fv(const float* v);
void smColor4fv(const float* v);
void smTexCoord1fv(const float* v);
void smTexCoord2fv(const float* v);
void smTexCoord3fv(const float* v);
// Narrow forms: the values are converted to float here and packed by the
// program's declared storage (u16/u8 packing is the layout's business).
void smColor3ubv(const uint8_t* v);  // 0..255 -> 0..1
void smColor4ubv(const uint8_t* v);
void smTexCoord2usv(const uint16_t* v);  // 0..65535 -> 0..1

void smVertex3fv(const float* v);  // w = 1
void smVertex4fv(const float* v);

}  // namespace smash
