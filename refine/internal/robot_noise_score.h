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
//
// A "view" here is any group of residual blocks that share one correction
// block: one camera's view of a sample (the single-camera refinement), or
// every camera's view of one robot pose (a rig, refine/rig_refinement.h).
#ifndef HANDEYE_REFINE_INTERNAL_ROBOT_NOISE_SCORE_H_
#define HANDEYE_REFINE_INTERNAL_ROBOT_NOISE_SCORE_H_

#include <vector>

#include <ceres/problem.h>

#include "core/dataset.h"
#include "refine/internal/refinement_problem.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// The rows of a problem the statistic is formed from: `residual_blocks` in
// order, and per residual row its group (an observation group, or the robot
// component of a correction prior's row) and whether it is a prior row.
// Every row touches at most one correction block; each correction block
// has exactly as many prior rows as its tangent size.
struct ScoreRows {
  std::vector<ceres::ResidualBlockId> residual_blocks;
  std::vector<int> row_group;
  std::vector<bool> row_prior;
};

// The statistic of `problem`, built at the pixel-only solution with every
// observation row whitened by its group's sigma and the corrections free
// (at zero) with their priors: the shared parameters are all its free
// blocks that are not in `corrections`. False when it cannot be formed.
bool CorrectionScore(ceres::Problem* problem,
                     const std::vector<double*>& corrections,
                     const ScoreRows& rows, double* statistic);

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
