#include "core/sim/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "core/axyb_mapping.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rotation.h"
#include "core/target.h"
#include "tests/test_util.h"
#include "tests/core/sim/scene_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::Rigid3Near;

constexpr double kDeg = M_PI / 180.0;
using testing::ChainCameraFromTarget;
using testing::MakeScene;
using testing::ResidualCoordinates;
using testing::Mean;
using testing::Scene;
using testing::StdDev;

TEST(SynthesizeScene, CornerNoiseHasTheStatedSigma) {
  for (double sigma : {0.3, 1.0}) {
    SceneOptions options;
    options.pixel_noise = sigma;
    options.seed = 3;
    const Scene scene = MakeScene(options);
    const std::vector<double> residuals = ResidualCoordinates(scene, false);
    ASSERT_GE(residuals.size(), 1000u);
    EXPECT_NEAR(StdDev(residuals), sigma, 0.1 * sigma);
    EXPECT_NEAR(Mean(residuals), 0.0, 0.1 * sigma);
  }
  SceneOptions options;
  options.pixel_noise = 0.0;
  const std::vector<double> exact =
      ResidualCoordinates(MakeScene(options), false);
  for (double r : exact) EXPECT_NEAR(r, 0.0, 1e-9);
}

TEST(SynthesizeScene, OutlierFractionRespected) {
  SceneOptions options;
  options.outlier_fraction = 0.1;
  options.outlier_px = 20.0;
  options.pixel_noise = 0.3;
  const Scene scene = MakeScene(options);
  const int total = 20 * 54;
  EXPECT_EQ(scene.truth.num_corners, total);
  EXPECT_EQ(scene.truth.num_outliers, 108);
  int counted = 0;
  for (const SceneView& view : scene.truth.views) {
    counted += static_cast<int>(view.outlier_ids[0].size());
  }
  EXPECT_EQ(counted, 108);
  // Outliers are off by outlier_px, the rest by the noise only.
  const std::vector<Eigen::Vector3d> corners =
      CornersInTarget(*scene.dataset.target);
  for (size_t v = 0; v < scene.dataset.samples.size(); ++v) {
    const SceneView& view = scene.truth.views[v];
    for (const CornerObservation& c : scene.dataset.samples[v].corners) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(Project(
          *scene.dataset.camera, view.camera_from_target * corners[c.id], &uv));
      const double error = (c.uv - uv).norm();
      const bool outlier = std::binary_search(
          view.outlier_ids[0].begin(), view.outlier_ids[0].end(), c.id);
      if (outlier) {
        EXPECT_NEAR(error, 20.0, 2.0);
      } else {
        EXPECT_LT(error, 2.0);
      }
    }
  }
  const std::vector<double> inliers = ResidualCoordinates(scene, true);
  EXPECT_NEAR(StdDev(inliers), 0.3, 0.03);
}

TEST(SynthesizeScene, BadViewsAreFlagged) {
  SceneOptions options;
  options.bad_views = 3;
  const Scene scene = MakeScene(options);
  int bad = 0;
  for (size_t v = 0; v < scene.truth.views.size(); ++v) {
    const SceneView& view = scene.truth.views[v];
    const std::vector<double>& reported = *scene.dataset.samples[v].joints;
    Rigid3d reported_pose;
    ASSERT_TRUE(SampleBaseFromFlange(
        scene.dataset, scene.dataset.samples[v], &reported_pose));
    if (!view.bad) {
      EXPECT_EQ(reported, view.true_joints);
      continue;
    }
    ++bad;
    ASSERT_GE(view.bad_joint, 0);
    ASSERT_LT(view.bad_joint, 6);
    EXPECT_GE(std::abs(view.bad_offset), 5.0 * kDeg);
    EXPECT_LE(std::abs(view.bad_offset), 10.0 * kDeg);
    for (int i = 0; i < 6; ++i) {
      const double expected = i == view.bad_joint ? view.bad_offset : 0.0;
      EXPECT_NEAR(reported[i] - view.true_joints[i], expected, 1e-15);
    }
    EXPECT_GT(RotationDistance(reported_pose.RotationMatrix(),
                               view.base_from_flange.RotationMatrix()),
              4.9 * kDeg);
  }
  EXPECT_EQ(bad, 3);
}

TEST(SynthesizeScene, JointNoiseOnTheReportedJoints) {
  SceneOptions options;
  options.joint_noise = 1e-3;
  options.views = 40;
  const Scene scene = MakeScene(options);
  std::vector<double> differences;
  for (size_t v = 0; v < scene.truth.views.size(); ++v) {
    for (int i = 0; i < 6; ++i) {
      differences.push_back((*scene.dataset.samples[v].joints)[i] -
                            scene.truth.views[v].true_joints[i]);
    }
  }
  EXPECT_NEAR(StdDev(differences), 1e-3, 0.15e-3);
}

