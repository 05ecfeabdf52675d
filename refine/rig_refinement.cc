#include "refine/rig_refinement.h"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <memory>
#include <utility>

#include <ceres/ceres.h>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/internal/rig_derived.h"
#include "refine/internal/rig_noise.h"
#include "refine/internal/problem_size.h"
#include "refine/internal/rig_problem.h"

namespace handeye {
namespace {

// What one run computes for robot_noise auto besides its answer: the score
// statistic of the score_model component at zero (a pixel-only run),
// -2 log(L_none / L_model) (a correction-model run); score_value -1 and
// lr_formed false when not asked for or not formed.
struct RigRunStatistics {
  RobotNoise score_model = RobotNoise::kNone;
  bool likelihood_ratio = false;
  double score_value = -1.0;
  bool lr_formed = false;
  double lr_value = 0.0;
};

// One run of the rig refinement for the noise model of `options`
// (robot_noise none, pose or joints, or the fixed correction priors).
bool RefineRigModel(const Dataset& dataset, const RigRefineInput& initial,
                    const RefineOptions& options, RigRefineResult* result,
                    RigRefineSummary* summary, RigRunStatistics* statistics) {
  const auto start = std::chrono::steady_clock::now();
  *summary = RigRefineSummary();
  *result = RigRefineResult();
  std::string error;
  auto refuse = [&](const std::string& message) {
    summary->status = RefineStatus::kInvalidInput;
    summary->message = message;
    return false;
  };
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
  // Stage 2: plain least squares on what is kept, and the covariance. With
  // robot-pose corrections the pixel and (robot_noise pose) the robot
  // sigmas are estimated by the iterated variance components, and every
  // residual is whitened by its estimate.
  auto problem = std::make_unique<ceres::Problem>();
  rp.Build(false, problem.get());
  if (!rp.Solve(problem.get(), summary)) {
    summary->status = RefineStatus::kFailed;
    summary->message = "the final solve failed: " + summary->termination;
    return false;
  }
  internal::RigGroups groups;
  if (rp.corrections()) {
    const bool joints = rp.correction_model() == RobotNoise::kJoints;
    // The robot groups are estimated unless a correction prior fixes them.
    const bool robot =
        joints ? !(options.joint_correction_sigma_rad > 0.0)
               : options.robot_noise == RobotNoise::kPose &&
                     !(options.pose_correction_sigma_rad > 0.0) &&
                     !(options.pose_correction_sigma_m > 0.0);
    const double floor_px = options.min_pixel_sigma;
    for (int it = 0;; ++it) {
      if (!internal::RigGroupStatistics(rp, problem.get(), &groups)) {
        summary->status = RefineStatus::kDegenerate;
        summary->message = "the rig's noise model cannot be estimated";
        return false;
      }
      double s[internal::kRigGroups] = {rp.sigma_px(), rp.sigma_rotation(),
                                        rp.sigma_translation(),
                                        rp.sigma_joint()};
      double change = 0.0;
      for (int g = 0; g < internal::kRigGroups; ++g) {
        const bool estimate = g == 0 ? options.estimate_pixel_sigma : robot;
        if (!estimate || !(groups.redundancy[g] > 0.0) ||
            !(groups.ss[g] > 0.0)) {
          continue;
        }
        double next = s[g] * std::sqrt(groups.ss[g] / groups.redundancy[g]);
        if (g == 0) next = std::max(next, floor_px);
        change = std::max(change, std::abs(next / s[g] - 1.0));
        s[g] = next;
      }
      ++summary->variance_iterations;
      if (change < 0.01 || it + 1 >= options.max_variance_iterations) break;
      rp.SetWhitening(s[0], s[1], s[2], s[3]);
      problem = std::make_unique<ceres::Problem>();
      rp.Build(false, problem.get());
      if (!rp.Solve(problem.get(), summary)) {
        summary->status = RefineStatus::kFailed;
        summary->message = "the final solve failed: " + summary->termination;
        return false;
      }
    }
    summary->noise_model = rp.correction_model();
    auto component = [&](const char* name, double sigma, int g,
                         double to_unit, const char* unit, bool estimated) {
      NoiseComponent c;
      c.name = name;
      c.sigma = sigma * to_unit;
      c.estimated = estimated;
      c.unit = unit;
      c.redundancy = groups.redundancy[g];
      c.observations = groups.rows[g];
      c.std = estimated && groups.redundancy[g] > 0.0
                  ? c.sigma / std::sqrt(2.0 * groups.redundancy[g])
                  : 0.0;
      summary->noise.push_back(c);
    };
    component("pixel", rp.sigma_px(), 0, 1.0, "px",
              options.estimate_pixel_sigma);
    if (joints) {
      // One sigma shared by every joint, in deg (the same number in mm for
      // a prismatic joint: rad -> deg as m -> mm x 180 / (pi 1000)).
      component("robot_joint", rp.sigma_joint(), 3, kRadToDeg, "deg", robot);
    } else {
      component("robot_rotation", rp.sigma_rotation(), 1, kRadToDeg, "deg",
                robot);
      component("robot_translation", rp.sigma_translation(), 2, 1e3, "mm",
                robot);
    }
    double null_value = 0.0;
    if (statistics->likelihood_ratio &&
        internal::RigPixelOnlyLikelihood(rp, &null_value)) {
      const double sigma[internal::kRigGroups] = {
          rp.sigma_px(), rp.sigma_rotation(), rp.sigma_translation(),
          rp.sigma_joint()};
      statistics->lr_value = null_value - groups.MinusTwoLogLikelihood(sigma);
      statistics->lr_formed = true;
    }
  }
  double cost = 0.0;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr,
                    nullptr, nullptr);
  summary->num_residuals = problem->NumResiduals();
  summary->num_parameters =
      internal::NumFreeParameters(*problem);
  const int dof = summary->num_residuals - summary->num_parameters;
  if (dof <= 0) {
    summary->status = RefineStatus::kDegenerate;
    summary->message = "fewer residuals than unknowns";
    return false;
  }
  // Without corrections: sigma_hat from the cost (the corners' only). With
  // them: the estimated pixel sigma, and the covariance needs no scale.
  const double scale_sigma =
      rp.corrections() ? 1.0 : std::sqrt(2.0 * cost / dof);
  summary->sigma_px = rp.corrections() ? rp.sigma_px()
                                       : scale_sigma * options.pixel_sigma;
  const std::vector<double> norms = rp.KeptCornerNorms();
  if (!norms.empty()) {
    summary->final_rms_px = Rms(norms);
    summary->median_px = Median(norms);
    summary->p95_px = Quantile(norms, 0.95);
  }
  if (statistics->score_model != RobotNoise::kNone && !rp.corrections()) {
    double score = 0.0;
    if (internal::RigRobotNoiseScore(rp, statistics->score_model,
                                     summary->sigma_px, &score)) {
      statistics->score_value = score;
    }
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
    cov.variance_scale = rp.corrections() ? 1.0
                         : known > 0.0
                             ? std::pow(known / options.pixel_sigma, 2)
                             : scale_sigma * scale_sigma;
    const std::vector<LabeledBlock> blocks = rp.Labels();
    if (ComputeCovariance(problem.get(), blocks, cov, &result->covariance)) {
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

}  // namespace

bool RefineRig(const Dataset& dataset, const RigRefineInput& initial,
               const RefineOptions& options, RigRefineResult* result,
               RigRefineSummary* summary) {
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
  RigRunStatistics none_statistics;
  const bool fixed_priors = options.pose_correction_sigma_rad > 0.0 ||
                            options.pose_correction_sigma_m > 0.0 ||
                            options.joint_correction_sigma_rad > 0.0;
  if (fixed_priors || options.robot_noise != RobotNoise::kAuto) {
    const bool ok = RefineRigModel(dataset, initial, options, result, summary,
                                   &none_statistics);
    summary->noise_reason =
        fixed_priors ? "robot component fixed by the options"
        : options.robot_noise == RobotNoise::kNone
            ? "robot poses taken as exact (robot_noise none)"
            : std::string("robot component '") +
                  RobotNoiseName(options.robot_noise) +
                  "' estimated as asked (robot_noise)";
    return ok;
  }
  // robot_noise auto: the candidate is the joint model when every sample
  // has the robot's joints, else the pose model; the pixel-only rig first,
  // with the score test of the candidate at zero; when that does not rule
  // it out the candidate is fitted and the likelihood-ratio test decides.
  bool pose_only = false;
  const int num_joints =
      dataset.robot.has_value() ? dataset.robot->NumJoints() : 0;
  bool joints = num_joints > 0;
  for (const Sample& s : dataset.samples) {
    for (const CameraView& v : s.views) {
      pose_only |= v.corners.empty() && v.camera_from_target.has_value();
    }
    joints &= s.joints.has_value() &&
              static_cast<int>(s.joints->size()) == num_joints;
  }
  const RobotNoise candidate = joints ? RobotNoise::kJoints : RobotNoise::kPose;
  RefineOptions none = options;
  none.robot_noise = RobotNoise::kNone;
  none_statistics.score_model = pose_only ? RobotNoise::kNone : candidate;
  const bool none_ok = RefineRigModel(dataset, initial, none, result, summary,
                                      &none_statistics);
  if (pose_only) {
    summary->noise_reason =
        "no robot component: a view gives a target pose only, and the "
        "robot corrections of a rig need corners in every view";
    return none_ok;
  }
  const double score = none_statistics.score_value;
  if (none_ok && score >= 0.0 && score <= kRobotNoiseScoreThreshold) {
    summary->noise_reason = ScoreScreenReason(candidate, score);
    summary->robot_noise_score = score;
    return true;
  }
  RefineOptions model = options;
  model.robot_noise = candidate;
  RigRunStatistics model_statistics;
  model_statistics.likelihood_ratio = true;
  RigRefineResult model_result;
  RigRefineSummary model_summary;
  const bool model_ok = RefineRigModel(dataset, initial, model, &model_result,
                                       &model_summary, &model_statistics);
  const double lr = model_statistics.lr_value;
  const bool keep = model_ok && model_statistics.lr_formed &&
                    lr > kRobotNoiseLrThreshold;
  if (keep) {
    *result = std::move(model_result);
    *summary = std::move(model_summary);
  }
  summary->noise_reason =
      model_ok && model_statistics.lr_formed
          ? LikelihoodRatioReason(candidate, lr)
          : NotFittedReason(candidate,
                            model_ok ? "its likelihood could not be formed"
                                     : model_summary.message);
  summary->robot_noise_score = std::max(score, 0.0);
  summary->robot_noise_lr = lr;
  return keep || none_ok;
}

}  // namespace handeye
