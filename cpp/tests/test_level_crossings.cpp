// The dead zone's level crossings (cpp/src/hbm/level_crossings.*, shared by
// the exact quadrature and the monodromy) against closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "../src/hbm/level_crossings.hpp"

namespace pg {
namespace {

// delta(phi) = A cos(k (phi - phi0)) as the coefficients c_p, p = -k..k.
Eigen::VectorXcd cosine(double A, int k, double phi0) {
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(2 * k + 1);
  c[2 * k] = 0.5 * A * std::polar(1.0, -k * phi0);
  c[0] = std::conj(c[2 * k]);
  return c;
}

std::vector<double> crossings_of(const Eigen::VectorXcd& c, int k, double b, int N) {
  Eigen::VectorXd v(N);
  for (int s = 0; s < N; ++s) v[s] = level_crossings::evaluate(c, k, 2.0 * M_PI * s / N);
  std::vector<double> cuts;
  level_crossings::append(c, k, b, v, &cuts);
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

// A cos(k (phi - phi0)) = +-b at k (phi - phi0) = +-alpha, +-(pi - alpha)
// (mod 2 pi), alpha = acos(b / A): 4 k crossings in [0, 2 pi), each to
// round-off (1e-14 of the period).
TEST(LevelCrossings, CrossingsOfACosineAreItsClosedForm) {
  for (const int k : {1, 3, 7}) {
    const double A = 2.5, b = 1.0, phi0 = 0.3;
    const double alpha = std::acos(b / A);
    std::vector<double> exact;
    for (int j = 0; j < k; ++j) {
      for (const double u : {alpha, -alpha, M_PI - alpha, alpha - M_PI}) {
        double phi = std::fmod(phi0 + (u + 2.0 * M_PI * j) / k, 2.0 * M_PI);
        if (phi < 0.0) phi += 2.0 * M_PI;
        exact.push_back(phi);
      }
    }
    std::sort(exact.begin(), exact.end());
    const std::vector<double> cuts = crossings_of(cosine(A, k, phi0), k, b, 16 * (k + 1));
    ASSERT_EQ(cuts.size(), exact.size()) << "k = " << k;
    for (size_t i = 0; i < cuts.size(); ++i) EXPECT_NEAR(cuts[i], exact[i], 1e-14) << "k = " << k;
  }
}

// Near tangency, A = b (1 + 1e-10): each of the 2 k crossings of +b pairs
// with one 2 sqrt(2e-10) / k apart (a dip across the level and back between
// two samples, found by the extremum search), the slope ~0 at both.  Every
// cut lies in [0, 2 pi) and has delta within round-off of the level.
TEST(LevelCrossings, NearTangentCrossingsAreFoundAndExact) {
  for (const int k : {1, 3}) {
    const double b = 1.0, A = b * (1.0 + 1e-10), phi0 = 0.3;
    const Eigen::VectorXcd c = cosine(A, k, phi0);
    const std::vector<double> cuts = crossings_of(c, k, b, 16 * (k + 1));
    EXPECT_EQ(cuts.size(), static_cast<size_t>(2 * k + 2 * k)) << "k = " << k;
    for (const double phi : cuts) {
      EXPECT_GE(phi, 0.0);
      EXPECT_LT(phi, 2.0 * M_PI);
      EXPECT_LE(std::abs(std::abs(level_crossings::evaluate(c, k, phi)) - b), 1e-14) << "k = " << k;
    }
  }
}

}  // namespace
}  // namespace pg
