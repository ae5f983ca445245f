// The interpreter's handler for class Texture (SPEC 7.6): the lookup of a
// whole chunk goes to the TextureUnits in one call (texture_units.h), as
// float rows: the coordinate (TXP's divided by the component after it),
// the derivatives (TXD's operands, or the quad derivatives of the
// coordinate where the level of detail comes from the quad), TXB's bias.
#pragma once

#include <type_traits>

#include "formats/isa.h"
#include "formats/semantics/modes.h"
#include "unit/chunk_state.h"

namespace smash::interpreter {

// The float rows of one lookup in ChunkState::lookup.
struct LookupRows {
  float* coord[4];
  float* ddx[4];
  float* ddy[4];
  float* out[4];
  float* bias;

  explicit LookupRows(float* t) : bias(t + size_t(16) * W) {
    for (uint32_t c = 0; c < 4; ++c) {
      coord[c] = t + size_t(c) * W;
      ddx[c] = t + size_t(4 + c) * W;
      ddy[c] = t + size_t(8 + c) * W;
      out[c] = t + size_t(12 + c) * W;
    }
  }
};

// The Precision of mode P, which a lookup passes on: the level-of-detail
// rule depends on it (SPEC 7.6).
template <class P> constexpr Precision precision_of() {
  namespace modes = formats::modes;
  if constexpr (std::is_same_v<P, modes::Reference>) return Precision::Reference;
  if constexpr (std::is_same_v<P, modes::Fast>) return Precision::Fast;
  if constexpr (std::is_same_v<P, modes::Half>) return Precision::Half;
  return Precision::Accurate;
}

// The coordinate in float; kProjective: the first `dims` components
// divided by component `dims`.
template <class P, bool kProjective>
void lookup_coordinates(const BoundSource<P>& s, uint32_t dims, const LookupRows& rows) {
  const typename P::T* a[4];
  fetch(s, a);
  for (uint32_t c = 0; c < 4; ++c) {
    if (kProjective && c < dims) {
      const typename P::T* q = a[dims];
      for (uint32_t l = 0; l < W; ++l) rows.coord[c][l] = static_cast<float>(formats::ops::project(a[c][l], q[l]));
    } else {
      for (uint32_t l = 0; l < W; ++l) rows.coord[c][l] = static_cast<float>(a[c][l]);
    }
  }
}

// kSources: the register sources of the opcode's row. 1: TEX and TXP; 2:
// TXB (the bias is the second); 3: TXD (the derivatives are the second
// and third).
template <class P, bool kProjective, int kSources>
size_t lookup(ChunkState<P>& m, const BoundInstruction<P>& I, size_t pc) {
  using T = typename P::T;
  constexpr bool kExplicit = kSources == 3, kBias = kSources == 2;
  // The lanes looked up: those in the mask, or of them the live ones not
  // killed (I.live_lanes_only; the others' result is 0).
  Mask used{};
  const uint32_t* looked_up = m.mask.data();
  uint32_t lookups = m.active;
  if (I.live_lanes_only) {
    lookups = 0;
    for (uint32_t l = 0; l < W; ++l) {
      used[l] = m.mask[l] & m.live[l] & ~m.killed[l] & 1u;
      lookups += used[l];
    }
    looked_up = used.data();
  }
  if (m.stats) m.stats->texture_lookups += lookups;
  const auto target = formats::TextureTarget(I.control);
  const LookupRows rows(m.lookup.data());
  lookup_coordinates<P, kProjective>(I.s[0], uint32_t(formats::texture_target_dims(target)), rows);
  LookupArgs args;
  args.lanes = W;
  args.active = looked_up;
  args.precision = precision_of<P>();
  for (uint32_t c = 0; c < 4; ++c) {
    args.coord[c] = rows.coord[c];
    args.out[c] = rows.out[c];
  }
  if constexpr (kExplicit) {
    const T *gx[4], *gy[4];
    fetch(I.s[1], gx);
    fetch(I.s[2], gy);
    for (uint32_t c = 0; c < 4; ++c)
      for (uint32_t l = 0; l < W; ++l) {
        rows.ddx[c][l] = static_cast<float>(gx[c][l]);
        rows.ddy[c][l] = static_cast<float>(gy[c][l]);
      }
    args.explicit_derivatives = true;
  } else if (I.reads_quad) {
    for (uint32_t c = 0; c < 4; ++c) {
      formats::ops::quad_ddx<W>(rows.coord[c], rows.ddx[c]);
      formats::ops::quad_ddy<W>(rows.coord[c], rows.ddy[c]);
    }
  }
  if (kExplicit || I.reads_quad)
    for (uint32_t c = 0; c < 4; ++c) {
      args.ddx[c] = rows.ddx[c];
      args.ddy[c] = rows.ddy[c];
    }
  if constexpr (kBias) {
    const T* bb[4];
    fetch(I.s[1], bb);
    for (uint32_t l = 0; l < W; ++l) rows.bias[l] = static_cast<float>(bb[0][l]);
    args.bias = rows.bias;
  }
  m.textures->sample(I.tex_unit, target, args);
  for_lanes(m, [&](uint32_t l0, auto len) SMASH_INLINE_LAMBDA {
    constexpr uint32_t L = decltype(len)::value;
    T res[4][L];
    for (uint32_t c = 0; c < 4; ++c)
      for (uint32_t i = 0; i < L; ++i)
        res[c][i] = !I.live_lanes_only || used[l0 + i] ? static_cast<T>(rows.out[c][l0 + i]) : T(0);
    write_all<L>(m, I, l0, res);
  });
  return pc + 1;
}

}  // namespace smash::interpreter
