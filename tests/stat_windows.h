// Acceptance windows of the Monte-Carlo tests, sized to the number of trials
// actually run: a statistic that has a known distribution when the code is
// right (a mean NEES, an RMSE over the Cramer-Rao sigma, a coverage count)
// is accepted in the two-sided interval that holds it with probability
// 1 - alpha. alpha, the false-alarm rate of one window, is kFalseAlarmRate
// unless a test says otherwise; a test that checks m windows at once
// (e.g. 12 components) gives each alpha / m (Bonferroni), so that the
// test as a whole false-alarms at most alpha.
//
// Quantiles: the normal by bisection of erfc, the chi-square by bisection
// of the regularised lower incomplete gamma function (series below a + 1,
// Lentz's continued fraction above), the binomial by summing its mass.
#ifndef HANDEYE_TESTS_STAT_WINDOWS_H_
#define HANDEYE_TESTS_STAT_WINDOWS_H_

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <string_view>
#include <vector>

namespace handeye {
namespace testing {

inline constexpr double kFalseAlarmRate = 1e-3;

// P(N(0, 1) <= x).
inline double NormalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

// x with P(N(0, 1) <= x) = p, 0 < p < 1.
inline double NormalQuantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (NormalCdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
inline double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // sum_n x^n / (a (a + 1) ... (a + n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < 1e-17 * std::abs(sum)) break;
    }
    return std::exp(log_prefix) * sum;
  }
  // Q(a, x) by the continued fraction 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a
  // - ...)), evaluated with the modified Lentz method.
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, f = d;
  for (int n = 1; n < 100000; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * f;
}

inline double ChiSquareCdf(double x, double dof) {
  return RegularizedGammaP(0.5 * dof, 0.5 * x);
}

// x with P(chi2(dof) <= x) = p, 0 < p < 1.
inline double ChiSquareQuantile(double p, double dof) {
  double lo = 0.0, hi = dof + 50.0 * std::sqrt(2.0 * dof) + 100.0;
  for (int i = 0; i < 300; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Window {
  double lo = 0.0;
  double hi = 0.0;
  bool Contains(double value) const { return value >= lo && value <= hi; }
};

inline std::ostream& operator<<(std::ostream& os, const Window& w) {
  return os << "[" << w.lo << ", " << w.hi << "]";
}

// The mean of `trials` independent chi2(dof) draws, e.g. the mean NEES
// e^T P^-1 e over `trials` trials of a dof-dimensional Gaussian error whose
// covariance is P: trials * mean is chi2(trials * dof).
inline Window MeanChiSquareWindow(int dof, int trials,
                                  double alpha = kFalseAlarmRate) {
  const double n = static_cast<double>(dof) * trials;
  return {ChiSquareQuantile(0.5 * alpha, n) / trials,
          ChiSquareQuantile(1.0 - 0.5 * alpha, n) / trials};
}

// RMSE / sigma of one component over `trials` independent N(0, sigma^2)
// errors: the square root of a mean of chi2(1) draws.
inline Window RmseRatioWindow(int trials, double alpha = kFalseAlarmRate) {
  const Window w = MeanChiSquareWindow(1, trials, alpha);
  return {std::sqrt(w.lo), std::sqrt(w.hi)};
}

// The number of successes among `n` independent trials that each succeed
// with probability p (e.g. errors within k of their sigma: p = 2 Phi(k) - 1):
// the counts [lo, hi] with P(X < lo) <= alpha / 2 and P(X > hi) <= alpha / 2.
inline Window BinomialCountWindow(int n, double p,
                                  double alpha = kFalseAlarmRate) {
  std::vector<double> pmf(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double log_choose = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) -
                              std::lgamma(n - k + 1.0);
    const double log_p = (k > 0 ? k * std::log(p) : 0.0) +
                         (n - k > 0 ? (n - k) * std::log1p(-p) : 0.0);
    pmf[k] = std::exp(log_choose + log_p);
  }
  int lo = 0;
  double below = 0.0;
  while (lo < n && below + pmf[lo] <= 0.5 * alpha) below += pmf[lo++];
  int hi = n;
  double above = 0.0;
  while (hi > 0 && above + pmf[hi] <= 0.5 * alpha) above += pmf[hi--];
  return {static_cast<double>(lo), static_cast<double>(hi)};
}

// HANDEYE_LONG_TESTS=1 (any value but empty or "0"): the Monte-Carlo tests
// run several scenes (seeds) and more trials.
inline bool LongTests() {
  const char* value = std::getenv("HANDEYE_LONG_TESTS");
  return value != nullptr && *value != '\0' && std::string_view(value) != "0";
}

// The scene seeds a Monte-Carlo test runs: `first` alone, or `first` and
// the next four in the long mode (each seed's windows at the test's alpha).
inline std::vector<uint64_t> MonteCarloSeeds(uint64_t first) {
  std::vector<uint64_t> seeds = {first};
  if (LongTests()) {
    for (uint64_t s = first + 1; s < first + 5; ++s) seeds.push_back(s);
  }
  return seeds;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_STAT_WINDOWS_H_
