// Camera or robot? (refine/noise_model.h ChooseNoiseCause.) The decision
// at its boundaries: each case sits between a threshold and twice (or
// half) it, so moving either threshold by a factor of 2 flips it.
#include <gtest/gtest.h>

#include "refine/noise_model.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

TEST(NoiseCause, CameraThresholdIsTheChiSquareUpperPoint) {
  for (int dof = 1; dof <= 12; ++dof) {
    EXPECT_NEAR(CameraLrThreshold(dof),
                testing::ChiSquareQuantile(1.0 - 1e-3, dof), 2e-3)
        << dof;
  }
}

TEST(NoiseCause, EachThresholdMovedTwofoldFlipsADecision) {
  const int dof = 9;  // fx fy cx cy k1 k2 p1 p2 k3
  const double q = CameraLrThreshold(dof);  // 27.88
  const double r = kRobotNoiseLrThreshold;  // 9.55
  // Camera past its threshold by more than the robot past its own, and
  // the camera's statistic under twice its threshold: a camera threshold x2
  // gives the robot.
  EXPECT_EQ(ChooseNoiseCause(r + 2.0, 1.5 * q, dof), NoiseCause::kCamera);
  // The camera's statistic between half its threshold and the threshold,
  // the robot just past its own: a camera threshold / 2 gives the camera.
  EXPECT_EQ(ChooseNoiseCause(r + 1.0, 0.75 * q, dof), NoiseCause::kRobot);
  // The robot's statistic under twice its threshold, the camera's margin
  // smaller than the robot's: a robot threshold x2 gives the camera.
  EXPECT_EQ(ChooseNoiseCause(1.8 * r, q + 1.0, dof), NoiseCause::kRobot);
  // The robot's statistic between half its threshold and it: a robot
  // threshold / 2 makes a robot out of noise.
  EXPECT_EQ(ChooseNoiseCause(0.7 * r, 0.5 * q, dof), NoiseCause::kNone);
  // Both past, the larger margin wins.
  EXPECT_EQ(ChooseNoiseCause(r + 50.0, q + 60.0, dof), NoiseCause::kCamera);
  EXPECT_EQ(ChooseNoiseCause(r + 60.0, q + 50.0, dof), NoiseCause::kRobot);
  // No camera candidate (nothing free).
  EXPECT_EQ(ChooseNoiseCause(r + 1.0, 1e6, 0), NoiseCause::kRobot);
}

TEST(NoiseCause, ReasonNamesTheWinnerAndBothStatistics) {
  const std::string camera = CameraOrRobotReason(
      NoiseCause::kCamera, RobotNoise::kPose, 120.0, 900.0, 9);
  EXPECT_NE(camera.find("the camera"), std::string::npos) << camera;
  EXPECT_NE(camera.find("900"), std::string::npos) << camera;
  EXPECT_NE(camera.find("L_pose"), std::string::npos) << camera;
  const std::string robot = CameraOrRobotReason(
      NoiseCause::kRobot, RobotNoise::kPose, 120.0, 20.0, 9);
  EXPECT_NE(robot.find("the robot, not the camera, explains the data"), std::string::npos) << robot;
}

}  // namespace
}  // namespace handeye
