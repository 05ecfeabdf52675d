// The noise model with estimated variance components (refine/noise_model.h)
// on simulated data whose robot poses carry noise the dataset does not
// announce: the default (robot_noise auto) must find the robot component,
// estimate its size, and report a covariance that matches the scatter of
// its answers (mean NEES of the 12 tangent coordinates of X and Y near 12)
// with errors near the Cramer-Rao bound that counts the robot noise
// (refine/crlb.h, computed independently of Refine at the truth).
//
// Trials: HANDEYE_LONG_TESTS=1 runs 50 per case; the default suite runs
// fewer, with every window widened to the two-sided 1e-3 false-alarm point
// of the statistic for the trials run (never narrower than the target).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/statistics.h"
#include "refine/crlb.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::Gaussian;
using testing::PerturbedStart;
using testing::PoseError;
using testing::UnderSanitizer;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;
// Two-sided 1e-3 normal quantile.
constexpr double kZ = 3.29;

int Trials(int short_run) {
  const char* long_tests = std::getenv("HANDEYE_LONG_TESTS");
  if (long_tests != nullptr && std::string(long_tests) == "1") return 50;
  return UnderSanitizer() ? std::max(4, short_run / 4) : short_run;
}

// The window of the mean NEES of `trials` draws of chi2(12): the target
// [0.8, 1.25] x 12, widened to 12 +- z sqrt(24 / trials) when that is wider.
void ExpectNees(double nees, int trials) {
  const double half = kZ * std::sqrt(24.0 / trials);
  EXPECT_GT(nees, std::min(0.8 * 12.0, 12.0 - half)) << trials << " trials";
  EXPECT_LT(nees, std::max(1.25 * 12.0, 12.0 + half)) << trials << " trials";
}

const NoiseComponent* FindComponent(const RefineSummary& summary,
                                    const std::string& name) {
  for (const NoiseComponent& c : summary.noise) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

struct Scatter {
  Eigen::Matrix<double, 12, 1> squared_error =
      Eigen::Matrix<double, 12, 1>::Zero();
  double nees = 0.0;
  int trials = 0;
  void Add(const Eigen::Matrix<double, 12, 1>& e,
           const Eigen::MatrixXd& reported) {
    squared_error += e.cwiseAbs2();
    nees += e.dot(reported.ldlt().solve(e));
    ++trials;
  }
  double RmseOverBound(const Eigen::Matrix<double, 12, 12>& bound) const {
    double mean = 0.0;
    for (int i = 0; i < 12; ++i) {
      mean += std::sqrt(squared_error[i] / trials / bound(i, i)) / 12.0;
    }
    return mean;
  }
};

TEST(NoiseModelTest, UnannouncedJointNoiseIsEstimatedAndCovered) {
  const double joint_noise = 0.02 * kDeg;
  const int trials = Trials(16);
  SceneOptions scene;
  scene.views = 20;
  scene.pixel_noise = 0.0;
  scene.use_joints = true;
  scene.seed = 17;
  Dataset truth_dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &truth_dataset, &truth, &error)) << error;
  CrlbOptions crlb;
  crlb.pixel_sigma = kPixelNoise;
  crlb.joint_sigma_rad = joint_noise;
  Eigen::Matrix<double, 12, 12> bound;
  ASSERT_TRUE(CramerRaoBound(truth_dataset, truth, crlb, &bound, &error))
      << error;

  const RefineOptions options;  // the default: robot_noise auto
  Scatter scatter;
  std::vector<double> joint_sigmas, pixel_sigmas;
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    for (Sample& s : dataset.samples) {
      for (double& q : *s.joints) q += Gaussian(joint_noise);
    }
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                       options, &result, &summary))
        << summary.message;
    ASSERT_EQ(summary.noise_model, RobotNoise::kJoints) << summary.noise_reason;
    ASSERT_GT(summary.robot_noise_lr, kRobotNoiseLrThreshold);
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    const NoiseComponent* joint = FindComponent(summary, "robot_joint");
    const NoiseComponent* pixel = FindComponent(summary, "pixel");
    ASSERT_NE(joint, nullptr);
    ASSERT_NE(pixel, nullptr);
    EXPECT_TRUE(joint->estimated);
    EXPECT_EQ(joint->unit, "deg");
    EXPECT_GT(joint->std, 0.0);
    joint_sigmas.push_back(joint->sigma * kDeg);
    pixel_sigmas.push_back(pixel->sigma);
    scatter.Add(PoseError(result, truth), result.covariance.covariance);
  }
  const double nees = scatter.nees / trials;
  const double ratio = scatter.RmseOverBound(bound);
  RecordProperty("nees", std::to_string(nees));
  RecordProperty("rmse_over_bound", std::to_string(ratio));
  ExpectNees(nees, trials);
  // RMSE over the bound: the relative error of an RMSE from n trials is
  // about 1 / sqrt(2 n).
  EXPECT_LT(ratio, std::max(1.2, 1.0 + kZ / std::sqrt(2.0 * trials)));
  RecordProperty("joint_sigma_over_truth",
                 std::to_string(Median(joint_sigmas) / joint_noise));
  RecordProperty("pixel_sigma_over_truth",
                 std::to_string(Median(pixel_sigmas) / kPixelNoise));
  EXPECT_NEAR(Median(joint_sigmas) / joint_noise, 1.0, 0.2);
  EXPECT_NEAR(Median(pixel_sigmas) / kPixelNoise, 1.0, 0.2);
}

