// Encoder noise on the robot's joint readings: taking the joints as exact
// falls well short of the Cramer-Rao bound that accounts for the noise;
// per-view joint corrections with the noise as their prior reach it, and
// the reported covariance is then that of the scatter.
//
// The bound is refine/crlb.h's, computed independently of Refine: the
// Fisher information of the augmented problem (X, Y and one joint
// correction per view, the corners whitened by the pixel sigma and the
// corrections by their prior) from the Jacobian at the truth, marginalised
// to the 12 tangent coordinates of X and Y.
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "refine/crlb.h"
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
using testing::Window;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;

// The 12 x 12 bound on X, Y (refine/crlb.h) for corners with per-axis noise
// `pixel_sigma` and joint readings with noise `joint_sigma` (0: exact
// joints).
Eigen::MatrixXd Bound(const Dataset& dataset, const SceneTruth& truth,
                      double pixel_sigma, double joint_sigma) {
  CrlbOptions options;
  options.pixel_sigma = pixel_sigma;
  options.joint_sigma_rad = joint_sigma;
  Eigen::Matrix<double, 12, 12> bound;
  std::string error;
  EXPECT_TRUE(CramerRaoBound(dataset, truth, options, &bound, &error))
      << error;
  return bound;
}

struct Scatter {
  Eigen::Matrix<double, 12, 1> squared_error =
      Eigen::Matrix<double, 12, 1>::Zero();
  double nees_reported = 0.0;  // mean e^T P_reported^-1 e
  double nees_bound = 0.0;     // mean e^T bound^-1 e
  int trials = 0;

  void Add(const Eigen::Matrix<double, 12, 1>& e,
           const Eigen::MatrixXd& bound_information,
           const Eigen::MatrixXd* reported) {
    squared_error += e.cwiseAbs2();
    nees_bound += e.dot(bound_information * e);
    if (reported != nullptr) nees_reported += e.dot(reported->ldlt().solve(e));
    ++trials;
  }
  // RMSE / sqrt(bound) of component i.
  double ComponentRatio(const Eigen::MatrixXd& bound, int i) const {
    return std::sqrt(squared_error[i] / trials / bound(i, i));
  }
  // Mean over the 12 components of RMSE / sqrt(bound).
  double RmseOverBound(const Eigen::MatrixXd& bound) const {
    double mean = 0.0;
    for (int i = 0; i < 12; ++i) {
      mean += std::sqrt(squared_error[i] / trials / bound(i, i)) / 12.0;
    }
    return mean;
  }
};

struct EncoderNoise {
  double joint_noise;  // rad per joint
  // Lower limit of RMSE / bound with the joints taken as exact (measured:
  // 1.8 at 0.01 deg, 4.2 at 0.05 deg on this scene).
  double min_exact_ratio;
};

class JointNoiseTest : public ::testing::TestWithParam<EncoderNoise> {
 protected:
  void RunTrials(double joint_noise, uint64_t seed, int trials);
};

TEST_P(JointNoiseTest, JointCorrectionsReachTheBoundThatCountsTheNoise) {
  const double joint_noise = GetParam().joint_noise;
  // Each trial refines twice with per-view joint corrections (seconds):
  // the default run is short, its windows sized to it; the long mode
  // (HANDEYE_LONG_TESTS=1) runs 200 trials on five scenes.
  const int trials = UnderSanitizer() ? 6 : testing::LongTests() ? 200 : 20;
  for (uint64_t seed : testing::MonteCarloSeeds(17)) {
    SCOPED_TRACE("scene seed " + std::to_string(seed));
    RunTrials(joint_noise, seed, trials);
    if (HasFatalFailure()) return;
  }
}

