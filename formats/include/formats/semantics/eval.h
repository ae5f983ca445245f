// One lane of one instruction in a precision mode, through the opcode
// definitions of ops.h and modes.h: the host program and the compiler's
// folder compute with this; the shader unit applies the same definitions
// over rows of lanes.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "formats/isa.h"
#include "formats/semantics/modes.h"
#include "formats/semantics/ops.h"

namespace formats::semantics {

template <class M> using Lane4 = std::array<typename M::T, 4>;

// An opcode evaluate() computes: the ALU opcodes (classes PerComponent,
// Scalar, Dot, Vec3) and NOISE.
inline bool evaluable(Opcode op) {
  const OpClass c = op_info(op).cls;
  return c == OpClass::PerComponent || c == OpClass::Scalar || c == OpClass::Dot || c == OpClass::Vec3 ||
         c == OpClass::Noise;
}

// The four result components of `op` in mode M, before M::store, from the
// sources' values after swizzle, modifiers and M::load (unused sources
// ignored). The caller applies the write mask. Throws std::invalid_argument
// for an opcode evaluable() refuses and for a NOISE dimension outside 1..3.
template <class M>
Lane4<M> evaluate(Opcode op, uint8_t control, const Lane4<M>& a, const Lane4<M>& b, const Lane4<M>& c) {
  using T = typename M::T;
  const OpInfo& info = op_info(op);
  Lane4<M> d{};
  auto A = [&](int k) { return a[size_t(k)]; };
  auto B = [&](int k) { return b[size_t(k)]; };
  auto each1 = [&](auto f) {
    for (size_t k = 0; k < 4; ++k) d[k] = f(a[k]);
    return d;
  };
  auto each2 = [&](auto f) {
    for (size_t k = 0; k < 4; ++k) d[k] = f(a[k], b[k]);
    return d;
  };
  auto each3 = [&](auto f) {
    for (size_t k = 0; k < 4; ++k) d[k] = f(a[k], b[k], c[k]);
    return d;
  };
  auto splat = [&](T x) {
    d.fill(x);
    return d;
  };
  switch (op) {
    case Opcode::Mov: return each1(ops::Mov{});
    case Opcode::Abs: return each1(ops::Abs{});
    case Opcode::Flr: return each1(ops::Flr{});
    case Opcode::Frc: return each1(ops::Frc{});
    case Opcode::Add: return each2(ops::Add{});
    case Opcode::Mul: return each2(ops::Mul{});
    case Opcode::Min: return each2(ops::Min{});
    case Opcode::Max: return each2(ops::Max{});
    case Opcode::Slt: return each2(ops::Slt{});
    case Opcode::Sge: return each2(ops::Sge{});
    case Opcode::Seq: return each2(ops::Seq{});
    case Opcode::Sne: return each2(ops::Sne{});
    case Opcode::Mad: return each3(ops::MadOf<M>{});
    case Opcode::Cmp: return each3(ops::Cmp{});
    case Opcode::Lrp: return each3(ops::Lrp{});
    case Opcode::Dp2: return splat(ops::dot<2, false>(A, B));
    case Opcode::Dp3: return splat(ops::dot<3, false>(A, B));
    case Opcode::Dp4: return splat(ops::dot<4, false>(A, B));
    case Opcode::Dph: return splat(ops::dot<3, true>(A, B));
    case Opcode::Xpd:
      for (int k = 0; k < 4; ++k) d[size_t(k)] = ops::cross(A, B, k);
      return d;
    case Opcode::Nrm3:
      for (int k = 0; k < 4; ++k) d[size_t(k)] = ops::normalize3<M>(A, k);
      return d;
    case Opcode::Rcp: return splat(M::rcp(a[0]));
    case Opcode::Rsq: return splat(M::rsq(a[0]));
    case Opcode::Sqrt: return splat(M::sqrt(a[0]));
    case Opcode::Ex2: return splat(M::ex2(a[0]));
    case Opcode::Lg2: return splat(M::lg2(a[0]));
    case Opcode::Pow: return splat(M::pow(a[0], b[0]));
    case Opcode::Sin: return splat(M::sin(a[0]));
    case Opcode::Cos: return splat(M::cos(a[0]));
    case Opcode::Noise: {
      if (control < 1 || control > 3)
        throw std::invalid_argument("NOISE dimension " + std::to_string(control) + " (must be 1..3)");
      for (int k = 0; k < 4; ++k) {
        const ops::NoisePoint<T> p = ops::noise_point(int(control), k, a[0], a[1], a[2]);
        M::noise(&p.x, &p.y, &p.z, &d[size_t(k)], 1);
      }
      return d;
    }
    default: break;
  }
  throw std::invalid_argument(std::string(info.mnemonic) + " is not an opcode a single lane can evaluate");
}

// Sources as the compiler holds them (binary32, after swizzle and
// modifiers), loaded into mode M's registers.
template <class M> Lane4<M> load(const std::array<float, 4>& v) {
  Lane4<M> r{};
  for (size_t k = 0; k < 4; ++k) r[k] = M::load(static_cast<typename M::T>(v[k]));
  return r;
}

// What a register of M holds after `op` wrote component k: M::store of the
// result.
template <class M>
Lane4<M> evaluate_stored(Opcode op, uint8_t control, const std::array<std::array<float, 4>, 3>& src) {
  Lane4<M> r = evaluate<M>(op, control, load<M>(src[0]), load<M>(src[1]), load<M>(src[2]));
  for (auto& x : r) x = M::store(x);
  return r;
}

// The result of `op` on binary32 sources in every precision mode, and
// where they agree: bit k of `agree` is set when every mode's register
// would hold the same value in component k (the reference mode's double
// exactly a binary32, the same bits as the others'). Only such a component
// may be replaced by a literal without changing any mode's image (SPEC 7.9).
struct EveryMode {
  std::array<float, 4> value{};  // accurate mode's result
  uint8_t agree = 0;
};
inline EveryMode evaluate_in_every_mode(Opcode op, uint8_t control, const std::array<std::array<float, 4>, 3>& src) {
  EveryMode r;
  const Lane4<modes::Accurate> acc = evaluate_stored<modes::Accurate>(op, control, src);
  const Lane4<modes::Fast> fast = evaluate_stored<modes::Fast>(op, control, src);
  const Lane4<modes::Half> half = evaluate_stored<modes::Half>(op, control, src);
  const Lane4<modes::Reference> ref = evaluate_stored<modes::Reference>(op, control, src);
  for (size_t k = 0; k < 4; ++k) {
    r.value[k] = acc[k];
    const uint32_t bits = std::bit_cast<uint32_t>(acc[k]);
    // (fast's registers may hold any NaN: as it leaves, it is canonical.)
    const bool same = std::bit_cast<uint32_t>(modes::leave(fast[k])) == bits && std::bit_cast<uint32_t>(half[k]) == bits &&
                      std::bit_cast<uint64_t>(ref[k]) == std::bit_cast<uint64_t>(static_cast<double>(acc[k]));
    if (same) r.agree = uint8_t(r.agree | (1u << k));
  }
  return r;
}

}  // namespace formats::semantics
