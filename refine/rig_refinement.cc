#include "refine/rig_refinement.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "core/rig.h"
#include "core/statistics.h"
#include "refine/internal/rig_derived.h"
#include "refine/internal/rig_problem.h"

namespace handeye {

bool RefineRig(const Dataset& dataset, const RigRefineInput& initial,
               const RefineOptions& options, RigRefineResult* result,
               RigRefineSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = RigRefineSummary();
  *result = RigRefineResult();
  std::string error;
  auto refuse = [&](const std::string& message) {
    summary->status = RefineStatus::kInvalidInput;
    summary->message = message;
    return false;
  };
  if (!options.IsValid(&error)) return refuse(error);
  if (options.refine_robot) {
    return refuse("refine_robot is not available for a camera rig");
  }
  if (options.robot_noise == RobotNoise::kJoints ||
      options.robot_noise == RobotNoise::kPose ||
      options.joint_correction_sigma_rad > 0.0 ||
      options.pose_correction_sigma_rad > 0.0 ||
      options.pose_correction_sigma_m > 0.0) {
    return refuse(
        "robot-noise estimation is not available for a camera rig (use "
        "robot_noise none)");
  }
  internal::RigProblem rp(dataset, options);
  if (!rp.Initialize(initial, &error)) return refuse(error);
  {
    const std::vector<double> norms = rp.KeptCornerNorms();
    summary->initial_rms_px = norms.empty() ? 0.0 : Rms(norms);
  }
  // Stage 1: robust.
  {
    ceres::Problem problem;
    rp.Build(true, &problem);
    if (!rp.Solve(&problem, summary)) {
      summary->status = RefineStatus::kFailed;
      summary->message = "the robust solve failed: " + summary->termination;
      return false;
    }
  }
  rp.RejectOutliers(summary);
  // Stage 2: plain least squares on what is kept, and the covariance.
  ceres::Problem problem;
  rp.Build(false, &problem);
  if (!rp.Solve(&problem, summary)) {
    summary->status = RefineStatus::kFailed;
    summary->message = "the final solve failed: " + summary->termination;
    return false;
  }
  double cost = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr,
                   nullptr);
  summary->num_residuals = problem.NumResiduals();
  summary->num_parameters = internal::RigProblem::NumFreeParameters(problem);
  const int dof = summary->num_residuals - summary->num_parameters;
  if (dof <= 0) {
    summary->status = RefineStatus::kDegenerate;
    summary->message = "fewer residuals than unknowns";
    return false;
  }
  const double scale_sigma = std::sqrt(2.0 * cost / dof);
  summary->sigma_px = scale_sigma * options.pixel_sigma;
  const std::vector<double> norms = rp.KeptCornerNorms();
  if (!norms.empty()) {
    summary->final_rms_px = Rms(norms);
    summary->median_px = Median(norms);
    summary->p95_px = Quantile(norms, 0.95);
  }
  rp.Fill(result, summary);
  for (size_t a = 0; a < dataset.cameras.size(); ++a) {
    for (size_t b = a + 1; b < dataset.cameras.size(); ++b) {
      RigDerived d;
      d.name = dataset.cameras[a].id + "_from_" + dataset.cameras[b].id;
      d.a = static_cast<int>(a);
      d.b = static_cast<int>(b);
      d.pose = CameraFromCamera(result->cameras[a], result->cameras[b]);
      result->derived.push_back(d);
    }
  }
  summary->status = summary->termination == "NO_CONVERGENCE"
                        ? RefineStatus::kNoConvergence
                        : RefineStatus::kOk;
  if (options.compute_covariance) {
    CovarianceOptions cov;
    const double known = options.known_pixel_sigma;
    cov.variance_scale = known > 0.0
                             ? std::pow(known / options.pixel_sigma, 2)
                             : scale_sigma * scale_sigma;
    const std::vector<LabeledBlock> blocks = rp.Labels();
    if (ComputeCovariance(&problem, blocks, cov, &result->covariance)) {
      internal::PropagateDerived(result->derived, result->cameras,
                                 &result->covariance);
    } else {
      summary->status = RefineStatus::kDegenerate;
      summary->message = "the covariance of the rig is " +
                         result->covariance.status + ": " +
                         result->covariance.message;
    }
  }
  summary->seconds = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - start)
                         .count();
  return summary->status == RefineStatus::kOk ||
         summary->status == RefineStatus::kNoConvergence;
}

}  // namespace handeye
