#include "tools/calib/stored_calibration.h"

#include <cmath>
#include <cstdio>

namespace handeye {
namespace {

// A component's sigma in SI from its unit (deg, rad, mm, m, px).
double SigmaSi(const ResultNoiseComponent& c) {
  if (c.unit == "deg") return c.sigma * M_PI / 180.0;
  if (c.unit == "mm") return c.sigma * 1e-3;
  return c.sigma;  // rad, m, px
}

bool SameNumber(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max({1.0, std::abs(a), std::abs(b)});
}

std::string CameraText(const CameraModel& c) {
  char buffer[200];
  std::snprintf(buffer, sizeof(buffer), "%dx%d fx %.6g fy %.6g cx %.6g cy %.6g",
                c.width, c.height, c.fx, c.fy, c.cx, c.cy);
  return buffer;
}

}  // namespace

bool StoredCalibrationOf(const CalibrationResult& result,
                         StoredCalibration* stored, std::string* error) {
  *stored = StoredCalibration();
  if (result.rig.has_value()) {
    *error = "the result is a camera rig's; verify and --prior take one camera";
    return false;
  }
  if (!result.refined.has_value()) {
    *error = "the result has no refined answer (calibrated with "
             "--refine=false?): its uncertainty is needed";
    return false;
  }
  if (!result.uncertainty.has_value() ||
      result.uncertainty->covariance.rows() == 0) {
    *error = "the result has no covariance (uncertainty.covariance): it "
             "cannot say what a consistent view looks like";
    return false;
  }
  const Uncertainty& u = *result.uncertainty;
  const std::string names[2] = {RobotSideName(result.setup),
                                WorldSideName(result.setup)};
  const char* axes[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  int index[12];
  for (int k = 0; k < 12; ++k) {
    const std::string label = names[k / 6] + "." + axes[k % 6];
    index[k] = -1;
    for (size_t i = 0; i < u.covariance_labels.size(); ++i) {
      if (u.covariance_labels[i] == label) index[k] = static_cast<int>(i);
    }
    if (index[k] < 0) {
      *error = "the result's covariance has no row '" + label +
               "' (a parameter held fixed?)";
      return false;
    }
  }
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 12; ++c) {
      stored->covariance(r, c) = u.covariance(index[r], index[c]);
    }
  }
  stored->setup = result.setup;
  stored->robot_side = result.refined->robot_side;
  stored->world_side = result.refined->world_side;
  stored->sigma_px = u.sigma_px;
  if (result.noise.has_value()) {
    const NoiseModelInfo& n = *result.noise;
    stored->robot_noise = n.model == "pose"     ? RobotNoise::kPose
                          : n.model == "joints" ? RobotNoise::kJoints
                                                : RobotNoise::kNone;
    for (const ResultNoiseComponent& c : n.components) {
      if (c.name == "pixel" && c.sigma > 0.0) stored->sigma_px = c.sigma;
      if (c.name == "robot.rotation") stored->robot_rotation_rad = SigmaSi(c);
      if (c.name == "robot.translation") {
        stored->robot_translation_m = SigmaSi(c);
      }
      // One sigma shared by every joint, in deg for a revolute joint.
      if (c.name.rfind("robot.joint", 0) == 0 && c.unit == "deg" &&
          stored->robot_joint_rad == 0.0) {
        stored->robot_joint_rad = SigmaSi(c);
      }
      if (c.name == "target_pose.rotation") {
        stored->pose_rotation_rad = SigmaSi(c);
      }
      if (c.name == "target_pose.translation") {
        stored->pose_translation_m = SigmaSi(c);
      }
    }
  }
  if (result.refined->camera.has_value()) {
    stored->camera = result.refined->camera;
    stored->camera_refined = true;
  } else if (result.report.has_value() &&
             result.report->camera.camera.HasIntrinsics()) {
    stored->camera = result.report->camera.camera;
  }
  stored->robot = result.refined->robot;
  return true;
}

void ApplyStoredNoiseModel(const StoredCalibration& stored,
                           bool known_pixel_sigma, RefineOptions* options) {
  options->robot_noise = RobotNoise::kNone;
  options->joint_correction_sigma_rad = 0.0;
  options->pose_correction_sigma_rad = 0.0;
  options->pose_correction_sigma_m = 0.0;
  if (stored.robot_noise == RobotNoise::kPose &&
      stored.robot_rotation_rad > 0.0 && stored.robot_translation_m > 0.0) {
    options->pose_correction_sigma_rad = stored.robot_rotation_rad;
    options->pose_correction_sigma_m = stored.robot_translation_m;
  } else if (stored.robot_noise == RobotNoise::kJoints &&
             stored.robot_joint_rad > 0.0) {
    options->joint_correction_sigma_rad = stored.robot_joint_rad;
  }
  if (stored.pose_rotation_rad > 0.0 && stored.pose_translation_m > 0.0) {
    options->pose_sigma_rotation_rad = stored.pose_rotation_rad;
    options->pose_sigma_translation_m = stored.pose_translation_m;
    options->estimate_pose_sigma = false;
  }
  if (known_pixel_sigma && stored.sigma_px > 0.0) {
    options->pixel_sigma = stored.sigma_px;
    options->known_pixel_sigma = stored.sigma_px;
    options->estimate_pixel_sigma = false;
  }
}

bool UsePriorOf(const CalibrationResult& result, RefineOptions* options,
                std::string* error) {
  StoredCalibration stored;
  if (!StoredCalibrationOf(result, &stored, error)) return false;
  UnknownsPrior prior;
  if (!MakeUnknownsPrior(stored.robot_side, stored.world_side,
                         stored.covariance, &prior, error)) {
    return false;
  }
  options->prior = prior;
  ApplyStoredNoiseModel(stored, /*known_pixel_sigma=*/false, options);
  return true;
}

bool UseStoredModels(const StoredCalibration& stored, Dataset* dataset,
                     std::string* error) {
  if (stored.robot.has_value() && dataset->robot.has_value()) {
    dataset->robot = stored.robot;
  }
  if (!stored.camera.has_value()) {
    if (dataset->camera.has_value() && dataset->camera->HasIntrinsics()) {
      return true;
    }
    bool corners = false;
    for (const Sample& s : dataset->samples) {
      corners |= !s.corners.empty() || !s.image.empty();
    }
    if (!corners) return true;  // pose-only
    *error = "the dataset has no intrinsics and the result names no camera";
    return false;
  }
  const CameraModel& c = *stored.camera;
  if (!dataset->camera.has_value()) {
    dataset->camera = c;
    return true;
  }
  CameraModel& d = *dataset->camera;
  const bool size = (d.width == 0 && d.height == 0) ||
                    (d.width == c.width && d.height == c.height);
  bool same = size && (!d.HasIntrinsics() || stored.camera_refined ||
                       (d.model == c.model && SameNumber(d.fx, c.fx) &&
                        SameNumber(d.fy, c.fy) && SameNumber(d.cx, c.cx) &&
                        SameNumber(d.cy, c.cy)));
  if (same && d.HasIntrinsics() && !stored.camera_refined) {
    const auto pd = PaddedDistortion(d), pc = PaddedDistortion(c);
    for (int i = 0; i < pd.size(); ++i) same &= SameNumber(pd[i], pc[i]);
  }
  if (!same) {
    *error = "camera: the dataset's (" + CameraText(d) +
             ") is not the one the result was calibrated with (" +
             CameraText(c) + "): a different camera cannot be verified "
             "against it";
    return false;
  }
  d = c;
  return true;
}

}  // namespace handeye
