// The synthetic scene: a robot, a camera and a target in a known cell,
// observed in many views with controlled noise, outliers and kinematic
// error. The core of `handeye simulate` and of every refinement test and
// benchmark (COLMAP's SynthesizeDataset, RCT's pose generators).
//
// How a scene is made (all frames target_from_source, SI units):
//  * The unknown on the robot X (flange_from_camera for eye_in_hand,
//    flange_from_target for eye_to_hand) is a fixed, non-trivial transform
//    (about 0.1 m, tens of degrees) unless given.
//  * At the home configuration q0 of the nominal robot the camera sees the
//    board centre straight on at the middle of the distance range; this fixes
//    the unknown in the world: base_from_target = base_from_flange(q0) * X *
//    camera_from_target0 (eye_in_hand), base_from_camera = base_from_flange(q0)
//    * X * target_from_camera0 (eye_to_hand).
//  * Each view samples a relative pose camera_from_target: the line of sight
//    tilted from the board normal by up to max_view_angle (uniform over the
//    cap), a distance in [min_distance, max_distance], a roll about the
//    optical axis in +-max_roll and the board centre up to max_off_axis off
//    the optical axis. The flange pose that realises it is solved by damped
//    least-squares inverse kinematics on the TRUE robot, started from q0; the
//    view is kept when IK converges and the whole board projects inside the
//    image (with `image_margin`), in front of the camera, at a viewing angle
//    <= max_view_angle and a distance in range. The truth is then recomputed
//    from the joints the IK found, so it is exactly consistent. IK
//    solutions outside the joint limits are refused. A chain of fewer than
//    six joints (a positioner) draws its joints uniformly within the limits
//    instead and keeps the visible views.
//  * The robot reports measured joints = true + N(0, joint_noise) (plus a
//    5-10 deg error on one joint of each bad view). In pose-only mode
//    (use_joints = false) it reports base_from_flange = FK_nominal(measured)
//    * [Exp(N(0, pose_noise_rotation)), N(0, pose_noise_translation)]: what a
//    controller with the nominal model prints.
//  * Corners are the true projections + N(0, pixel_noise) per axis; a chosen
//    subset (outlier_fraction of all corners of the dataset, exactly rounded)
//    is displaced by outlier_px in a uniformly random direction.
//  * A camera rig (cameras > 1, core/rig.h): camera 0 is the camera above;
//    camera k sits k * baseline along camera 0's x axis, turned about its y
//    axis to look at the point of camera 0's optical axis at the home
//    distance. Each unknown of camera k is camera 0's times
//    camera0_from_camera; a view is kept when every camera sees the whole
//    board by the rules above. The robot pose of a sample (its joints, their
//    noise, a bad view's wrong joint, the pose noise) is shared by all
//    cameras; pixel noise and outliers are drawn per camera's corner. The
//    dataset then lists `cameras` ("left", "right" for two, else "cam0",
//    "cam1", ...), every sample one view per camera and the ground truth
//    every camera's unknown.
//
// Determinism: everything is drawn from one std::mt19937_64 stream through
// SceneRandom (own uniform and Box-Muller normal, no std:: distributions), so
// a seed gives the same scene on every platform and compiler. With
// noise_seed set, the robot-report, pixel and outlier draws come from a
// second stream of that seed, so that the noise can be redrawn on one
// geometry.
#ifndef HANDEYE_CORE_SIM_SYNTHETIC_SCENE_H_
#define HANDEYE_CORE_SIM_SYNTHETIC_SCENE_H_

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/axyb_mapping.h"  // SceneCameraFromTarget
#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

// Portable random numbers: mt19937_64 is fully specified by the standard;
// the std:: distributions are not, so we use our own.
class SceneRandom {
 public:
  explicit SceneRandom(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double Uniform();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n), n > 0 (rejection, no modulo bias).
  uint64_t UniformInt(uint64_t n);
  // N(0, sigma^2) by Box-Muller (both values of each pair are used).
  double Gaussian(double sigma);
  Eigen::Vector3d GaussianVector(double sigma);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// The simulator's default camera: 1600 x 1200, fx = fy = 1400, cx = 799.5,
// cy = 599.5; pinhole, or OpenCV with the mild distortion below.
CameraModel DefaultSceneCamera(bool distortion);
// k1 k2 p1 p2 k3 of DefaultSceneCamera(true): -0.12, 0.05, 4e-4, -3e-4, 0.
std::vector<double> DefaultSceneDistortion();
// A 9 x 6 inner-corner chessboard, 25 mm squares.
TargetSpec DefaultSceneTarget();
// The centre of the bounding box of `corners` (the target's corner_in_target
// points); `corners` must not be empty.
Eigen::Vector3d BoardCentre(const std::vector<Eigen::Vector3d>& corners);
// The default unknown on the robot for a setup (flange_from_camera or
// flange_from_target): ~0.1 m offset, a rotation of tens of degrees.
Rigid3d DefaultRobotSide(Setup setup, const TargetSpec& target);
// The home configuration of the paper arm for a setup (radians), the flange
// ~0.45 m out from the shoulder: eye_in_hand pointing down at a board below
// the base, eye_to_hand pointing up at a camera above the arm.
std::vector<double> DefaultHomeJoints(Setup setup);
// The home configuration of a robot: DefaultHomeJoints(setup) for a
// six-joint arm, Franka's ready pose for "panda" (0, -45, 0, -135, 0, 90,
// 45 deg), zeros for a chain of fewer than six joints (a positioner, whose
// views are drawn in joint space instead of by inverse kinematics).
std::vector<double> DefaultHomeJoints(Setup setup, const RobotModel& robot);

// The most cameras of a rig.
inline constexpr int kMaxSceneCameras = 16;

struct SceneOptions {
  Setup setup = Setup::kEyeInHand;
  int views = 20;
  double pixel_noise = 0.3;  // px, standard deviation per image axis
  double joint_noise = 0.0;  // rad, encoder noise on the reported joints
  // The true robot = nominal + N(0, sigma^2) on every DH parameter: a and d
  // (metres) with dh_noise_length, alpha and theta (radians) with
  // dh_noise_angle (a URDF chain: its 7 offsets per joint, lengths and
  // angles likewise).
  double dh_noise_length = 0.0;
  double dh_noise_angle = 0.0;
  // false: samples carry base_from_flange only and the dataset no robot.
  bool use_joints = true;
  double pose_noise_rotation = 0.0;     // rad per axis (pose-only mode)
  double pose_noise_translation = 0.0;  // m per axis (pose-only mode)

