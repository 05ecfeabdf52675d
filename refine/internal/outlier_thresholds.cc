#include "refine/internal/outlier_thresholds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/statistics.h"

namespace handeye {
namespace internal {

CornerThreshold CornerOutlierThreshold(const std::vector<double>& norms,
                                       double k, double min_rejection_px) {
  CornerThreshold t;
  t.sigma = Median(norms) / std::sqrt(2.0 * std::log(2.0));
  t.threshold = std::max(k * std::sqrt(2.0) * t.sigma, min_rejection_px);
  return t;
}

ViewThreshold ViewOutlierThreshold(const std::vector<double>& view_medians,
                                   double k, double min_rejection_px) {
  ViewThreshold t;
  t.median = Median(view_medians);
  std::vector<double> deviations;
  for (double x : view_medians) deviations.push_back(std::abs(x - t.median));
  t.spread = std::max(
      {1.4826 * Median(deviations), 0.1 * t.median, min_rejection_px});
  t.threshold = t.median + k * t.spread;
  return t;
}

std::string CornerOutlierReason(double residual_px, double k,
                                const CornerThreshold& t) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer),
                "residual %.3g px > %.3g px (k %.3g x sigma %.3g x sqrt 2)",
                residual_px, t.threshold, k, t.sigma);
  return buffer;
}

std::string ViewOutlierReason(double view_median_px, double k,
                              const ViewThreshold& t) {
  char buffer[192];
  std::snprintf(buffer, sizeof(buffer),
                "outlier view: median residual %.3g px > %.3g px "
                "(median %.3g + %.3g x %.3g over views)",
                view_median_px, t.threshold, t.median, k, t.spread);
  return buffer;
}

}  // namespace internal
}  // namespace handeye
