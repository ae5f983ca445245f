// The type names of the paper: Sh{Input,Output,Reg,Attribute,}<Semantic><N><storage>.
//   ShInputNormal3f, ShOutputParam2us, ShRegParam1f, ShAttributeColor3f,
//   ShColor3f, ShTexture2DColor3f, ShAttributeAffXform3x4f, ...
// Storage suffixes f (32-bit float), us (16-bit), ub (8-bit) choose the
// packing of inputs and outputs; registers and attributes are always float.
#pragma once

#include "sh/generic.h"
#include "sh/matrix.h"
#include "sh/texture.h"

namespace sh {

#define SH_DETAIL_TUPLE_NAMES(SEMNAME, SEM, N)                                                  \
  using Sh##SEMNAME##N##f = ShTuple<N, SEM>;                                                     \
  using ShReg##SEMNAME##N##f = ShTuple<N, SEM>;                                                  \
  using ShAttribute##SEMNAME##N##f = ShAttribute<N, SEM>;                                        \
  using ShInput##SEMNAME##N##f = ShInput<N, SEM, formats::Storage::F32>;                         \
  using ShInput##SEMNAME##N##us = ShInput<N, SEM, formats::Storage::U16>;                        \
  using ShInput##SEMNAME##N##ub = ShInput<N, SEM, formats::Storage::U8>;                         \
  using ShOutput##SEMNAME##N##f = ShOutput<N, SEM, formats::Storage::F32>;                       \
  using ShOutput##SEMNAME##N##us = ShOutput<N, SEM, formats::Storage::U16>;                      \
  using ShOutput##SEMNAME##N##ub = ShOutput<N, SEM, formats::Storage::U8>;                       \
  using ShTexture##SEMNAME##N##f = ShTexture<ShTuple<N, SEM>>;                                   \
  using ShTexture1D##SEMNAME##N##f = ShTexture1D<ShTuple<N, SEM>>;                               \
  using ShTexture2D##SEMNAME##N##f = ShTexture2D<ShTuple<N, SEM>>;                               \
  using ShTexture3D##SEMNAME##N##f = ShTexture3D<ShTuple<N, SEM>>;                               \
  using ShTextureCube##SEMNAME##N##f = ShTextureCube<ShTuple<N, SEM>>;

#define SH_DETAIL_SEMANTIC_NAMES(SEMNAME, SEM) \
  SH_DETAIL_TUPLE_NAMES(SEMNAME, SEM, 1)       \
  SH_DETAIL_TUPLE_NAMES(SEMNAME, SEM, 2)       \
  SH_DETAIL_TUPLE_NAMES(SEMNAME, SEM, 3)       \
  SH_DETAIL_TUPLE_NAMES(SEMNAME, SEM, 4)

SH_DETAIL_SEMANTIC_NAMES(Param, Semantic::Param)
SH_DETAIL_SEMANTIC_NAMES(Point, Semantic::Point)
SH_DETAIL_SEMANTIC_NAMES(Vector, Semantic::Vector)
SH_DETAIL_SEMANTIC_NAMES(Normal, Semantic::Normal)
SH_DETAIL_SEMANTIC_NAMES(Color, Semantic::Color)
SH_DETAIL_SEMANTIC_NAMES(TexCoord, Semantic::TexCoord)
#undef SH_DETAIL_SEMANTIC_NAMES
#undef SH_DETAIL_TUPLE_NAMES

// The generic tuple under the name later Sh releases give it (ShAttrib4f):
// a value of semantic Param, the same type as ShParam4f.
using ShAttrib1f = ShTuple<1, Semantic::Param>;
using ShAttrib2f = ShTuple<2, Semantic::Param>;
using ShAttrib3f = ShTuple<3, Semantic::Param>;
using ShAttrib4f = ShTuple<4, Semantic::Param>;

using ShAttributeAffXform3x4f = ShAttributeMatrix<3, 4, AttributeKind::AffineXform>;
using ShAttributeProjXform4x4f = ShAttributeMatrix<4, 4, AttributeKind::ProjXform>;
using ShAttributeMatrix4x4f = ShAttributeMatrix<4, 4, AttributeKind::Matrix>;
using ShAffXform3x4f = ShMatrix<3, 4, AttributeKind::AffineXform>;
using ShProjXform4x4f = ShMatrix<4, 4, AttributeKind::ProjXform>;
using ShMatrix4x4f = ShMatrix<4, 4, AttributeKind::Matrix>;

}  // namespace sh
