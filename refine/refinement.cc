#include "refine/refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <utility>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "core/target.h"
#include "refine/internal/cost_functions.h"
#include "refine/internal/identifiability.h"
#include "refine/internal/model_choice.h"
#include "refine/internal/refinement_pipeline.h"
#include "refine/internal/refinement_problem.h"
#include "refine/pose_manifold.h"

namespace handeye {

const char* LossTypeName(LossType loss) {
  switch (loss) {
    case LossType::kNone: return "none";
    case LossType::kHuber: return "huber";
    case LossType::kCauchy: return "cauchy";
    case LossType::kSoftL1: return "soft_l1";
    case LossType::kTukey: return "tukey";
  }
  return "none";
}

bool ParseLossType(const std::string& name, LossType* loss) {
  CHECK(loss != nullptr);
  for (LossType l : {LossType::kNone, LossType::kHuber, LossType::kCauchy,
                     LossType::kSoftL1, LossType::kTukey}) {
    if (name == LossTypeName(l)) {
      *loss = l;
      return true;
    }
  }
  return false;
}

const char* RefineStatusName(RefineStatus status) {
  switch (status) {
    case RefineStatus::kOk: return "ok";
    case RefineStatus::kInvalidInput: return "invalid_input";
    case RefineStatus::kDegenerate: return "degenerate";
    case RefineStatus::kNoConvergence: return "no_convergence";
    case RefineStatus::kFailed: return "failed";
  }
  return "failed";
}

bool RefineOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(pixel_sigma > 0.0)) return fail("pixel_sigma must be > 0");
  if (!(pose_sigma_rotation_rad > 0.0) || !(pose_sigma_translation_m > 0.0)) {
    return fail("pose_sigma_rotation_rad and pose_sigma_translation_m must "
                "be > 0");
  }
  if (loss != LossType::kNone && !(loss_scale_px > 0.0)) {
    return fail("loss_scale_px must be > 0 with a robust loss");
  }
  if (!(outlier_k >= 0.0)) return fail("outlier_k must be >= 0");
  if (!(min_rejection_px >= 0.0)) return fail("min_rejection_px must be >= 0");
  if (min_corners_per_view < 1) return fail("min_corners_per_view must be >= 1");
  if (!(joint_correction_sigma_rad >= 0.0) ||
      !(pose_correction_sigma_rad >= 0.0) ||
      !(pose_correction_sigma_m >= 0.0)) {
    return fail("correction sigmas must be >= 0");
  }
  if ((pose_correction_sigma_rad > 0.0) != (pose_correction_sigma_m > 0.0)) {
    return fail("pose_correction_sigma_rad and pose_correction_sigma_m are "
                "set together");
  }
  if (joint_correction_sigma_rad > 0.0 && pose_correction_sigma_rad > 0.0) {
    return fail("joint corrections and pose corrections are exclusive");
  }
  if (refine_robot && pose_correction_sigma_rad > 0.0) {
    return fail("pose corrections apply to measured robot poses, not to "
                "refine_robot (use joint_correction_sigma_rad)");
  }
  if (refine_robot && robot_noise == RobotNoise::kPose) {
    return fail("robot_noise pose applies to measured robot poses, not to "
                "refine_robot (use joints)");
  }
  if (!(pose_loss_scale_deg > 0.0) || !(pose_loss_scale_mm > 0.0)) {
    return fail("pose_loss_scale_deg and pose_loss_scale_mm must be > 0");
  }
  if (!(min_rejection_deg >= 0.0) || !(min_rejection_mm >= 0.0)) {
    return fail("min_rejection_deg and min_rejection_mm must be >= 0");
  }
  if (!(robot_joint_sigma_start_rad > 0.0) ||
      !(robot_rotation_sigma_start_rad > 0.0) ||
      !(robot_translation_sigma_start_m > 0.0)) {
    return fail("the robot sigma starts must be > 0");
  }
  if (max_variance_iterations < 0) {
    return fail("max_variance_iterations must be >= 0");
  }
  if (!dh_mask.empty() && dh_mask.size() % kDhParametersPerJoint != 0 &&
      dh_mask.size() % kUrdfParametersPerJoint != 0) {
    return fail("dh_mask needs 4 entries per joint (7 for a URDF chain)");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(identifiability_tolerance > 0.0)) {
    return fail("identifiability_tolerance must be > 0");
  }
  if (!(known_pixel_sigma >= 0.0)) return fail("known_pixel_sigma must be >= 0");
  if (!(min_pixel_sigma > 0.0)) return fail("min_pixel_sigma must be > 0");
  return true;
}

