// The harmonic balance solvers users call: one point, or a whole branch
// (continuation.hpp over HarmonicBalance), each point with its outputs
// (HbmPointOutputs) and Hill stability.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pg/continuation.hpp"
#include "pg/hbm.hpp"
#include "pg/hill.hpp"
#include "pg/system.hpp"

namespace pg {

struct HbmSolution {
  Eigen::VectorXd z;          // [coefficients; lambda]
  HbmPointOutputs outputs;
  bool converged = false;
  int iterations = 0;
  double residual_norm = 0.0;
  std::string message;        // Ceres' message
  bool stability_computed = false;
  HillStability stability;
};

struct HbmBranch {
  std::vector<HbmSolution> points;
  std::vector<HbmSolution> folds;   // postprocessed turning points
  std::vector<int> fold_after;      // fold k lies after points[fold_after[k]]
  std::vector<int> fold_sign;       // sign of dlambda/ds before fold k
  ContinuationResult continuation;  // raw result (counters, stop reason)
  int samples = 0;                  // N actually used
  double seconds = 0.0;
  double stability_seconds = 0.0;
  double output_seconds = 0.0;
};

// A solution at frequency omega: the corrector from the linear guess, else
// a homotopy in the excitation scale from 0 to options.excitation_scale at
// fixed omega (contact loss makes the linear guess poor at large errors).
// Returns false with the reasons in *message.
bool hbm_start(const System& system, const HbmOptions& options, double omega,
               const CorrectorOptions& corrector, Eigen::VectorXd* z, std::string* message);

// Hill stability of the solution z = [x; lambda].
HillStability hbm_stability(HarmonicBalance& hb, const Eigen::VectorXd& z, double tolerance);

// Postprocessing of a converged z (outputs and, if asked, Hill stability).
HbmSolution hbm_postprocess(HarmonicBalance& hb, const Eigen::VectorXd& z, bool stability,
                            double stability_tolerance);

// One point at options.omega (options.parameter is ignored: frequency).
// guess: [x; Omega] or empty (linear guess).  Never throws for a solver
// failure: converged = false with Ceres' message.
HbmSolution hbm_solve(const System& system, HbmOptions options, const CorrectorOptions& corrector,
                      const Eigen::VectorXd& guess, bool stability,
                      double stability_tolerance = 1e-6);

// A branch over options.parameter from lambda_start to lambda_end.
HbmBranch hbm_continuation(const System& system, const HbmOptions& options,
                           const ContinuationOptions& continuation, bool stability,
                           double stability_tolerance = 1e-6,
                           const ProgressCallback& progress = nullptr);

}  // namespace pg
