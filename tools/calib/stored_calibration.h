// What `verify` and `calibrate --prior` take from a stored result.yaml: the
// answer, the covariance of the two unknowns, the noise model (pixel sigma,
// robot component, pose-only components) and the camera and robot the
// answer was made with.
#ifndef HANDEYE_TOOLS_CALIB_STORED_CALIBRATION_H_
#define HANDEYE_TOOLS_CALIB_STORED_CALIBRATION_H_

#include <optional>
#include <string>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "refine/unknowns_prior.h"

namespace handeye {

struct StoredCalibration {
  Setup setup = Setup::kEyeInHand;
  Rigid3d robot_side;  // flange_from_camera | flange_from_target
  Rigid3d world_side;  // base_from_target | base_from_camera
  // The covariance of the two unknowns, result.yaml's tangent and order
  // (robot_side rx .. tz, world_side rx .. tz), SI.
  Matrix12d covariance = Matrix12d::Zero();
  // The noise model (SI; 0 when absent).
  double sigma_px = 0.0;
  RobotNoise robot_noise = RobotNoise::kNone;  // kNone | kPose | kJoints
  double robot_rotation_rad = 0.0, robot_translation_m = 0.0;
  double robot_joint_rad = 0.0;  // one sigma shared by every joint
  double pose_rotation_rad = 0.0, pose_translation_m = 0.0;
  // The camera the answer used (refined, else the report's); unset when
  // the result names none.
  std::optional<CameraModel> camera;
  bool camera_refined = false;
  std::optional<RobotModel> robot;  // when the kinematics were refined
};

// Reads `result` (a single camera, refined, with a covariance of both
// unknowns). False with one line (exit code 2) naming what is missing.
bool StoredCalibrationOf(const CalibrationResult& result,
                         StoredCalibration* stored, std::string* error);

// The refinement fixed at the stored noise model: the robot component at
// its sigma (or none), the pose-only components at theirs; with
// `known_pixel_sigma` the corners weighed by the stored pixel sigma too.
void ApplyStoredNoiseModel(const StoredCalibration& stored,
                           bool known_pixel_sigma, RefineOptions* options);

// calibrate --prior: the stored answer and covariance as the refinement's
// prior (refine/unknowns_prior.h) and its noise model's robot component
// held at the stored sigma (the pixel sigma is estimated from the new
// views). False with one line when the result cannot serve as a prior.
bool UsePriorOf(const CalibrationResult& result, RefineOptions* options,
                std::string* error);

// The dataset made to use the stored camera and robot: a dataset without
// intrinsics takes the stored camera; one with intrinsics must match it
// (size, model, fx fy cx cy and distortion to 1e-6 relative; a camera the
// result refined is taken over when the size and model match). False with
// one line naming both values when they differ.
bool UseStoredModels(const StoredCalibration& stored, Dataset* dataset,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_STORED_CALIBRATION_H_
