#include "refine/internal/outlier_rejection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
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

namespace {

// Rounds of the pose-only rejection before it stops without a fixed point
// (a cycle; not seen in practice).
constexpr int kMaxPoseRejectionRounds = 10;

// One round: the pose-only samples `index` (views of rp) whose rotation or
// translation residual norm at rp's parameters is above k sqrt(3) sigma,
// sigma per axis from the median norm over those not in `rejected` (the
// kept ones, median / 1.538, a 3-D Gaussian's median norm), the limit
// floored by options.min_rejection_deg / _mm. Their reasons into *reasons.
std::vector<bool> PoseOutlierRound(const RefineOptions& options,
                                   const RefinementProblem& rp,
                                   const std::vector<int>& index,
                                   const std::vector<bool>& rejected,
                                   std::vector<std::string>* reasons) {
  const double k = options.outlier_k;
  std::vector<double> rotations, translations, kept_rot, kept_trans;
  for (size_t i = 0; i < index.size(); ++i) {
    double rotation = 0.0, translation = 0.0;
    rp.PoseResidual(rp.views()[index[i]], &rotation, &translation);
    rotations.push_back(rotation * kRadToDeg);
    translations.push_back(translation * 1e3);
    if (!rejected[i]) {
      kept_rot.push_back(rotations.back());
      kept_trans.push_back(translations.back());
    }
  }
  // As for the corners, the limit is k sqrt(3) s.
  auto threshold = [&](const std::vector<double>& x, double floor,
                       double* sigma) {
    *sigma = Median(x) / 1.538;
    return std::max(k * std::sqrt(3.0) * *sigma, floor);
  };
  double rs = 0, ts = 0;
  const double rotation_limit =
      threshold(kept_rot, options.min_rejection_deg, &rs);
  const double translation_limit =
      threshold(kept_trans, options.min_rejection_mm, &ts);
  std::vector<bool> out(index.size(), false);
  reasons->assign(index.size(), std::string());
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
    out[i] = true;
    (*reasons)[i] = buffer;
  }
  return out;
}

}  // namespace

bool RejectPoseOutliers(const RefineOptions& options,
                        const std::function<bool()>& solve,
                        RefinementProblem* rp, RefineSummary* summary) {
  std::vector<int> index;
  for (size_t v = 0; v < rp->views().size(); ++v) {
    const View& view = rp->views()[v];
    if (view.kept && view.pose_only) index.push_back(static_cast<int>(v));
  }
  if (index.size() < 3) return true;
  std::vector<bool> rejected(index.size(), false);
  std::vector<std::string> reasons;
  for (int round = 0; round < kMaxPoseRejectionRounds; ++round) {
    const std::vector<bool> next =
        PoseOutlierRound(options, *rp, index, rejected, &reasons);
    if (next == rejected) break;
    rejected = next;
    // Fewer than 3 kept: no rejection can be judged.
    if (std::count(rejected.begin(), rejected.end(), false) < 3) {
      rejected.assign(index.size(), false);
      break;
    }
    for (size_t i = 0; i < index.size(); ++i) {
      rp->mutable_views()[index[i]].kept = !rejected[i];
    }
    if (!solve()) return false;
  }
  for (size_t i = 0; i < index.size(); ++i) {
    View& view = rp->mutable_views()[index[i]];
    view.kept = !rejected[i];
    if (!rejected[i]) continue;
    view.reason = reasons[i];
    summary->rejected_views.push_back({view.id, view.reason});
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
