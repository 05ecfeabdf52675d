// `handeye import --from=industrial_calibration` on ROS-Industrial's
// kinematic-calibration layout (industrial_calibration's
// examples/data/kinematic_calibration, read by examples/
// kinematic_calibration.cpp): a camera fixed in the cell measures the pose
// of a target carried by a two-axis part positioner.
//
//   measurements.yaml         one map per measurement, keyed by a stamp:
//     'STAMP': {camera_joints: [], target_joints: [j1, j2],
//               pose: {x, y, z, qw, qx, qy, qz}}
//   pose_initial_guesses.yaml camera_mount_to_camera_guess,
//                             target_mount_to_target_guess: {x .. qz}
//
// Mapping (ROS-I names "a_to_b" the pose of b in a, our a_from_b):
//  * pose = camera_to_target = camera_from_target (metres, Hamilton
//    quaternion by key), a pose-only sample;
//  * target_joints = the positioner's joint readings (radians): the
//    dataset's `joints`, through `robot`; camera_joints must be empty (the
//    camera's chain is empty in the example; a moving camera chain has no
//    counterpart here and is refused);
//  * the robot is the example's createTwoAxisPositioner(): ROS-I's DH is
//    the classical (standard) convention Trans_z(d) Rot_z(theta)
//    Trans_x(r) Rot_x(alpha) = our standard_dh with a = r, and its table
//    [d, theta, r, alpha] is j1 [0, 0, 0, -90 deg] (limits +-180 deg),
//    j2 [-0.475 m, -90 deg, 0, 0] (limits +-360 deg); its base offset,
//    Trans(2.2, 0, 1.6) Rot_x(90 deg) in the world, is base_from_link0, so
//    "base" is ROS-I's world = the camera mount;
//  * setup eye_to_hand: base_from_camera = camera_mount_to_camera,
//    flange_from_target = target_mount_to_target (the chain's tip is the
//    target mount). The guesses are echoed in a note (a dataset has no
//    initial guesses); ROS-I also refines the world-to-positioner base
//    (guess identity), kept fixed here (`calibrate --refine_robot` refines
//    the DH offsets).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace internal {

