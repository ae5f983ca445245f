// The host program interpreter (see smash/host_program.h): one lane in the
// precision mode's registers, through the opcode definitions of
// formats/semantics (the same the shader units compute with).
#include "smash/host_program.h"

#include <array>
#include <cstdio>
#include <stdexcept>

#include "formats/semantics/eval.h"
#include "formats/semantics/matrix.h"
#include "formats/text.h"
#include "smash/machine_error.h"

namespace smash {

namespace {

using formats::Instruction;
using formats::Opcode;
using formats::RegFile;

template <class M>
class Host {
  using T = typename M::T;
  using R4 = std::array<T, 4>;

 public:
  Host(const formats::Module& m, std::vector<formats::Vec4>& constants)
      : m_(m), constants_(constants), c_(constants.size()), t_(m.host.temp_count) {
    // Constants are loaded as a level program loads them (SPEC 7.1); the
    // temporaries start at 0.
    for (size_t i = 0; i < constants.size(); ++i)
      for (size_t k = 0; k < 4; ++k) c_[i][k] = M::load(static_cast<T>(constants[i][k]));
  }

  HostProgramResult run() {
    HostProgramResult res;
    const auto& code = m_.host.code;
    for (size_t pc = 0; pc < code.size(); ++pc) step(code[pc], pc, res);
    // Only the registers the program wrote go back (the others keep the
    // caller's exact values, whatever the mode's load did to them).
    for (size_t i = 0; i < constants_.size(); ++i)
      for (size_t k = 0; k < 4; ++k)
        if (written_[i] >> k & 1) constants_[i][k] = formats::modes::leave(static_cast<float>(c_[i][k]));
    return res;
  }

 private:
  R4& reg(RegFile f, uint32_t i) { return f == RegFile::Constant ? c_[i] : t_[i]; }
  R4 src(const formats::SrcOperand& o) {
    const R4& r = reg(o.file, o.index);
    R4 v;
    for (int c = 0; c < 4; ++c)
      v[size_t(c)] = formats::ops::modified(r[size_t(formats::swizzle_component(o.swizzle, c))], o.abs, o.negate);
    return v;
  }
  formats::matrix::Mat mat(const formats::SrcOperand& o) {
    formats::matrix::Mat m;
    for (uint32_t r = 0; r < 4; ++r)
      for (size_t c = 0; c < 4; ++c) m[r][c] = static_cast<double>(reg(o.file, o.index + r)[c]);
    return m;
  }
  void mark(const formats::DstOperand& d, uint32_t row, uint8_t mask) {
    if (d.file == RegFile::Constant) written_[d.index + row] |= mask;
  }
  void put(const formats::DstOperand& d, const R4& v, uint32_t row = 0, uint8_t mask = 0) {
    if (!mask) mask = d.mask;
    R4& r = reg(d.file, d.index + row);
    for (size_t c = 0; c < 4; ++c)
      if (mask >> c & 1) r[c] = M::store(v[c]);
    mark(d, row, mask);
  }
  // Matrices are computed in double and each element converted to the
  // mode's register type once (SPEC 7.8).
  void put_mat(const formats::DstOperand& d, const formats::matrix::Mat& m) {
    for (uint32_t r = 0; r < 4; ++r) {
      R4 v;
      for (size_t c = 0; c < 4; ++c) v[c] = static_cast<T>(m[r][c]);
      put(d, v, r, 0xF);
    }
  }

  void step(const Instruction& in, size_t pc, HostProgramResult& res) {
    namespace mx = formats::matrix;
    switch (in.op) {
      case Opcode::Mmul: put_mat(in.dst, mx::multiply(mat(in.src[0]), mat(in.src[1]))); return;
      case Opcode::Trn: put_mat(in.dst, mx::transpose(mat(in.src[0]))); return;
      case Opcode::Adj: put_mat(in.dst, mx::adjugate(mat(in.src[0]))); return;
      case Opcode::Det: {
        const T d = static_cast<T>(mx::determinant(mat(in.src[0])));
        put(in.dst, R4{d, d, d, d});
        return;
      }
      case Opcode::Inv: {
        const mx::Mat x = mat(in.src[0]);
        bool singular = false;
        const mx::Mat inv = mx::inverse(x, &singular);
        if (singular)
          res.warnings.push_back("host instruction #" + std::to_string(pc) + " (" + formats::format_instruction(in) +
                                 "): the matrix is singular (determinant 0); the result is its "
                                 "adjoint scaled by 0 (all zeros)");
        const double kappa = singular ? 0.0 : mx::condition_number(x, inv);
        if (!(kappa <= 16777216.0)) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.3g", kappa);
          res.warnings.push_back("host instruction #" + std::to_string(pc) + " (" + formats::format_instruction(in) +
                                 "): the matrix is ill-conditioned (condition number " + buf +
                                 "); its inverse has no significant float digits");
        }
        put_mat(in.dst, inv);
        return;
      }
      default: break;
    }
    // Every other host opcode is a one-lane ALU operation (the validator
    // admits no other in a host program).
    R4 s[3]{};
    for (int i = 0; i < in.src_count() && i < 3; ++i) s[i] = src(in.src[i]);
    put(in.dst, formats::semantics::evaluate<M>(in.op, in.control, s[0], s[1], s[2]));
  }

  const formats::Module& m_;
  std::vector<formats::Vec4>& constants_;
  std::vector<R4> c_;
  std::vector<R4> t_;
  std::vector<uint8_t> written_ = std::vector<uint8_t>(constants_.size(), 0);
};

static_assert(uint8_t(Precision::Reference) == uint8_t(formats::modes::Mode::Reference) &&
              uint8_t(Precision::Accurate) == uint8_t(formats::modes::Mode::Accurate) &&
              uint8_t(Precision::Fast) == uint8_t(formats::modes::Mode::Fast) &&
              uint8_t(Precision::Half) == uint8_t(formats::modes::Mode::Half));

}  // namespace

HostProgramResult run_host_program(const formats::Module& m, std::vector<formats::Vec4>& constants,
                                   Precision precision) {
  if (constants.size() < m.constants.size())
    throw std::invalid_argument("the host program reads " + std::to_string(m.constants.size()) +
                                " constant registers, but the table given holds " +
                                std::to_string(constants.size()));
  if (const std::string problem = formats::math::fp_environment_problem(); !problem.empty())
    throw MachineError("the host program cannot run: " + problem);
  const auto mode = formats::modes::Mode(static_cast<uint8_t>(precision));
  return formats::modes::with_mode(mode, [&](auto M) { return Host<decltype(M)>(m, constants).run(); });
}

}  // namespace smash
