#include "pg/integrator/ode.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "pg/system/small_products.hpp"

namespace pg {

void ContactEvents::resize(int m) {
  contact_loss.setZero(m);
  contact_regain.setZero(m);
  back_collision.setZero(m);
  back_release.setZero(m);
}

void ContactEvents::clear() { resize(static_cast<int>(contact_loss.size())); }

SystemOde::SystemOde(const System& system, double omega, bool frozen_modes,
                     bool variational)
    : SystemOde(system, omega, frozen_modes, variational ? 2 * system.dofs() : 0) {}

SystemOde::SystemOde(const System& system, double omega, bool frozen_modes,
                     int tangent_columns)
    : system_(system),
      omega_(omega),
      frozen_(frozen_modes),
      cols_(tangent_columns),
      n_(system.dofs()),
      m_(system.num_elements()),
      ws_(system.make_workspace()) {
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n_, n_);
  minv_ = system.mass_factor().solve(eye);
  minv_k_ = minv_ * system.stiffness();
  minv_c_ = minv_ * system.persistent_damping();
  minv_g_ = minv_ * system.directions();
  g_t_ = system.directions().transpose();
  gaps_ = system.half_gaps();
  ks_.setZero(m_);
  cs_.setZero(m_);
  modes_.setOnes(m_);
  if (cols_ < 0 || cols_ > 2 * n_) {
    throw std::invalid_argument("tangent_columns must be in [0, 2 * dofs]");
  }
  gphi_.setZero(m_, std::max(cols_, 1));
  events_.resize(m_);
}

void SystemOde::rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                    Eigen::Ref<Eigen::VectorXd> dydt) {
  if (!profile_) return evaluate(t, y, dydt);
  const auto start = std::chrono::steady_clock::now();
  evaluate(t, y, dydt);
  rhs_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void SystemOde::evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                         Eigen::Ref<Eigen::VectorXd> dydt) {
  // The equations of motion are System::rhs's; with frozen modes each dead
  // zone stays on its piece over the step (the kinks are located events).
  const Eigen::VectorXi* pieces = frozen_ ? &modes_ : nullptr;
  if (cols_ == 0) {  // the state alone: no head() views (a Ref temporary each)
    system_.rhs(t, y, omega_, ws_, dydt, pieces);
    return;
  }
  system_.rhs(t, y.head(2 * n_), omega_, ws_, dydt.head(2 * n_), pieces);
  for (int j = 0; j < m_; ++j) {
    const double k = system_.element_stiffness(j, ws_);
    const bool contact = frozen_ ? modes_[j] != 0 : dead_zone_slope(ws_.deflection[j], gaps_[j]) != 0.0;
    ks_[j] = frozen_ ? (contact ? k : 0.0) : k * dead_zone_slope(ws_.deflection[j], gaps_[j]);
    cs_[j] = contact ? system_.switched_damping()[j] : 0.0;
  }
  // Phi (2n x cols, column-major after the state): Phi_q' = Phi_v,
  // Phi_v' = -M^-1 (K_eff Phi_q + C_t Phi_v), K_eff = K + G diag(k s) G^T.
  const int N = 2 * n_;
  Eigen::Map<const Eigen::MatrixXd> phi(y.data() + N, N, cols_);
  Eigen::Map<Eigen::MatrixXd> dphi(dydt.data() + N, N, cols_);
  dphi.topRows(n_) = phi.bottomRows(n_);
  gphi_.noalias() = g_t_ * phi.topRows(n_);
  gphi_ = ks_.asDiagonal() * gphi_;
  dphi.bottomRows(n_).noalias() = -minv_k_ * phi.topRows(n_);
  dphi.bottomRows(n_).noalias() -= minv_c_ * phi.bottomRows(n_);
  dphi.bottomRows(n_).noalias() -= minv_g_ * gphi_;
  if (system_.has_switched_damping()) {
    // Dampers that act only in contact: -M^-1 G diag(c chi) G^T Phi_v.
    gphi_.noalias() = g_t_ * phi.bottomRows(n_);
    gphi_ = cs_.asDiagonal() * gphi_;
    dphi.bottomRows(n_).noalias() -= minv_g_ * gphi_;
  }
}

