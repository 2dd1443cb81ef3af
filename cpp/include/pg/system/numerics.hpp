// Small numerical helpers every layer uses, written once: argument checks,
// the bracketing root finder, and the ordering of Floquet multipliers.
#pragma once

#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace pg {

// a * b without C99 Annex G's inf/NaN recovery: operator* on
// std::complex tests every product for NaN and calls __muldc3 where it
// finds one, a branch per product in the exact quadrature's inner loops.
// The operands there are finite (or the residual fails anyway).
inline std::complex<double> product(std::complex<double> a, std::complex<double> b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// Throws std::invalid_argument(message) unless ok: the one way the core
// rejects bad input (pybind11 turns it into a Python ValueError).
inline void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// Root of f in the bracket [a, b] with f(a) = fa, f(b) = fb of opposite
// signs (or zero; without a sign change it returns a), by regula falsi with the Illinois modification (the stagnant end's
// value is halved), falling back to bisection when an iterate leaves the
// bracket.  Stops when the bracket is shorter than xtol or after
// max_iterations.  Returns the last iterate on the side of b's sign (for an
// event: just past the crossing).  If f returns NaN (cannot be evaluated)
// the search stops and returns the best iterate so far.
double illinois_root(const std::function<double(double)>& f, double a, double fa, double b,
                     double fb, double xtol, int max_iterations = 200);

// Floquet multipliers (eigenvalues of a monodromy matrix) by descending
// modulus: the first decides stability.
Eigen::VectorXcd sorted_multipliers(const Eigen::MatrixXd& monodromy);

// exp(X) of small dense matrices, called many times with one size (the
// monodromy's Magnus pieces: a few hundred 2n x 2n exponentials per point).
// Scaling and squaring of the degree-10 Taylor polynomial, evaluated in
// Paterson-Stockmeyer form (5 products), with X / 2^s scaled to
// ||.||_1 <= 1/4: truncation (1/4)^11 / 11! = 6e-15 relative.  Workspace
// kept between calls.  Against Eigen's Pade exp(): the planetary
// monodromy's stability 17-19 % faster (16 x 16 pieces).
class MatrixExponential {
 public:
  // out = exp(x); a non-finite x gives NaN.
  void operator()(const Eigen::MatrixXd& x, Eigen::MatrixXd& out);

 private:
  Eigen::MatrixXd y_, y2_, y3_, y4_, a_, t_;
};

}  // namespace pg