namespace {

using internal::RunConfig;
using internal::RunPipeline;

bool Fail(RefineStatus status, const std::string& message,
          RefineSummary* summary) {
  summary->status = status;
  summary->message = message;
  return false;
}

// The robot model kAuto tries, and why (or kNone and why not).
RobotNoise CandidateRobotModel(const Dataset& dataset,
                               const RefineOptions& options,
                               std::string* why_not) {
  bool joints = dataset.robot.has_value() && dataset.robot->NumJoints() > 0;
  bool corners = false, pose_only = false;
  const bool rig = IsRig(dataset);
  for (const Sample& s : dataset.samples) {
    // The sample's corners and target poses (a rig's: over its views).
    bool has_corners = !rig && !s.corners.empty();
    bool has_pose = !rig && s.corners.empty() && s.camera_from_target;
    for (const CameraView& v : s.views) {
      has_corners |= rig && !v.corners.empty();
      has_pose |= rig && v.corners.empty() && v.camera_from_target;
    }
    joints &= s.joints.has_value() &&
              static_cast<int>(s.joints->size()) == dataset.robot->NumJoints() &&
              has_corners;
    corners |= has_corners;
    pose_only |= has_pose;
  }
  if (joints) return RobotNoise::kJoints;
  if (corners && !options.refine_robot) return RobotNoise::kPose;
  *why_not = pose_only && !corners
                 ? "pose-only samples: the robot's error cannot be told from "
                   "the camera_from_target error, which the pose_rotation / "
                   "pose_translation components absorb"
                 : "refine_robot needs joint readings for a robot component";
  return RobotNoise::kNone;
}

// The starting sigma of `model`'s robot component.
void SetRobotStart(const RefineOptions& options, RobotNoise model,
                   RunConfig* config) {
  if (model == RobotNoise::kJoints) {
    config->joint = options.robot_joint_sigma_start_rad;
  } else {
    config->rotation = options.robot_rotation_sigma_start_rad;
    config->translation = options.robot_translation_sigma_start_m;
  }
}

// robot_noise auto detected a robot component (*result, *summary: that
// model's fit). Which answer: the one that predicts held-out views through
// their measured poses better, by the linearized leave-one-view-out of
// refine/internal/sandwich_covariance.h (CompareHeldOut). The robot
// model's weights win on independent per-view robot noise; the pixel-only
// weights win when the robot's error is largely systematic (it varies
// smoothly with the pose, as on real arms: README, "Robot noise"), and
// then the answer is the pixel-only fit with the sandwich covariance under
// the detected model. The summary keeps the model's components and the
// test's figures either way. The fit is left as it was when the
// comparison cannot be formed or the refit fails.
bool ChooseWeights(const Dataset& dataset, const RefineInput& initial,
                   const RefineOptions& options, RefineResult* result,
                   RefineSummary* summary) {
  RunConfig config;
  config.sandwich = internal::SigmasOfFit(*summary);
  if (!config.sandwich.usable()) return true;
  internal::HeldOutComparison held_out;
  config.held_out = &held_out;
  RefineResult pixel_result;
  RefineSummary pixel_summary;
  if (!RunPipeline(dataset, initial, options, config, &pixel_result,
                   &pixel_summary) ||
      held_out.views == 0) {
    return true;
  }
  char figures[224];
  std::snprintf(figures, sizeof(figures),
                "held-out views predicted to %.4g px with the robot "
                "model's weights, %.4g px with the pixel-only weights "
                "(paired z %.2g, the pixel-only answer needs %.3g)",
                held_out.robot_weights_px, held_out.pixel_weights_px,
                held_out.pixel_better_z, internal::kPixelAnswerMinZ);
  if (!(held_out.pixel_better_z > internal::kPixelAnswerMinZ)) {
    summary->noise_reason += std::string("; ") + figures +
                             ": the robot model's answer";
    return true;
  }
  pixel_summary.noise_model = summary->noise_model;
  pixel_summary.pixel_answer = true;
  pixel_summary.noise_reason =
      summary->noise_reason + "; " + figures +
      ": the pixel-only answer, its covariance widened by the robot "
      "component (sandwich)";
  pixel_summary.robot_noise_lr = summary->robot_noise_lr;
  pixel_summary.robot_noise_score = summary->robot_noise_score;
  pixel_summary.variance_iterations = summary->variance_iterations;
  pixel_summary.noise = summary->noise;
  pixel_summary.iterations += summary->iterations;
  *result = std::move(pixel_result);
  *summary = std::move(pixel_summary);
  return true;
}

}  // namespace

