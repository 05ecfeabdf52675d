// SceneRandom, the simulator's default camera, target and robot poses, and
// SceneOptions::IsValid (core/sim/synthetic_scene.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <glog/logging.h>

#include "core/rotation.h"
#include "core/limits.h"
#include "core/rig.h"
#include "core/sim/synthetic_scene.h"

namespace handeye {

namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

// --------------------------------------------------------- SceneRandom --

double SceneRandom::Uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

uint64_t SceneRandom::UniformInt(uint64_t n) {
  CHECK_GT(n, 0u);
  // Largest multiple of n representable: reject above it.
  const uint64_t limit = std::numeric_limits<uint64_t>::max() -
                         std::numeric_limits<uint64_t>::max() % n;
  uint64_t x;
  do {
    x = engine_();
  } while (x >= limit);
  return x % n;
}

double SceneRandom::Gaussian(double sigma) {
  if (has_spare_) {
    has_spare_ = false;
    return sigma * spare_;
  }
  // Box-Muller on (0, 1] x [0, 1): 1 - Uniform() is never 0.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return sigma * radius * std::cos(2.0 * M_PI * u2);
}

Eigen::Vector3d SceneRandom::GaussianVector(double sigma) {
  const double x = Gaussian(sigma);
  const double y = Gaussian(sigma);
  const double z = Gaussian(sigma);
  return Eigen::Vector3d(x, y, z);
}

// ------------------------------------------------------------ defaults --

CameraModel DefaultSceneCamera(bool distortion) {
  CameraModel camera;
  camera.width = 1600;
  camera.height = 1200;
  camera.fx = camera.fy = 1400.0;
  camera.cx = 799.5;
  camera.cy = 599.5;
  if (distortion) {
    camera.model = CameraModelType::kOpenCv;
    camera.distortion = DefaultSceneDistortion();
  }
  return camera;
}

std::vector<double> DefaultSceneDistortion() {
  return {-0.12, 0.05, 4e-4, -3e-4, 0.0};
}

TargetSpec DefaultSceneTarget() {
  TargetSpec target;
  target.type = TargetType::kChessboard;
  target.cols = 9;
  target.rows = 6;
  target.square = 0.025;
  return target;
}

Eigen::Vector3d BoardCentre(const std::vector<Eigen::Vector3d>& corners) {
  Eigen::Vector3d lo = corners.front(), hi = corners.front();
  for (const Eigen::Vector3d& c : corners) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  return 0.5 * (lo + hi);
}

Rigid3d DefaultRobotSide(Setup setup, const TargetSpec& target) {
  if (setup == Setup::kEyeInHand) {
    // flange_from_camera: the camera looks roughly along the flange z axis,
    // tilted by ~15 deg and turned by ~30 deg about it, 0.1 m off the flange
    // centre.
    return Rigid3d::FromRotationTranslation(
        ExpSO3(Eigen::Vector3d(0.15, -0.20, 0.50)),
        Eigen::Vector3d(0.06, -0.04, 0.07));
  }
  // flange_from_target: the board faces away from the flange (its z axis
  // points back into the flange, as a camera facing the tool sees it), tilted
  // and turned, its centre ~5 cm in front of the flange.
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      ExpSO3(Eigen::Vector3d(0.10, -0.15, 0.40));
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(target);
  const Eigen::Vector3d centre =
      corners.empty() ? Eigen::Vector3d::Zero() : BoardCentre(corners);
  return Rigid3d::FromRotationTranslation(
      r, Eigen::Vector3d(0.01, -0.02, 0.05) - r * centre);
}

std::vector<double> DefaultHomeJoints(Setup setup, const RobotModel& robot) {
  if (robot.name == "panda") {
    // Franka's "ready" pose: the flange pointing down, mid-range joints.
    return {0.0, -M_PI / 4, 0.0, -3.0 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4};
  }
  if (robot.name == "scara") {
    // The elbow bent at 90 deg, the quill half out.
    return {0.0, 90.0 * kDeg, 0.15, 0.0};
  }
  if (robot.NumJoints() < 6) return std::vector<double>(robot.NumJoints(), 0.0);
  return DefaultHomeJoints(setup);
}

std::vector<double> DefaultHomeJoints(Setup setup) {
  if (setup == Setup::kEyeInHand) {
    return {0.0, -57.0 * kDeg, 31.0 * kDeg, 0.0, 26.0 * kDeg, 0.0};
  }
  return {0.0, -55.0 * kDeg, 31.0 * kDeg, 0.0, -156.0 * kDeg, 0.0};
}

// -------------------------------------------------------------- options --

bool SceneOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (views < 1 || views > kMaxViews)
    return fail("views must be in [1, " + std::to_string(kMaxViews) + "]");
  if (!(pixel_noise >= 0.0)) return fail("pixel_noise must be >= 0");
  if (!(joint_noise >= 0.0)) return fail("joint_noise must be >= 0");
  if (!(dh_noise_length >= 0.0) || !(dh_noise_angle >= 0.0))
    return fail("dh_noise_length and dh_noise_angle must be >= 0");
  if (!(pose_noise_rotation >= 0.0) || !(pose_noise_translation >= 0.0))
    return fail("pose_noise_rotation and pose_noise_translation must be >= 0");
  if (robot.NumJoints() < 1)
    return fail("robot '" + robot.name + "' has no joints");
  if (!home_joints.empty() &&
      static_cast<int>(home_joints.size()) != robot.NumJoints())
    return fail("home_joints must have one value per joint of the robot");
  if (home_joints.empty() && robot.NumJoints() != 6 &&
      robot.name != "panda" && robot.name != "positioner" &&
      robot.name != "scara")
    return fail("home_joints must be given for a robot that is not 6-joint");
  if (camera.width <= 0 || camera.height <= 0 || !camera.HasIntrinsics())
    return fail("camera needs a positive size and fx, fy");
  if (camera.width > kMaxImageSidePx || camera.height > kMaxImageSidePx)
    return fail("camera width and height must be at most " +
                std::to_string(kMaxImageSidePx) + " pixels");
  if (target.type != TargetType::kPoints &&
      target.type != TargetType::kMarker &&
      (target.cols > kMaxTargetSide || target.rows > kMaxTargetSide))
    return fail("target cols and rows must be at most " +
                std::to_string(kMaxTargetSide) + ", got " +
                std::to_string(target.cols) + "x" +
                std::to_string(target.rows));
  const size_t nd = camera.distortion.size();
  std::string expected;
  if (IsWideAngle(camera.model)
          ? !IsValidDistortionSize(camera.model, nd, &expected)
          : (nd != 0 && nd != 4 && nd != 5 && nd != 8))
    return fail(std::string("camera distortion of model '") +
                CameraModelName(camera.model) + "' must have " +
                (expected.empty() ? "0, 4, 5 or 8" : expected) + " values");
  if (NumCorners(target) < 4) return fail("target needs at least 4 corners");
  if (target.type != TargetType::kPoints && !(target.square > 0.0))
    return fail("target square must be > 0");
  if (!(outlier_fraction >= 0.0 && outlier_fraction < 1.0))
    return fail("outlier_fraction must be in [0, 1)");
  if (!(outlier_px >= 0.0)) return fail("outlier_px must be >= 0");
  if (bad_views < 0 || bad_views > views)
    return fail("bad_views must be in [0, views]");
  if (!(min_distance > 0.0 && min_distance < max_distance))
    return fail("need 0 < min_distance < max_distance");
  if (!(max_view_angle > 0.0 && max_view_angle < 0.5 * M_PI))
    return fail("max_view_angle must be in (0, pi/2)");
  if (!(max_roll >= 0.0 && max_roll <= M_PI))
    return fail("max_roll must be in [0, pi]");
  if (!(max_off_axis >= 0.0 && max_off_axis < 0.5 * M_PI))
    return fail("max_off_axis must be in [0, pi/2)");
  if (!(image_margin >= 0.0) ||
      2.0 * image_margin >= std::min(camera.width, camera.height))
    return fail("image_margin must be >= 0 and leave part of the image");
  if (max_attempts_per_view < 1)
    return fail("max_attempts_per_view must be at least 1");
  if (cameras < 1 || cameras > kMaxSceneCameras)
    return fail("cameras must be in 1.." + std::to_string(kMaxSceneCameras) +
                ", got " + std::to_string(cameras));
  if (cameras > 1 && !(baseline > 0.0 && baseline <= 1.0))
    return fail("baseline must be in (0, 1] m");
  if (cameras > 1 && views < kMinRigSamplesPerCamera)
    return fail("a rig needs at least " +
                std::to_string(kMinRigSamplesPerCamera) + " views");
  return true;
}

}  // namespace handeye
