// Internal to the refinement: one run of the refinement sequence for one
// noise model; Refine (refinement.cc) chooses the model and calls it.
#ifndef HANDEYE_REFINE_INTERNAL_REFINEMENT_PIPELINE_H_
#define HANDEYE_REFINE_INTERNAL_REFINEMENT_PIPELINE_H_

#include "core/dataset.h"
#include "refine/internal/sandwich_covariance.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

struct RunConfig {
  // The starting sigma of the robot groups (> 0 turns the corrections on).
  double joint = 0.0, rotation = 0.0, translation = 0.0;
  // Estimate the robot component (else it stays fixed at the sigma above).
  bool estimate_robot = false;
  // Also fit the pixel-only model on the same observations and put the
  // likelihood-ratio statistic in summary->robot_noise_lr.
  bool likelihood_ratio = false;
  // kJoints | kPose: after the solve, the score test of that robot
  // component at zero (refine/internal/robot_noise_score.h) into *score,
  // -1 when it cannot be formed. Only for runs without a robot component.
  RobotNoise score_model = RobotNoise::kNone;
  double* score = nullptr;
  // Usable: the covariance of this run's answer is the sandwich under that
  // robot model (refine/internal/sandwich_covariance.h), for a pixel-only
  // run.
  RobotModelSigmas sandwich;
  // With `sandwich` usable: the held-out comparison of the pixel-only and
  // the robot model's weights (refine/internal/sandwich_covariance.h) into
  // *held_out, its `views` 0 when it cannot be formed.
  HeldOutComparison* held_out = nullptr;
};

// Fills *summary and *result afresh (summary->seconds, noise_model and
// noise_reason are left to the caller); false as Refine.
bool RunPipeline(const Dataset& dataset, const RefineInput& initial,
                 const RefineOptions& options, const RunConfig& config,
                 RefineResult* result, RefineSummary* summary);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_REFINEMENT_PIPELINE_H_