void SystemOde::apply_saltation(int j, double delta_c, Eigen::Ref<Eigen::VectorXd> y) {
  // Phi_v -= M^-1 g_j delta_c (g_j^T Phi_q): the saltation matrix of the
  // damper's jump (header comment).
  if (cols_ == 0 || delta_c == 0.0) return;
  const int N = 2 * n_;
  Eigen::Map<Eigen::MatrixXd> phi(y.data() + N, N, cols_);
  const Eigen::RowVectorXd gq = g_t_.row(j) * phi.topRows(n_);
  phi.bottomRows(n_).noalias() -= (delta_c * minv_g_.col(j)) * gq;
}

void SystemOde::deflections(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                            Eigen::Ref<Eigen::VectorXd> out) {
  ws_.basis.set_phase(omega_ * t);
  set_product(g_t_, y.data(), out.data());
  for (int j = 0; j < m_; ++j) {
    out[j] -= system_.element(j).excitation.value(ws_.basis);
  }
}

void SystemOde::switch_values(double t,
                              const Eigen::Ref<const Eigen::VectorXd>& y,
                              Eigen::Ref<Eigen::VectorXd> g) {
  deflections(t, y, ws_.deflection);
  for (int j = 0; j < m_; ++j) {
    const double d = ws_.deflection[j];
    const double b = gaps_[j];
    double upper = 1.0, lower = 1.0;  // inactive boundaries stay positive
    if (b > 0.0) {
      if (modes_[j] == 1) upper = d - b;
      if (modes_[j] == 0) { upper = b - d; lower = d + b; }
      if (modes_[j] == -1) lower = -b - d;
    }
    g[2 * j] = upper;
    g[2 * j + 1] = lower;
  }
}

bool SystemOde::switch_rates(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                             Eigen::Ref<Eigen::VectorXd> rates) {
  // The basis is usually at this phase already (switch_values just ran).
  ws_.basis.set_phase(omega_ * t);
  for (int j = 0; j < m_; ++j) {
    const double rho = g_t_.row(j).dot(y.segment(n_, n_)) - omega_ * system_.element(j).excitation.derivative(ws_.basis);
    const double b = gaps_[j];
    double upper = 0.0, lower = 0.0;  // inactive boundaries do not move
    if (b > 0.0) {
      if (modes_[j] == 1) upper = rho;
      if (modes_[j] == 0) { upper = -rho; lower = rho; }
      if (modes_[j] == -1) lower = -rho;
    }
    rates[2 * j] = upper;
    rates[2 * j + 1] = lower;
  }
  return true;
}

void SystemOde::on_switch(double, Eigen::Ref<Eigen::VectorXd> y,
                          const std::vector<int>& crossed) {
  for (int k : crossed) {
    const int j = k / 2;
    const bool upper = k % 2 == 0;
    int& mode = modes_[j];
    const bool was_contact = mode != 0;
    if (upper && mode == 1) { mode = 0; ++events_.contact_loss[j]; }
    else if (upper && mode == 0) { mode = 1; ++events_.contact_regain[j]; }
    else if (!upper && mode == 0) { mode = -1; ++events_.back_collision[j]; }
    else if (!upper && mode == -1) { mode = 0; ++events_.back_release[j]; }
    const double c = system_.switched_damping()[j];
    if (c != 0.0 && was_contact != (mode != 0)) apply_saltation(j, mode != 0 ? c : -c, y);
  }
}

void SystemOde::classify(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  deflections(t, y, ws_.deflection);
  for (int j = 0; j < m_; ++j) {
    const double d = ws_.deflection[j];
    const double b = gaps_[j];
    modes_[j] = b == 0.0 ? 1 : (d > b ? 1 : (d < -b ? -1 : 0));
  }
}

}  // namespace pg