namespace {

// {x, y, z, qw, qx, qy, qz} by key.
bool KeyedPose(const YAML::Node& node, const std::string& file,
               const std::string& what, RotationTolerance* tolerance,
               Rigid3d* pose, std::string* error) {
  const char* const keys[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  double v[7];
  if (!node || !node.IsMap()) {
    *error = Where(file, node ? node.Mark().line + 1 : 0) + ": " + what +
             " is not a map {x, y, z, qw, qx, qy, qz}";
    return false;
  }
  for (int k = 0; k < 7; ++k) {
    const YAML::Node n = node[keys[k]];
    if (!n || !n.IsScalar() || !ParseDouble(n.Scalar(), &v[k])) {
      *error = Where(file, (n ? n : node).Mark().line + 1) + ": " + what +
               "." + keys[k] + (n ? " is not a number" : " is missing");
      return false;
    }
  }
  Eigen::Quaterniond q;
  double norm = 0.0;
  std::string why;
  if (!CheckedQuaternion(v[3], v[4], v[5], v[6], &q, &norm, &why)) {
    *error = Where(file, node.Mark().line + 1) + ": " + what + ": " + why;
    return false;
  }
  tolerance->AddQuaternion(norm);
  *pose = Rigid3d(q, Eigen::Vector3d(v[0], v[1], v[2]));
  return true;
}

RobotModel TwoAxisPositioner() {
  RobotModel robot;
  robot.name = "industrial_calibration two-axis positioner";
  robot.convention = DhConvention::kStandard;
  DhJoint j1;
  j1.alpha = -M_PI / 2.0;
  j1.has_limits = true;
  j1.lower = -M_PI;
  j1.upper = M_PI;
  DhJoint j2;
  j2.d = -0.475;
  j2.theta = -M_PI / 2.0;
  j2.has_limits = true;
  j2.lower = -2.0 * M_PI;
  j2.upper = 2.0 * M_PI;
  robot.joints = {j1, j2};
  robot.base_from_link0 = Rigid3d::FromRotationTranslation(
      Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::Vector3d(2.2, 0.0, 1.6));
  return robot;
}

std::string Describe(const Rigid3d& pose) {
  std::ostringstream s;
  s.precision(4);
  const Eigen::AngleAxisd aa(pose.RotationMatrix());
  s << "t = (" << 1e3 * pose.translation.x() << ", "
    << 1e3 * pose.translation.y() << ", " << 1e3 * pose.translation.z()
    << ") mm, " << aa.angle() * 180.0 / M_PI << " deg";
  return s.str();
}

}  // namespace

bool ImportIndustrialKinematic(const std::string& file,
                               const ImportOptions& options, Dataset* dataset,
                               std::vector<std::string>* notes,
                               std::string* error) {
  std::string text;
  if (!ReadTextFile(file, &text, error)) return false;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    *error = Where(file, e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!root.IsMap()) {
    *error = file + ": expected a map of measurements {camera_joints, "
                    "target_joints, pose} (industrial_calibration's "
                    "kinematic calibration)";
    return false;
  }
  Dataset& d = *dataset;
  d.robot = TwoAxisPositioner();
  RotationTolerance tolerance;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string id = it->first.Scalar();
    const YAML::Node m = it->second;
    const int line = it->first.Mark().line + 1;
    if (!m.IsMap()) {
      *error = Where(file, line) + ": measurement " + id + " is not a map";
      return false;
    }
    const YAML::Node camera_joints = m["camera_joints"];
    if (camera_joints && camera_joints.size() > 0) {
      *error = Where(file, camera_joints.Mark().line + 1) + ": measurement " +
               id + ": camera_joints is not empty (a camera on a moving "
                    "chain has no counterpart in a dataset)";
      return false;
    }
    const YAML::Node joints = m["target_joints"];
    if (!joints || !joints.IsSequence() || joints.size() != 2) {
      *error = Where(file, (joints ? joints : m).Mark().line + 1) +
               ": measurement " + id +
               ": target_joints must be the positioner's 2 joint readings";
      return false;
    }
    Sample sample;
    sample.id = id;
    std::vector<double> q(2);
    for (int k = 0; k < 2; ++k) {
      if (!joints[k].IsScalar() || !ParseDouble(joints[k].Scalar(), &q[k])) {
        *error = Where(file, joints[k].Mark().line + 1) + ": measurement " +
                 id + ": target_joints[" + std::to_string(k) +
                 "] is not a number";
        return false;
      }
    }
    sample.joints = q;
    Rigid3d camera_from_target;
    if (!KeyedPose(m["pose"], file, "measurement " + id + ": pose", &tolerance,
                   &camera_from_target, error)) {
      return false;
    }
    sample.camera_from_target = camera_from_target;
    d.samples.push_back(sample);
  }
  d.setup = options.setup.value_or(Setup::kEyeToHand);
  notes->push_back(
      "kinematic calibration layout: " + std::to_string(d.samples.size()) +
      " measurements of " + file +
      "; pose = camera_to_target = camera_from_target (metres), "
      "target_joints = the positioner's joints (radians)");
  notes->push_back(
      "robot: industrial_calibration's two-axis positioner "
      "(examples/kinematic_calibration.cpp): standard DH [d, theta, r, "
      "alpha] j1 [0, 0, 0, -90 deg], j2 [-0.475 m, -90 deg, 0, 0], "
      "base_from_link0 = its base offset Trans(2.2, 0, 1.6) m Rot_x(90 deg); "
      "base = ROS-I's world (the camera mount), kept fixed");
  notes->push_back(std::string("setup: ") + SetupName(d.setup) +
                   (options.setup ? " (given)"
                                  : " (a fixed camera measures the target "
                                    "on the positioner)"));
  tolerance.Report(file, notes);

  const std::string guesses =
      JoinPath(ParentPath(file), "pose_initial_guesses.yaml");
  if (IsRegularFile(guesses)) {
    try {
      const YAML::Node g = YAML::LoadFile(guesses);
      Rigid3d camera_guess, target_guess;
      if (KeyedPose(g["camera_mount_to_camera_guess"], guesses,
                    "camera_mount_to_camera_guess", &tolerance, &camera_guess,
                    error) &&
          KeyedPose(g["target_mount_to_target_guess"], guesses,
                    "target_mount_to_target_guess", &tolerance, &target_guess,
                    error)) {
        notes->push_back("not mapped: the initial guesses of " + guesses +
                         " (a dataset has none): base_from_camera " +
                         Describe(camera_guess) + ", flange_from_target " +
                         Describe(target_guess));
      } else {
        return false;
      }
    } catch (const YAML::Exception& e) {
      *error = Where(guesses, e.mark.line + 1) + ": " + e.msg;
      return false;
    }
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
