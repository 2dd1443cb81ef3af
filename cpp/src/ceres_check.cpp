#include "pg/ceres_check.hpp"

#include <ceres/ceres.h>

#include <memory>

namespace pg {
namespace {

class DistanceToTen final : public ceres::SizedCostFunction<1, 1> {
 public:
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = 10.0 - parameters[0][0];
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = -1.0;
    return true;
  }
};

}  // namespace

std::string ceres_version() { return CERES_VERSION_STRING; }

double ceres_smoke_solve() {
  double x = 0.5;
  ceres::Problem problem;
  // The problem takes ownership of the cost function.
  problem.AddResidualBlock(std::make_unique<DistanceToTen>().release(), nullptr, &x);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return x;
}

}  // namespace pg
