// Matrices: the transformation attributes of section 3 and their algebra.
//
// A matrix is held as 4 rows (an affine 3x4 also stores its implicit last
// row 0 0 0 1). In matrix-vector products a vector on the right is a
// column and on the left a row (section 5.1.2). A tuple one component
// short is extended with w = 1 if it is a Point and w = 0 otherwise, so a
// point transforms with translation and a vector or normal without.
// Expressions of matrix attributes inside a definition (inverse(modelview),
// perspective * modelview) become hidden attributes the host program
// computes; outside a definition they are evaluated at once.
#pragma once

#include <array>
#include <source_location>

#include "sh/generic.h"

namespace sh {

using formats::AttributeKind;

template <int R, int C, AttributeKind K>
class ShMatrix {
  static_assert((R == 3 && C == 4) || (R == 4 && C == 4), "matrices are 3x4 (affine) or 4x4");

 public:
  static constexpr int rows = R;
  static constexpr int cols = C;
  static constexpr AttributeKind kind = K;

  explicit ShMatrix(detail::VarPtr v) : var_(std::move(v)) {}
  // A host matrix: identity, or 16 values row-major (an affine matrix
  // takes 12 and keeps the last row 0 0 0 1).
  ShMatrix() : var_(detail::new_matrix_literal(nullptr, K)) {}
  explicit ShMatrix(const std::array<float, R * C>& rows_major) : var_(detail::new_matrix_literal(rows_major.data(), K)) {}
  template <int R2, int C2, AttributeKind K2>
  ShMatrix(const ShMatrix<R2, C2, K2>& o)
    requires(R2 == R && C2 == C)
      : var_(o.var()) {}

  const detail::VarPtr& var() const { return var_; }
  // Row i as a 4-tuple (inside a definition, reads the bound register).
  ShGeneric<4, Semantic::Param> operator[](int i) const {
    return ShGeneric<4, Semantic::Param>(detail::matrix_row(var_, i));
  }
  std::array<float, 16> value() const { return var_->value; }

 protected:
  detail::VarPtr var_;
};

// A named matrix attribute: ShAttributeAffXform3x4f modelview("modelview").
template <int R, int C, AttributeKind K>
class ShAttributeMatrix : public ShMatrix<R, C, K> {
 public:
  explicit ShAttributeMatrix(const char* name = nullptr, std::source_location l = std::source_location::current())
      : ShMatrix<R, C, K>(detail::declare_attribute(4, Semantic::Param, K, name, nullptr, detail::to_loc(l))) {}
  ShAttributeMatrix(const ShAttributeMatrix&) = delete;
  template <int R2, int C2, AttributeKind K2>
  ShAttributeMatrix& operator=(const ShMatrix<R2, C2, K2>& m) {
    detail::set_matrix_attribute(this->var_, m.var(), detail::current_loc());
    return *this;
  }
  ShAttributeMatrix& operator=(const ShAttributeMatrix& m) { return *this = static_cast<const ShMatrix<R, C, K>&>(m); }
  // Row-major values; an affine matrix takes 12.
  void set(const std::array<float, R * C>& rows_major) { detail::set_matrix_values(this->var_, rows_major.data(), R * C); }
  const std::string& name() const { return this->var_->name; }
  void push() { detail::push_attribute(this->var_); }
  void pop(std::source_location l = std::source_location::current()) { detail::pop_attribute(this->var_, detail::to_loc(l)); }
};

namespace detail {
constexpr AttributeKind product_kind(AttributeKind a, AttributeKind b) {
  if (a == AttributeKind::AffineXform && b == AttributeKind::AffineXform) return AttributeKind::AffineXform;
  if (a == AttributeKind::ProjXform || b == AttributeKind::ProjXform) return AttributeKind::ProjXform;
  return AttributeKind::Matrix;
}
}  // namespace detail

// Matrix product (both held as 4x4; an affine 3x4 has its implicit row).
template <int R1, int C1, AttributeKind K1, int R2, int C2, AttributeKind K2>
ShMatrix<(detail::product_kind(K1, K2) == AttributeKind::AffineXform ? 3 : 4), 4, detail::product_kind(K1, K2)>
operator*(const ShMatrix<R1, C1, K1>& a, const ShMatrix<R2, C2, K2>& b) {
  constexpr AttributeKind k = detail::product_kind(K1, K2);
  return ShMatrix<(k == AttributeKind::AffineXform ? 3 : 4), 4, k>(
      detail::matrix_op(Opcode::Mmul, k, a.var(), b.var(), detail::current_loc()));
}

template <int R, int C, AttributeKind K>
ShMatrix<R, C, K> inverse(const ShMatrix<R, C, K>& m, std::source_location l = std::source_location::current()) {
  return ShMatrix<R, C, K>(detail::matrix_op(Opcode::Inv, K, m.var(), nullptr, detail::to_loc(l)));
}
// The adjoint: the inverse times the determinant (no division, defined for
// singular matrices).
template <int R, int C, AttributeKind K>
ShMatrix<R, C, K> adjoint(const ShMatrix<R, C, K>& m, std::source_location l = std::source_location::current()) {
  return ShMatrix<R, C, K>(detail::matrix_op(Opcode::Adj, K, m.var(), nullptr, detail::to_loc(l)));
}
template <int R, int C, AttributeKind K>
ShMatrix<4, 4, AttributeKind::Matrix> transpose(const ShMatrix<R, C, K>& m,
                                                std::source_location l = std::source_location::current()) {
  return ShMatrix<4, 4, AttributeKind::Matrix>(
      detail::matrix_op(Opcode::Trn, AttributeKind::Matrix, m.var(), nullptr, detail::to_loc(l)));
}

// M * v: v is a column. v has C components, or C - 1 and is extended.
template <int R, int C, AttributeKind K, int N, Semantic S>
  requires(N == C || N == C - 1)
ShGeneric<R, S> operator*(const ShMatrix<R, C, K>& m, const ShGeneric<N, S>& v) {
  return ShGeneric<R, S>(detail::matrix_times_column(m.var(), R, v.ref(), N, S));
}
// v * M: v is a row with R components, or R - 1 and extended; the result
// has v's size (the linear part for a 3-component vector).
template <int R, int C, AttributeKind K, int N, Semantic S>
  requires(N == R || N == R - 1 || (R == 3 && N == 3))
ShGeneric<N, S> operator*(const ShGeneric<N, S>& v, const ShMatrix<R, C, K>& m) {
  return ShGeneric<N, S>(detail::row_times_matrix(v.ref(), N, S, m.var()));
}

// Any other size is a compile-time error that says which sizes fit.
template <int R, int C, AttributeKind K, int N, Semantic S>
  requires(!(N == C || N == C - 1))
ShGeneric<R, S> operator*(const ShMatrix<R, C, K>&, const ShGeneric<N, S>& v) {
  static_assert(detail::always<N == C || N == C - 1>,
                "sh: a matrix times a tuple (a column) needs as many components as the matrix has columns, "
                "or one fewer (a point or vector extended with w)");
  return ShGeneric<R, S>(v.ref());
}
template <int R, int C, AttributeKind K, int N, Semantic S>
  requires(!(N == R || N == R - 1 || (R == 3 && N == 3)))
ShGeneric<N, S> operator*(const ShGeneric<N, S>& v, const ShMatrix<R, C, K>&) {
  static_assert(detail::always<N == R || N == R - 1>,
                "sh: a tuple (a row) times a matrix needs as many components as the matrix has rows, "
                "or one fewer (a point or vector extended with w)");
  return v;
}

}  // namespace sh
