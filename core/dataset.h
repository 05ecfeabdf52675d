// The in-memory dataset: what io/ reads from dataset.yaml, what the
// simulator produces, and what the closed forms and the refinement consume.
// Plain data, SI units (metres, radians), frames named target_from_source.
#ifndef HANDEYE_CORE_DATASET_H_
#define HANDEYE_CORE_DATASET_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/intrinsics_provenance.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

// eye_in_hand: camera on the flange, target fixed in the cell; unknowns
// flange_from_camera and base_from_target.
// eye_to_hand: camera fixed, target on the flange; unknowns
// flange_from_target and base_from_camera.
enum class Setup { kEyeInHand, kEyeToHand };

// "eye_in_hand" / "eye_to_hand".
const char* SetupName(Setup setup);
bool ParseSetup(const std::string& name, Setup* setup);
// Names of the two unknowns in files and reports: the one on the robot
// ("flange_from_camera" / "flange_from_target") and the one in the world
// ("base_from_target" / "base_from_camera").
const char* RobotSideName(Setup setup);
const char* WorldSideName(Setup setup);

// One detected target corner: its id on the target (core/target.h) and its
// pixel position (OpenCV convention).
struct CornerObservation {
  int id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
};

// One camera's observation of the target in a sample of a camera rig
// (core/rig.h): the fields of a single-camera sample's observation.
struct CameraView {
  std::string camera;  // the id of a RigCamera of the dataset
  std::string image;   // path as written in the file, or ""
  std::vector<CornerObservation> corners;
  std::optional<Rigid3d> camera_from_target;
};

// One camera of a rig: its id (the frame name `<id>`) and its model.
struct RigCamera {
  std::string id;
  CameraModel model;
};

// One view, keyed by its id so that a failed detection can never shift the
// pairing of images and robot poses.
struct Sample {
  std::string id;
  std::string image;  // path as written in the file (relative to it), or ""
  // The robot pose, or the joint readings (radians) through `robot`.
  std::optional<Rigid3d> base_from_flange;
  std::optional<std::vector<double>> joints;
  // Detected corners; empty when none are given.
  std::vector<CornerObservation> corners;
  // A measured target pose (pose-only datasets).
  std::optional<Rigid3d> camera_from_target;
  // A camera rig: one entry per camera that saw the target in this robot
  // pose (image, corners and camera_from_target above are then unused).
  std::vector<CameraView> views;
};

struct GroundTruth {
  // flange_from_camera (eye_in_hand) or flange_from_target (eye_to_hand).
  Rigid3d robot_side;
  // base_from_target (eye_in_hand) or base_from_camera (eye_to_hand).
  Rigid3d world_side;
  std::optional<RobotModel> robot;
  std::optional<CameraModel> camera;
  std::optional<double> pixel_noise;
  // A camera rig: the per-camera unknown by camera id (flange_from_<id> or
  // base_from_<id>); the shared one is world_side (eye_in_hand,
  // base_from_target) or robot_side (eye_to_hand, flange_from_target).
  std::vector<std::pair<std::string, Rigid3d>> cameras;
};

// The clock offset of a dataset made from two time-stamped streams: a camera
// sample stamped t was paired with the robot's pose at robot time
// t + value_s (seconds); std_s its standard deviation, `method` how both were
// obtained.
struct TimeOffset {
  double value_s = 0.0;
  double std_s = 0.0;
  std::string method;
};

struct Dataset {
  Setup setup = Setup::kEyeInHand;
  std::optional<CameraModel> camera;
  // Where `camera`'s intrinsics came from (core/intrinsics_provenance.h).
  std::optional<IntrinsicsProvenance> camera_provenance;
  // A camera rig (core/rig.h) instead of `camera`: one or more cameras,
  // observed through each sample's `views`.
  std::vector<RigCamera> cameras;
  std::optional<TargetSpec> target;
  std::optional<RobotModel> robot;
  std::vector<Sample> samples;
  std::optional<GroundTruth> ground_truth;
  std::optional<TimeOffset> time_offset;
};

// base_from_flange of a sample: its pose, or the forward kinematics of its
// joints through `robot`. Returns false when neither is available.
bool SampleBaseFromFlange(const Dataset& dataset, const Sample& sample,
                          Rigid3d* base_from_flange);

}  // namespace handeye

#endif  // HANDEYE_CORE_DATASET_H_
