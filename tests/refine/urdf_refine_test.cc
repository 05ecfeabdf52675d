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
#include "refine/kinematic_corner_cost.h"
#include "refine/pose_manifold.h"
#include "refine/refinement.h"
#include "tests/core/urdf_test_util.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

RobotModel UrdfGantry() {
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
  RobotModel urdf = testing::UrdfModelFromDh(robot);
  // A tilted axis, so that the Jacobians do not rest on axis = z.
  urdf.urdf[3].axis = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  return urdf;
}

double MaxJacobianError(const ceres::CostFunction& cost,
                        const std::vector<double*>& parameters,
                        const std::vector<const ceres::Manifold*>& manifolds) {
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-3;
  ceres::GradientChecker checker(&cost, &manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), 1e-6, &results);
  double worst = 0.0;
  for (size_t b = 0; b < parameters.size(); ++b) {
    const Eigen::MatrixXd& a = results.local_jacobians[b];
    const Eigen::MatrixXd& n = results.local_numeric_jacobians[b];
    const double scale = std::max(1.0, n.cwiseAbs().maxCoeff());
    worst = std::max(worst, (a - n).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

TEST(UrdfCostJacobian, PrismaticChainCornerAndPoseCosts) {
  const auto robot = std::make_shared<const RobotModel>(UrdfGantry());
  const std::vector<double> q = {0.12, -0.05, 0.3, 0.4};
  const auto view = std::make_shared<const ViewKinematics>(robot, q);
  ASSERT_EQ(view->dh_size(), 28);
  std::vector<double> offsets(28), correction(4);
  for (double& v : offsets) v = testing::Gaussian(1e-2);
  for (double& v : correction) v = testing::Gaussian(1e-3);
  const Rigid3d bf = ForwardKinematics(*robot, q);
  const Rigid3d x = testing::RandomRigid(0.1);
  const Rigid3d camera_from_target(
      Eigen::Quaterniond(testing::RandomRotationInBall(0.3)),
      Eigen::Vector3d(0.02, -0.01, 0.5));
  const Rigid3d y = bf * x * camera_from_target;  // eye_in_hand
  double robot_side[7], world_side[7];
  Rigid3ToParameters(x, robot_side);
  Rigid3ToParameters(y, world_side);
  double intrinsics[4] = {800, 805, 320, 240};
  double distortion[8] = {-0.1, 0.02, 1e-4, -2e-4, 0, 0, 0, 0};
  const RigidRightManifold pose;
  for (bool corrected : {false, true}) {
    const KinematicCornerCost corner(Setup::kEyeInHand, view, corrected,
                                     Eigen::Vector3d(0.03, 0.02, 0),
                                     Eigen::Vector2d(330, 250), 0.5);
    std::vector<double*> p = {robot_side, world_side, intrinsics, distortion,
                              offsets.data()};
    std::vector<const ceres::Manifold*> m = {&pose, &pose, nullptr, nullptr,
                                             nullptr};
    if (corrected) {
      p.push_back(correction.data());
      m.push_back(nullptr);
    }
    EXPECT_LT(MaxJacobianError(corner, p, m), 1e-6) << corrected;
    const KinematicPoseCost pose_cost(Setup::kEyeInHand, view, corrected,
                                      testing::RandomRigid(0.5), 1e-3, 1e-3);
    std::vector<double*> pp = {robot_side, world_side, offsets.data()};
    std::vector<const ceres::Manifold*> pm = {&pose, &pose, nullptr};
    if (corrected) {
      pp.push_back(correction.data());
      pm.push_back(nullptr);
    }
    EXPECT_LT(MaxJacobianError(pose_cost, pp, pm), 1e-6) << corrected;
  }
}

std::set<std::string> FixedNames(const RefineSummary& summary) {
  std::set<std::string> out;
  for (const FixedParameter& f : summary.fixed) out.insert(f.name);
  return out;
}

std::string FixedReason(const RefineSummary& summary,
                        const std::string& name) {
  for (const FixedParameter& f : summary.fixed) {
    if (f.name == name) return f.reason;
  }
  return "";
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
