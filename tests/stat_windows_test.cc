// The window arithmetic of the Monte-Carlo tests: quantiles against printed
// table values, and windows that hold a right answer at their stated rate
// and refuse a covariance off by a factor in either direction.
#include "tests/stat_windows.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace handeye {
namespace testing {
namespace {

TEST(StatWindowsTest, QuantilesMatchTheTables) {
  // Abramowitz & Stegun 26.2 and 26.4 (five significant digits).
  EXPECT_NEAR(NormalQuantile(0.975), 1.95996, 1e-5);
  EXPECT_NEAR(NormalQuantile(0.9995), 3.29053, 1e-5);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.84146, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 1), 10.8276, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 10), 20.4832, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 10), 3.24697, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.99, 100), 135.807, 1e-2);
  EXPECT_NEAR(ChiSquareQuantile(0.01, 100), 70.0649, 1e-2);
  // chi2(2) is exponential with mean 2: the quantile is -2 ln(1 - p).
  for (double p : {1e-4, 0.3, 0.9, 0.9995}) {
    EXPECT_NEAR(ChiSquareQuantile(p, 2), -2.0 * std::log1p(-p), 1e-9) << p;
  }
  // Large degrees of freedom: Wilson-Hilferty is good to ~1e-4 there.
  const double dof = 1200.0, z = NormalQuantile(1.0 - 5e-4);
  const double c = 2.0 / (9.0 * dof);
  const double wilson_hilferty = dof * std::pow(1.0 - c + z * std::sqrt(c), 3);
  EXPECT_NEAR(ChiSquareQuantile(1.0 - 5e-4, dof) / wilson_hilferty, 1.0, 2e-4);
}

TEST(StatWindowsTest, BinomialWindowHoldsItsTails) {
  // n = 10, p = 1/2: P(X <= 1) = 11/1024 > 0.005, P(X = 0) = 1/1024.
  const Window w = BinomialCountWindow(10, 0.5, 0.01);
  EXPECT_EQ(w.lo, 1.0);
  EXPECT_EQ(w.hi, 9.0);
  const Window sure = BinomialCountWindow(20, 1.0, 1e-3);
  EXPECT_EQ(sure.lo, 20.0);
  EXPECT_EQ(sure.hi, 20.0);
}

// Mean NEES of `trials` 12-dimensional errors drawn with covariance
// scale * I, judged against the identity.
double MeanNees(int trials, double scale) {
  double sum = 0.0;
  for (int t = 0; t < trials; ++t) {
    for (int i = 0; i < 12; ++i) {
      const double e = Gaussian(std::sqrt(scale));
      sum += e * e;
    }
  }
  return sum / trials;
}

TEST(StatWindowsTest, NeesWindowFalseAlarmsAtItsRateAndIsTwoSided) {
  // At alpha = 0.05 the false alarms of 400 repetitions are binomial
  // (400, 0.05) and must fall in that window at 1e-3.
  constexpr int kRepetitions = 400, kTrials = 25;
  const Window w = MeanChiSquareWindow(12, kTrials, 0.05);
  int alarms = 0;
  for (int r = 0; r < kRepetitions; ++r) {
    alarms += !w.Contains(MeanNees(kTrials, 1.0));
  }
  EXPECT_TRUE(BinomialCountWindow(kRepetitions, 0.05).Contains(alarms))
      << alarms;
  // The trial counts of the tests (the sanitizer's 12 up to 300): a
  // covariance 1.6 times too small or too large is outside the window, and
  // from 60 trials on, so is the mean NEES actually drawn.
  for (int trials : {12, 25, 60, 100, 300}) {
    const Window tight = MeanChiSquareWindow(12, trials);
    EXPECT_TRUE(tight.Contains(12.0)) << trials;
    EXPECT_LT(tight.hi, 1.6 * 12.0) << trials << " " << tight;
    EXPECT_GT(tight.lo, 12.0 / 1.6) << trials << " " << tight;
    if (trials < 60) continue;
    EXPECT_FALSE(tight.Contains(MeanNees(trials, 1.6))) << trials;
    EXPECT_FALSE(tight.Contains(MeanNees(trials, 1.0 / 1.6))) << trials;
  }
}

TEST(StatWindowsTest, RmseRatioWindowIsTheSquareRoot) {
  const Window mean = MeanChiSquareWindow(1, 100, 1e-3);
  const Window rmse = RmseRatioWindow(100, 1e-3);
  EXPECT_DOUBLE_EQ(rmse.lo * rmse.lo, mean.lo);
  EXPECT_DOUBLE_EQ(rmse.hi * rmse.hi, mean.hi);
  EXPECT_LT(rmse.lo, 1.0);
  EXPECT_GT(rmse.hi, 1.0);
}

}  // namespace
}  // namespace testing
}  // namespace handeye
