// Internal to the rig refinement: the variance components of a rig with
// robot-pose corrections (refine/internal/rig_problem.h corrections()).
//
// Groups: the corners (px), the priors' rotation rows and their
// translation rows. At the current solution, per group, the whitened sum of
// squares ss_k and the redundancy r_k = n_k - tr(N^-1 N_k), N = J^T J over
// the free parameters (Foerstner's estimate, as the single-camera
// refinement's variance-component estimation): sigma_k <- sigma_k
// sqrt(ss_k / r_k).
#ifndef HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_
#define HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_

#include <ceres/ceres.h>

#include "refine/internal/rig_problem.h"

namespace handeye {
namespace internal {

struct RigGroups {
  double ss[3] = {};          // pixel, robot rotation, robot translation
  double redundancy[3] = {};
  int rows[3] = {};
};

// False when the Jacobian cannot be evaluated or N is singular.
bool RigGroupStatistics(const RigProblem& rp, ceres::Problem* problem,
                        RigGroups* groups);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_
