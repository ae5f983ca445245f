// The host program's matrix operations (formats/SPEC.md 7.8), defined once:
// evaluated in double from the registers' values, each element then
// converted to the mode's register type. Used by the machine's host program
// and by the compiler for matrices of literals.
#pragma once

#include <array>
#include <cmath>

namespace formats::matrix {

using Row = std::array<double, 4>;
using Mat = std::array<Row, 4>;  // m[row][column]

inline Mat multiply(const Mat& x, const Mat& y) {
  Mat p{};
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = 0; j < 4; ++j) {
      double s = 0;
      for (size_t k = 0; k < 4; ++k) s += x[i][k] * y[k][j];
      p[i][j] = s;
    }
  return p;
}

inline Mat transpose(const Mat& x) {
  Mat t{};
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = 0; j < 4; ++j) t[i][j] = x[j][i];
  return t;
}

// The 3x3 determinant of rows r0 r1 r2 and columns c0 c1 c2 of m.
inline double det3(const Mat& m, size_t r0, size_t r1, size_t r2, size_t c0, size_t c1, size_t c2) {
  return m[r0][c0] * (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) -
         m[r0][c1] * (m[r1][c0] * m[r2][c2] - m[r1][c2] * m[r2][c0]) +
         m[r0][c2] * (m[r1][c0] * m[r2][c1] - m[r1][c1] * m[r2][c0]);
}

// The adjugate: adj[i][j] = (-1)^(i+j) minor(row j, column i).
inline Mat adjugate(const Mat& m) {
  Mat a{};
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = 0; j < 4; ++j) {
      size_t r[3], c[3], nr = 0, nc = 0;
      for (size_t k = 0; k < 4; ++k) {
        if (k != j) r[nr++] = k;
        if (k != i) c[nc++] = k;
      }
      const double minor = det3(m, r[0], r[1], r[2], c[0], c[1], c[2]);
      a[i][j] = (i + j) % 2 == 0 ? minor : -minor;
    }
  return a;
}

// Expansion along the first row.
inline double determinant(const Mat& m) {
  double d = 0;
  for (size_t j = 0; j < 4; ++j) {
    size_t c[3], nc = 0;
    for (size_t k = 0; k < 4; ++k)
      if (k != j) c[nc++] = k;
    d += (j % 2 == 0 ? 1.0 : -1.0) * m[0][j] * det3(m, 1, 2, 3, c[0], c[1], c[2]);
  }
  return d;
}

// INV = ADJ / DET. A singular matrix (determinant exactly 0) gives the
// adjugate scaled by 0 (every element +0 or -0), never inf or NaN from the
// division; `singular` says which case it was.
inline Mat inverse(const Mat& m, bool* singular = nullptr) {
  Mat adj = adjugate(m);
  const double det = determinant(m);
  const double scale = det == 0.0 ? 0.0 : 1.0 / det;
  for (Row& r : adj)
    for (double& v : r) v *= scale;
  if (singular) *singular = det == 0.0;
  return adj;
}

// The condition number |m|inf |m^-1|inf (maximum row sums) of m given its
// inverse; above 2^24 a float inverse has no significant digit left.
inline double condition_number(const Mat& m, const Mat& inv) {
  auto norm = [](const Mat& x) {
    double n = 0.0;
    for (const Row& r : x) n = std::fmax(n, std::fabs(r[0]) + std::fabs(r[1]) + std::fabs(r[2]) + std::fabs(r[3]));
    return n;
  };
  return norm(m) * norm(inv);
}

}  // namespace formats::matrix
