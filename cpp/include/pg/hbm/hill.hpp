// Stability of a periodic solution by Hill's method.
//
// A perturbation e^{s tau} u(phi) of the periodic solution turns the
// linearised equation into the quadratic Hill eigenproblem
//   (Delta0 + s Delta1 + s^2 Delta2) u = 0
// (HarmonicBalance::hill_matrices).  Its 2 n (2H + 1) eigenvalues are the
// Floquet exponents repeated at s + i k omega_0; the 2 n with the smallest
// |Im s| are kept (the sorting of Peletan et al. 2013 and NLvib).
#pragma once

#include <string>

#include <Eigen/Core>

namespace pg {

enum class Instability { kNone = 0, kFold = 1, kPeriodDoubling = 2, kNeimarkSacker = 3 };
const char* instability_name(Instability i);

struct HillStability {
  Eigen::VectorXcd exponents;    // 2 dofs, sorted by descending Re
  Eigen::VectorXcd multipliers;  // exp(s T), T the response period
  double max_real = 0.0;         // largest Re of the kept exponents
  bool stable = true;            // max_real <= tolerance
  // Kind of the critical multiplier when unstable: +1 (fold), -1 (period
  // doubling) or a complex pair (Neimark-Sacker).
  Instability kind = Instability::kNone;
};

// Floquet multipliers as the eigenvalues of a monodromy matrix (the
// time-domain alternative to Hill's method; same result type, exponents
// log(mu) / T).
HillStability monodromy_stability(const Eigen::MatrixXd& monodromy, double period,
                                  double tolerance = 1e-6);

// True when multipliers in error by much less than margin cannot change
// the verdict: none within margin of the unit circle and, outside it, no
// complex pair within margin of the real axis, no two real ones within
// margin of each other (either could change the real / complex counts),
// and every one within margin of the leading modulus (it could lead in a
// refined run) of the leader's kind and clear of the kind's angle
// boundaries.  Two real roots split by round-off (1e-6 relative: the
// planets' cyclic symmetry) are one double root in every run and do not
// count as close.  The screened monodromy relies on it.
bool verdict_is_robust(const HillStability& s, double margin);

// delta0..2 are square of size dofs * (2H + 1); period = 2 pi nu / Omega.
// Throws std::invalid_argument on inconsistent sizes.
HillStability hill_stability(const Eigen::MatrixXd& delta0, const Eigen::MatrixXd& delta1,
                             const Eigen::MatrixXd& delta2, int dofs, double period,
                             double tolerance = 1e-6);

}  // namespace pg
