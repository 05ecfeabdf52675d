#include "tools/calib/calibrate_settings.h"

#include "tools/calib/calibrate_held.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/closed_form.h"
#include "refine/noise_model.h"
#include "refine/refinement.h"

namespace handeye {

namespace {

// A value as the user typed it ("-1", "0.25", "inf").
std::string OptionNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// One line naming the option when a value is not a finite number >= 0 (or
// > 0 with `positive`).
bool CheckValue(const OptionStyle& style, const char* name, double value,
                bool positive, std::string* error) {
  if (std::isfinite(value) && (positive ? value > 0.0 : value >= 0.0)) {
    return true;
  }
  *error = style.one + style.dash + name + ": must be " +
           (positive ? "> 0" : ">= 0") + ", got " + OptionNumber(value);
  return false;
}

// The noise-model options, checked here so that the messages name the
// options (RefineOptions::IsValid names its own fields).
bool CheckNoise(const CalibrateSettings& s, const OptionStyle& style,
                RobotNoise model, std::string* error) {
  if (!CheckValue(style, "joint_sigma_deg", s.joint_sigma_deg, false, error) ||
      !CheckValue(style, "pose_sigma_deg", s.pose_sigma_deg, false, error) ||
      !CheckValue(style, "pose_sigma_mm", s.pose_sigma_mm, false, error) ||
      !CheckValue(style, "pose_loss_scale_deg", s.pose_loss_scale_deg, true,
                  error) ||
      !CheckValue(style, "pose_loss_scale_mm", s.pose_loss_scale_mm, true,
                  error) ||
      !CheckValue(style, "loss_scale_px", s.loss_scale_px, s.loss != "none",
                  error)) {
    return false;
  }
  const std::string& d = style.dash;
  const bool joint = s.joint_sigma_deg > 0.0;
  const bool pose = s.pose_sigma_deg > 0.0 || s.pose_sigma_mm > 0.0;
  if ((s.pose_sigma_deg > 0.0) != (s.pose_sigma_mm > 0.0)) {
    *error = style.several + d + "pose_sigma_deg and " + d +
             "pose_sigma_mm go together";
    return false;
  }
  if (joint && pose) {
    *error = style.several + d + "joint_sigma_deg and " + d +
             "pose_sigma_* exclude each other (one robot component)";
    return false;
  }
  if (s.refine_robot && pose) {
    *error = d + "pose_sigma_* apply to measured robot poses; with " + d +
             "refine_robot use " + d + "joint_sigma_deg";
    return false;
  }
  if (s.refine_robot && model == RobotNoise::kPose) {
    *error = d + "robot_noise=pose applies to measured robot poses; with " +
             d + "refine_robot use " + d + "robot_noise=joints";
    return false;
  }
  if ((joint || pose) && model != RobotNoise::kAuto &&
      model != (joint ? RobotNoise::kJoints : RobotNoise::kPose)) {
    *error = style.one + d + "robot_noise=" + RobotNoiseName(model) +
             " contradicts " + d +
             (joint ? "joint_sigma_deg" : "pose_sigma_deg/" + d +
                                              "pose_sigma_mm") +
             ", which fix" + (joint ? "es the joints" : " the pose") +
             " component";
    return false;
  }
  return true;
}

bool RefineOptionsFromSettings(const CalibrateSettings& s,
                               const OptionStyle& style,
                               RefineOptions* options, std::string* error) {
  if (!ParseLossType(s.loss, &options->loss)) {
    *error = style.one + style.dash + "loss: unknown loss '" + s.loss +
             "' (none | huber | cauchy | soft_l1 | tukey)";
    return false;
  }
  if (!ParseRobotNoise(s.robot_noise, &options->robot_noise)) {
    *error = style.one + style.dash + "robot_noise: unknown model '" +
             s.robot_noise + "' (auto | none | joints | pose)";
    return false;
  }
  if (!CheckNoise(s, style, options->robot_noise, error)) return false;
  options->loss_scale_px = s.loss_scale_px;
  options->refine_robot = s.refine_robot;
  options->refine_intrinsics = s.refine_intrinsics;
  options->joint_correction_sigma_rad = s.joint_sigma_deg * M_PI / 180.0;
  options->pose_correction_sigma_rad = s.pose_sigma_deg * M_PI / 180.0;
  options->pose_correction_sigma_m = s.pose_sigma_mm * 1e-3;
  options->pose_loss_scale_deg = s.pose_loss_scale_deg;
  options->pose_loss_scale_mm = s.pose_loss_scale_mm;
  if (!ParseHeldValues(s.fix, &options->held_values, error)) return false;
  return options->IsValid(error);
}

bool QaLimitsFromSettings(const CalibrateSettings& s, const OptionStyle& style,
                          QaLimits* limits, std::string* error) {
  const struct {
    const char* name;
    double value;
  } values[11] = {
      {"qa_max_rms_px", s.qa_max_rms_px},
      {"qa_max_rotation_std_deg", s.qa_max_rotation_std_deg},
      {"qa_max_translation_std_mm", s.qa_max_translation_std_mm},
      {"qa_min_sigma_ratio", s.qa_min_sigma_ratio},
      {"qa_max_pose_rotation_deg", s.qa_max_pose_rotation_deg},
      {"qa_max_pose_translation_mm", s.qa_max_pose_translation_mm},
      {"qa_max_robot_rotation_deg", s.qa_max_robot_rotation_deg},
      {"qa_max_robot_translation_mm", s.qa_max_robot_translation_mm},
      {"qa_max_robot_joint_deg", s.qa_max_robot_joint_deg},
      {"qa_max_robot_deg", s.qa_max_robot_deg},
      {"qa_max_robot_mm", s.qa_max_robot_mm}};
  for (const auto& v : values) {
    if (!(v.value >= 0.0) || !std::isfinite(v.value)) {
      *error = style.one + style.dash + v.name +
               ": must be a finite number >= 0, got " + OptionNumber(v.value);
      return false;
    }
  }
  limits->max_rms_px = s.qa_max_rms_px;
  limits->max_rotation_std_deg = s.qa_max_rotation_std_deg;
  limits->max_translation_std_mm = s.qa_max_translation_std_mm;
  limits->min_sigma_ratio = s.qa_min_sigma_ratio;
  limits->max_pose_rotation_deg = s.qa_max_pose_rotation_deg;
  limits->max_pose_translation_mm = s.qa_max_pose_translation_mm;
  limits->max_robot_rotation_deg = s.qa_max_robot_rotation_deg;
  limits->max_robot_translation_mm = s.qa_max_robot_translation_mm;
  limits->max_robot_joint_deg = s.qa_max_robot_joint_deg;
  limits->max_plausible_robot_deg = s.qa_max_robot_deg;
  limits->max_plausible_robot_mm = s.qa_max_robot_mm;
  return true;
}

}  // namespace

bool CalibrateOptionsFromSettings(const CalibrateSettings& settings,
                                  const OptionStyle& style,
                                  CalibrateOptions* options,
                                  std::string* error) {
  if (!ParseClosedFormMethod(settings.method, &options->method)) {
    *error = style.one + style.dash + "method: unknown method '" +
             settings.method +
             "' (dq_two_step | quat_two_step | dq_one_step | li | shah)";
    return false;
  }
  if (!RefineOptionsFromSettings(settings, style, &options->refine_options,
                                 error) ||
      !QaLimitsFromSettings(settings, style, &options->qa, error)) {
    return false;
  }
  options->refine = settings.refine;
  options->refine_intrinsics_from_views = !settings.refine_intrinsics_given;
  options->leave_one_out = settings.loo;
  return true;
}

}  // namespace handeye
