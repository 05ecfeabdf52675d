// refine_robot on chains that are not six-joint arms: the Franka Panda
// (seven joints, Monte-Carlo against the Cramer-Rao bound), a two-axis
// positioner carrying the target past a fixed camera (corners and pose-only
// samples), and the Jacobians of prismatic chains through GradientChecker.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/sim/synthetic_scene.h"
#include "refine/crlb.h"
#include "refine/internal/kinematic_corner_cost.h"
#include "refine/pose_manifold.h"
#include "refine/refinement.h"
#include "tests/refine/kinematic_test_util.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::DhGantry;
using testing::ExpectKinematicCostJacobiansMatch;
using testing::FixedNames;
using testing::FixedReason;
using testing::LongTests;
using testing::PerturbedStart;
using testing::PoseError;

constexpr double kDeg = M_PI / 180.0;

TEST(KinematicCostJacobian, PrismaticChainCornerAndPoseCosts) {
  const auto robot = std::make_shared<const RobotModel>(DhGantry());
  std::vector<double> dh(16);
  for (double& v : dh) v = testing::Gaussian(1e-3);
  ExpectKinematicCostJacobiansMatch(robot, {0.12, -0.05, 0.3, 0.4}, dh);
}

SceneOptions PandaScene(int views, uint64_t seed) {
  SceneOptions scene;
  scene.setup = Setup::kEyeInHand;
  scene.views = views;
  scene.pixel_noise = 0.0;
  scene.robot = PandaRobot();
  scene.dh_noise_length = 0.5e-3;
  scene.dh_noise_angle = 0.05 * kDeg;
  scene.seed = seed;
  return scene;
}

// Monte-Carlo on the Panda: 30 views, 0.3 px, DH perturbed by 0.5 mm /
// 0.05 deg, robot refined. The error of (X, Y) is measured against the
// identifiable truth (the noise-free refinement: the offsets the data
// cannot separate held at nominal, X and Y absorbing them).
TEST(PandaRefineRobot, IdentifiabilityAndMonteCarloAgainstTheBound) {
  constexpr int kViews = 30;
  constexpr double kPixelNoise = 0.3;
  Dataset clean;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(PandaScene(kViews, 5), &clean, &truth, &error))
      << error;
  ASSERT_EQ(clean.robot->NumJoints(), 7);
  const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.003);
  RefineOptions options;
  options.refine_robot = true;
  RefineResult reference;
  RefineSummary reference_summary;
  ASSERT_TRUE(Refine(clean, start, options, &reference, &reference_summary))
      << reference_summary.message;
  EXPECT_LT(reference_summary.final_rms_px, 1e-5);
  // Modified DH: joint 1's a and alpha act before the first axis (they move
  // the whole arm: base_from_target absorbs them) and the last joint's d and
  // theta after the last axis (flange_from_camera absorbs them).
  const std::set<std::string> fixed = FixedNames(reference_summary);
  for (const char* name : {"robot.joint1.a", "robot.joint1.alpha",
                           "robot.joint7.d", "robot.joint7.theta"}) {
    EXPECT_TRUE(fixed.count(name)) << name;
  }
  EXPECT_NE(FixedReason(reference_summary, "robot.joint1.a")
                .find("base_from_target"),
            std::string::npos)
      << FixedReason(reference_summary, "robot.joint1.a");
  EXPECT_NE(FixedReason(reference_summary, "robot.joint7.theta")
                .find("flange_from_camera"),
            std::string::npos)
      << FixedReason(reference_summary, "robot.joint7.theta");
  EXPECT_LT(fixed.size(), 12u);

  SceneTruth identifiable = truth;
  identifiable.robot_side = reference.robot_side;
  identifiable.world_side = reference.world_side;
  // The bound of an estimator that refines the same offsets.
  CrlbOptions crlb;
  crlb.pixel_sigma = kPixelNoise;
  crlb.dh_free.assign(4 * 7, true);
  const char* const kinds[4] = {"a", "alpha", "d", "theta"};
  for (int i = 0; i < 28; ++i) {
    const std::string name =
        "robot.joint" + std::to_string(i / 4 + 1) + "." + kinds[i % 4];
    crlb.dh_free[i] = fixed.count(name) == 0;
  }
  Eigen::Matrix<double, 12, 12> bound;
  ASSERT_TRUE(CramerRaoBound(clean, truth, crlb, &bound, &error)) << error;

  const int trials = LongTests() ? 50 : 6;
  double sum_e2 = 0.0, nees = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    Dataset noisy = clean;
    AddPixelNoise(kPixelNoise, &noisy);
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(noisy, start, options, &result, &summary))
        << summary.message;
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    ASSERT_EQ(FixedNames(summary), fixed);
    const Eigen::Matrix<double, 12, 1> e = PoseError(result, identifiable);
    sum_e2 += e.squaredNorm();
    const Eigen::MatrixXd p =
        result.covariance.covariance.topLeftCorner(12, 12);
    nees += e.dot(p.ldlt().solve(e)) / 12.0;
  }
  const double rmse = std::sqrt(sum_e2 / trials);
  const double bound_rmse = std::sqrt(bound.trace());
  nees /= trials;
  RecordProperty("rmse_over_bound", std::to_string(rmse / bound_rmse));
  RecordProperty("nees_per_dimension", std::to_string(nees));
  // Windows from the trials: the mean of trials x 12 squared standard
  // normals has a standard deviation of sqrt(2 / (12 trials)); 3 of them.
  const double spread = 3.0 * std::sqrt(2.0 / (12.0 * trials));
  EXPECT_LT(rmse / bound_rmse, std::max(1.2, std::sqrt(1.0 + spread)));
  EXPECT_GT(nees, std::min(0.7, 1.0 - spread));
  EXPECT_LT(nees, std::max(1.3, 1.0 + spread));
}

