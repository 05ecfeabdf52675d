// The error at the working point (tools/calib/working_points.h): the
// calibration's share against the Monte-Carlo scatter of the point through
// many calibrations of the same truth, the robot's share against sampled
// robot pose errors, and the eye-to-hand map. Trials: HANDEYE_LONG_TESTS=1
// runs 800 calibrations, the default suite 60.
#include "tools/calib/working_points.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "tests/stat_windows.h"
#include "tests/tools/calib/verify_test_util.h"

namespace handeye {
namespace {

using testing::CalibrateScene;
using testing::MakeVerifyScene;
using testing::VerifyScene;

// Per principal axis of `predicted`: sqrt(mean (a . e)^2 / a^T P a).
Eigen::Vector3d ScatterRatios(const std::vector<Eigen::Vector3d>& errors,
                              const Eigen::Matrix3d& predicted) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(predicted);
  Eigen::Vector3d ratios;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = eig.eigenvectors().col(k);
    double ss = 0.0;
    for (const Eigen::Vector3d& e : errors) ss += a.dot(e) * a.dot(e);
    ratios[k] = std::sqrt(ss / errors.size() / eig.eigenvalues()[k]);
  }
  return ratios;
}

TEST(WorkingPointsTest, CalibrationShareMatchesMonteCarloScatter) {
  const int trials = testing::LongTests() ? 800 : 60;
  const VerifyScene reference = MakeVerifyScene(15, 900);
  WorkingPointSpec spec;
  spec.in_camera = Eigen::Vector3d(0.03, -0.02, 0.5);
  Rigid3d b;
  ASSERT_TRUE(SampleBaseFromFlange(reference.dataset,
                                   reference.dataset.samples[0], &b));
  const Eigen::Vector3d truth =
      b * (reference.truth.robot_side * spec.in_camera);
  std::vector<Eigen::Vector3d> errors;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int i = 0; i < trials; ++i) {
    const VerifyScene scene = MakeVerifyScene(15, 2000 + i);
    StoredCalibration stored;
    std::string error;
    ASSERT_TRUE(StoredCalibrationOf(CalibrateScene(scene.dataset), &stored,
                                    &error))
        << error;
    std::vector<WorkingPoint> points;
    ASSERT_TRUE(ComputeWorkingPoints(stored, reference.dataset, {spec},
                                     &points, &error))
        << error;
    ASSERT_EQ(points.size(), 1u);
    EXPECT_EQ(points[0].sample, reference.dataset.samples[0].id);
    EXPECT_EQ(points[0].robot_semi_axes_mm.norm(), 0.0);  // robot exact
    errors.push_back(points[0].in_base - truth);
    predicted += points[0].calibration_covariance / trials;
  }
  const Eigen::Vector3d ratios = ScatterRatios(errors, predicted);
  const testing::Window w = testing::RmseRatioWindow(trials, 1e-3 / 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(w.Contains(ratios[k])) << k << ": " << ratios[k] << " " << w;
  }
  RecordProperty("trials", trials);
  RecordProperty("ratio_x1000_axis0", static_cast<int>(1000 * ratios[0]));
  RecordProperty("ratio_x1000_axis1", static_cast<int>(1000 * ratios[1]));
  RecordProperty("ratio_x1000_axis2", static_cast<int>(1000 * ratios[2]));
}

// The robot's share (pose model) against base_from_flange errors drawn
// from the model and the nonlinear map applied; and the joints model
// against joint errors drawn likewise.
TEST(WorkingPointsTest, RobotShareMatchesSampledRobotErrors) {
  const VerifyScene scene = MakeVerifyScene(6, 901);
  const Sample& sample = scene.dataset.samples[1];
  StoredCalibration stored;
  stored.setup = Setup::kEyeInHand;
  stored.robot_side = scene.truth.robot_side;
  stored.world_side = scene.truth.world_side;
  WorkingPointSpec spec;
  spec.in_camera = Eigen::Vector3d(-0.05, 0.04, 0.45);
  spec.sample = sample.id;
  Rigid3d b;
  ASSERT_TRUE(SampleBaseFromFlange(scene.dataset, sample, &b));
  const Eigen::Vector3d in_flange = scene.truth.robot_side * spec.in_camera;
  const int draws = 4000;
  const testing::Window w = testing::RmseRatioWindow(draws, 1e-3 / 6);
  for (RobotNoise model : {RobotNoise::kPose, RobotNoise::kJoints}) {
    stored.robot_noise = model;
    stored.robot_rotation_rad = 0.05 * M_PI / 180.0;
    stored.robot_translation_m = 0.2e-3;
    stored.robot_joint_rad = 0.02 * M_PI / 180.0;
    std::vector<WorkingPoint> points;
    std::string error;
    ASSERT_TRUE(ComputeWorkingPoints(stored, scene.dataset, {spec}, &points,
                                     &error))
        << error;
    EXPECT_EQ(points[0].calibration_semi_axes_mm.norm(), 0.0);
    SceneRandom random(17);
    std::vector<Eigen::Vector3d> errors;
    for (int i = 0; i < draws; ++i) {
      Rigid3d moved = b;
      if (model == RobotNoise::kPose) {
        moved.rotation = b.rotation * QuaternionExp(random.GaussianVector(
                                          stored.robot_rotation_rad));
        moved.translation += random.GaussianVector(stored.robot_translation_m);
      } else {
        std::vector<double> q = *sample.joints;
        for (double& v : q) v += random.Gaussian(stored.robot_joint_rad);
        moved = ForwardKinematics(*scene.dataset.robot, q);
      }
      errors.push_back(moved * in_flange - b * in_flange);
    }
    const Eigen::Vector3d ratios =
        ScatterRatios(errors, points[0].robot_covariance);
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(w.Contains(ratios[k]))
          << RobotNoiseName(model) << " axis " << k << ": " << ratios[k];
    }
  }
}

TEST(WorkingPointsTest, EyeToHandMapsThroughBaseFromCamera) {
  StoredCalibration stored;
  stored.setup = Setup::kEyeToHand;
  stored.world_side.rotation = QuaternionExp(Eigen::Vector3d(0.1, -0.2, 0.3));
  stored.world_side.translation = Eigen::Vector3d(0.4, 0.1, 1.2);
  stored.covariance = Matrix12d::Identity() * 1e-8;
  Dataset dataset;
  dataset.setup = Setup::kEyeToHand;
  Sample s;
  s.id = "a";
  s.base_from_flange = Rigid3d();
  dataset.samples.push_back(s);
  WorkingPointSpec spec;
  spec.in_camera = Eigen::Vector3d(0.01, 0.02, 0.8);
  std::vector<WorkingPoint> points;
  std::string error;
  ASSERT_TRUE(
      ComputeWorkingPoints(stored, dataset, {spec}, &points, &error));
  EXPECT_TRUE(points[0].in_base.isApprox(stored.world_side * spec.in_camera,
                                         1e-12));
  // Only base_from_camera's block moves it: translation 1e-4 m per axis
  // plus the rotation's lever arm |p| 1e-4 rad.
  const double expected =
      3.0 * 1e-4 * std::sqrt(1.0 + spec.in_camera.squaredNorm()) * 1e3;
  EXPECT_NEAR(points[0].calibration_semi_axes_mm[0], expected, 1e-9);
  spec.sample = "missing";
  EXPECT_FALSE(
      ComputeWorkingPoints(stored, dataset, {spec}, &points, &error));
  EXPECT_NE(error.find("missing"), std::string::npos);
}

}  // namespace
}  // namespace handeye