  RobotModel robot = PaperRobot();  // the nominal model
  // Home configuration (robot.NumJoints() values); empty: DefaultHomeJoints.
  std::vector<double> home_joints;
  // The camera (every camera of a rig). With `distortion` set and
  // camera.distortion empty, the default mild distortion is added (and the
  // model becomes OpenCV).
  CameraModel camera = DefaultSceneCamera(false);
  bool distortion = false;
  TargetSpec target = DefaultSceneTarget();
  // The unknown on the robot; unset: DefaultRobotSide(setup, target).
  std::optional<Rigid3d> robot_side;
  // A bumped camera: after the world unknown is laid out from the robot
  // side, the camera is moved by this much in its own frame (metres;
  // flange_from_camera or base_from_camera), the target staying put.
  Eigen::Vector3d camera_shift = Eigen::Vector3d::Zero();

  double outlier_fraction = 0.0;  // of all corners of the dataset, [0, 1)
  double outlier_px = 20.0;       // displacement of an outlier, px
  int bad_views = 0;              // views with a wrong robot report

  double min_distance = 0.3;  // camera to board centre, m
  double max_distance = 1.0;
  double max_view_angle = 50.0 * M_PI / 180.0;  // line of sight vs normal
  double max_roll = 60.0 * M_PI / 180.0;        // about the optical axis
  double max_off_axis = 10.0 * M_PI / 180.0;    // board centre off the axis
  double image_margin = 10.0;                   // px from the image border
  int max_attempts_per_view = 200;
  // The first view is the home view (the home joints, camera 0 straight on
  // at mid-range); the others sampled.
  bool home_view_first = false;
  uint64_t seed = 1;
  // The second stream of the noise draws (see the top); unset: `seed`'s.
  std::optional<uint64_t> noise_seed;

  // A camera rig (see the top): the number of cameras, 1..kMaxSceneCameras,
  // and the distance between neighbours, metres.
  int cameras = 1;
  double baseline = 0.1;

  bool IsValid(std::string* error) const;
};

// The truth of one accepted view (same order as dataset.samples).
struct SceneView {
  std::string id;
  std::vector<double> true_joints;      // radians
  std::vector<double> reported_joints;  // what the sample carries (or the
                                        // basis of its pose in pose-only mode)
  Rigid3d base_from_flange;             // FK of the true robot
  Rigid3d camera_from_target;           // camera 0's
  bool bad = false;    // the reported robot pose is wrong
  int bad_joint = -1;  // which joint, and by how much (rad)
  double bad_offset = 0.0;
  // Per camera (index as SceneTruth::cameras): the corner ids displaced by
  // outlier_px, ascending.
  std::vector<std::vector<int>> outlier_ids;
};

// One camera of the scene: its id in a rig dataset and its pose in camera
// 0's frame (identity for camera 0).
struct SceneCamera {
  std::string id;
  Rigid3d camera0_from_camera;
};

struct SceneTruth {
  Setup setup = Setup::kEyeInHand;
  RobotModel robot;  // the true kinematics
  // true - nominal DH parameters, kDhParametersPerJoint per joint (da,
  // dalpha, dd, dtheta; a URDF chain kUrdfParametersPerJoint): the layout
  // of ForwardKinematicsMatrix's offsets.
  std::vector<double> dh_offsets;
  CameraModel camera;  // the model of every camera
  // Camera 0's unknowns: flange_from_camera / flange_from_target, and
  // base_from_target / base_from_camera.
  Rigid3d robot_side;
  Rigid3d world_side;
  std::vector<SceneCamera> cameras;  // one for a single camera
  std::vector<SceneView> views;
  int attempts = 0;  // candidate views tried (accepted: views.size())
  int num_corners = 0;
  int num_outliers = 0;

  // camera_from_target of camera `camera` in view `view`.
  Rigid3d CameraFromTarget(int view, int camera) const;
  // Camera `camera`'s own unknown: flange_from_<id> (eye_in_hand) or
  // base_from_<id> (eye_to_hand); camera 0's robot_side / world_side.
  Rigid3d CameraUnknown(int camera) const;
};

// Fills `dataset` (setup, camera, target, nominal robot when use_joints,
// samples "001", "002", ... with joints or base_from_flange and all corners
// of the board, ground_truth; a rig: `cameras` instead of camera, the
// corners in each sample's `views`, ground_truth.cameras) and `truth` (may
// be null). Returns false with
// `error` set when the options are invalid or fewer than options.views
// views could be found in views * max_attempts_per_view attempts (the
// message counts the candidates each check rejected). `dataset` is left
// untouched on failure.
bool SynthesizeScene(const SceneOptions& options,
                     Dataset* dataset,
                     SceneTruth* truth,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_SYNTHETIC_SCENE_H_