// The windows (tests/stat_windows.h, at testing::kFalseAlarmRate for the
// trials run): the mean NEES against the reported covariance in the
// chi2(12 N) / N window, each component's RMSE / sqrt(bound) in the
// sqrt(chi2(N) / N) window at alpha / 12.
void JointNoiseTest::RunTrials(double joint_noise, uint64_t seed,
                               int trials) {
  SceneOptions scene;
  scene.views = 20;
  scene.pixel_noise = 0.0;  // both noises are added per trial
  scene.use_joints = true;
  scene.seed = seed;
  Dataset truth_dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &truth_dataset, &truth, &error)) << error;

  const Eigen::MatrixXd bound =
      Bound(truth_dataset, truth, kPixelNoise, joint_noise);
  const Eigen::MatrixXd pixel_only_bound =
      Bound(truth_dataset, truth, kPixelNoise, 0.0);
  const Eigen::MatrixXd bound_information = bound.inverse();

  RefineOptions exact;  // the joints as exact
  exact.robot_noise = RobotNoise::kNone;
  RefineOptions corrected;
  corrected.joint_correction_sigma_rad = joint_noise;
  Scatter exact_scatter, corrected_scatter;
  double mean_sigma = 0.0;  // sigma_hat with the corrections, px
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    for (Sample& s : dataset.samples) {
      for (double& q : *s.joints) q += Gaussian(joint_noise);
    }
    const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.005);
    RefineResult exact_result, corrected_result;
    RefineSummary exact_summary, corrected_summary;
    ASSERT_TRUE(Refine(dataset, start, exact, &exact_result, &exact_summary))
        << exact_summary.message;
    ASSERT_TRUE(Refine(dataset, start, corrected, &corrected_result,
                       &corrected_summary))
        << corrected_summary.message;
    ASSERT_TRUE(corrected_result.covariance.ok())
        << corrected_result.covariance.message;
    ASSERT_EQ(corrected_result.covariance.covariance.rows(), 12);
    mean_sigma += corrected_summary.sigma_px / trials;
    exact_scatter.Add(PoseError(exact_result, truth), bound_information,
                      nullptr);
    corrected_scatter.Add(PoseError(corrected_result, truth),
                          bound_information,
                          &corrected_result.covariance.covariance);
  }
  const double exact_ratio = exact_scatter.RmseOverBound(bound);
  const double corrected_ratio = corrected_scatter.RmseOverBound(bound);
  const double nees = corrected_scatter.nees_reported / trials;
  RecordProperty("exact_joints_rmse_over_bound", std::to_string(exact_ratio));
  RecordProperty("corrected_rmse_over_bound", std::to_string(corrected_ratio));
  RecordProperty("corrected_nees_reported", std::to_string(nees));
  RecordProperty("corrected_nees_bound",
                 std::to_string(corrected_scatter.nees_bound / trials));
  RecordProperty("exact_nees_bound",
                 std::to_string(exact_scatter.nees_bound / trials));
  double bound_over_pixel_only = 0.0;
  for (int i = 0; i < 12; ++i) {
    bound_over_pixel_only +=
        std::sqrt(bound(i, i) / pixel_only_bound(i, i)) / 12.0;
  }
  RecordProperty("bound_over_pixel_only_bound",
                 std::to_string(bound_over_pixel_only));

  EXPECT_GT(exact_ratio, GetParam().min_exact_ratio);
  const Window ratio_window =
      testing::RmseRatioWindow(trials, testing::kFalseAlarmRate / 12.0);
  for (int i = 0; i < 12; ++i) {
    const double ratio = corrected_scatter.ComponentRatio(bound, i);
    EXPECT_TRUE(ratio_window.Contains(ratio))
        << "component " << i << ": " << ratio << " outside " << ratio_window;
  }
  // The corners are weighed by their estimated noise, which is the true one.
  RecordProperty("corrected_sigma_px", std::to_string(mean_sigma));
  EXPECT_NEAR(mean_sigma, kPixelNoise, 0.03);
  const Window nees_window = testing::MeanChiSquareWindow(12, trials);
  EXPECT_TRUE(nees_window.Contains(nees))
      << nees << " outside " << nees_window;
}

INSTANTIATE_TEST_SUITE_P(Encoders, JointNoiseTest,
                         ::testing::Values(EncoderNoise{0.01 * kDeg, 1.5},
                                           EncoderNoise{0.05 * kDeg, 3.0}));

}  // namespace
}  // namespace handeye
