#include <chrono>
#include <stdexcept>

#include <Eigen/Dense>

#include "pg/hbm_branch.hpp"

namespace pg {

KernelTimings time_kernels(const System& system, const HbmOptions& options,
                           const Eigen::VectorXd& z, int repeats) {
  using Clock = std::chrono::steady_clock;
  HarmonicBalance hb(system, options);
  const int nx = hb.num_unknowns();
  if (z.size() != nx + 1 || repeats < 1) throw std::invalid_argument("time_kernels: bad z or repeats");
  Eigen::VectorXd r(nx), rhs = Eigen::VectorXd::Ones(nx + 1), x(nx + 1);
  RowMatrix jac(nx + 1, nx + 1);
  jac.setZero();
  jac(nx, nx) = 1.0;
  KernelTimings t;
  t.size = nx + 1;
  auto t0 = Clock::now();
  for (int i = 0; i < repeats; ++i) hb.Evaluate(z.data(), r.data(), nullptr);
  t.residual = std::chrono::duration<double>(Clock::now() - t0).count() / repeats;
  t0 = Clock::now();
  for (int i = 0; i < repeats; ++i) hb.Evaluate(z.data(), r.data(), jac.data());
  t.residual_and_jacobian = std::chrono::duration<double>(Clock::now() - t0).count() / repeats;
  const Eigen::MatrixXd a = jac;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(nx + 1);
  t0 = Clock::now();
  for (int i = 0; i < repeats; ++i) {
    lu.compute(a);
    x = lu.solve(rhs);
  }
  t.dense_lu = std::chrono::duration<double>(Clock::now() - t0).count() / repeats;
  return t;
}

}  // namespace pg
