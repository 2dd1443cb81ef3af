#include "pg/integrator/shooting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/LU>

#include "pg/integrator/ode.hpp"

namespace pg {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

double relative(const Eigen::VectorXd& f, const Eigen::VectorXd& x) {
  return f.lpNorm<Eigen::Infinity>() / std::max(x.lpNorm<Eigen::Infinity>(), 1e-12);
}

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// One evaluation of F(x) = x(P T; x) - x, with its Jacobian if asked.
struct Evaluation {
  bool ok = false;
  Eigen::VectorXd f;
  double r = 0.0;
  Eigen::MatrixXd monodromy;
  std::string message;
};

class PeriodResidual {
 public:
  PeriodResidual(const System& system, double omega, int P, const SteadyStateOptions& o,
                 NewtonOutcome& out)
      : system_(system), omega_(omega), P_(P), o_(o), out_(out) {}

  Evaluation operator()(const Eigen::VectorXd& x, bool jacobian) {
    Evaluation e;
    PeriodMap pm = period_map(system_, omega_, x, P_, o_, jacobian);
    out_.counters += pm.counters;
    if (jacobian) ++out_.jacobians;
    if (pm.status != IntegrationStatus::kSuccess || !pm.state.allFinite()) {
      e.message = "integration failed: " + pm.message;
      return e;
    }
    e.ok = true;
    e.f = pm.state - x;
    e.r = relative(e.f, x);
    e.monodromy = std::move(pm.monodromy);
    return e;
  }

 private:
  const System& system_;
  double omega_;
  int P_;
  const SteadyStateOptions& o_;
  NewtonOutcome& out_;
};

}  // namespace

PeriodMap period_map(const System& system, double omega, const Eigen::VectorXd& x0,
                     int periods, const SteadyStateOptions& o, bool jacobian) {
  const int N = 2 * system.dofs();
  PeriodMap out;
  SystemOde ode(system, omega, o.locate_events, jacobian ? N : 0);
  ode.classify(0.0, x0);
  Eigen::VectorXd y(ode.size());
  y.head(N) = x0;
  if (jacobian) Eigen::Map<Eigen::MatrixXd>(y.data() + N, N, N).setIdentity();
  RkIntegrator integ(ode, o.stepper);
  const double T = kTwoPi / omega;
  double h = 0.0;
  for (int p = 0; p < periods; ++p) {
    integ.reset(0.0, y, h);  // the field is T-periodic: restart at tau = 0
    out.status = integ.advance(T);
    h = integ.step_size();
    if (out.status != IntegrationStatus::kSuccess) {
      out.message = integ.message();
      break;
    }
    y = integ.y();
  }
  out.counters = integ.counters();
  out.state = y.head(N);
  if (jacobian) out.monodromy = Eigen::Map<const Eigen::MatrixXd>(y.data() + N, N, N);
  return out;
}

NewtonOutcome shoot_newton(const System& system, double omega, const Eigen::VectorXd& x0,
                           int P, const SteadyStateOptions& o) {
  const ShootingOptions& s = o.shooting;
  NewtonOutcome out;
  out.x = x0;
  PeriodResidual residual(system, omega, P, o, out);
  Evaluation cur = residual(out.x, true);
  if (!cur.ok) {
    out.message = cur.message;
    return out;
  }
  const int N = static_cast<int>(x0.size());
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(N, N);
  out.monodromy = cur.monodromy;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(out.monodromy - eye);
  bool fresh = true;  // the Jacobian was evaluated at the current iterate
  out.residual = cur.r;
  while (true) {
    if (cur.r <= s.tol) {
      out.converged = true;
      out.message = "converged in " + std::to_string(out.iterations) + " Newton steps (" +
                    std::to_string(out.jacobians) + " Jacobians), residual " + sci(cur.r);
      return out;
    }
    if (out.iterations >= s.max_iterations) {
      out.message = "no convergence in " + std::to_string(s.max_iterations) +
                    " Newton steps (residual " + sci(cur.r) + ")";
      return out;
    }
    // A multiplier at 1 (a fold, or a symmetry) makes M - I singular.
    const double rcond = lu.rcond();
    if (!(rcond > 1e-13)) {
      out.message = "singular Jacobian M - I (reciprocal condition " + sci(rcond) +
                    "): a Floquet multiplier at 1, e.g. at a fold";
      return out;
    }
    const Eigen::VectorXd dx = -lu.solve(cur.f);
    // Backtracking on |F|_inf (Armijo-like sufficient decrease).
    double alpha = 1.0;
    Evaluation trial;
    bool accepted = false;
    while (alpha >= s.min_damping) {
      trial = residual(out.x + alpha * dx, false);
      if (trial.ok && trial.r < (1.0 - 0.25 * alpha) * cur.r) {
        accepted = true;
        break;
      }
      // At the noise floor a fresh Newton step that does not decrease the
      // residual meets the integration's own error: shorter steps only
      // sample that noise (one period map each, six more down to 1/64).
      if (fresh && cur.r <= 100.0 * s.tol) break;
      alpha *= 0.5;
    }
    ++out.iterations;
    if (!accepted) {
      if (!fresh) {  // a stale Jacobian: refresh it here and retry
        cur = residual(out.x, true);
        if (!cur.ok) { out.message = cur.message; return out; }
        out.monodromy = cur.monodromy;
        lu.compute(out.monodromy - eye);
        fresh = true;
        continue;
      }
      if (cur.r <= 100.0 * s.tol) {  // the integration noise floor
        out.converged = true;
        out.message = "converged to the integration noise floor in " +
                      std::to_string(out.iterations) + " Newton steps, residual " + sci(cur.r);
        return out;
      }
      out.message = "line search stalled at residual " + sci(cur.r) + " (step fraction < " +
                    sci(s.min_damping) + ")";
      return out;
    }
    const double ratio = trial.r / cur.r;
    out.x += alpha * dx;
    cur = std::move(trial);
    out.residual = cur.r;
    fresh = false;
    if (ratio > s.refresh_ratio && cur.r > s.tol) {  // slow: a new Jacobian
      cur = residual(out.x, true);
      if (!cur.ok) { out.message = cur.message; return out; }
      out.monodromy = cur.monodromy;
      lu.compute(out.monodromy - eye);
      fresh = true;
    }
  }
}

}  // namespace pg
