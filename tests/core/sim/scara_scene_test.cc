// The SCARA of the simulator (core/kinematics.h ScaraRobot, core/sim/
// planar_views.h): R R P R with every axis vertical, views found for both
// setups within the joint limits, every flange rotation about the vertical,
// corners that are the projections of the truth.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/axyb_mapping.h"
#include "core/camera.h"
#include "core/kinematics.h"
#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"

namespace handeye {
namespace {

TEST(ScaraRobot, IsRrprWithVerticalAxes) {
  const RobotModel robot = ScaraRobot();
  ASSERT_EQ(robot.NumJoints(), 4);
  EXPECT_EQ(robot.joints[2].type, JointType::kPrismatic);
  EXPECT_TRUE(IsPlanarChain(robot));
  EXPECT_FALSE(IsPlanarChain(PaperRobot()));
  EXPECT_FALSE(IsPlanarChain(PandaRobot()));
  RobotModel by_name;
  ASSERT_TRUE(BuiltinRobot("scara", &by_name));
  EXPECT_EQ(by_name.name, "scara");
  // The quill lowers the flange by its reading, the wrist turns it about
  // the vertical; the elbow at 90 deg puts the flange at (0.35, 0.30).
  const Rigid3d a = ForwardKinematics(robot, {0.0, M_PI / 2, 0.10, 0.0});
  const Rigid3d b = ForwardKinematics(robot, {0.0, M_PI / 2, 0.20, 0.7});
  EXPECT_NEAR(a.translation.x(), 0.35, 1e-12);
  EXPECT_NEAR(a.translation.y(), 0.30, 1e-12);
  EXPECT_NEAR(a.translation.z() - b.translation.z(), 0.10, 1e-12);
  const Eigen::Vector3d turn =
      LogSO3(a.RotationMatrix().transpose() * b.RotationMatrix());
  EXPECT_NEAR(std::abs(turn.z()), 0.7, 1e-12);
  EXPECT_NEAR(turn.head<2>().norm(), 0.0, 1e-12);
}

class ScaraScene : public ::testing::TestWithParam<Setup> {};

TEST_P(ScaraScene, ViewsWithinTheLimitsTurningAboutTheVertical) {
  SceneOptions options;
  options.setup = GetParam();
  options.robot = ScaraRobot();
  options.views = 20;
  options.pixel_noise = 0.0;
  options.seed = 5;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(options, &dataset, &truth, &error)) << error;
  ASSERT_EQ(dataset.samples.size(), 20u);
  const std::vector<Eigen::Vector3d> corners =
      CornersInTarget(*dataset.target);
  const Eigen::Matrix3d r0 = truth.views[0].base_from_flange.RotationMatrix();
  double largest_turn = 0.0;
  for (size_t v = 0; v < truth.views.size(); ++v) {
    const SceneView& view = truth.views[v];
    for (int j = 0; j < 4; ++j) {
      const DhJoint& joint = options.robot.joints[j];
      EXPECT_GE(view.true_joints[j], joint.lower);
      EXPECT_LE(view.true_joints[j], joint.upper);
    }
    // Relative to the first view, a turn about the base's vertical only.
    const Eigen::Vector3d turn =
        LogSO3(view.base_from_flange.RotationMatrix() * r0.transpose());
    EXPECT_LT(turn.head<2>().norm(), 1e-12);
    largest_turn = std::max(largest_turn, std::abs(turn.z()));
    // The corners are the projections of the chain (noise-free).
    const Rigid3d camera_from_target = SceneCameraFromTarget(
        options.setup, truth.robot_side, truth.world_side,
        view.base_from_flange);
    const Sample& sample = dataset.samples[v];
    ASSERT_EQ(sample.corners.size(), corners.size());
    for (const CornerObservation& c : sample.corners) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(Project(*dataset.camera,
                          camera_from_target * corners[c.id], &uv));
      EXPECT_LT((uv - c.uv).norm(), 1e-9);
    }
  }
  // The views do turn (up to +-60 deg), or nothing would be determined.
  EXPECT_GT(largest_turn, 20.0 * M_PI / 180.0);
}

INSTANTIATE_TEST_SUITE_P(Setups, ScaraScene,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand),
                         [](const ::testing::TestParamInfo<Setup>& info) {
                           return info.param == Setup::kEyeInHand
                                      ? std::string("EyeInHand")
                                      : std::string("EyeToHand");
                         });

}  // namespace
}  // namespace handeye