TEST(SynthesizeScene, DhNoiseMakesTheTrueRobotDiffer) {
  SceneOptions options;
  options.dh_noise_length = 1e-3;
  options.dh_noise_angle = 1e-3;
  const Scene scene = MakeScene(options);
  const RobotModel nominal = PaperRobot();
  const RobotModel& truth = scene.truth.robot;
  ASSERT_EQ(truth.NumJoints(), 6);
  ASSERT_EQ(scene.truth.dh_offsets.size(), 24u);
  double largest = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double* offset = &scene.truth.dh_offsets[kDhParametersPerJoint * i];
    EXPECT_DOUBLE_EQ(truth.joints[i].a, nominal.joints[i].a + offset[0]);
    EXPECT_DOUBLE_EQ(truth.joints[i].alpha,
                     nominal.joints[i].alpha + offset[1]);
    EXPECT_DOUBLE_EQ(truth.joints[i].d, nominal.joints[i].d + offset[2]);
    EXPECT_DOUBLE_EQ(truth.joints[i].theta,
                     nominal.joints[i].theta + offset[3]);
    for (int k = 0; k < 4; ++k)
      largest = std::max(largest, std::abs(offset[k]));
  }
  EXPECT_GT(largest, 5e-4);
  EXPECT_LT(largest, 5e-3);
  // The dataset carries the nominal model, the ground truth the true one.
  EXPECT_EQ(scene.dataset.robot->joints[1].a, nominal.joints[1].a);
  EXPECT_EQ(scene.dataset.ground_truth->robot->joints[1].a, truth.joints[1].a);
  // The offsets as FK offsets reproduce the true robot.
  const SceneView& view = scene.truth.views[0];
  EXPECT_THAT(
      ForwardKinematics(nominal, view.true_joints, &scene.truth.dh_offsets),
      Rigid3Near(view.base_from_flange, 1e-12, 1e-12));
  // The nominal model is off by about a millimetre.
  const double off = (ForwardKinematics(nominal, view.true_joints).translation -
                      view.base_from_flange.translation)
                         .norm();
  EXPECT_GT(off, 1e-4);
  EXPECT_LT(off, 2e-2);
}

TEST(SynthesizeScene, PoseOnlySamples) {
  SceneOptions options;
  options.use_joints = false;
  options.views = 30;
  const Scene exact = MakeScene(options);
  EXPECT_FALSE(exact.dataset.robot.has_value());
  EXPECT_FALSE(exact.dataset.ground_truth->robot.has_value());
  for (size_t v = 0; v < exact.dataset.samples.size(); ++v) {
    const Sample& s = exact.dataset.samples[v];
    EXPECT_FALSE(s.joints.has_value());
    ASSERT_TRUE(s.base_from_flange.has_value());
    EXPECT_THAT(
        *s.base_from_flange,
        Rigid3Near(exact.truth.views[v].base_from_flange, 1e-12, 1e-12));
  }

  options.pose_noise_rotation = 1e-3;
  options.pose_noise_translation = 2e-4;
  const Scene noisy = MakeScene(options);
  std::vector<double> rotation, translation;
  for (size_t v = 0; v < noisy.dataset.samples.size(); ++v) {
    const Rigid3d& truth = noisy.truth.views[v].base_from_flange;
    const Rigid3d& reported = *noisy.dataset.samples[v].base_from_flange;
    // R_reported = R_true Exp(w): w on the right.
    const Eigen::Vector3d w =
        LogSO3(truth.RotationMatrix().transpose() * reported.RotationMatrix());
    const Eigen::Vector3d dt = reported.translation - truth.translation;
    for (int k = 0; k < 3; ++k) {
      rotation.push_back(w[k]);
      translation.push_back(dt[k]);
    }
  }
  EXPECT_NEAR(StdDev(rotation), 1e-3, 0.25e-3);
  EXPECT_NEAR(StdDev(translation), 2e-4, 0.5e-4);
}

TEST(SynthesizeScene, CustomTargetAndRobotSide) {
  SceneOptions options;
  options.views = 8;
  options.target.cols = 7;
  options.target.rows = 5;
  options.target.square = 0.03;
  options.robot_side = Rigid3d::FromRotationTranslation(
      ExpSO3(Eigen::Vector3d(0.0, 0.3, 0.2)), Eigen::Vector3d(0.0, 0.05, 0.1));
  const Scene scene = MakeScene(options);
  EXPECT_THAT(scene.truth.robot_side,
              Rigid3Near(*options.robot_side, 0.0, 0.0));
  for (const Sample& s : scene.dataset.samples) {
    EXPECT_EQ(s.corners.size(), 35u);
  }
}

TEST(SynthesizeScene, FailsWithAClearMessageWhenNoViewFits) {
  SceneOptions options;
  options.views = 3;
  options.target.square = 0.5;  // a 4 m x 2.5 m board never fits at <= 1 m
  options.max_attempts_per_view = 5;
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(SynthesizeScene(options, &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("of 3 views in 15 attempts"));
  EXPECT_THAT(error, HasSubstr("board not wholly in the image"));
}

}  // namespace
}  // namespace handeye
