// Modified-DH chains written as URDF chains, composed from elementary
// motions (independently of core's DhLink and UrdfLink), for the tests of
// URDF chains: as a RobotModel and as URDF text.
#ifndef HANDEYE_TESTS_CORE_URDF_TEST_UTIL_H_
#define HANDEYE_TESTS_CORE_URDF_TEST_UTIL_H_

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "core/kinematics.h"
#include "core/rigid3.h"

namespace handeye {
namespace testing {

// A gantry: three prismatic axes and a revolute wrist; modified DH, base
// and flange at the identity, no joint limits.
inline RobotModel DhGantry() {
  constexpr double kDeg = M_PI / 180.0;
  RobotModel robot;
  robot.name = "gantry";
  DhJoint z;
  z.type = JointType::kPrismatic;
  z.d = 0.2;
  DhJoint y = z;
  y.alpha = -90 * kDeg;
  DhJoint x = z;
  x.alpha = 90 * kDeg;
  x.theta = 90 * kDeg;
  DhJoint wrist;
  wrist.a = 0.03;
  wrist.alpha = 30 * kDeg;
  wrist.d = 0.07;
  robot.joints = {z, y, x, wrist};
  return robot;
}

// Joint i of a modified-DH chain as a URDF joint with axis z: RotZ(theta +
// q) TransZ(d) = TransZ(d) RotZ(theta) RotZ(q), so the origin is
// RotX(alpha) TransX(a) TransZ(d) RotZ(theta) (revolute); a prismatic joint
// RotZ(theta) TransZ(d + q) has origin RotX(alpha) TransX(a) RotZ(theta)
// TransZ(d).
inline Rigid3d DhJointOrigin(const DhJoint& j) {
  const Eigen::Matrix3d rx =
      Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(j.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Both orders give the same transform: TransZ(d) commutes with RotZ.
  const Eigen::Vector3d t =
      Eigen::Vector3d(j.a, 0, 0) + rx * Eigen::Vector3d(0, 0, j.d);
  return Rigid3d::FromRotationTranslation(rx * rz, t);
}

// `dh` (modified DH) as a URDF chain: joint i named "j<i>", its origin
// DhJointOrigin, base_from_link0 folded into joint 1.
inline RobotModel UrdfModelFromDh(const RobotModel& dh) {
  RobotModel out;
  out.name = dh.name;
  out.last_from_flange = dh.last_from_flange;
  for (int i = 0; i < dh.NumJoints(); ++i) {
    DhJoint joint = dh.joints[i];
    UrdfJoint geometry;
    geometry.name = "j" + std::to_string(i + 1);
    geometry.origin = DhJointOrigin(joint);
    if (i == 0) geometry.fixed_before = dh.base_from_link0;
    joint.a = joint.alpha = joint.d = joint.theta = 0.0;
    out.joints.push_back(joint);
    out.urdf.push_back(geometry);
  }
  return out;
}

inline std::string UrdfOriginXml(const Rigid3d& pose) {
  // URDF rpy: R = RotZ(yaw) RotY(pitch) RotX(roll).
  const Eigen::Vector3d ypr = pose.RotationMatrix().eulerAngles(2, 1, 0);
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "<origin xyz=\"%.17g %.17g %.17g\" rpy=\"%.17g %.17g %.17g\"/>",
                pose.translation.x(), pose.translation.y(),
                pose.translation.z(), ypr[2], ypr[1], ypr[0]);
  return buffer;
}

// `dh` (modified DH, revolute and prismatic) as URDF text: links "world",
// "base", "link1".., "flange"; a fixed joint "mount" world -> base carrying
// base_from_link0, a fixed joint "tool" from the last link to the flange
// carrying last_from_flange; with `split_third`, joint 3's origin split into
// a fixed joint "j3_mount" (RotX(alpha) TransX(a)) and the movable rest.
inline std::string UrdfTextFromDh(const RobotModel& dh, bool split_third) {
  std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"" + dh.name +
                    "\">\n  <link name=\"world\"/>\n  <link name=\"base\"/>\n";
  for (int i = 1; i <= dh.NumJoints(); ++i) {
    xml += "  <link name=\"link" + std::to_string(i) + "\"/>\n";
  }
  xml += "  <link name=\"flange\"/>\n";
  xml += "  <joint name=\"mount\" type=\"fixed\"><parent link=\"world\"/>"
         "<child link=\"base\"/>" +
         UrdfOriginXml(dh.base_from_link0) + "</joint>\n";
  for (int i = 0; i < dh.NumJoints(); ++i) {
    const DhJoint& j = dh.joints[i];
    std::string parent = i == 0 ? "base" : "link" + std::to_string(i);
    const std::string child = "link" + std::to_string(i + 1);
    Rigid3d origin = DhJointOrigin(j);
    if (split_third && i == 2) {
      const Rigid3d mount = Rigid3d::FromRotationTranslation(
          Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX())
              .toRotationMatrix(),
          Eigen::Vector3d(j.a, 0, 0));
      xml += "  <link name=\"link3_mount\"/>\n  <joint name=\"j3_mount\" "
             "type=\"fixed\"><parent link=\"" + parent +
             "\"/><child link=\"link3_mount\"/>" + UrdfOriginXml(mount) +
             "</joint>\n";
      parent = "link3_mount";
      origin = mount.Inverse() * origin;
    }
    const bool prismatic = j.type == JointType::kPrismatic;
    std::string limit;
    if (j.has_limits) {
      char buffer[160];
      std::snprintf(buffer, sizeof(buffer),
                    "<limit lower=\"%.17g\" upper=\"%.17g\" effort=\"1\" "
                    "velocity=\"1\"/>",
                    j.lower, j.upper);
      limit = buffer;
    } else if (prismatic) {
      limit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    }
    const std::string type =
        prismatic ? "prismatic" : (j.has_limits ? "revolute" : "continuous");
    xml += "  <joint name=\"j" + std::to_string(i + 1) + "\" type=\"" + type +
           "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
           "\"/>" + UrdfOriginXml(origin) + "<axis xyz=\"0 0 1\"/>" + limit +
           "</joint>\n";
  }
  xml += "  <joint name=\"tool\" type=\"fixed\"><parent link=\"link" +
         std::to_string(dh.NumJoints()) +
         "\"/><child link=\"flange\"/>" + UrdfOriginXml(dh.last_from_flange) +
         "</joint>\n</robot>\n";
  return xml;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_CORE_URDF_TEST_UTIL_H_
