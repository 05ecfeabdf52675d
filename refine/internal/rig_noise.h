// Internal to the rig refinement: the variance components of a rig with
// robot-pose corrections (refine/internal/rig_problem.h corrections()), and
// the model choice of robot_noise auto on a rig.
//
// Groups: the corners (px), the pose priors' rotation rows and their
// translation rows, the joint priors' rows. At the current solution, per group, the whitened sum of
// squares ss_k and the redundancy r_k = n_k - tr(N^-1 N_k), N = J^T J over
// the free parameters (Foerstner's estimate, as the single-camera
// refinement's variance-component estimation): sigma_k <- sigma_k
// sqrt(ss_k / r_k).
//
// The choice (the single-camera refinement's, refine/noise_model.h): the
// candidate is the joint model when every sample has the robot's joints,
// else the pose model; the score statistic of its component(s) at zero
// from the pixel-only solution (refine/internal/robot_noise_score.h, a "view" there being every
// camera's view of one sample, which share one correction); above
// kRobotNoiseScoreThreshold the candidate is fitted and kept when
// -2 log(L_none / L_model) > kRobotNoiseLrThreshold. -2 log L of the
// model is log det of the samples' correction blocks of N plus, per group,
// n_k log sigma_k^2 + ss_k (the corrections integrated out); that of the
// pixel-only model on the same observations n log(SS / n) + n, SS the
// corners' sum of squares in px^2 over their n coordinates (the limit of
// the model's value as the robot sigmas go to zero, the pixel sigma
// at its maximum-likelihood value).
#ifndef HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_
#define HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_

#include <ceres/ceres.h>

#include "refine/internal/rig_problem.h"

namespace handeye {
namespace internal {

// Pixel, robot rotation, robot translation, robot joint.
inline constexpr int kRigGroups = 4;
struct RigGroups {
  double ss[kRigGroups] = {};
  double redundancy[kRigGroups] = {};
  int rows[kRigGroups] = {};
  double log_det_nuisance = 0.0;  // log det of the sample blocks of N
  // -2 log L at the whitening sigmas (px, rad, m, rad).
  double MinusTwoLogLikelihood(const double sigma[kRigGroups]) const;
};

// False when the Jacobian cannot be evaluated or N is singular.
bool RigGroupStatistics(RigProblem& rp, ceres::Problem* problem,
                        RigGroups* groups);

// The score statistic of the `model` (kPose or kJoints) component at zero,
// from `solved` (the pixel-only rig at its solution) with the corners
// whitened by `pixel_sigma` (px, its a-posteriori sigma). False when it
// cannot be formed.
bool RigRobotNoiseScore(const RigProblem& solved, RobotNoise model,
                        double pixel_sigma, double* statistic);

// -2 log L of the pixel-only model on rp's kept observations, refitted
// from rp's solution with the robot poses as measured (rp is left
// unchanged). False on a solver failure.
bool RigPixelOnlyLikelihood(const RigProblem& rp, double* value);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_
