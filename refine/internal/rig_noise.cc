#include "refine/internal/rig_noise.h"

#include <cmath>
#include <vector>

#include "refine/internal/refinement_problem.h"
#include "refine/internal/robot_noise_score.h"

namespace handeye {
namespace internal {

bool RigRobotNoiseScore(const RigProblem& solved, RobotNoise model,
                        double pixel_sigma, double* statistic) {
  *statistic = 0.0;
  if (!(pixel_sigma > 0.0) || solved.corrections() ||
      solved.has_pose_only() ||
      (model == RobotNoise::kJoints && !solved.joints_available()) ||
      (model != RobotNoise::kJoints && model != RobotNoise::kPose)) {
    return false;
  }
  // The corrections free at zero with unit priors (the statistic does not
  // depend on the priors' scale).
  RigProblem rp = solved;
  rp.SetCorrections(model, 1.0, 1.0);
  rp.set_sigma(kPixelGroup, pixel_sigma);
  rp.set_sigma(kRobotRotationGroup, 1.0);
  rp.set_sigma(kRobotTranslationGroup, 1.0);
  rp.set_sigma(kRobotJointGroup, 1.0);
  ceres::Problem problem;
  rp.Build(/*robust=*/false, &problem);
  ScoreRows rows;
  for (const auto& [id, kind] : rp.tags()) {
    rows.residual_blocks.push_back(id);
    if (kind == kCornerBlock) {
      rows.row_group.insert(rows.row_group.end(), 2, kPixelGroup);
      rows.row_prior.insert(rows.row_prior.end(), 2, false);
    } else if (kind == kPosePriorBlock) {
      rows.row_group.insert(rows.row_group.end(), 3, kRobotRotationGroup);
      rows.row_group.insert(rows.row_group.end(), 3, kRobotTranslationGroup);
      rows.row_prior.insert(rows.row_prior.end(), 6, true);
    } else {
      const int n =
          problem.GetCostFunctionForResidualBlock(id)->num_residuals();
      rows.row_group.insert(rows.row_group.end(), n, kRobotJointGroup);
      rows.row_prior.insert(rows.row_prior.end(), n, true);
    }
  }
  return CorrectionScore(&problem, rp.SampleBlocks(), rows, statistic);
}

bool RigPixelOnlyLikelihood(const RigProblem& rp, double* value) {
  RigProblem null_model = rp;
  null_model.SetCorrections(RobotNoise::kNone, 0.0, 0.0);
  ceres::Problem problem;
  null_model.Build(/*robust=*/false, &problem);
  RigRefineSummary scratch;
  if (!null_model.Solve(&problem, &scratch)) return false;
  GroupStatistics statistics;
  if (!ComputeGroupStatistics(&problem, null_model.tags(),
                              null_model.SampleBlocks(), &statistics) ||
      statistics.rows[kPixelGroup] == 0 ||
      !(statistics.ss[kPixelGroup] > 0.0)) {
    return false;
  }
  NoiseConfig noise;
  noise.estimate[kPixelGroup] = true;
  double sigma[kNumGroups];
  for (int k = 0; k < kNumGroups; ++k) sigma[k] = null_model.sigma(Group(k));
  *value = NullLikelihood(sigma, noise, statistics);
  return true;
}

}  // namespace internal
}  // namespace handeye
