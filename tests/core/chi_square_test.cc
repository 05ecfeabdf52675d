// core/chi_square.h against closed forms and tabulated quantiles.
#include "core/chi_square.h"

#include <cmath>

#include <gtest/gtest.h>

namespace handeye {
namespace {

TEST(ChiSquareTest, ClosedForms) {
  // dof 2: exp(-x / 2); dof 1: erfc(sqrt(x / 2)); dof 4: (1 + x/2) e^(-x/2).
  for (double x : {0.01, 0.5, 2.0, 10.0, 40.0, 200.0}) {
    EXPECT_NEAR(ChiSquareSurvival(x, 2) / std::exp(-0.5 * x), 1.0, 1e-12) << x;
    EXPECT_NEAR(ChiSquareSurvival(x, 1) / std::erfc(std::sqrt(0.5 * x)), 1.0,
                1e-10)
        << x;
    EXPECT_NEAR(ChiSquareSurvival(x, 4) / ((1 + 0.5 * x) * std::exp(-0.5 * x)),
                1.0, 1e-12)
        << x;
  }
  EXPECT_EQ(ChiSquareSurvival(0.0, 12), 1.0);
  EXPECT_EQ(ChiSquareSurvival(-1.0, 12), 1.0);
}

TEST(ChiSquareTest, TabulatedQuantiles) {
  // NIST/SEMATECH upper critical values.
  EXPECT_NEAR(ChiSquareSurvival(32.909, 12), 1e-3, 1e-6);
  EXPECT_NEAR(ChiSquareSurvival(21.026, 12), 0.05, 1e-5);
  EXPECT_NEAR(ChiSquareSurvival(12.592, 6), 0.05, 1e-5);
  EXPECT_NEAR(ChiSquareSurvival(124.342, 100), 0.05, 1e-5);
  // A large dof (the residual test): the median is ~dof (1 - 2/(9 dof))^3.
  const double dof = 1620;
  EXPECT_NEAR(ChiSquareSurvival(dof * std::pow(1 - 2 / (9 * dof), 3), dof),
              0.5, 1e-4);
}

TEST(ChiSquareTest, UpperQuantilesInvertTheTail) {
  // Closed forms: dof 2 has Q = exp(-x/2), so x = -2 log(alpha); dof 1 has
  // Q = erfc(sqrt(x/2)).
  for (double alpha : {0.5, 0.05, 1e-3, 1e-9}) {
    EXPECT_NEAR(ChiSquareUpperQuantile(alpha, 2), -2.0 * std::log(alpha),
                1e-9 * -std::log(alpha))
        << alpha;
    const double x = ChiSquareUpperQuantile(alpha, 1);
    EXPECT_NEAR(std::erfc(std::sqrt(0.5 * x)) / alpha, 1.0, 1e-9) << alpha;
  }
  // NIST/SEMATECH upper critical values at 1e-3.
  EXPECT_NEAR(ChiSquareUpperQuantile(1e-3, 1), 10.828, 1e-3);
  EXPECT_NEAR(ChiSquareUpperQuantile(1e-3, 5), 20.515, 1e-3);
  EXPECT_NEAR(ChiSquareUpperQuantile(1e-3, 12), 32.909, 1e-3);
  EXPECT_NEAR(ChiSquareUpperQuantile(0.05, 100), 124.342, 1e-3);
}

}  // namespace
}  // namespace handeye
