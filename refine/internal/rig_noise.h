// Internal to the rig refinement: robot_noise auto's two statistics on a
// rig (the choice itself is refine/internal/model_choice.h, the variance
// components refine/internal/noise_estimation.h, both shared with the
// single camera).
//
// The score statistic of the candidate's component(s) at zero from the
// pixel-only solution (refine/internal/robot_noise_score.h, a "view" there
// being every camera's view of one sample, which share one correction).
// -2 log L of the pixel-only model on the same observations as a
// correction model: NullLikelihood of the refit with the robot poses as
// measured, n log(SS / n) + n, SS the corners' sum of squares in px^2 over
// their n coordinates (the limit of the model's value as the robot sigmas
// go to zero, the pixel sigma at its maximum-likelihood value).
#ifndef HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_
#define HANDEYE_REFINE_INTERNAL_RIG_NOISE_H_

#include "refine/internal/rig_problem.h"

namespace handeye {
namespace internal {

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