bool Refine(const Dataset& dataset, const RefineInput& initial,
            const RefineOptions& options, RefineResult* result,
            RefineSummary* summary) {
  CHECK(result != nullptr);
  CHECK(summary != nullptr);
  *summary = RefineSummary();
  *result = RefineResult();
  const auto start = std::chrono::steady_clock::now();
  auto finish = [&](bool ok) {
    summary->seconds = std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - start)
                           .count();
    return ok;
  };

  std::string error;
  if (!options.IsValid(&error)) {
    return finish(Fail(RefineStatus::kInvalidInput, error, summary));
  }
  RunConfig config;
  config.joint = options.joint_correction_sigma_rad;
  config.rotation = options.pose_correction_sigma_rad;
  config.translation = options.pose_correction_sigma_m;
  if (config.joint > 0.0 || config.rotation > 0.0) {
    const bool ok = RunPipeline(dataset, initial, options, config, result,
                                summary);
    summary->noise_model =
        config.joint > 0.0 ? RobotNoise::kJoints : RobotNoise::kPose;
    summary->noise_reason = "robot component fixed by the options";
    return finish(ok);
  }
  RobotNoise model = options.robot_noise;
  std::string why_not;
  if (model == RobotNoise::kAuto) {
    model = CandidateRobotModel(dataset, options, &why_not);
    if (model == RobotNoise::kNone) {
      const bool ok = RunPipeline(dataset, initial, options, config, result,
                                  summary);
      summary->noise_model = RobotNoise::kNone;
      summary->noise_reason = "no robot component: " + why_not;
      return finish(ok);
    }
    config.likelihood_ratio = true;
  }
  if (model == RobotNoise::kNone) {
    const bool ok = RunPipeline(dataset, initial, options, config, result,
                                summary);
    summary->noise_model = RobotNoise::kNone;
    summary->noise_reason = "robot poses taken as exact (robot_noise none)";
    return finish(ok);
  }
  if (!config.likelihood_ratio) {
    config.estimate_robot = true;
    SetRobotStart(options, model, &config);
    const bool ok = RunPipeline(dataset, initial, options, config, result,
                                summary);
    summary->noise_model = model;
    summary->noise_reason = std::string("robot component '") +
                            RobotNoiseName(model) +
                            "' estimated as asked (robot_noise)";
    return finish(ok);
  }
  // kAuto (refine/internal/model_choice.h).
  const std::function<internal::ModelFit(bool, RefineResult*,
                                         RefineSummary*)>
      fit_none = [&](bool with_score, RefineResult* r, RefineSummary* s) {
        internal::ModelFit fit;
        RunConfig screen;
        if (with_score) {
          screen.score_model = model;
          screen.score = &fit.score;
        }
        fit.ok = RunPipeline(dataset, initial, options, screen, r, s);
        fit.message = s->message;
        return fit;
      };
  const std::function<internal::ModelFit(RefineResult*, RefineSummary*)>
      fit_model = [&](RefineResult* r, RefineSummary* s) {
        RunConfig robot = config;
        robot.estimate_robot = true;
        SetRobotStart(options, model, &robot);
        internal::ModelFit fit;
        fit.ok = RunPipeline(dataset, initial, options, robot, r, s);
        fit.lr_formed = fit.ok;
        fit.lr = s->robot_noise_lr;
        fit.message = s->message;
        return fit;
      };
  if (!internal::ChooseRobotNoise(model, options.robot_noise_screen,
                                  fit_none, fit_model, result, summary)) {
    return finish(false);
  }
  if (summary->noise_model == RobotNoise::kNone) return finish(true);
  return finish(ChooseWeights(dataset, initial, options, result, summary));
}

}  // namespace handeye
