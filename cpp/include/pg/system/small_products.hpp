// Matrix-vector products for the hot paths (RHS, RK stages), sized for the
// few dofs and stages of these models: Eigen's dynamic-size gemv dispatch
// (blocking, zeroing the destination, copying a strided operand) costs more
// than the arithmetic at these sizes (callgrind: the gear pair's RHS spent
// most of its time in it).
//
// Each sum runs in column order in one register per output, as Eigen's
// column-major gemv kernel sums, so a product A x of a column-major A keeps
// its bits.  Scalar loops on purpose: at these sizes the vectorized forms
// (zeroing by memset, alias checks, peeled epilogues) cost more than they
// save.
#pragma once

#include <Eigen/Core>

namespace pg {

// (A x)_i, A column-major with leading dimension lda.
inline double row_times(const double* a, Eigen::Index i, Eigen::Index cols,
                        Eigen::Index lda, const double* x) {
  double acc = 0.0;
  for (Eigen::Index j = 0; j < cols; ++j) acc += a[i + j * lda] * x[j];
  return acc;
}

// out = A x; A is rows x cols, column-major with leading dimension lda.
inline void set_product(const double* a, Eigen::Index rows, Eigen::Index cols,
                        Eigen::Index lda, const double* x, double* out) {
  for (Eigen::Index i = 0; i < rows; ++i) out[i] = row_times(a, i, cols, lda, x);
}

inline void set_product(const Eigen::MatrixXd& a, const double* x, double* out) {
  set_product(a.data(), a.rows(), a.cols(), a.rows(), x, out);
}

// out = A^T x (A rows x cols, column-major): out_j = g_j . x for the
// columns g_j, summed as Eigen's row-major gemv kernel does with SSE2
// packets of two (the build's): even and odd terms apart, then together,
// then an odd last term.  Keeps the bits of `A.transpose() * x`.
inline void set_transposed_product(const Eigen::MatrixXd& a, const double* x, double* out) {
  const Eigen::Index rows = a.rows(), cols = a.cols();
  for (Eigen::Index j = 0; j < cols; ++j) {
    const double* g = a.data() + j * rows;
    double even = 0.0, odd = 0.0;
    Eigen::Index i = 0;
    for (; i + 2 <= rows; i += 2) {
      even += g[i] * x[i];
      odd += g[i + 1] * x[i + 1];
    }
    double sum = even + odd;
    if (i < rows) sum += g[i] * x[i];
    out[j] = sum;
  }
}

// out += A x with the product summed first (out_i + (A x)_i, Eigen's
// `out.noalias() += A * x`).
inline void add_product(const Eigen::MatrixXd& a, const double* x, double* out) {
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    out[i] += row_times(a.data(), i, a.cols(), a.rows(), x);
  }
}

}  // namespace pg
