#include "refine/internal/outlier_rejection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/internal/outlier_thresholds.h"

namespace handeye {
namespace internal {

void RejectCornerOutliers(const RefineOptions& options, RefinementProblem* rp,
                    RefineSummary* summary) {
  const double k = options.outlier_k;
  std::vector<double> all;
  std::vector<std::vector<double>> per_view(rp->views().size());
  for (size_t v = 0; v < rp->views().size(); ++v) {
    const View& view = rp->views()[v];
    if (!view.kept || view.pose_only) continue;
    for (const CornerTerm& c : view.corners) {
      if (!c.kept) continue;
      const double r = rp->CornerResidualPx(view, c);
      per_view[v].push_back(r);
      all.push_back(r);
    }
  }
  if (all.empty()) return;
  const CornerThreshold corner = CornerOutlierThreshold(
      all, k, options.min_rejection_px);
  std::vector<double> view_medians;
  for (const auto& r : per_view) {
    if (!r.empty()) view_medians.push_back(Median(r));
  }
  const ViewThreshold view_threshold =
      ViewOutlierThreshold(view_medians, k, options.min_rejection_px);

  for (size_t v = 0; v < rp->views().size(); ++v) {
    View& view = rp->mutable_views()[v];
    if (!view.kept || view.pose_only || per_view[v].empty()) continue;
    const double median = Median(per_view[v]);
    if (median > view_threshold.threshold) {
      view.kept = false;
      view.reason = ViewOutlierReason(median, k, view_threshold);
      summary->rejected_views.push_back({view.id, view.reason});
      continue;
    }
    int kept = 0;
    size_t i = 0;
    for (CornerTerm& c : view.corners) {
      if (!c.kept) continue;
      const double r = per_view[v][i++];
      if (r > corner.threshold) {
        c.kept = false;
        summary->rejected_corners.push_back(
            {view.id, c.id, r, CornerOutlierReason(r, k, corner)});
      } else {
        ++kept;
      }
    }
    if (kept < options.min_corners_per_view) {
      view.kept = false;
      view.reason = "too few corners left after outlier rejection";
      summary->rejected_views.push_back({view.id, view.reason});
    }
  }
}

void RejectPoseOutliers(const RefineOptions& options, RefinementProblem* rp,
                        RefineSummary* summary) {
  const double k = options.outlier_k;
  std::vector<int> index;
  std::vector<double> rotations, translations;
  for (size_t v = 0; v < rp->views().size(); ++v) {
    const View& view = rp->views()[v];
    if (!view.kept || !view.pose_only) continue;
    double rotation = 0.0, translation = 0.0;
    rp->PoseResidual(view, &rotation, &translation);
    index.push_back(static_cast<int>(v));
    rotations.push_back(rotation * kRadToDeg);
    translations.push_back(translation * 1e3);
  }
  if (index.size() < 3) return;
  // The median norm of a 3-D Gaussian residual with sigma s per axis is
  // 1.538 s; as for the corners, the limit is k sqrt(3) s.
  auto threshold = [&](const std::vector<double>& x, double floor,
                       double* sigma) {
    *sigma = Median(x) / 1.538;
    return std::max(k * std::sqrt(3.0) * *sigma, floor);
  };
  double rs = 0, ts = 0;
  const double rotation_limit =
      threshold(rotations, options.min_rejection_deg, &rs);
  const double translation_limit =
      threshold(translations, options.min_rejection_mm, &ts);
  for (size_t i = 0; i < index.size(); ++i) {
    char buffer[192];
    if (rotations[i] > rotation_limit) {
      std::snprintf(buffer, sizeof(buffer),
                    "outlier pose pair: rotation residual %.3g deg > %.3g "
                    "deg (k %.3g x sigma %.3g x sqrt 3)",
                    rotations[i], rotation_limit, k, rs);
    } else if (translations[i] > translation_limit) {
      std::snprintf(buffer, sizeof(buffer),
                    "outlier pose pair: translation residual %.3g mm > %.3g "
                    "mm (k %.3g x sigma %.3g x sqrt 3)",
                    translations[i], translation_limit, k, ts);
    } else {
      continue;
    }
    View& view = rp->mutable_views()[index[i]];
    view.kept = false;
    view.reason = buffer;
    summary->rejected_views.push_back({view.id, buffer});
  }
}

}  // namespace internal
}  // namespace handeye
