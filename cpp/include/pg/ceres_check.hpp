// Ceres is linked from the foundation on, so that a broken Ceres install
// fails the first build rather than the harmonic-balance one.
#pragma once

#include <string>

namespace pg {

// Version string of the Ceres the core was built against.
std::string ceres_version();

// Solves min (10 - x)^2 / 2 from x = 0.5 with an analytic cost function and
// returns x (10 when Ceres works).  Used by the build smoke test.
double ceres_smoke_solve();

}  // namespace pg
