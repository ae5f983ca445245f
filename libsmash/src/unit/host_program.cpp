// The host program interpreter (see smash/host_program.h): one lane, fp64.
#include "smash/host_program.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "formats/text.h"
#include "unit/policy.h"

namespace smash {

namespace {

using formats::Instruction;
using formats::Opcode;
using formats::RegFile;
using D4 = std::array<double, 4>;
using M4 = std::array<D4, 4>;
using R = unit::ReferencePolicy;

double det3(const M4& m, int r0, int r1, int r2, int c0, int c1, int c2) {
  return m[r0][c0] * (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) -
         m[r0][c1] * (m[r1][c0] * m[r2][c2] - m[r1][c2] * m[r2][c0]) +
         m[r0][c2] * (m[r1][c0] * m[r2][c1] - m[r1][c1] * m[r2][c0]);
}

// The adjugate: adj[i][j] = (-1)^(i+j) * minor(j, i).
M4 adjugate(const M4& m) {
  M4 a{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      int r[3], c[3], nr = 0, nc = 0;
      for (int k = 0; k < 4; ++k) {
        if (k != j) r[nr++] = k;
        if (k != i) c[nc++] = k;
      }
      double minor = det3(m, r[0], r[1], r[2], c[0], c[1], c[2]);
      a[size_t(i)][size_t(j)] = ((i + j) % 2 == 0) ? minor : -minor;
    }
  return a;
}

double determinant(const M4& m) {
  double d = 0;
  for (int j = 0; j < 4; ++j) {
    int c[3], nc = 0;
    for (int k = 0; k < 4; ++k)
      if (k != j) c[nc++] = k;
    double minor = det3(m, 1, 2, 3, c[0], c[1], c[2]);
    d += (j % 2 == 0 ? 1.0 : -1.0) * m[0][size_t(j)] * minor;
  }
  return d;
}

class Host {
 public:
  Host(const formats::Module& m, std::vector<formats::Vec4>& constants)
      : m_(m), constants_(constants), c_(constants.size()), t_(m.host.temp_count) {
    for (size_t i = 0; i < constants.size(); ++i)
      for (size_t k = 0; k < 4; ++k) c_[i][k] = double(constants[i][k]);
  }

  HostProgramResult run() {
    HostProgramResult res;
    const auto& code = m_.host.code;
    for (size_t pc = 0; pc < code.size(); ++pc) step(code[pc], pc, res);
    for (size_t i = 0; i < constants_.size(); ++i)
      for (size_t k = 0; k < 4; ++k) constants_[i][k] = static_cast<float>(c_[i][k]);
    return res;
  }

 private:
  D4& reg(RegFile f, uint32_t i) { return f == RegFile::Constant ? c_[i] : t_[i]; }
  D4 src(const formats::SrcOperand& o) {
    const D4& r = reg(o.file, o.index);
    D4 v;
    for (int c = 0; c < 4; ++c) {
      double x = r[size_t(formats::swizzle_component(o.swizzle, c))];
      if (o.abs) x = std::fabs(x);
      if (o.negate) x = -x;
      v[size_t(c)] = x;
    }
    return v;
  }
  M4 mat(const formats::SrcOperand& o) {
    M4 m;
    for (uint32_t r = 0; r < 4; ++r) m[r] = reg(o.file, o.index + r);
    return m;
  }
  void put_mat(const formats::DstOperand& d, const M4& m) {
    for (uint32_t r = 0; r < 4; ++r) reg(d.file, d.index + r) = m[r];
  }
  void put(const formats::DstOperand& d, const D4& v) {
    D4& r = reg(d.file, d.index);
    for (size_t c = 0; c < 4; ++c)
      if (d.mask >> c & 1) r[c] = v[c];
  }
  static D4 splat(double x) { return {x, x, x, x}; }

  template <class F>
  static D4 map(const D4& a, const D4& b, const D4& c, F f) {
    D4 r;
    for (size_t k = 0; k < 4; ++k) r[k] = f(a[k], b[k], c[k]);
    return r;
  }

