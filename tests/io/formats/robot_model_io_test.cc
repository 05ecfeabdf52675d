// The robot model of dataset.yaml: prismatic joints, joint limits, built-in
// chains, and the refusals of a DH row that omits a key and of joint
// readings outside their range, with their exact messages.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/kinematics.h"
#include "io/formats/dataset_io.h"

namespace handeye {
namespace {

const char kHead[] = R"(format: handeye-dataset/1
setup: eye_in_hand
units: {length: mm, angle: deg}
)";

std::string Dataset1(const std::string& robot, const std::string& joints) {
  return std::string(kHead) + robot +
         "samples:\n  - id: \"07\"\n    joints: " + joints +
         "\n    camera_from_target: {t: [0, 0, 500], rotvec: [0, 0, 0]}\n";
}

const char kGantry[] = R"(robot:
  convention: modified_dh
  joints:
    - {a: 0, alpha: 0, d: 200, theta: 0, type: prismatic, limits: [-100, 900]}
    - {a: 10, alpha: -90, d: 0, theta: 0, limits: [-170, 170]}
    - {a: 0, alpha: 90, d: 50, theta: 0}
)";

bool Parse(const std::string& text, Dataset* dataset, std::string* error) {
  return ParseDataset(text, "/data/dataset.yaml", dataset, nullptr, error);
}

TEST(RobotModelIo, PrismaticJointAndLimitsInFileUnits) {
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(Parse(Dataset1(kGantry, "[250, 30, -720]"), &dataset, &error))
      << error;
  const RobotModel& robot = *dataset.robot;
  ASSERT_EQ(robot.NumJoints(), 3);
  EXPECT_EQ(robot.joints[0].type, JointType::kPrismatic);
  EXPECT_EQ(robot.joints[1].type, JointType::kRevolute);
  EXPECT_TRUE(robot.joints[0].has_limits);
  EXPECT_NEAR(robot.joints[0].lower, -0.1, 1e-15);
  EXPECT_NEAR(robot.joints[0].upper, 0.9, 1e-15);
  EXPECT_NEAR(robot.joints[1].upper, 170 * M_PI / 180, 1e-15);
  EXPECT_FALSE(robot.joints[2].has_limits);
  const std::vector<double>& q = *dataset.samples[0].joints;
  EXPECT_NEAR(q[0], 0.25, 1e-15);  // a length: mm to m
  EXPECT_NEAR(q[1], 30 * M_PI / 180, 1e-15);
  EXPECT_NEAR(q[2], -720 * M_PI / 180, 1e-12);  // within 4 pi
  // The prismatic reading adds to d: 200 + 250 mm up; then joint 3's 50 mm
  // along its z, which the -90 / +90 twists and joint 2's 30 deg turn to
  // (sin 30, 0, cos 30) in the base; joint 2's a is 10 mm along x.
  const Rigid3d flange = ForwardKinematics(robot, q);
  EXPECT_NEAR(flange.translation.x(), 0.01 + 0.05 * 0.5, 1e-12);
  EXPECT_NEAR(flange.translation.y(), 0.0, 1e-12);
  EXPECT_NEAR(flange.translation.z(), 0.45 + 0.05 * std::sqrt(0.75), 1e-12);
}

TEST(RobotModelIo, BuiltinRobotsByName) {
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(Parse(Dataset1("robot: panda\n", "[0, -45, 0, -135, 0, 90, 45]"),
                    &dataset, &error))
      << error;
  EXPECT_EQ(dataset.robot->NumJoints(), 7);
  ASSERT_TRUE(Parse(Dataset1("robot: {model: positioner}\n", "[10, 200]"),
                    &dataset, &error))
      << error;
  EXPECT_EQ(dataset.robot->NumJoints(), 2);
}

TEST(RobotModelIo, MissingDhKeyIsRefusedByName) {
  const std::string robot = R"(robot:
  convention: modified_dh
  joints:
    - {a: 0, alpha: 0, d: 300, theta: 0}
    - {a: 0, d: 0, theta: 0}
)";
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(Parse(Dataset1(robot, "[0, 0]"), &dataset, &error));
  EXPECT_EQ(error,
            "/data/dataset.yaml:8: key 'robot.joints[1].alpha': missing DH "
            "key (every joint gives a, alpha, d and theta)");
}

TEST(RobotModelIo, JointOutsideItsLimitsIsRefusedNamingSampleAndJoint) {
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(Parse(Dataset1(kGantry, "[250, 171, 0]"), &dataset, &error));
  EXPECT_EQ(error,
            "/data/dataset.yaml:12: sample \"07\": key 'joints': joint 2 "
            "reading 171 is outside its limits [-170, 170]");
  EXPECT_FALSE(Parse(Dataset1(kGantry, "[-101, 0, 0]"), &dataset, &error));
  EXPECT_EQ(error,
            "/data/dataset.yaml:12: sample \"07\": key 'joints': joint 1 "
            "reading -101 is outside its limits [-100, 900]");
}

TEST(RobotModelIo, AbsurdRevoluteReadingWithoutLimitsIsRefused) {
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(Parse(Dataset1(kGantry, "[0, 0, 1e6]"), &dataset, &error));
  EXPECT_EQ(error,
            "/data/dataset.yaml:12: sample \"07\": key 'joints': joint 3 "
            "reading 1e+06 is outside |q| <= 4 pi (720) for a revolute "
            "joint without limits");
  EXPECT_FALSE(Parse(Dataset1(kGantry, "[0, 0, 1e308]"), &dataset, &error));
  EXPECT_NE(error.find("joint 3 reading 1e+308 is outside"), std::string::npos)
      << error;
}

TEST(RobotModelIo, TypeAndLimitsSurviveWriteAndRead) {
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(Parse(Dataset1(kGantry, "[250, 30, 0]"), &dataset, &error))
      << error;
  const std::string text = DatasetToYaml(dataset);
  Dataset again;
  ASSERT_TRUE(Parse(text, &again, &error)) << error << "\n" << text;
  ASSERT_EQ(again.robot->NumJoints(), 3);
  for (int i = 0; i < 3; ++i) {
    const DhJoint& a = dataset.robot->joints[i];
    const DhJoint& b = again.robot->joints[i];
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.has_limits, b.has_limits);
    EXPECT_NEAR(a.lower, b.lower, 1e-12);
    EXPECT_NEAR(a.upper, b.upper, 1e-12);
    EXPECT_NEAR(a.d, b.d, 1e-12);
  }
  EXPECT_NEAR((*again.samples[0].joints)[0], 0.25, 1e-12);
}

}  // namespace
}  // namespace handeye
