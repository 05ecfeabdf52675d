// The sequence of one refinement run for one noise model (see
// refinement.h): identifiability, robust solve, rejection, the final solve
// with the variance components, the statistics and the covariance.
#include "refine/internal/refinement_pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/statistics.h"
#include "refine/internal/identifiability.h"
#include "refine/internal/held_directions.h"
#include "refine/internal/leave_one_out_steps.h"
#include "refine/internal/noise_estimation.h"
#include "refine/internal/outlier_rejection.h"
#include "refine/internal/problem_size.h"
#include "refine/internal/refinement_stages.h"
#include "refine/internal/robot_noise_score.h"

namespace handeye {
namespace internal {

namespace {

// The relative cost change at which the first (robust) solve stops.
constexpr double kRobustFunctionTolerance = 1e-6;

// Identifiability at the start, on the problem without its loss (a view's
// corners are one residual block, so building it costs little): parameters
// the data cannot separate are fixed and reported. False (summary failed)
// when the check fails or a pose is among them.
bool FixUnidentifiable(const RefineOptions& options, RefinementProblem* rp,
                       RefineSummary* summary) {
  std::string error;
  if (!HoldUndetermined(options, rp, summary)) return false;
  ceres::Problem plain;
  rp->Build(/*robust=*/false, &plain);
  IdentifiabilityOptions identifiability;
  identifiability.tolerance = options.identifiability_tolerance;
  std::vector<UnidentifiableParameter> unidentifiable;
  const std::vector<LabeledBlock> blocks = rp->Labels();
  if (!FindUnidentifiableParameters(&plain, blocks, identifiability,
                                    &unidentifiable, &error)) {
    return Fail(RefineStatus::kFailed, error, summary);
  }
  for (const UnidentifiableParameter& p : unidentifiable) {
    if (blocks[p.block].kind == LabeledBlock::Kind::kPose) {
      return Fail(RefineStatus::kDegenerate,
                  "the data do not determine " + p.name + ": " + p.reason +
                      " (degenerate motion?)",
                  summary);
    }
    rp->FixCoordinate(blocks[p.block], p.coordinate);
    summary->fixed.push_back({p.name, p.reason});
  }
  return true;
}

// The groups a run estimates: the robot's when asked, the pose-only
// samples' unless fixed by the options, and the corners' along with them.
NoiseConfig EstimatedGroups(const RefineOptions& options,
                            const RunConfig& config,
                            const RefinementProblem& rp) {
  NoiseConfig noise;
  if (config.estimate_robot) {
    noise.estimate[kRobotJointGroup] = rp.joint_corrections();
    noise.estimate[kRobotRotationGroup] = rp.pose_corrections();
    noise.estimate[kRobotTranslationGroup] = rp.pose_corrections();
  }
  if (options.estimate_pose_sigma && rp.has_pose_only()) {
    noise.estimate[kPoseRotationGroup] = true;
    noise.estimate[kPoseTranslationGroup] = true;
  }
  noise.estimate[kPixelGroup] = noise.any() &&
                                options.known_pixel_sigma <= 0.0 &&
                                options.estimate_pixel_sigma;
  return noise;
}

// The first solve, with the robust loss (the corners whitened by the known
// pixel sigma when they are weighed against other terms). When a plain
// solve follows (robust || reject), this one only finds the outliers and
// the start of that solve, which brings the answer to the options'
// tolerance: it stops at a relative cost change of
// kRobustFunctionTolerance. Not with variance components (`vce`): their
// iteration stops at its own tolerance, so its answer would move with the
// start (by ~1e-3 in leave-one-out folds). False on a solver failure.
bool RobustSolve(const RefineOptions& options, bool vce, bool weigh_corners,
                 RefinementProblem* rp, RefineSummary* summary,
                 std::string* termination) {
  const bool robust = options.loss != LossType::kNone;
  const bool reject = options.outlier_k > 0.0;
  if (weigh_corners && options.known_pixel_sigma > 0.0 &&
      rp->corner_sigma() != options.known_pixel_sigma) {
    rp->set_corner_sigma(options.known_pixel_sigma);
  }
  ceres::Problem first;
  rp->Build(robust, &first);
  RefineOptions first_options = options;
  if ((robust || reject) && !vce) {
    first_options.function_tolerance =
        std::max(options.function_tolerance, kRobustFunctionTolerance);
  }
  return Solve(first_options, &first, rp->NuisanceBlocks(), summary,
               termination);
}

// After the final solve: the residual statistics, sigma_hat and the
// components, the score test (when asked), the result and its status, the
// covariance (one-step leave-one-out, the held values' check) and, for a
// pixel-only run under a robot model, the held-out comparison and the
// sandwich.
void FinishRun(const Dataset& dataset, const RefineOptions& options,
               const RunConfig& config, const NoiseConfig& noise, bool vce,
               bool weigh_corners, GroupStatistics* statistics,
               RefinementProblem* rp, ceres::Problem* problem,
               RefineResult* result, RefineSummary* summary) {
  // Residual statistics, sigma_hat and the components.
  const int dof = FillStatistics(options, noise, vce, weigh_corners,
                                 statistics, rp, problem, summary);
  for (const FixedParameter& f : rp->OptionFixed()) summary->fixed.push_back(f);
  if (config.score != nullptr) {
    *config.score = -1.0;
    double score = 0.0;
    if (config.score_model != RobotNoise::kNone && !rp->has_priors() &&
        RobotNoiseScore(dataset, options, *rp, summary->sigma_px,
                        config.score_model, &score)) {
      *config.score = score;
    }
  }

  rp->FillResult(result);
  summary->status = summary->termination == "NO_CONVERGENCE"
                        ? RefineStatus::kNoConvergence
                        : RefineStatus::kOk;
  summary->message = summary->status == RefineStatus::kOk
                         ? "converged"
                         : "iteration limit reached";

  FinishCovariance(options, vce, dof, rp, problem, result, summary);
  CheckHeldValues(CovarianceScale(options, vce, *rp, *summary), rp, summary);
  if (config.sandwich.usable() && config.held_out != nullptr &&
      !CompareHeldOut(dataset, options, *rp, config.sandwich,
                      config.held_out)) {
    config.held_out->views = 0;
  }
  if (config.sandwich.usable() && options.compute_covariance &&
      result->covariance.ok()) {
    SandwichCovariance(dataset, options, *rp, config.sandwich,
                       &result->covariance);
  }
}

}  // namespace

bool RunPipeline(const Dataset& dataset, const RefineInput& initial,
                 const RefineOptions& options, const RunConfig& config,
                 RefineResult* result, RefineSummary* summary) {
  *summary = RefineSummary();
  *result = RefineResult();
  std::string error;
  RefinementProblem rp(dataset, options);
  rp.set_sigma(kRobotJointGroup, config.joint);
  rp.set_sigma(kRobotRotationGroup, config.rotation);
  rp.set_sigma(kRobotTranslationGroup, config.translation);
  if (!rp.Initialize(initial, summary, &error) ||
      !rp.HoldValues(options.held_values, &error)) {
    return Fail(RefineStatus::kInvalidInput, error, summary);
  }
  summary->held = rp.UserHeldRecords();
  if (rp.NumKeptViews() < 3) {
    return Fail(RefineStatus::kDegenerate,
                "too few usable views (" + std::to_string(rp.NumKeptViews()) +
                    "); at least 3 are needed",
                summary);
  }

  // Initial RMS over every corner, at the start.
  summary->initial_rms_px = rp.CornerRms(nullptr);

  const bool robust = options.loss != LossType::kNone;
  const bool reject = options.outlier_k > 0.0;

  if (options.check_identifiability &&
      !FixUnidentifiable(options, &rp, summary)) {
    return false;
  }
  const NoiseConfig noise = EstimatedGroups(options, config, rp);
  const bool vce = noise.any();

  // Robust solve, rejection, plain least-squares solve.
  std::string termination;
  auto solve = [&](ceres::Problem* problem) {
    return Solve(options, problem, rp.NuisanceBlocks(), summary,
                 &termination);
  };
  // With prior terms the corners' whitening sigma sets their weight against
  // the priors, so it must be their actual noise: the known one, or the
  // estimate below.
  const bool weigh_corners = (rp.has_priors() || vce) && rp.has_corners();
  const bool estimate_sigma = weigh_corners &&
                              options.known_pixel_sigma <= 0.0 &&
                              options.estimate_pixel_sigma;
  if (!RobustSolve(options, vce, weigh_corners, &rp, summary, &termination)) {
    return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                summary);
  }
  if (reject) {
    RejectCornerOutliers(options, &rp, summary);
    const std::function<bool()> resolve = [&] {
      return RobustSolve(options, vce, weigh_corners, &rp, summary,
                         &termination);
    };
    if (!RejectPoseOutliers(options, resolve, &rp, summary)) {
      return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                  summary);
    }
  }
  if (rp.NumKeptViews() < 3) {
    return Fail(RefineStatus::kDegenerate,
                "too few views left after outlier rejection", summary);
  }
  auto problem = std::make_unique<ceres::Problem>();
  rp.Build(/*robust=*/false, problem.get());
  bool solve_again = robust || reject;
  GroupStatistics statistics;
  if (vce) {
    if (!EstimateNoiseModel(options, config, noise, solve, &termination, &rp,
                            &problem, &statistics, summary)) {
      return false;
    }
    solve_again = false;
  } else if (estimate_sigma) {
    bool solved = false;
    if (!ReweightCorners(options, solve, termination, &rp, &problem, &solved,
                         summary)) {
      return false;
    }
    solve_again &= !solved;
  }
  if (solve_again && !solve(problem.get())) {
    return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                summary);
  }
  summary->termination = termination;
  FinishRun(dataset, options, config, noise, vce, weigh_corners, &statistics,
            &rp, problem.get(), result, summary);
  return true;
}

}  // namespace internal
}  // namespace handeye
