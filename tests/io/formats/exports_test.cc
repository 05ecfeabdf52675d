// The ready-to-paste exports of result.yaml (StandardExports), read back the
// way their consumers read them: the URDF rpy through URDF's own formula
// (fixed axes, R = Rz(yaw) Ry(pitch) Rx(roll)), the tf2 quaternion as
// x y z w, the 4x4 as a row-major nested list. Each must rebuild the
// transform to 1e-12, for a general rotation and at pitch = +-90 degrees.
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/dataset.h"
#include "core/rigid3.h"
#include "io/formats/result_io.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

constexpr double kTolerance = 1e-12;

// Every number in `text` (the separators "[],{}:\"=" and letters dropped),
// in order.
std::vector<double> Numbers(const std::string& text) {
  std::string cleaned;
  for (char c : text) {
    const bool numeric = (c >= '0' && c <= '9') || c == '.' || c == '-' ||
                         c == '+' || c == 'e';
    cleaned += numeric ? c : ' ';
  }
  std::istringstream in(cleaned);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    // "e" alone is a letter of a word, not part of a number.
    if (token.find_first_of("0123456789") == std::string::npos) continue;
    values.push_back(std::stod(token));
  }
  return values;
}

Eigen::Matrix3d Rx(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d Ry(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d Rz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The string after "rpy=\"" up to the next quote, and likewise for xyz.
std::string Attribute(const std::string& origin, const std::string& name) {
  const std::string key = name + "=\"";
  const size_t at = origin.find(key);
  if (at == std::string::npos) return "";
  const size_t end = origin.find('"', at + key.size());
  return origin.substr(at + key.size(), end - at - key.size());
}

void ExpectExportsRebuild(const std::map<std::string, std::string>& exports,
                          const std::string& name, const Rigid3d& pose,
                          bool check_urdf_rotation = true) {
  SCOPED_TRACE(name);
  const Eigen::Matrix3d r = pose.RotationMatrix();
  const Eigen::Vector3d& t = pose.translation;

  // URDF <origin xyz rpy/>.
  ASSERT_EQ(exports.count("urdf_origin." + name), 1u);
  const std::string origin = exports.at("urdf_origin." + name);
  const std::vector<double> xyz = Numbers(Attribute(origin, "xyz"));
  const std::vector<double> rpy = Numbers(Attribute(origin, "rpy"));
  ASSERT_EQ(xyz.size(), 3u) << origin;
  ASSERT_EQ(rpy.size(), 3u) << origin;
  const Eigen::Matrix3d urdf = Rz(rpy[2]) * Ry(rpy[1]) * Rx(rpy[0]);
  if (check_urdf_rotation) {
    EXPECT_LT((urdf - r).cwiseAbs().maxCoeff(), kTolerance)
        << origin << "\nrebuilt\n" << urdf << "\nexpected\n" << r;
  }
  EXPECT_LT((Eigen::Vector3d(xyz[0], xyz[1], xyz[2]) - t).norm(), kTolerance);

  // tf2_ros static_transform_publisher: x y z qx qy qz qw parent child.
  ASSERT_EQ(exports.count("ros_static_transform_publisher." + name), 1u);
  const std::string tf = exports.at("ros_static_transform_publisher." + name);
  std::istringstream in(tf);
  double x, y, z, qx, qy, qz, qw;
  std::string parent, child;
  ASSERT_TRUE(in >> x >> y >> z >> qx >> qy >> qz >> qw >> parent >> child)
      << tf;
  const size_t from = name.find("_from_");
  EXPECT_EQ(parent, name.substr(0, from));
  EXPECT_EQ(child, name.substr(from + 6));
  const Eigen::Matrix3d from_quaternion =
      Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  EXPECT_LT((from_quaternion - r).cwiseAbs().maxCoeff(), kTolerance) << tf;
  EXPECT_LT((Eigen::Vector3d(x, y, z) - t).norm(), kTolerance);

  // position_quaternion: {position: [x, y, z], orientation_xyzw: [...]}.
  const std::vector<double> pq =
      Numbers(exports.at("position_quaternion." + name));
  ASSERT_EQ(pq.size(), 7u);
  EXPECT_LT((Eigen::Quaterniond(pq[6], pq[3], pq[4], pq[5]).toRotationMatrix() -
             r).cwiseAbs().maxCoeff(),
            kTolerance);
  EXPECT_LT((Eigen::Vector3d(pq[0], pq[1], pq[2]) - t).norm(), kTolerance);

  // The 4x4, row-major.
  const std::vector<double> m = Numbers(exports.at("matrix." + name));
  ASSERT_EQ(m.size(), 16u);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      EXPECT_NEAR(m[4 * row + col], r(row, col), kTolerance) << row << col;
    }
    EXPECT_NEAR(m[4 * row + 3], t[row], kTolerance) << row;
  }
  EXPECT_EQ(m[12], 0.0);
  EXPECT_EQ(m[13], 0.0);
  EXPECT_EQ(m[14], 0.0);
  EXPECT_EQ(m[15], 1.0);
}