  void step(const Instruction& in, size_t pc, HostProgramResult& res) {
    D4 a{}, b{}, c{};
    const auto& info = in.info();
    bool matrix_src = info.operand_count > 1 && info.operands[1] == formats::OperandKind::MatSrc;
    if (!matrix_src) {
      int n = in.src_count();
      if (n > 0) a = src(in.src[0]);
      if (n > 1) b = src(in.src[1]);
      if (n > 2) c = src(in.src[2]);
    }
    switch (in.op) {
      case Opcode::Mov: put(in.dst, a); break;
      case Opcode::Add: put(in.dst, map(a, b, c, [](double x, double y, double) { return x + y; })); break;
      case Opcode::Mul: put(in.dst, map(a, b, c, [](double x, double y, double) { return x * y; })); break;
      case Opcode::Mad:
        put(in.dst, map(a, b, c, [](double x, double y, double z) { double p = x * y; return p + z; }));
        break;
      case Opcode::Dp2: put(in.dst, splat(a[0] * b[0] + a[1] * b[1])); break;
      case Opcode::Dp3: put(in.dst, splat(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])); break;
      case Opcode::Dp4: put(in.dst, splat(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])); break;
      case Opcode::Dph: put(in.dst, splat(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + b[3])); break;
      case Opcode::Xpd:
        put(in.dst, D4{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0], 0.0});
        break;
      // SPEC 7.2: exactly one NaN gives the other operand; min of the two
      // zeros is -0, max +0.
      case Opcode::Min:
        put(in.dst, map(a, b, c, [](double x, double y, double) {
              if (x != x) return y;
              if (y != y) return x;
              if (x == y) return std::signbit(x) ? x : y;
              return y < x ? y : x;
            }));
        break;
      case Opcode::Max:
        put(in.dst, map(a, b, c, [](double x, double y, double) {
              if (x != x) return y;
              if (y != y) return x;
              if (x == y) return std::signbit(x) ? y : x;
              return x < y ? y : x;
            }));
        break;
      case Opcode::Abs: put(in.dst, map(a, b, c, [](double x, double, double) { return std::fabs(x); })); break;
      case Opcode::Flr: put(in.dst, map(a, b, c, [](double x, double, double) { return std::floor(x); })); break;
      case Opcode::Frc:
        put(in.dst, map(a, b, c, [](double x, double, double) { return x - std::floor(x); }));
        break;
      case Opcode::Slt: put(in.dst, map(a, b, c, [](double x, double y, double) { return x < y ? 1.0 : 0.0; })); break;
      case Opcode::Sge: put(in.dst, map(a, b, c, [](double x, double y, double) { return x >= y ? 1.0 : 0.0; })); break;
      case Opcode::Seq: put(in.dst, map(a, b, c, [](double x, double y, double) { return x == y ? 1.0 : 0.0; })); break;
      case Opcode::Sne: put(in.dst, map(a, b, c, [](double x, double y, double) { return x != y ? 1.0 : 0.0; })); break;
      case Opcode::Cmp: put(in.dst, map(a, b, c, [](double x, double y, double z) { return x < 0 ? y : z; })); break;
      case Opcode::Lrp:
        put(in.dst, map(a, b, c, [](double x, double y, double z) { return x * y + (1.0 - x) * z; }));
        break;
      case Opcode::Rcp: put(in.dst, splat(R::rcp(a[0]))); break;
      case Opcode::Rsq: put(in.dst, splat(R::rsq(a[0]))); break;
      case Opcode::Sqrt: put(in.dst, splat(R::sqrt(a[0]))); break;
      case Opcode::Ex2: put(in.dst, splat(R::ex2(a[0]))); break;
      case Opcode::Lg2: put(in.dst, splat(R::lg2(a[0]))); break;
      case Opcode::Pow: put(in.dst, splat(R::pow(a[0], b[0]))); break;
      case Opcode::Sin: put(in.dst, splat(R::sin(a[0]))); break;
      case Opcode::Cos: put(in.dst, splat(R::cos(a[0]))); break;
      case Opcode::Nrm3: {
        double d = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
        put(in.dst, D4{R::nrm(a[0], d), R::nrm(a[1], d), R::nrm(a[2], d), 0.0});
        break;
      }
      case Opcode::Mmul: {
        M4 x = mat(in.src[0]), y = mat(in.src[1]), p{};
        for (size_t i = 0; i < 4; ++i)
          for (size_t j = 0; j < 4; ++j) {
            double s = 0;
            for (size_t k = 0; k < 4; ++k) s += x[i][k] * y[k][j];
            p[i][j] = s;
          }
        put_mat(in.dst, p);
        break;
      }
      case Opcode::Trn: {
        M4 x = mat(in.src[0]), t{};
        for (size_t i = 0; i < 4; ++i)
          for (size_t j = 0; j < 4; ++j) t[i][j] = x[j][i];
        put_mat(in.dst, t);
        break;
      }
      case Opcode::Adj: put_mat(in.dst, adjugate(mat(in.src[0]))); break;
      case Opcode::Inv: {
        M4 x = mat(in.src[0]);
        M4 adj = adjugate(x);
        double det = determinant(x);
        double scale = 1.0 / det;
        if (det == 0.0) {
          scale = 0.0;
          res.warnings.push_back("host instruction #" + std::to_string(pc) + " (" +
                                 formats::format_instruction(in) +
                                 "): the matrix is singular (determinant 0); the result is its "
                                 "adjoint scaled by 0 (all zeros)");
        }
        for (auto& r : adj)
          for (double& v : r) v *= scale;
        if (det != 0.0) {
          // Conditioning: kappa = |M|inf |M^-1|inf (max row sums). Above 2^24
          // the float inverse has no significant digit left.
          auto norm = [](const M4& mm) {
            double n = 0.0;
            for (const auto& row : mm)
              n = std::max(n, std::fabs(row[0]) + std::fabs(row[1]) + std::fabs(row[2]) + std::fabs(row[3]));
            return n;
          };
          const double kappa = norm(x) * norm(adj);
          if (!(kappa <= 16777216.0)) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.3g", kappa);
            res.warnings.push_back("host instruction #" + std::to_string(pc) + " (" +
                                   formats::format_instruction(in) +
                                   "): the matrix is ill-conditioned (condition number " + buf +
                                   "); its inverse has no significant float digits");
          }
        }
        put_mat(in.dst, adj);
        break;
      }
      case Opcode::Det: put(in.dst, splat(determinant(mat(in.src[0])))); break;
      default:  // level-only opcodes never reach a validated host program
        break;
    }
  }

  const formats::Module& m_;
  std::vector<formats::Vec4>& constants_;
  std::vector<D4> c_;
  std::vector<D4> t_;
};

}  // namespace

HostProgramResult run_host_program(const formats::Module& m, std::vector<formats::Vec4>& constants) {
  if (constants.size() < m.constants.size())
    throw std::invalid_argument("the host program reads " + std::to_string(m.constants.size()) +
                                " constant registers, but the table given holds " +
                                std::to_string(constants.size()));
  return Host(m, constants).run();
}

}  // namespace smash
