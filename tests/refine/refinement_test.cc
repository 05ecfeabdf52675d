#include "refine/refinement.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::AddPixelNoise;
using testing::Gaussian;
using testing::MakeScene;
using testing::PerturbedStart;
using testing::PoseError;
using testing::Rigid3Near;
using testing::Uniform;

constexpr double kDeg = M_PI / 180.0;

class NoiseFreeTest : public ::testing::TestWithParam<Setup> {};

TEST_P(NoiseFreeTest, RecoversTheTruthExactlyFromAPerturbedStart) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(GetParam(), 12, /*use_joints=*/false, &dataset, &truth);
  const RefineInput start = PerturbedStart(truth, 3.0 * kDeg, 0.02);
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, start, RefineOptions(), &result, &summary))
      << summary.message;
  EXPECT_EQ(summary.status, RefineStatus::kOk);
  EXPECT_THAT(result.robot_side, Rigid3Near(truth.robot_side, 1e-8, 1e-8));
  EXPECT_THAT(result.world_side, Rigid3Near(truth.world_side, 1e-8, 1e-8));
  EXPECT_GT(summary.initial_rms_px, 1.0);
  EXPECT_LT(summary.final_rms_px, 1e-6);
  EXPECT_TRUE(summary.rejected_corners.empty());
  EXPECT_TRUE(summary.rejected_views.empty());
  EXPECT_EQ(summary.samples.size(), dataset.samples.size());
}

INSTANTIATE_TEST_SUITE_P(Setups, NoiseFreeTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

TEST(RefineTest, PoseOnlySamplesRecoverTheTruth) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 10, false, &dataset, &truth);
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    dataset.samples[i].corners.clear();
    dataset.samples[i].camera_from_target = truth.views[i].camera_from_target;
  }
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 2.0 * kDeg, 0.01),
                     RefineOptions(), &result, &summary))
      << summary.message;
  EXPECT_THAT(result.robot_side, Rigid3Near(truth.robot_side, 1e-8, 1e-8));
  EXPECT_THAT(result.world_side, Rigid3Near(truth.world_side, 1e-8, 1e-8));
}

TEST(RefineTest, RefineRobotOnPoseSamplesIsRefusedWithAMessage) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 6, /*use_joints=*/false, &dataset, &truth);
  dataset.robot = PaperRobot();  // a model, but the samples carry poses
  RefineOptions options;
  options.refine_robot = true;
  RefineResult result;
  RefineSummary summary;
  EXPECT_FALSE(Refine(dataset, PerturbedStart(truth, 0.0, 0.0), options,
                      &result, &summary));
  EXPECT_EQ(summary.status, RefineStatus::kInvalidInput);
  EXPECT_THAT(summary.message, HasSubstr("refine_robot needs joint readings"));
  EXPECT_THAT(summary.message, HasSubstr("'001'"));
  EXPECT_THAT(summary.message, HasSubstr("base_from_flange"));
}

TEST(RefineTest, InvalidOptionsAreRefused) {
  RefineOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.pixel_sigma = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("pixel_sigma"));
  LossType loss;
  EXPECT_TRUE(ParseLossType("soft_l1", &loss));
  EXPECT_EQ(loss, LossType::kSoftL1);
  EXPECT_FALSE(ParseLossType("l2", &loss));
}

