// Internal to the refinement: the rejection between the robust and the
// plain solve of one camera's problem (refine/internal/refinement_pipeline.cc),
// with the thresholds of refine/internal/outlier_thresholds.h.
#ifndef HANDEYE_REFINE_INTERNAL_OUTLIER_REJECTION_H_
#define HANDEYE_REFINE_INTERNAL_OUTLIER_REJECTION_H_

#include <functional>

#include "refine/internal/refinement_problem.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// Corners above the corner threshold are dropped, and views whose median
// corner residual is above the view threshold (or that keep fewer than
// options.min_corners_per_view corners) are rejected; each is listed in
// summary with its reason.
void RejectCornerOutliers(const RefineOptions& options, RefinementProblem* rp,
                          RefineSummary* summary);

// Pose-only samples whose rotation or translation residual norm is above
// k sqrt(3) sigma are rejected, sigma per axis from the median norm over
// the kept pose-only samples (median / 1.538, a 3-D Gaussian's median
// norm), the limit floored by options.min_rejection_deg / _mm. Iterated to
// its fixed point: after a round that changes the rejected set, `solve`
// re-solves rp's problem on what is kept, and the next round judges every
// pose-only sample (a rejected one may come back) with sigma from the new
// kept set; it stops when a round rejects the same set (at most 10
// rounds). So a gross pair does not shield the others: the set rejected
// with it is the set rejected without it, plus it. Each rejection is
// listed in summary->rejected_views with its reason. Fewer than 3
// pose-only samples, or a round that would keep fewer than 3: none is
// rejected. False when `solve` fails.
bool RejectPoseOutliers(const RefineOptions& options,
                        const std::function<bool()>& solve,
                        RefinementProblem* rp, RefineSummary* summary);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_OUTLIER_REJECTION_H_
