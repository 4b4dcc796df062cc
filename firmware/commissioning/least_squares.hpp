#pragma once
// Fixed-size linear least squares, accumulated one sample per tick: the normal equations
// A^T A x = A^T y are summed in place (N*N + N numbers, no heap) and solved once at the
// end by Gaussian elimination with partial pivoting. Callers scale their regressors to
// order one so that float keeps its digits.
#include <cmath>

namespace servopneu::fw::commissioning {

template <typename Real, int N>
class LeastSquares {
 public:
  void reset() {
    for (int i = 0; i < N; ++i) {
      aty_[i] = 0;
      for (int j = 0; j < N; ++j) ata_[i][j] = 0;
    }
    count_ = 0;
  }

  void add(const Real (&row)[N], Real y) {
    for (int i = 0; i < N; ++i) {
      aty_[i] += row[i] * y;
      for (int j = 0; j < N; ++j) ata_[i][j] += row[i] * row[j];
    }
    ++count_;
  }

  int count() const { return count_; }

  // False when there are fewer samples than unknowns or the system is singular.
  bool solve(Real (&x)[N]) const {
    if (count_ < N) return false;
    Real a[N][N + 1];
    Real scale = 0;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) a[i][j] = ata_[i][j];
      a[i][N] = aty_[i];
      scale = std::fmax(scale, std::fabs(ata_[i][i]));
    }
    const Real tiny = scale * Real(1e-12);
    for (int col = 0; col < N; ++col) {
      int pivot = col;
      for (int r = col + 1; r < N; ++r)
        if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
      if (!(std::fabs(a[pivot][col]) > tiny)) return false;
      if (pivot != col)
        for (int j = 0; j <= N; ++j) {
          const Real t = a[col][j];
          a[col][j] = a[pivot][j];
          a[pivot][j] = t;
        }
      for (int r = 0; r < N; ++r) {
        if (r == col) continue;
        const Real f = a[r][col] / a[col][col];
        for (int j = col; j <= N; ++j) a[r][j] -= f * a[col][j];
      }
    }
    for (int i = 0; i < N; ++i) x[i] = a[i][N] / a[i][i];
    for (int i = 0; i < N; ++i)
      if (!std::isfinite(x[i])) return false;
    return true;
  }

 private:
  Real ata_[N][N] = {};
  Real aty_[N] = {};
  int count_ = 0;
};

}  // namespace servopneu::fw::commissioning
