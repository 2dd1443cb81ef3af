// Periodic orbits by shooting: Newton's method on the period map
// F(x0) = x(P T; x0) - x0 = 0 (T = 2 pi / Omega, P the period multiple).
//
// The Jacobian is M - I with M the monodromy matrix, from the variational
// equations the integrator carries exactly across the dead-zone kinks
// (saltation matrix = identity, ode.hpp).  Newton is damped (backtracking on
// |F|_inf) and reuses its Jacobian while the residual falls fast (a chord
// step needs one plain period instead of one with 2n tangent columns), so a
// good guess costs about one variational period.  A failure (integration,
// line search stalled, singular M - I at a fold, iteration limit) is
// returned with its reason, never thrown.
#pragma once

#include <string>

#include <Eigen/Core>

#include "pg/integrator/integrator.hpp"
#include "pg/integrator/steady_state.hpp"
#include "pg/system/system.hpp"

namespace pg {

// x(P T; x0) and, if asked, the monodromy d x(P T) / d x0.
struct PeriodMap {
  Eigen::VectorXd state;      // 2 dofs
  Eigen::MatrixXd monodromy;  // 2 dofs square (empty without jacobian)
  IntegrationStatus status = IntegrationStatus::kSuccess;
  std::string message;
  IntegrationCounters counters;
};
PeriodMap period_map(const System& system, double omega, const Eigen::VectorXd& x0,
                     int periods, const SteadyStateOptions& options, bool jacobian);

struct NewtonOutcome {
  bool converged = false;
  Eigen::VectorXd x;          // the last iterate (the orbit's start if converged)
  Eigen::MatrixXd monodromy;  // at the last Jacobian evaluation (near x)
  double residual = 0.0;      // |F|_inf / max(|x|_inf, 1e-12)
  int iterations = 0;         // Newton steps taken
  int jacobians = 0;          // variational periods (Jacobian evaluations)
  std::string message;
  IntegrationCounters counters;
};

// Damped Newton-chord iteration from x0 with options.shooting.
NewtonOutcome shoot_newton(const System& system, double omega, const Eigen::VectorXd& x0,
                           int period_multiple, const SteadyStateOptions& options);

// A periodic orbit by shooting, in the shape of steady_state(): guess empty
// means options.shooting.transient_periods of transient from the static
// state.  Converged: status kPeriodic (stable or not: see `stable`, from
// the orbit's own monodromy, integrated over its window), the window
// sampled over period_multiple * sample_repeats periods.  Otherwise
// status kFailed with the reason.  Throws std::invalid_argument on bad
// options or sizes only.
SteadyStateResult shooting(const System& system, double omega,
                           const SteadyStateOptions& options,
                           const Eigen::VectorXd& guess = Eigen::VectorXd(),
                           int period_multiple = 1);

}  // namespace pg
