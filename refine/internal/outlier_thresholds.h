// Internal to the refinement: the outlier thresholds between the robust
// and the plain solve (refine/internal/outlier_rejection.cc), for one
// camera and a rig alike (a rig's view is one camera in one sample).
//   corner: k sqrt(2) sigma, sigma from the median corner residual norm
//     (the median norm of a 2-D Gaussian residual is sigma sqrt(2 ln 2)),
//     floored at min_rejection_px;
//   view: a view whose median residual is above median + k spread over the
//     views' medians, spread = max(1.4826 MAD, 0.1 median,
//     min_rejection_px).
#ifndef HANDEYE_REFINE_INTERNAL_OUTLIER_THRESHOLDS_H_
#define HANDEYE_REFINE_INTERNAL_OUTLIER_THRESHOLDS_H_

#include <string>
#include <vector>

namespace handeye {
namespace internal {

struct CornerThreshold {
  double sigma = 0.0;      // per-axis sigma from the median norm, px
  double threshold = 0.0;  // px
};

struct ViewThreshold {
  double median = 0.0;  // of the views' median residuals, px
  double spread = 0.0;  // px
  double threshold = 0.0;
};

// `norms`: every kept corner's residual norm (not empty).
CornerThreshold CornerOutlierThreshold(const std::vector<double>& norms,
                                       double k, double min_rejection_px);

// `view_medians`: each view's median corner residual norm (not empty).
ViewThreshold ViewOutlierThreshold(const std::vector<double>& view_medians,
                                   double k, double min_rejection_px);

// The reasons recorded for a rejected corner and a rejected view.
std::string CornerOutlierReason(double residual_px, double k,
                                const CornerThreshold& t);
std::string ViewOutlierReason(double view_median_px, double k,
                              const ViewThreshold& t);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_OUTLIER_THRESHOLDS_H_
