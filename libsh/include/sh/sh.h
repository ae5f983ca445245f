// The embedded shading language of "Shader Metaprogramming" (McCool, Qin,
// Popa): include this and write the paper's shaders as C++.
#pragma once

#include "sh/compile.h"
#include "sh/error.h"
#include "sh/generic.h"
#include "sh/library.h"
#include "sh/matrix.h"
#include "sh/shader.h"
#include "sh/shading.h"
#include "sh/target.h"
#include "sh/texture.h"
#include "sh/types.h"

// The listings use the names unqualified, as the paper does.
#ifndef SH_NO_GLOBAL_NAMES
using namespace sh;
#endif
