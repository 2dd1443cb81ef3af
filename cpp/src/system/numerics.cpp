#include "pg/system/numerics.hpp"

#include <algorithm>
#include <complex>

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

}  // namespace pg
