// The harmonic balance solvers users call: one point, or a whole branch
// (continuation.hpp over HarmonicBalance), each point with its outputs
// (HbmPointOutputs) and stability (Hill's method or the monodromy matrix).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pg/continuation/continuation.hpp"
#include "pg/hbm/hbm.hpp"
#include "pg/hbm/hill.hpp"
#include "pg/system/system.hpp"

namespace pg {

enum class StabilityMethod {
  kHill,       // Hill's quadratic eigenproblem in the harmonic basis (hill.hpp)
  kMonodromy,  // eigenvalues of the monodromy matrix (HarmonicBalance::monodromy)
};

struct StabilityOptions {
  bool enabled = true;
  StabilityMethod method = StabilityMethod::kMonodromy;  // see hbm.py: Hill needs larger H
  double tolerance = 1e-6;     // unstable if max Re(exponent) > tolerance
  // Uniform pieces of the monodromy where the stiffness varies (cut at the
  // contact crossings too; without stiffness ripple each contact segment is
  // one exact piece).  Magnus 4: the planetary e = 2 branch's multipliers
  // within 4.3e-7 of 2048 pieces at 256 (6.7e-6 at 128, 2.5e-8 at 512),
  // i.e. exponents within ~1e-7 of the tolerance's 1e-6.
  int monodromy_samples = 256;
  // Screening of branch points (hbm_continuation; hbm_solve computes the
  // full monodromy): the monodromy at screening_samples pieces per
  // excitation period first (nu T: nu times as many; the planetary e = 2
  // branch's multipliers, |mu| up to 4, within 1.6e-4 of 1024 pieces at 64,
  // 9.7e-6 at 128, 6.2e-7 at 256; a coarse eigensolver failure falls
  // through to the full monodromy); it is kept where
  // verdict_is_robust (hill.hpp) with screening_margin, 60x that error:
  // the verdict, the kind and the counts of real / complex multipliers
  // outside the circle are then those of the full monodromy, computed
  // everywhere else (681 of the 729 points were screened).  0: off.
  int screening_samples = 64;
  double screening_margin = 1e-2;

  bool IsValid(std::string* error) const;
};

struct HbmSolution {
  Eigen::VectorXd z;          // [coefficients; lambda]
  HbmPointOutputs outputs;
  bool converged = false;
  int iterations = 0;
  double residual_norm = 0.0;
  std::string message;        // Ceres' message
  bool stability_computed = false;
  HillStability stability;
  int stability_samples = 0;  // monodromy pieces behind stability (0: Hill's method)
};

struct HbmBranch {
  std::vector<HbmSolution> points;
  std::vector<HbmSolution> folds;   // postprocessed turning points
  std::vector<int> fold_after;      // fold k lies after points[fold_after[k]]
  std::vector<int> fold_sign;       // sign of dlambda/ds before fold k
  std::vector<bool> fold_certified; // fold k confirmed by a refined re-run
  ContinuationResult continuation;  // raw result (counters, stop reason, diagnostics)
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

// Stability of the solution z = [x; lambda] by the chosen method;
// *samples_used (if given) receives the monodromy pieces behind it.
HillStability hbm_stability(HarmonicBalance& hb, const Eigen::VectorXd& z,
                            const StabilityOptions& stability, int* samples_used = nullptr);

// Postprocessing of a converged z (outputs and, if enabled, stability).
// Where the stability eigensolver fails (a long period at low Omega),
// stability_computed stays false: the point is kept, its stability unknown.
HbmSolution hbm_postprocess(HarmonicBalance& hb, const Eigen::VectorXd& z,
                            const StabilityOptions& stability);

// One point at options.omega (options.parameter is ignored: frequency).
// guess: [x; Omega] or empty (linear guess).  Never throws for a solver
// failure: converged = false with Ceres' message.
HbmSolution hbm_solve(const System& system, HbmOptions options, const CorrectorOptions& corrector,
                      const Eigen::VectorXd& guess, const StabilityOptions& stability);

// A branch over options.parameter from lambda_start to lambda_end.
HbmBranch hbm_continuation(const System& system, const HbmOptions& options,
                           const ContinuationOptions& continuation,
                           const StabilityOptions& stability,
                           const ProgressCallback& progress = nullptr);

}  // namespace pg