Rigid3d Pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  return Rigid3d::FromRotationTranslation(r, t);
}

TEST(ExportsTest, GeneralRotationsRebuildFromEveryForm) {
  for (int trial = 0; trial < 50; ++trial) {
    const Rigid3d robot_side = testing::RandomRigid(0.3);
    const Rigid3d world_side = testing::RandomRigid(1.0);
    const auto exports =
        StandardExports(Setup::kEyeInHand, robot_side, world_side);
    ExpectExportsRebuild(exports, "flange_from_camera", robot_side);
    ExpectExportsRebuild(exports, "base_from_target", world_side);
  }
}

// Rotations with pitch = +-90 degrees (fixed-axis rpy), where only roll - yaw
// (or roll + yaw) is determined: any split must rebuild the same rotation.
std::vector<Rigid3d> GimbalLockPoses() {
  std::vector<Rigid3d> poses;
  for (double pitch : {M_PI / 2, -M_PI / 2}) {
    for (double roll : {0.0, 0.3, -2.0}) {
      for (double yaw : {0.0, -1.1, 2.9}) {
        poses.push_back(Pose(Rz(yaw) * Ry(pitch) * Rx(roll),
                             Eigen::Vector3d(0.1, -0.2, 0.3)));
      }
    }
  }
  return poses;
}

TEST(ExportsTest, PitchNinetyDegreesRebuildsFromQuaternionAndMatrix) {
  for (const Rigid3d& pose : GimbalLockPoses()) {
    const auto exports = StandardExports(Setup::kEyeInHand, pose, pose);
    ExpectExportsRebuild(exports, "flange_from_camera", pose,
                         /*check_urdf_rotation=*/false);
  }
}

TEST(ExportsTest, PitchNinetyDegreesRebuildsFromUrdfRpy) {
  for (const Rigid3d& pose : GimbalLockPoses()) {
    const auto exports = StandardExports(Setup::kEyeInHand, pose, pose);
    ExpectExportsRebuild(exports, "flange_from_camera", pose);
  }
}

TEST(ExportsTest, EyeToHandNamesItsFrames) {
  const Rigid3d flange_from_target = testing::RandomRigid(0.2);
  const Rigid3d base_from_camera = testing::RandomRigid(1.0);
  const auto exports = StandardExports(Setup::kEyeToHand, flange_from_target,
                                       base_from_camera);
  std::vector<std::string> keys;
  for (const auto& [key, value] : exports) keys.push_back(key);
  const std::vector<std::string> expected = {
      "matrix.base_from_camera",
      "matrix.flange_from_target",
      "position_quaternion.base_from_camera",
      "position_quaternion.flange_from_target",
      "ros_static_transform_publisher.base_from_camera",
      "ros_static_transform_publisher.flange_from_target",
      "urdf_origin.base_from_camera",
      "urdf_origin.flange_from_target"};
  EXPECT_EQ(keys, expected);
  ExpectExportsRebuild(exports, "flange_from_target", flange_from_target);
  ExpectExportsRebuild(exports, "base_from_camera", base_from_camera);
  // tf2 argument order: parent frame, then child.
  const std::string tf =
      exports.at("ros_static_transform_publisher.base_from_camera");
  EXPECT_EQ(tf.substr(tf.size() - std::string(" base camera").size()),
            " base camera");
}

}  // namespace
}  // namespace handeye
