#include "core/chi_square.h"

#include <cmath>

#include <glog/logging.h>

namespace handeye {

double ChiSquareSurvival(double x, double dof) {
  CHECK_GT(dof, 0.0);
  if (!(x > 0.0)) return 1.0;
  if (std::isinf(x)) return 0.0;
  const double a = 0.5 * dof, z = 0.5 * x;
  const double log_prefix = a * std::log(z) - z - std::lgamma(a);
  if (z < a + 1.0) {
    // P(a, z) = e^(log_prefix) sum_n z^n / (a (a + 1) ... (a + n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= z / (a + n);
      sum += term;
      if (std::abs(term) < 1e-17 * std::abs(sum)) break;
    }
    return 1.0 - std::exp(log_prefix) * sum;
  }
  // Q(a, z) = e^(log_prefix) / (z + 1 - a - 1 (1 - a) / (z + 3 - a - ...)).
  constexpr double kTiny = 1e-300;
  double b = z + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, f = d;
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
  return std::exp(log_prefix) * f;
}

double ChiSquareUpperQuantile(double alpha, double dof) {
  CHECK(alpha > 0.0 && alpha < 1.0) << alpha;
  CHECK_GT(dof, 0.0);
  double lo = 0.0, hi = dof + 10.0;
  while (ChiSquareSurvival(hi, dof) > alpha) hi *= 2.0;
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareSurvival(mid, dof) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace handeye
