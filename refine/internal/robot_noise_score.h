// Internal to the refinement: the score (Lagrange-multiplier) test of the
// robot variance component at zero, from the pixel-only solution alone.
//
// Under the robot model the per-view corrections d_v ~ N(0, tau_k^2) (per
// component k) enter the whitened residuals of view v as C_v d_v, so the
// residuals' covariance is I + sum_k tau_k^2 C_vk C_vk^T. At tau = 0 (the
// pixel-only model, solved) the score of tau_k^2 is
//   U_k = 1/2 sum_v ( |C_vk^T e_v|^2 - tr(C_vk^T (I - H) C_vk) ),
// e the whitened residuals, H the hat matrix of the shared parameters (X,
// Y, ...), and its information, with the groups' own sigmas estimated,
//   I_k = 1/2 sum_v |C_vk^T C_vk|_F^2 - sum_g (1/2 sum_v |C_vk,g|_F^2)^2 /
//         (n_g / 2).
// z_k = U_k / sqrt(I_k) is N(0, 1) without robot noise; the statistic is
// sum_k max(z_k, 0)^2, asymptotically the likelihood-ratio statistic of
// the same test (one Jacobian evaluation instead of the robot model's fit).
#ifndef HANDEYE_REFINE_INTERNAL_ROBOT_NOISE_SCORE_H_
#define HANDEYE_REFINE_INTERNAL_ROBOT_NOISE_SCORE_H_

#include "core/dataset.h"
#include "refine/internal/refinement_problem.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// `solved`: the pixel-only problem at its final solution, `pixel_sigma` its
// a-posteriori corner sigma (px). `robot`: kJoints or kPose. Returns false
// when the statistic cannot be formed (then the robot model must be
// fitted to decide).
bool RobotNoiseScore(const Dataset& dataset, const RefineOptions& options,
                     const RefinementProblem& solved, double pixel_sigma,
                     RobotNoise robot, double* statistic);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_ROBOT_NOISE_SCORE_H_
