// NOISE without the opcode: Ken Perlin's improved noise (2002) built from
// arithmetic and lookups into a compiler-generated hash texture.
//
// The texture "sh_noise_hash" is 1D, 512 texels, one channel: texel i holds
// P[i & 255] / 255 with P the permutation of the reference implementation
// (the same table the machine uses, formats/src/math/noise.cpp), so every
// index the algorithm forms (at most 511) is in range whatever the wrap
// mode, and u8 storage holds the values exactly. A lookup samples texel i
// at its centre (i + 0.5) / 512 with TXD and zero derivatives, so MIP level
// 0 is read and nearest or linear filtering return the texel itself; the
// integer is recovered as floor(255 t + 0.5).
//
// The arithmetic follows the machine's order of operations (formats/SPEC.md
// 7.7): fractions x - floor(x), cells floor(x) mod 256 (exact), fade
// ((t*t)*t)*((t*(t*6-15))+10), lerp a + t*(b - a) (MAD is unfused, so it
// rounds like the C++ expression), grad by the low 4 bits of the hash. The
// eight corner gradients are computed four at a time in the components of
// one register. Results agree with the machine's NOISE up to the rounding
// of the working precision (bit for bit in the float modes).
#include "formats/noise_permutation.h"
#include <cmath>

#include "backend_detail.h"
#include "sh/error.h"

namespace sh::backend {
namespace {

using namespace ir;
using formats::Opcode;

using formats::kNoisePermutation;
constexpr uint32_t kHashTexels = 512;
constexpr const char* kHashName = "sh_noise_hash";

Operand op(ValueId v, std::array<uint8_t, 4> swz = {0, 1, 2, 3}, bool neg = false) {
  Operand o;
  o.value = v;
  o.swizzle = swz;
  o.negate = neg;
  return o;
}
std::array<uint8_t, 4> rep(uint8_t c) { return {c, c, c, c}; }
Operand neg(Operand o) {
  o.negate = !o.negate;
  return o;
}

struct Emitter {
  Program& p;
  Block& out;
  SourceLoc loc;
  uint32_t tex = 0;  // index into p.textures

  ValueId temp(const char* name, uint8_t size = 4) { return p.add_temp(size, name, loc); }
  Operand lit(float x, float y, float z, float w) { return op(p.add_literal({x, y, z, w}, 4)); }
  Operand lit(float x) { return op(p.add_literal({x, x, x, x}, 1), rep(0)); }

  void emit(Opcode o, ValueId dst, uint8_t mask, std::initializer_list<Operand> srcs, uint8_t control = 0) {
    Stmt s;
    s.instr.op = o;
    s.instr.dst = dst;
    s.instr.mask = mask;
    s.instr.control = control;
    for (const Operand& x : srcs) s.instr.src[s.instr.src_count++] = x;
    if (formats::op_info(o).has(formats::kTexture)) s.instr.texture = tex;
    s.instr.loc = loc;
    s.loc = loc;
    out.push_back(s);
  }
  ValueId emit_new(const char* name, Opcode o, uint8_t mask, std::initializer_list<Operand> srcs) {
    ValueId d = temp(name);
    emit(o, d, mask, srcs);
    return d;
  }

  // hv.c = P[idx.c] for every c in `mask` (idx holds integers 0..511).
  ValueId hash(ValueId idx, uint8_t mask, std::array<uint8_t, 4> idx_swz = {0, 1, 2, 3}) {
    ValueId coord = emit_new("noise_coord", Opcode::Mad, mask,
                             {op(idx, idx_swz), lit(1.0f / kHashTexels), lit(0.5f / kHashTexels)});
    ValueId hv = temp("noise_hash");
    Operand zero = lit(0, 0, 0, 0);
    for (uint8_t c = 0; c < 4; ++c) {
      if (!(mask & (1u << c))) continue;
      ValueId t = temp("noise_texel", 1);
      emit(Opcode::Txd, t, 0x1, {op(coord, rep(c)), zero, zero}, uint8_t(formats::TextureTarget::Tex1D));
      emit(Opcode::Mad, hv, uint8_t(1u << c), {op(t, rep(0)), lit(255.0f), lit(0.5f)});
    }
    emit(Opcode::Flr, hv, mask, {op(hv)});
    return hv;
  }