SceneOptions PositionerScene(int views, uint64_t seed) {
  SceneOptions scene;
  scene.setup = Setup::kEyeToHand;
  scene.views = views;
  scene.pixel_noise = 0.0;
  scene.robot = PositionerRobot();
  scene.dh_noise_length = 0.5e-3;
  scene.dh_noise_angle = 0.1 * kDeg;
  scene.seed = seed;
  return scene;
}

// A two-axis positioner with perturbed offsets, the target on its table and
// a fixed camera: refined from corners, the identifiability analysis names
// the offsets X and Y absorb; refined from pose-only samples
// (camera_from_target), the chain predicts held-out target poses to the
// measurement noise.
TEST(PositionerRefineRobot, CornersAndPoseOnlySamples) {
  constexpr int kViews = 50, kTraining = 30;
  Dataset clean;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(
      SynthesizeScene(PositionerScene(kViews, 3), &clean, &truth, &error))
      << error;
  ASSERT_EQ(clean.robot->NumJoints(), 2);
  const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.003);
  RefineOptions options;
  options.refine_robot = true;
  Dataset training = clean;
  training.samples.resize(kTraining);
  RefineResult corners;
  RefineSummary corners_summary;
  ASSERT_TRUE(Refine(training, start, options, &corners, &corners_summary))
      << corners_summary.message;
  EXPECT_LT(corners_summary.final_rms_px, 1e-5);
  const std::set<std::string> fixed = FixedNames(corners_summary);
  // Before the tilt axis: joint 1's a and alpha (base_from_camera absorbs
  // them); after the table axis: joint 2's d and theta (flange_from_target).
  for (const char* name : {"robot.joint1.a", "robot.joint1.alpha",
                           "robot.joint2.d", "robot.joint2.theta"}) {
    EXPECT_TRUE(fixed.count(name)) << name;
  }

  // Pose-only: every sample gives camera_from_target (measured with 0.2 mrad
  // and 0.2 mm noise) instead of corners.
  constexpr double kRot = 2e-4, kTrans = 2e-4;
  Dataset poses = clean;
  for (size_t i = 0; i < poses.samples.size(); ++i) {
    Sample& s = poses.samples[i];
    s.corners.clear();
    const Rigid3d& c = truth.views[i].camera_from_target;
    s.camera_from_target = Rigid3d::FromRotationTranslation(
        c.RotationMatrix() * ExpSO3(testing::GaussianVector(kRot)),
        c.translation + testing::GaussianVector(kTrans));
  }
  poses.target.reset();
  poses.camera.reset();
  Dataset pose_training = poses;
  pose_training.samples.resize(kTraining);
  RefineOptions pose_options = options;
  pose_options.pose_sigma_rotation_rad = kRot;
  pose_options.pose_sigma_translation_m = kTrans;
  // The measurement noise is known here: weigh the poses by it.
  pose_options.estimate_pose_sigma = false;
  RefineResult refined;
  RefineSummary summary;
  ASSERT_TRUE(Refine(pose_training, start, pose_options, &refined, &summary))
      << summary.message;
  ASSERT_TRUE(refined.robot.has_value());
  // Held-out prediction of the target position in the camera, against the
  // measured pose (whose noise per axis is kTrans).
  double sum2 = 0.0, nominal2 = 0.0;
  int n = 0;
  for (int i = kTraining; i < kViews; ++i) {
    const std::vector<double>& q = *poses.samples[i].joints;
    const Rigid3d predicted = SceneCameraFromTarget(
        Setup::kEyeToHand, refined.robot_side, refined.world_side,
        ForwardKinematics(*refined.robot, q));
    const Rigid3d nominal = SceneCameraFromTarget(
        Setup::kEyeToHand, truth.robot_side, truth.world_side,
        ForwardKinematics(*clean.robot, q));
    const Rigid3d& actual = *poses.samples[i].camera_from_target;
    sum2 += (predicted.translation - actual.translation).squaredNorm();
    nominal2 += (nominal.translation - actual.translation).squaredNorm();
    n += 3;
  }
  const double rms = std::sqrt(sum2 / n);
  RecordProperty("held_out_rms_over_noise", std::to_string(rms / kTrans));
  EXPECT_LT(rms, 1.2 * kTrans);
  EXPECT_GT(std::sqrt(nominal2 / n), 2.0 * kTrans);
}

}  // namespace
}  // namespace handeye
