#include "pg/hbm/hill.hpp"

#include "pg/system/numerics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace pg {

const char* instability_name(Instability i) {
  switch (i) {
    case Instability::kNone: return "";
    case Instability::kFold: return "fold";
    case Instability::kPeriodDoubling: return "period-doubling";
    case Instability::kNeimarkSacker: return "neimark-sacker";
  }
  return "";
}

namespace {

constexpr double kKindAngle = 0.05;  // |arg mu| below: fold; above pi minus it: period doubling

Instability classify(std::complex<double> mu) {
  const double arg = std::abs(std::arg(mu));
  if (arg < kKindAngle) return Instability::kFold;
  return arg > M_PI - kKindAngle ? Instability::kPeriodDoubling : Instability::kNeimarkSacker;
}

// |Im mu| / |mu| at or below which a multiplier counts as real (Python's
// multipliers.COMPLEX): a double root split by round-off, as the cyclic
// symmetry of equally spaced planets makes many, stays one real double.
constexpr double kRealTolerance = 1e-6;

bool is_real(std::complex<double> mu) { return std::abs(mu.imag()) <= kRealTolerance * std::abs(mu); }

// Within margin of each other, yet not one (round-off split) double root.
bool close_but_distinct(double gap, double scale, double margin) {
  return gap > kRealTolerance * scale && gap <= margin * scale;
}

}  // namespace

bool verdict_is_robust(const HillStability& s, double margin) {
  const Eigen::VectorXcd& mu = s.multipliers;  // by descending modulus
  std::vector<std::complex<double>> outside;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const double r = std::abs(mu[i]);
    if (!std::isfinite(r) || std::abs(r - 1.0) <= margin * std::max(1.0, r)) return false;
    if (r > 1.0) outside.push_back(mu[i]);
  }
  for (size_t i = 0; i < outside.size(); ++i) {
    const double r = std::abs(outside[i]);
    // A complex pair about to meet on the real axis, or two real ones
    // about to leave it: a refined run could count them differently.
    if (!is_real(outside[i]) && std::abs(outside[i].imag()) <= margin * r) return false;
    for (size_t j = i + 1; j < outside.size(); ++j) {
      if (is_real(outside[i]) && is_real(outside[j]) &&
          close_but_distinct(std::abs(outside[i] - outside[j]), r, margin)) {
        return false;
      }
    }
  }
  if (outside.empty()) return true;
  // The kind is the leading multiplier's.  Every multiplier that could lead
  // in a refined run (modulus within margin of the leading one) must be clear
  // of the kind's angle boundaries, and of one kind with the leader: two
  // kinds are never one split root, and a tie sorts either way.
  const double r0 = std::abs(outside[0]);
  const Instability kind = classify(outside[0]);
  for (const std::complex<double>& m : outside) {
    if (r0 - std::abs(m) > margin * r0) break;  // by descending modulus
    const double arg = std::abs(std::arg(m));
    if (std::abs(arg - kKindAngle) <= margin || std::abs(arg - (M_PI - kKindAngle)) <= margin) return false;
    if (classify(m) != kind) return false;
  }
  return true;
}

HillStability monodromy_stability(const Eigen::MatrixXd& phi, double period, double tolerance) {
  if (phi.rows() != phi.cols() || phi.rows() < 1 || !(period > 0.0)) {
    throw std::invalid_argument("monodromy_stability: square matrix and period > 0 needed");
  }
  HillStability out;
  out.multipliers = sorted_multipliers(phi);
  out.exponents = out.multipliers.array().log() / period;
  out.max_real = out.exponents[0].real();
  out.stable = out.max_real <= tolerance;
  if (!out.stable) out.kind = classify(out.multipliers[0]);
  return out;
}

HillStability hill_stability(const Eigen::MatrixXd& d0, const Eigen::MatrixXd& d1,
                             const Eigen::MatrixXd& d2, int dofs, double period,
                             double tolerance) {
  const Eigen::Index m = d0.rows();
  if (d0.cols() != m || d1.rows() != m || d1.cols() != m || d2.rows() != m || d2.cols() != m ||
      dofs < 1 || m < 2 * dofs || !(period > 0.0)) {
    throw std::invalid_argument("hill_stability: inconsistent sizes or period");
  }
  // First-order companion form [0 I; -D2^-1 D0, -D2^-1 D1].
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(d2);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  a.topRightCorner(m, m).setIdentity();
  a.bottomLeftCorner(m, m) = -lu.solve(d0);
  a.bottomRightCorner(m, m) = -lu.solve(d1);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw std::runtime_error("hill_stability: eigensolver failed");
  const Eigen::VectorXcd& s = es.eigenvalues();
  std::vector<Eigen::Index> order(static_cast<size_t>(s.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Eigen::Index i, Eigen::Index j) {
    return std::abs(s[i].imag()) < std::abs(s[j].imag());
  });
  const int keep = 2 * dofs;
  order.resize(static_cast<size_t>(keep));
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index i, Eigen::Index j) { return s[i].real() > s[j].real(); });
  HillStability out;
  out.exponents.resize(keep);
  out.multipliers.resize(keep);
  for (int k = 0; k < keep; ++k) {
    out.exponents[k] = s[order[static_cast<size_t>(k)]];
    out.multipliers[k] = std::exp(out.exponents[k] * period);
  }
  out.max_real = out.exponents[0].real();
  out.stable = out.max_real <= tolerance;
  if (!out.stable) out.kind = classify(out.multipliers[0]);
  return out;
}

}  // namespace pg