  // grad(h, x, y, z) for four corners at once: X4, Y4, Z4 the corner offsets.
  ValueId grad(ValueId hashes, Operand X4, Operand Y4, Operand Z4) {
    ValueId h = emit_new("noise_h", Opcode::Mul, 0xF, {op(hashes), lit(1.0f / 16)});
    emit(Opcode::Frc, h, 0xF, {op(h)});
    emit(Opcode::Mul, h, 0xF, {op(h), lit(16.0f)});  // h & 15
    ValueId s8 = emit_new("noise_s8", Opcode::Sge, 0xF, {op(h), lit(8.0f)});
    ValueId u = emit_new("noise_u", Opcode::Cmp, 0xF, {op(s8, {0, 1, 2, 3}, true), Y4, X4});
    ValueId s4 = emit_new("noise_s4", Opcode::Slt, 0xF, {op(h), lit(4.0f)});
    ValueId e = emit_new("noise_e", Opcode::Seq, 0xF, {op(h), lit(12.0f)});
    ValueId e2 = emit_new("noise_e2", Opcode::Seq, 0xF, {op(h), lit(14.0f)});
    emit(Opcode::Add, e, 0xF, {op(e), op(e2)});
    ValueId w2 = emit_new("noise_w", Opcode::Cmp, 0xF, {op(e, {0, 1, 2, 3}, true), X4, Z4});
    ValueId v = emit_new("noise_v", Opcode::Cmp, 0xF, {op(s4, {0, 1, 2, 3}, true), Y4, op(w2)});
    ValueId half = emit_new("noise_half", Opcode::Mul, 0xF, {op(h), lit(0.5f)});
    ValueId b0 = emit_new("noise_b0", Opcode::Frc, 0xF, {op(half)});  // 0.5 where h & 1
    ValueId q = emit_new("noise_q", Opcode::Flr, 0xF, {op(half)});
    emit(Opcode::Mul, q, 0xF, {op(q), lit(0.5f)});
    ValueId b1 = emit_new("noise_b1", Opcode::Frc, 0xF, {op(q)});  // 0.5 where h & 2
    ValueId r1 = emit_new("noise_gu", Opcode::Cmp, 0xF, {neg(op(b0)), neg(op(u)), op(u)});
    ValueId r2 = emit_new("noise_gv", Opcode::Cmp, 0xF, {neg(op(b1)), neg(op(v)), op(v)});
    return emit_new("noise_grad", Opcode::Add, 0xF, {op(r1), op(r2)});
  }