TEST(RefineTest, OutliersAndABadViewAreRejectedByTheDefault) {
  Dataset clean;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 20, false, &clean, &truth);
  AddPixelNoise(0.3, &clean);
  // 10% of the corners displaced by 10-20 px per axis, and one view whose robot
  // pose is off by 2 degrees.
  Dataset dirty = clean;
  std::set<std::pair<std::string, int>> injected;
  for (Sample& s : dirty.samples) {
    for (CornerObservation& c : s.corners) {
      if (Uniform(0.0, 1.0) < 0.1) {
        // 10..20 px per axis, either sign.
        const auto offset = [] {
          return (Uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * Uniform(10.0, 20.0);
        };
        c.uv += Eigen::Vector2d(offset(), offset());
        injected.insert({s.id, c.id});
      }
    }
  }
  Sample& bad = dirty.samples[7];
  bad.base_from_flange->rotation =
      bad.base_from_flange->rotation *
      Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * kDeg,
                                           Eigen::Vector3d(1, 1, 0).normalized()));
  const RefineInput start = PerturbedStart(truth, 2.0 * kDeg, 0.01);

  RefineResult clean_result, dirty_result;
  RefineSummary clean_summary, dirty_summary;
  ASSERT_TRUE(Refine(clean, start, RefineOptions(), &clean_result,
                     &clean_summary));
  ASSERT_TRUE(Refine(dirty, start, RefineOptions(), &dirty_result,
                     &dirty_summary))
      << dirty_summary.message;
  ASSERT_TRUE(clean_result.covariance.ok());

  // The bad view is named.
  ASSERT_EQ(dirty_summary.rejected_views.size(), 1u);
  EXPECT_EQ(dirty_summary.rejected_views[0].sample_id, bad.id);
  EXPECT_THAT(dirty_summary.rejected_views[0].reason, HasSubstr("outlier"));
  // Nearly every injected outlier outside the bad view is found, and few
  // good corners are lost.
  int found = 0, false_alarms = 0, injected_elsewhere = 0;
  for (const auto& p : injected) injected_elsewhere += p.first != bad.id;
  for (const RejectedCorner& c : dirty_summary.rejected_corners) {
    if (injected.count({c.sample_id, c.corner_id})) {
      ++found;
    } else {
      ++false_alarms;
    }
  }
  EXPECT_GE(found, 0.9 * injected_elsewhere);
  EXPECT_LE(false_alarms, 10);

  // Errors within 1.5x the clean ones, in the clean covariance's metric.
  const Eigen::MatrixXd& p = clean_result.covariance.covariance;
  const Eigen::MatrixXd info = p.topLeftCorner(12, 12).inverse();
  const Eigen::Matrix<double, 12, 1> e_clean = PoseError(clean_result, truth);
  const Eigen::Matrix<double, 12, 1> e_dirty = PoseError(dirty_result, truth);
  const double m_clean = std::sqrt(e_clean.dot(info * e_clean));
  const double m_dirty = std::sqrt(e_dirty.dot(info * e_dirty));
  EXPECT_LE(m_dirty, 1.5 * std::max(m_clean, std::sqrt(12.0)))
      << "clean " << m_clean << " dirty " << m_dirty;
  EXPECT_NEAR(dirty_summary.sigma_px, 0.3, 0.05);
}

TEST(RefineTest, RefineRobotFixesWhatTheDataCannotSeparate) {
  SceneOptions scene;
  scene.setup = Setup::kEyeInHand;
  scene.views = 25;
  scene.pixel_noise = 0.0;
  scene.use_joints = true;
  scene.dh_noise_length = 0.5e-3;
  scene.dh_noise_angle = 0.05 * kDeg;
  scene.seed = 11;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
  RefineOptions options;
  options.refine_robot = true;
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 1.0 * kDeg, 0.005),
                     options, &result, &summary))
      << summary.message;
  // The DH errors are absorbed: the reprojection error vanishes.
  EXPECT_GT(summary.initial_rms_px, 1.0);
  EXPECT_LT(summary.final_rms_px, 1e-5);
  ASSERT_TRUE(result.robot.has_value());
  // Structural dependencies are found and named.
  std::set<std::string> fixed;
  for (const FixedParameter& f : summary.fixed) {
    fixed.insert(f.name);
    EXPECT_THAT(f.reason, HasSubstr("trades against")) << f.name;
    EXPECT_THAT(f.reason, HasSubstr("correlation")) << f.name;
  }
  EXPECT_TRUE(fixed.count("robot.joint1.theta"));  // about the base z axis
  EXPECT_TRUE(fixed.count("robot.joint1.d"));      // along it
  EXPECT_TRUE(fixed.count("robot.joint6.theta"));  // about the flange axis
  EXPECT_TRUE(fixed.count("robot.joint6.d"));
  // The rest has a covariance.
  EXPECT_TRUE(result.covariance.ok()) << result.covariance.message;
}

