// refine_robot on URDF chains (7 offsets per joint: the zero offset and the
// joint origin's six components): the analytic Jacobians through
// GradientChecker (prismatic included), the identifiability fixing on the
// Panda and the positioner written as URDF, and the refined chain's
// prediction of held-out views.
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "core/kinematics.h"
#include "core/sim/synthetic_scene.h"
#include "refine/internal/kinematic_corner_cost.h"
#include "refine/pose_manifold.h"
#include "refine/refinement.h"
#include "tests/core/urdf_test_util.h"
#include "tests/refine/kinematic_test_util.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

using testing::FixedNames;
using testing::FixedReason;

constexpr double kDeg = M_PI / 180.0;

// The DH gantry written as URDF.
RobotModel UrdfGantry() {
  RobotModel urdf = testing::UrdfModelFromDh(testing::DhGantry());
  // A tilted axis, so that the Jacobians do not rest on axis = z.
  urdf.urdf[3].axis = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  return urdf;
}

TEST(UrdfCostJacobian, PrismaticChainCornerAndPoseCosts) {
  const auto robot = std::make_shared<const RobotModel>(UrdfGantry());
  const std::vector<double> q = {0.12, -0.05, 0.3, 0.4};
  ASSERT_EQ(ViewKinematics(robot, q).dh_size(), 28);
  std::vector<double> offsets(28);
  for (double& v : offsets) v = testing::Gaussian(1e-2);
  testing::ExpectKinematicCostJacobiansMatch(robot, q, offsets);
}

// Noise-free corners of `dh` written as a URDF chain with its offsets
// perturbed (0.5 mm / 0.05 deg): the refinement reaches zero residual, fixes
// the offsets the data cannot separate and names their partners, and the
// refined chain predicts held-out views exactly.
void CheckUrdfRefinement(const RobotModel& dh, Setup setup,
                         const std::string& robot_side_name,
                         const std::string& world_side_name) {
  constexpr int kViews = 36, kTraining = 30;
  SceneOptions scene;
  scene.setup = setup;
  scene.views = kViews;
  scene.pixel_noise = 0.0;
  scene.robot = testing::UrdfModelFromDh(dh);
  scene.dh_noise_length = 0.5e-3;
  scene.dh_noise_angle = 0.05 * kDeg;
  scene.seed = 21;
  Dataset clean;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &clean, &truth, &error)) << error;
  ASSERT_TRUE(clean.robot->IsUrdf());
  Dataset training = clean;
  training.samples.resize(kTraining);
  const RefineInput start = testing::PerturbedStart(truth, 0.5 * kDeg, 0.003);
  RefineOptions options;
  options.refine_robot = true;
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(training, start, options, &result, &summary))
      << summary.message;
  EXPECT_LT(summary.final_rms_px, 1e-5);
  const std::set<std::string> fixed = FixedNames(summary);
  // Joint 1's origin and zero offset act before every axis: a constant
  // transform on the base side, which the world-side unknown absorbs.
  for (const char* kind : {"offset", "x", "y", "z", "rx", "ry", "rz"}) {
    const std::string name = std::string("robot.j1.") + kind;
    EXPECT_TRUE(fixed.count(name)) << name;
    EXPECT_NE(FixedReason(summary, name).find(world_side_name),
              std::string::npos)
        << name << ": " << FixedReason(summary, name);
  }
  // Every other joint's rotation about its own axis (rz: the axis is z in
  // these chains) is its zero offset again; the last joint's (and its zero
  // offset) act after every axis, a constant transform on the flange side
  // which the robot-side unknown absorbs.
  const int n = dh.NumJoints();
  for (int j = 2; j <= n; ++j) {
    const std::string name = "robot.j" + std::to_string(j) + ".rz";
    const std::string partner =
        j < n ? "j" + std::to_string(j) + ".offset" : robot_side_name;
    EXPECT_TRUE(fixed.count(name)) << name;
    EXPECT_NE(FixedReason(summary, name).find(partner), std::string::npos)
        << name << ": " << FixedReason(summary, name);
  }
  const std::string last_offset = "robot.j" + std::to_string(n) + ".offset";
  EXPECT_NE(FixedReason(summary, last_offset).find(robot_side_name),
            std::string::npos)
      << last_offset << ": " << FixedReason(summary, last_offset);
  EXPECT_LT(fixed.size(), 7u * dh.NumJoints());
  ASSERT_TRUE(result.robot.has_value() && result.robot->IsUrdf());
  double worst = 0.0, nominal = 0.0;
  for (int i = kTraining; i < kViews; ++i) {
    const std::vector<double>& q = *clean.samples[i].joints;
    const Rigid3d predicted = SceneCameraFromTarget(
        setup, result.robot_side, result.world_side,
        ForwardKinematics(*result.robot, q));
    const Rigid3d unrefined = SceneCameraFromTarget(
        setup, truth.robot_side, truth.world_side,
        ForwardKinematics(*clean.robot, q));
    const Rigid3d& actual = truth.views[i].camera_from_target;
    worst = std::max(worst,
                     (predicted.translation - actual.translation).norm());
    nominal = std::max(nominal,
                       (unrefined.translation - actual.translation).norm());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(nominal, 1e-4);
}

TEST(UrdfRefineRobot, PandaEyeInHand) {
  CheckUrdfRefinement(PandaRobot(), Setup::kEyeInHand, "flange_from_camera",
                      "base_from_target");
}

TEST(UrdfRefineRobot, PositionerEyeToHand) {
  CheckUrdfRefinement(PositionerRobot(), Setup::kEyeToHand,
                      "flange_from_target", "base_from_camera");
}

}  // namespace
}  // namespace handeye
