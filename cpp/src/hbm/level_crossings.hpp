// Where an element's deflection, a trigonometric polynomial of the response
// phase, crosses the levels +-b of its dead zone: shared by the exact
// quadrature of the residual (exact_quadrature.cpp) and the monodromy
// (monodromy.cpp), so that both cut the period at the same phases.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace pg {
namespace level_crossings {

// delta(phi) = sum_p c_p e^{i p phi}, p = -degree..degree, c_{-p} = conj(c_p).
double evaluate(const Eigen::Ref<const Eigen::VectorXcd>& c, int degree, double phi);
// d delta / d phi.
double slope(const Eigen::Ref<const Eigen::VectorXcd>& c, int degree, double phi);

// Appends to `cuts` (unsorted) the phases in [0, 2 pi) where delta crosses
// +b or -b (b > 0), given its values v at the uniform phases 2 pi s / N:
// each sign change between samples, refined to round-off, and each dip
// across a level and back between two samples that no sign change shows.
void append(const Eigen::Ref<const Eigen::VectorXcd>& c, int degree, double b,
            const Eigen::Ref<const Eigen::VectorXd>& v, std::vector<double>* cuts);

}  // namespace level_crossings
}  // namespace pg
