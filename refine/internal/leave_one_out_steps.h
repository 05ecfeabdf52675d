// Internal to the refinement: the one-step leave-one-view-out estimates of
// the final solve (refinement.h, LeaveOneOutStep).
#ifndef HANDEYE_REFINE_INTERNAL_LEAVE_ONE_OUT_STEPS_H_
#define HANDEYE_REFINE_INTERNAL_LEAVE_ONE_OUT_STEPS_H_

#include <vector>

#include <ceres/problem.h>

#include "refine/internal/refinement_problem.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// `problem` is the last Build of `rp`, solved (no robust loss);
// `variance_scale` is sigma_hat^2 relative to the whitening. Fills one
// step per kept view (ok false for all when the problem has free per-view
// nuisance blocks or residuals without a view). The parameters of `rp` are
// left as they were.
//
// Cost: one evaluation of the Jacobian of every residual block, H_v and
// g_v accumulated per view from its rows, one Cholesky factor of H; then
// per view only dense work in the free parameters (n of them): the
// leverage from the symmetric eigenvalues of L^-1 H_v L^-T, a Cholesky
// factor and solve of (H - H_v), and the estimate read out at the stepped
// parameters.
// All views together are linear in the number of views.
void ComputeLeaveOneOutSteps(RefinementProblem* rp, ceres::Problem* problem,
                             double variance_scale,
                             std::vector<LeaveOneOutStep>* steps);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_LEAVE_ONE_OUT_STEPS_H_