  // result.k = noise_n(2^k * src) for the component k.
  void component(const Operand& src, int n, int k, ValueId result) {
    const uint8_t used = uint8_t((1u << n) - 1u);
    ValueId P = temp("noise_p");
    if (n < 3) emit(Opcode::Mov, P, uint8_t(0x7 & ~used), {lit(0.0f)});
    if (k == 0) emit(Opcode::Mov, P, used, {src});
    else emit(Opcode::Mul, P, used, {src, lit(std::ldexp(1.0f, k))});
    ValueId fl = emit_new("noise_floor", Opcode::Flr, 0x7, {op(P)});
    ValueId F = emit_new("noise_frac", Opcode::Add, 0x7, {op(P), neg(op(fl))});
    ValueId cell = emit_new("noise_cell", Opcode::Mul, 0x7, {op(fl), lit(1.0f / 256)});
    emit(Opcode::Frc, cell, 0x7, {op(cell)});
    emit(Opcode::Mul, cell, 0x7, {op(cell), lit(256.0f)});  // X Y Z: floor mod 256
    ValueId in6 = emit_new("noise_fade", Opcode::Mad, 0x7, {op(F), lit(6.0f), lit(-15.0f)});
    emit(Opcode::Mad, in6, 0x7, {op(F), op(in6), lit(10.0f)});
    ValueId f3 = emit_new("noise_t3", Opcode::Mul, 0x7, {op(F), op(F)});
    emit(Opcode::Mul, f3, 0x7, {op(f3), op(F)});
    ValueId U = emit_new("noise_uvw", Opcode::Mul, 0x7, {op(f3), op(in6)});
    // A = P[X] + Y, B = P[X+1] + Y
    ValueId i1 = emit_new("noise_i", Opcode::Add, 0x3, {op(cell, rep(0)), lit(0, 1, 0, 0)});
    ValueId h1 = hash(i1, 0x3);
    emit(Opcode::Add, h1, 0x3, {op(h1), op(cell, rep(1))});
    // (AA, AB, BA, BB) = (P[A], P[A+1], P[B], P[B+1]) + Z
    ValueId i2 = emit_new("noise_i", Opcode::Add, 0xF, {op(h1, {0, 0, 1, 1}), lit(0, 1, 0, 1)});
    ValueId h2 = hash(i2, 0xF);
    emit(Opcode::Add, h2, 0xF, {op(h2), op(cell, rep(2))});
    // corner hashes (AA, BA, AB, BB) and (AA+1, BA+1, AB+1, BB+1)
    ValueId g1h = hash(h2, 0xF, {0, 2, 1, 3});
    ValueId i3 = emit_new("noise_i", Opcode::Add, 0xF, {op(h2, {0, 2, 1, 3}), lit(1.0f)});
    ValueId g2h = hash(i3, 0xF);
    ValueId X4 = emit_new("noise_x4", Opcode::Add, 0xF, {op(F, rep(0)), lit(0, -1, 0, -1)});
    ValueId Y4 = emit_new("noise_y4", Opcode::Add, 0xF, {op(F, rep(1)), lit(0, 0, -1, -1)});
    ValueId Z4b = emit_new("noise_z4", Opcode::Add, 0xF, {op(F, rep(2)), lit(-1.0f)});
    ValueId g1 = grad(g1h, op(X4), op(Y4), op(F, rep(2)));
    ValueId g2 = grad(g2h, op(X4), op(Y4), op(Z4b));
    // lerps over x (four at once), y (two), z (one)
    ValueId D = temp("noise_d");
    emit(Opcode::Add, D, 0x3, {op(g1, {1, 3, 0, 0}), neg(op(g1, {0, 2, 0, 0}))});
    emit(Opcode::Add, D, 0xC, {op(g2, {0, 0, 1, 3}), neg(op(g2, {0, 0, 0, 2}))});
    ValueId L = temp("noise_lx");
    emit(Opcode::Mad, L, 0x3, {op(U, rep(0)), op(D), op(g1, {0, 2, 0, 0})});
    emit(Opcode::Mad, L, 0xC, {op(U, rep(0)), op(D), op(g2, {0, 0, 0, 2})});
    ValueId D2 = emit_new("noise_d", Opcode::Add, 0x3, {op(L, {1, 3, 0, 0}), neg(op(L, {0, 2, 0, 0}))});
    ValueId M = emit_new("noise_ly", Opcode::Mad, 0x3, {op(U, rep(1)), op(D2), op(L, {0, 2, 0, 0})});
    ValueId D3 = emit_new("noise_d", Opcode::Add, 0x1, {op(M, rep(1)), neg(op(M, rep(0)))});
    emit(Opcode::Mad, result, uint8_t(1u << k), {op(U, rep(2)), op(D3, rep(0)), op(M, rep(0))});
  }
};

uint32_t hash_texture(ModuleIR& m) {
  for (uint32_t i = 0; i < m.textures.size(); ++i)
    if (m.textures[i].name == kHashName) return i;
  TextureInfo t;
  t.name = kHashName;
  t.target = formats::TextureTarget::Tex1D;
  t.channels = 1;
  t.width = kHashTexels;
  t.generated.resize(kHashTexels);
  for (uint32_t i = 0; i < kHashTexels; ++i) t.generated[i] = float(kNoisePermutation[i & 255]) / 255.0f;
  m.textures.push_back(std::move(t));
  return uint32_t(m.textures.size() - 1);
}

bool has_noise(const Block& b) {
  bool any = false;
  for_each_instr(b, [&](const Instr& in) { any = any || in.op == Opcode::Noise; });
  return any;
}

void lower_block(Block& b, Emitter& e) {
  Block out;
  for (Stmt& s : b) {
    if (s.kind != StmtKind::Instr) {
      lower_block(s.body, e);
      lower_block(s.else_body, e);
      out.push_back(std::move(s));
      continue;
    }
    if (s.instr.op != Opcode::Noise) {
      out.push_back(std::move(s));
      continue;
    }
    const Instr in = s.instr;
    if (in.control < 1 || in.control > 3)
      throw InternalError("NOISE with dimension " + std::to_string(in.control));
    Emitter local{e.p, out, in.loc.known() ? in.loc : s.loc, e.tex};
    Operand src = in.src[0];
    ValueId result = local.temp("noise");
    for (int k = 0; k < 4; ++k)
      if (in.mask & (1u << k)) local.component(src, in.control, k, result);
    local.emit(Opcode::Mov, in.dst, in.mask, {op(result)});
  }
  b = std::move(out);
}

}  // namespace

void lower_noise(ModuleIR& m, Program& p) {
  if (!has_noise(p.body)) return;
  uint32_t tex = p.add_texture(TextureUse{hash_texture(m)});
  Block dummy;
  Emitter e{p, dummy, p.loc, tex};
  lower_block(p.body, e);
}

}  // namespace sh::backend
