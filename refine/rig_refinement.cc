#include "refine/rig_refinement.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <algorithm>
#include <memory>
#include <utility>

#include <ceres/ceres.h>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/internal/model_choice.h"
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
  if (rp.corrections()) {
    const bool joints = rp.correction_model() == RobotNoise::kJoints;
    // The robot groups are estimated unless a correction prior fixes them.
    const bool robot =
        joints ? !(options.joint_correction_sigma_rad > 0.0)
               : options.robot_noise == RobotNoise::kPose &&
                     !(options.pose_correction_sigma_rad > 0.0) &&
                     !(options.pose_correction_sigma_m > 0.0);
    internal::NoiseConfig noise;
    noise.estimate[internal::kPixelGroup] = options.estimate_pixel_sigma;
    noise.estimate[internal::kRobotJointGroup] = joints && robot;
    noise.estimate[internal::kRobotRotationGroup] = !joints && robot;
    noise.estimate[internal::kRobotTranslationGroup] = !joints && robot;
    bool solve_failed = false;
    internal::VarianceSteps steps;
    steps.statistics = [&](internal::GroupStatistics* s) {
      return internal::ComputeGroupStatistics(problem.get(), rp.tags(),
                                              rp.SampleBlocks(), s);
    };
    steps.resolve = [&](const double* sigma) {
      for (int k = 0; k < internal::kNumGroups; ++k) {
        rp.set_sigma(internal::Group(k), sigma[k]);
      }
      problem = std::make_unique<ceres::Problem>();
      rp.Build(false, problem.get());
      solve_failed = !rp.Solve(problem.get(), summary);
      return !solve_failed;
    };
    double sigma[internal::kNumGroups];
    for (int k = 0; k < internal::kNumGroups; ++k) {
      sigma[k] = rp.sigma(internal::Group(k));
    }
    internal::GroupStatistics groups;
    if (!internal::EstimateVarianceComponents(options, noise, steps, sigma,
                                              &groups,
                                              &summary->variance_iterations)) {
      summary->status = solve_failed ? RefineStatus::kFailed
                                     : RefineStatus::kDegenerate;
      summary->message = solve_failed
                             ? "the final solve failed: " + summary->termination
                             : "the rig's noise model cannot be estimated";
      return false;
    }
    summary->noise_model = rp.correction_model();
    summary->noise = internal::Components(sigma, noise, groups);
    double null_value = 0.0;
    if (statistics->likelihood_ratio &&
        internal::RigPixelOnlyLikelihood(rp, &null_value)) {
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
  summary->sigma_px = rp.corrections() ? rp.sigma(internal::kPixelGroup)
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
  if (pose_only) {
    RefineOptions none = options;
    none.robot_noise = RobotNoise::kNone;
    const bool ok = RefineRigModel(dataset, initial, none, result, summary,
                                   &none_statistics);
    summary->noise_reason =
        "no robot component: a view gives a target pose only, and the "
        "robot corrections of a rig need corners in every view";
    return ok;
  }
  // The choice of refine/internal/model_choice.h.
  const std::function<internal::ModelFit(bool, RigRefineResult*,
                                         RigRefineSummary*)>
      fit_none = [&](bool with_score, RigRefineResult* r,
                     RigRefineSummary* s) {
        RefineOptions none = options;
        none.robot_noise = RobotNoise::kNone;
        RigRunStatistics statistics;
        if (with_score) statistics.score_model = candidate;
        internal::ModelFit fit;
        fit.ok = RefineRigModel(dataset, initial, none, r, s, &statistics);
        fit.score = statistics.score_value;
        fit.message = s->message;
        return fit;
      };
  const std::function<internal::ModelFit(RigRefineResult*,
                                         RigRefineSummary*)>
      fit_model = [&](RigRefineResult* r, RigRefineSummary* s) {
        RefineOptions model = options;
        model.robot_noise = candidate;
        RigRunStatistics statistics;
        statistics.likelihood_ratio = true;
        internal::ModelFit fit;
        fit.ok = RefineRigModel(dataset, initial, model, r, s, &statistics);
        fit.lr_formed = statistics.lr_formed;
        fit.lr = statistics.lr_value;
        fit.message = s->message;
        return fit;
      };
  return internal::ChooseRobotNoise(candidate, options.robot_noise_screen,
                                    fit_none, fit_model, result, summary);
}

}  // namespace handeye