TEST(NoiseModelTest, UnannouncedPoseNoiseIsEstimatedAndCovered) {
  const double rotation_noise = 0.05 * kDeg;
  const double translation_noise = 0.5e-3;
  const int trials = Trials(16);
  SceneOptions scene;
  scene.views = 20;
  scene.pixel_noise = 0.0;
  scene.use_joints = false;
  scene.seed = 23;
  Dataset truth_dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &truth_dataset, &truth, &error)) << error;

  const RefineOptions options;
  Scatter scatter;
  std::vector<double> rotations, translations;
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    for (size_t i = 0; i < dataset.samples.size(); ++i) {
      const Rigid3d& exact = truth.views[i].base_from_flange;
      const Eigen::Vector3d w = testing::GaussianVector(rotation_noise);
      const Eigen::Vector3d d = testing::GaussianVector(translation_noise);
      dataset.samples[i].base_from_flange = Rigid3d::FromRotationTranslation(
          exact.RotationMatrix() * ExpSO3(w), exact.translation + d);
    }
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                       options, &result, &summary))
        << summary.message;
    ASSERT_EQ(summary.noise_model, RobotNoise::kPose) << summary.noise_reason;
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    const NoiseComponent* rotation = FindComponent(summary, "robot_rotation");
    const NoiseComponent* translation =
        FindComponent(summary, "robot_translation");
    ASSERT_NE(rotation, nullptr);
    ASSERT_NE(translation, nullptr);
    EXPECT_EQ(translation->unit, "mm");
    rotations.push_back(rotation->sigma * kDeg);
    translations.push_back(translation->sigma * 1e-3);
    scatter.Add(PoseError(result, truth), result.covariance.covariance);
  }
  const double nees = scatter.nees / trials;
  RecordProperty("nees", std::to_string(nees));
  ExpectNees(nees, trials);
  RecordProperty("rotation_sigma_over_truth",
                 std::to_string(Median(rotations) / rotation_noise));
  RecordProperty("translation_sigma_over_truth",
                 std::to_string(Median(translations) / translation_noise));
  EXPECT_NEAR(Median(rotations) / rotation_noise, 1.0, 0.2);
  EXPECT_NEAR(Median(translations) / translation_noise, 1.0, 0.2);
}

// Exact robot poses: the test keeps the pixel-only model (false alarm
// 1e-3 per run), so the answer and sigma are those of robot_noise none.
TEST(NoiseModelTest, CleanRobotKeepsThePixelOnlyAnswer) {
  for (const bool use_joints : {true, false}) {
    Dataset truth_dataset;
    SceneTruth truth;
    testing::MakeScene(Setup::kEyeInHand, 20, use_joints, &truth_dataset,
                       &truth, /*seed=*/29);
    RefineOptions none;
    none.robot_noise = RobotNoise::kNone;
    for (int t = 0; t < 4; ++t) {
      Dataset dataset = truth_dataset;
      AddPixelNoise(kPixelNoise, &dataset);
      const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.005);
      RefineResult automatic, plain;
      RefineSummary automatic_summary, plain_summary;
      ASSERT_TRUE(Refine(dataset, start, RefineOptions(), &automatic,
                         &automatic_summary));
      ASSERT_TRUE(Refine(dataset, start, none, &plain, &plain_summary));
      EXPECT_EQ(automatic_summary.noise_model, RobotNoise::kNone)
          << automatic_summary.noise_reason;
      EXPECT_LT(automatic_summary.robot_noise_lr, kRobotNoiseLrThreshold);
      EXPECT_DOUBLE_EQ(automatic_summary.sigma_px, plain_summary.sigma_px);
      EXPECT_LT(PoseError(automatic, truth).norm() -
                    PoseError(plain, truth).norm(),
                1e-12);
    }
  }
}

}  // namespace
}  // namespace handeye
