// What the default sequence (robust solve, rejection, plain least squares)
// costs on clean data: the calibrate default must lose under 5% of the
// efficiency of a plain least-squares fit when there is nothing to reject.
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::MakeScene;
using testing::PerturbedStart;
using testing::PoseError;
using testing::UnderSanitizer;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;

class EfficiencyTest : public ::testing::TestWithParam<Setup> {};

TEST_P(EfficiencyTest, DefaultSequenceCostsUnderFivePercentOnCleanData) {
  const int trials = UnderSanitizer() ? 25 : 100;
  Dataset truth_dataset;
  SceneTruth truth;
  MakeScene(GetParam(), 20, /*use_joints=*/false, &truth_dataset, &truth,
            /*seed=*/13);

  // Plain least squares: no loss, no rejection, the pixel-only model.
  RefineOptions plain;
  plain.loss = LossType::kNone;
  plain.outlier_k = 0.0;
  plain.robot_noise = RobotNoise::kNone;
  // The default loss and rejection sequence. Its noise model is pinned to
  // the pixel-only one that the default (robot_noise auto) keeps on these
  // exact robot poses (NoiseModelTest.CleanRobotKeepsThePixelOnlyAnswer):
  // the same answer at ~1/50 of the cost.
  RefineOptions default_sequence;
  default_sequence.robot_noise = RobotNoise::kNone;

  // Errors are compared in the metric of the Cramer-Rao bound (the
  // covariance at the truth on noise-free data), which makes the 12
  // components of X and Y commensurable.
  Eigen::MatrixXd information;
  {
    RefineOptions at_truth = plain;
    at_truth.known_pixel_sigma = kPixelNoise;
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(truth_dataset, {truth.robot_side, truth.world_side},
                       at_truth, &result, &summary))
        << summary.message;
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    ASSERT_EQ(result.covariance.covariance.rows(), 12);
    information = result.covariance.covariance.inverse();
  }

  double mse_plain = 0.0, mse_default = 0.0;  // in the bound's metric
  Eigen::Matrix<double, 12, 1> sq_plain = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Matrix<double, 12, 1> sq_default = sq_plain;
  int rejected_corners = 0, rejected_views = 0;
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    const RefineInput start = PerturbedStart(truth, 1.0 * kDeg, 0.01);
    RefineResult plain_result, default_result;
    RefineSummary plain_summary, default_summary;
    ASSERT_TRUE(Refine(dataset, start, plain, &plain_result, &plain_summary))
        << plain_summary.message;
    ASSERT_TRUE(Refine(dataset, start, default_sequence, &default_result,
                       &default_summary))
        << default_summary.message;
    const Eigen::Matrix<double, 12, 1> e_plain = PoseError(plain_result, truth);
    const Eigen::Matrix<double, 12, 1> e_default =
        PoseError(default_result, truth);
    mse_plain += e_plain.dot(information * e_plain) / trials;
    mse_default += e_default.dot(information * e_default) / trials;
    sq_plain += e_plain.cwiseAbs2();
    sq_default += e_default.cwiseAbs2();
    rejected_corners +=
        static_cast<int>(default_summary.rejected_corners.size());
    rejected_views += static_cast<int>(default_summary.rejected_views.size());
  }
  // The efficiency cost: the ratio of the mean squared errors, in the
  // bound's metric and component by component.
  const double ratio = mse_default / mse_plain;
  EXPECT_LE(ratio, 1.05);
  double worst_component = 0.0;
  for (int i = 0; i < 12; ++i) {
    worst_component = std::max(worst_component, sq_default[i] / sq_plain[i]);
  }
  EXPECT_LE(worst_component, 1.10);
  // Plain least squares itself is at the bound: its mean NEES against the
  // bound in the chi2(12 N) / N window at testing::kFalseAlarmRate
  // (tests/stat_windows.h).
  const testing::Window nees_window = testing::MeanChiSquareWindow(12, trials);
  EXPECT_TRUE(nees_window.Contains(mse_plain))
      << mse_plain << " outside " << nees_window;
  RecordProperty("mse_ratio", std::to_string(ratio));
  RecordProperty("worst_component_ratio", std::to_string(worst_component));
  RecordProperty("mse_plain_over_bound", std::to_string(mse_plain / 12.0));
  RecordProperty("rejected_corners_per_trial",
                 std::to_string(static_cast<double>(rejected_corners) /
                                trials));
  RecordProperty("rejected_views_per_trial",
                 std::to_string(static_cast<double>(rejected_views) / trials));
}

INSTANTIATE_TEST_SUITE_P(Setups, EfficiencyTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

}  // namespace
}  // namespace handeye
