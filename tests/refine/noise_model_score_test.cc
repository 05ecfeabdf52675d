// The score screen of robot_noise auto (refine/noise_model.h): on clean data
// the statistic follows its null distribution and the pixel-only answer is
// that of robot_noise none; near the detection limit the screened default
// decides as the likelihood-ratio test alone (robot_noise_screen false).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::Gaussian;
using testing::PerturbedStart;
using testing::PoseError;
using testing::UnderSanitizer;

constexpr double kDeg = M_PI / 180.0;

// Without robot noise z ~ N(0, 1) per component and S = max(z, 0)^2 has mean
// 1/2 and variance 5/4 for one component (joints), mean 1 and variance 5/2
// for two independent ones (pose: rotation and translation). The window is
// the two-sided 1e-3 point of the mean of `trials` draws.
TEST(NoiseModelScoreTest, CleanDataFollowTheNullDistribution) {
  const int trials = UnderSanitizer() ? 6 : 16;
  for (const bool use_joints : {true, false}) {
    Dataset truth_dataset;
    SceneTruth truth;
    testing::MakeScene(Setup::kEyeInHand, 20, use_joints, &truth_dataset,
                       &truth, /*seed=*/31);
    RefineOptions none;
    none.robot_noise = RobotNoise::kNone;
    double sum = 0.0;
    int fitted = 0, positive = 0;
    for (int t = 0; t < trials; ++t) {
      Dataset dataset = truth_dataset;
      AddPixelNoise(0.3, &dataset);
      const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.005);
      RefineResult automatic, plain;
      RefineSummary automatic_summary, plain_summary;
      ASSERT_TRUE(Refine(dataset, start, RefineOptions(), &automatic,
                         &automatic_summary));
      EXPECT_EQ(automatic_summary.noise_model, RobotNoise::kNone)
          << automatic_summary.noise_reason;
      EXPECT_GE(automatic_summary.robot_noise_score, 0.0);
      sum += automatic_summary.robot_noise_score;
      if (automatic_summary.robot_noise_score > 0.0) ++positive;
      if (automatic_summary.robot_noise_lr != 0.0) ++fitted;
      if (t >= 4) continue;
      // The answer and sigma are exactly those of robot_noise none.
      ASSERT_TRUE(Refine(dataset, start, none, &plain, &plain_summary));
      EXPECT_DOUBLE_EQ(automatic_summary.sigma_px, plain_summary.sigma_px);
      EXPECT_EQ(PoseError(automatic, truth), PoseError(plain, truth));
    }
    const double mean = use_joints ? 0.5 : 1.0;
    const double variance = use_joints ? 1.25 : 2.5;
    const double half = 3.29 * std::sqrt(variance / trials);
    EXPECT_NEAR(sum / trials, mean, half) << (use_joints ? "joints" : "pose");
    // That window's lower end is below 0; two-sided in what it leaves out:
    // S > 0 in half the trials (joints: z > 0) or three quarters (pose:
    // either z > 0), a binomial count; and for one component the sum of
    // the positive scores is chi2(their count). A score stuck at 0, always
    // positive, or z scaled by 2 falls outside.
    const testing::Window count =
        testing::BinomialCountWindow(trials, use_joints ? 0.5 : 0.75);
    EXPECT_TRUE(count.Contains(positive)) << positive << " " << count;
    if (use_joints && positive > 0) {
      const testing::Window chi2 = {
          testing::ChiSquareQuantile(0.5 * testing::kFalseAlarmRate, positive),
          testing::ChiSquareQuantile(1.0 - 0.5 * testing::kFalseAlarmRate,
                                     positive)};
      EXPECT_TRUE(chi2.Contains(sum)) << sum << " " << chi2;
    }
    // P(S > 4) is 2.3% (joints) / 4.5% (pose): the robot model is fitted in
    // few runs (4 of 16 is a 1e-3 event at 4.5%).
    EXPECT_LE(fitted, std::max(2, trials / 4));
  }
}

// Joint noise at the detection limit (0.001 deg at 0.3 px, 20 views): the
// likelihood-ratio test detects it in some trials and not in others; the
// screened default must decide as the unscreened one in every trial, with
// the same answer.
TEST(NoiseModelScoreTest, ScreenKeepsTheLikelihoodRatioDecisions) {
  const int trials = UnderSanitizer() ? 1 : 3;
  Dataset truth_dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 20, /*use_joints=*/true,
                     &truth_dataset, &truth, /*seed=*/23);
  RefineOptions unscreened;
  unscreened.robot_noise_screen = false;
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(0.3, &dataset);
    for (Sample& s : dataset.samples) {
      for (double& q : *s.joints) q += Gaussian(0.001 * kDeg);
    }
    const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.005);
    RefineResult screened_result, full_result;
    RefineSummary screened, full;
    ASSERT_TRUE(Refine(dataset, start, RefineOptions(), &screened_result,
                       &screened));
    ASSERT_TRUE(Refine(dataset, start, unscreened, &full_result, &full));
    EXPECT_EQ(screened.noise_model, full.noise_model)
        << "score " << screened.robot_noise_score << ", lr "
        << full.robot_noise_lr;
    if (full.robot_noise_lr > kRobotNoiseLrThreshold) {
      EXPECT_GT(screened.robot_noise_score, kRobotNoiseScoreThreshold);
    }
    EXPECT_LT((PoseError(screened_result, truth) -
               PoseError(full_result, truth)).norm(),
              1e-9);
  }
}

// Robot noise well above the limit: the screen passes it on and the robot
// model is fitted and kept.
TEST(NoiseModelScoreTest, RobotNoiseIsPassedOn) {
  for (const bool use_joints : {true, false}) {
    SceneOptions scene;
    scene.views = 20;
    scene.use_joints = use_joints;
    scene.seed = 37;
    Dataset dataset;
    SceneTruth truth;
    std::string error;
    ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
    AddPixelNoise(0.3, &dataset);
    for (size_t i = 0; i < dataset.samples.size(); ++i) {
      Sample& s = dataset.samples[i];
      if (use_joints) {
        for (double& q : *s.joints) q += Gaussian(0.01 * kDeg);
        continue;
      }
      const Rigid3d& exact = truth.views[i].base_from_flange;
      s.base_from_flange = Rigid3d::FromRotationTranslation(
          exact.RotationMatrix() *
              ExpSO3(testing::GaussianVector(0.02 * kDeg)),
          exact.translation + testing::GaussianVector(0.2e-3));
    }
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                       RefineOptions(), &result, &summary));
    EXPECT_EQ(summary.noise_model,
              use_joints ? RobotNoise::kJoints : RobotNoise::kPose)
        << summary.noise_reason;
    EXPECT_GT(summary.robot_noise_score, kRobotNoiseScoreThreshold);
    EXPECT_GT(summary.robot_noise_lr, kRobotNoiseLrThreshold);
  }
}

}  // namespace
}  // namespace handeye