TEST(RefineTest, JointCorrectionsAbsorbEncoderNoise) {
  SceneOptions scene;
  scene.views = 20;
  scene.pixel_noise = 0.0;
  scene.joint_noise = 0.2e-3;
  scene.seed = 5;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
  RefineOptions plain, corrected;
  plain.robot_noise = RobotNoise::kNone;  // the joints taken as exact
  corrected.joint_correction_sigma_rad = 0.2e-3;
  RefineResult plain_result, corrected_result;
  RefineSummary plain_summary, corrected_summary;
  const RefineInput start = PerturbedStart(truth, 1.0 * kDeg, 0.005);
  ASSERT_TRUE(Refine(dataset, start, plain, &plain_result, &plain_summary));
  ASSERT_TRUE(Refine(dataset, start, corrected, &corrected_result,
                     &corrected_summary))
      << corrected_summary.message;
  EXPECT_EQ(corrected_result.joint_corrections.size(), 20u);
  // The corrected readings (reported + correction) are the true joints,
  // which the reported ones are not. (The corrected model nests the plain
  // one, so "its RMS is lower" alone could not fail.)
  double reported_sq = 0.0, corrected_sq = 0.0;
  int joints = 0;
  for (const SceneView& view : truth.views) {
    const auto it = corrected_result.joint_corrections.find(view.id);
    ASSERT_NE(it, corrected_result.joint_corrections.end()) << view.id;
    ASSERT_EQ(it->second.size(), view.true_joints.size());
    for (size_t j = 0; j < view.true_joints.size(); ++j) {
      const double reported = view.reported_joints[j] - view.true_joints[j];
      const double corrected = reported + it->second[j];
      reported_sq += reported * reported;
      corrected_sq += corrected * corrected;
      ++joints;
    }
  }
  ASSERT_GT(joints, 0);
  // To first order the corrected readings differ from the true ones by the
  // projection of the noise onto the 12 directions X and Y can take up
  // (the rest is seen by the corners), so their prior-whitened energy is
  // chi2(12), against chi2(joints) for the reported readings: each within
  // its window at testing::kFalseAlarmRate (one-sided for the corrected).
  const double sigma = 0.2e-3;
  const testing::Window reported_window =
      testing::MeanChiSquareWindow(joints, 1);
  EXPECT_TRUE(reported_window.Contains(reported_sq / (sigma * sigma)))
      << reported_sq / (sigma * sigma) << " outside " << reported_window;
  EXPECT_LT(corrected_sq / (sigma * sigma),
            testing::ChiSquareQuantile(1.0 - testing::kFalseAlarmRate, 12));
  EXPECT_GT(plain_summary.final_rms_px, 3.0 * corrected_summary.final_rms_px);
  RecordProperty("corrected_energy",
                 std::to_string(corrected_sq / (sigma * sigma)));
}

TEST(RefineTest, RefineIntrinsicsRecoversTheCamera) {
  SceneOptions scene;
  scene.views = 15;
  scene.pixel_noise = 0.0;
  scene.use_joints = false;
  scene.distortion = true;
  scene.seed = 9;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
  ASSERT_TRUE(dataset.camera.has_value());
  dataset.camera->fx += 8.0;
  dataset.camera->cy -= 4.0;
  dataset.camera->distortion[0] += 0.01;
  RefineOptions options;
  options.refine_intrinsics = true;
  options.distortion_mask[4] = false;  // k3: hold it
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 1.0 * kDeg, 0.005),
                     options, &result, &summary))
      << summary.message;
  ASSERT_TRUE(result.camera.has_value());
  EXPECT_NEAR(result.camera->fx, truth.camera.fx, 1e-5);
  EXPECT_NEAR(result.camera->cy, truth.camera.cy, 1e-5);
  EXPECT_NEAR(result.camera->distortion[0], truth.camera.distortion[0], 1e-8);
  EXPECT_LT(summary.final_rms_px, 1e-6);
  // Labels: 12 pose coordinates, 4 intrinsics, k1 k2 p1 p2.
  ASSERT_EQ(result.covariance.labels.size(), 20u) << result.covariance.message;
  EXPECT_EQ(result.covariance.labels[12], "camera.fx");
  EXPECT_EQ(result.covariance.labels[19], "camera.p2");
}

