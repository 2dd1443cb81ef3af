#include "pg/system/numerics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace pg {

double illinois_root(const std::function<double(double)>& f, double a, double fa, double b,
                     double fb, double xtol, int max_iterations) {
  if (fb == 0.0) return b;
  if (fa == 0.0 || (fa > 0.0) == (fb > 0.0)) return a;  // no crossing in the bracket
  int side = 0;
  for (int it = 0; it < max_iterations && std::abs(b - a) > xtol; ++it) {
    double c = (a * fb - b * fa) / (fb - fa);
    // Keep the iterate strictly inside; bisect if it is not.
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    // Two adjacent doubles: nothing lies between, so a tolerance below the
    // spacing stops here, not after max_iterations evaluations at the same ends.
    if (!(c > std::min(a, b) && c < std::max(a, b))) break;
    const double fc = f(c);
    if (std::isnan(fc)) break;
    if (fc == 0.0) return c;
    if ((fc > 0.0) == (fb > 0.0)) {
      b = c, fb = fc;
      if (side == -1) fa *= 0.5;  // Illinois: halve the stagnant end
      side = -1;
    } else {
      a = c, fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return b;
}

Eigen::VectorXcd sorted_multipliers(const Eigen::MatrixXd& monodromy) {
  require(monodromy.rows() == monodromy.cols() && monodromy.rows() > 0,
          "sorted_multipliers: a square, non-empty monodromy matrix is needed");
  const Eigen::EigenSolver<Eigen::MatrixXd> es(monodromy, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw std::runtime_error("sorted_multipliers: eigensolver failed");
  Eigen::VectorXcd mu = es.eigenvalues();
  std::sort(mu.data(), mu.data() + mu.size(),
            [](const std::complex<double>& x, const std::complex<double>& y) {
              return std::abs(x) > std::abs(y);
            });
  return mu;
}

void MatrixExponential::operator()(const Eigen::MatrixXd& x, Eigen::MatrixXd& out) {
  constexpr double kTheta = 0.25;
  // 1 / k! for k = 0..10.
  constexpr double c[11] = {1.0,         1.0,          1.0 / 2,       1.0 / 6,
                            1.0 / 24,    1.0 / 120,    1.0 / 720,     1.0 / 5040,
                            1.0 / 40320, 1.0 / 362880, 1.0 / 3628800};
  const double norm = x.cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(norm)) {
    out.setConstant(x.rows(), x.cols(), std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const int s = norm > kTheta ? static_cast<int>(std::ceil(std::log2(norm / kTheta))) : 0;
  y_ = std::ldexp(1.0, -s) * x;
  y2_.noalias() = y_ * y_;
  y3_.noalias() = y2_ * y_;
  y4_.noalias() = y2_ * y2_;
  // p(Y) = B0 + Y^4 (B1 + Y^4 B2): B0 = c0 + c1 Y + c2 Y^2 + c3 Y^3,
  // B1 = c4 + c5 Y + c6 Y^2 + c7 Y^3, B2 = c8 + c9 Y + c10 Y^2.
  a_ = c[9] * y_ + c[10] * y2_;
  a_.diagonal().array() += c[8];
  t_.noalias() = y4_ * a_;
  t_ += c[5] * y_ + c[6] * y2_ + c[7] * y3_;
  t_.diagonal().array() += c[4];
  out.noalias() = y4_ * t_;
  out += c[1] * y_ + c[2] * y2_ + c[3] * y3_;
  out.diagonal().array() += c[0];
  for (int i = 0; i < s; ++i) {
    t_.noalias() = out * out;
    out.swap(t_);
  }
}

}  // namespace pg