TEST(RefineTest, PoseCorrectionsAbsorbRobotPoseNoise) {
  SceneOptions scene;
  scene.views = 15;
  scene.pixel_noise = 0.0;
  scene.use_joints = false;
  scene.pose_noise_rotation = 0.02 * kDeg;
  scene.pose_noise_translation = 0.1e-3;
  scene.seed = 3;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
  RefineOptions plain, corrected;
  plain.robot_noise = RobotNoise::kNone;  // the poses taken as exact
  corrected.pose_correction_sigma_rad = 0.02 * kDeg;
  corrected.pose_correction_sigma_m = 0.1e-3;
  RefineResult plain_result, corrected_result;
  RefineSummary plain_summary, corrected_summary;
  const RefineInput start = PerturbedStart(truth, 1.0 * kDeg, 0.005);
  ASSERT_TRUE(Refine(dataset, start, plain, &plain_result, &plain_summary));
  ASSERT_TRUE(Refine(dataset, start, corrected, &corrected_result,
                     &corrected_summary))
      << corrected_summary.message;
  EXPECT_EQ(corrected_result.corrected_base_from_flange.size(), 15u);
  // The corrected robot poses are nearer the true ones than the reported
  // poses (the corrected model nests the plain one, so a lower RMS alone
  // could not fail).
  double reported_rot = 0.0, corrected_rot = 0.0;
  double reported_trans = 0.0, corrected_trans = 0.0;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    const Sample& sample = dataset.samples[i];
    const SceneView* view = nullptr;
    for (const SceneView& v : truth.views) {
      if (v.id == sample.id) view = &v;
    }
    ASSERT_NE(view, nullptr) << sample.id;
    ASSERT_TRUE(sample.base_from_flange.has_value());
    const auto it = corrected_result.corrected_base_from_flange.find(sample.id);
    ASSERT_NE(it, corrected_result.corrected_base_from_flange.end());
    const Rigid3d& true_pose = view->base_from_flange;
    reported_rot += std::pow(RotationDistance(
        sample.base_from_flange->RotationMatrix(), true_pose.RotationMatrix()),
        2);
    corrected_rot += std::pow(RotationDistance(
        it->second.RotationMatrix(), true_pose.RotationMatrix()), 2);
    reported_trans +=
        (sample.base_from_flange->translation - true_pose.translation)
            .squaredNorm();
    corrected_trans +=
        (it->second.translation - true_pose.translation).squaredNorm();
  }
  // As for the joints: the prior-whitened energy of the corrected poses'
  // error is chi2(12) to first order, that of the reported ones chi2(6 n).
  const double sigma_r = 0.02 * kDeg, sigma_t = 0.1e-3;
  const double reported_energy = reported_rot / (sigma_r * sigma_r) +
                                 reported_trans / (sigma_t * sigma_t);
  const double corrected_energy = corrected_rot / (sigma_r * sigma_r) +
                                  corrected_trans / (sigma_t * sigma_t);
  const int n = static_cast<int>(dataset.samples.size());
  const testing::Window reported_window =
      testing::MeanChiSquareWindow(6 * n, 1);
  EXPECT_TRUE(reported_window.Contains(reported_energy))
      << reported_energy << " outside " << reported_window;
  EXPECT_LT(corrected_energy,
            testing::ChiSquareQuantile(1.0 - testing::kFalseAlarmRate, 12));
  RecordProperty("corrected_energy", std::to_string(corrected_energy));
  EXPECT_TRUE(corrected_result.covariance.ok())
      << corrected_result.covariance.message;
}

}  // namespace
}  // namespace handeye
