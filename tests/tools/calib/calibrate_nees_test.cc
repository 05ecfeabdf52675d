// Calibrate() end to end over many seeded runs, both setups: the reported
// covariance must be the covariance of the errors it makes (a mean NEES in
// its chi-square window) and the reported sigmas must be the Cramer-Rao
// sigmas of the data (refine/crlb.h, built at the truth), with the default
// options (robot_noise auto, the robust and rejection sequence) on corner
// datasets of the simulator.
//
// One noise-free scene per setup; each run adds fresh N(0, 0.3^2) pixel
// noise per axis, so the bound is the same for every run and the errors are
// independent draws.
//
// The sigma check, sized: a reported sigma is sigma_hat_px sqrt(diag of the
// inverse Gauss-Newton information at the estimate). sigma_hat_px over
// ~2 x 540 residuals has a relative spread of 1 / sqrt(2 dof) ~ 2 %; the
// information at the estimate differs from the one at the truth by the
// relative size of the error (~1e-3). Over N runs the mean reported sigma
// therefore scatters by ~2.4 % / sqrt(N) around its expectation: the test
// measures that scatter and checks that its 1e-3 two-sided half-width is
// under half the window (measured: 2.1 % at N = 20, ~3.5 % at the
// sanitizer's N = 8), so the +-15 % is a bound on the bias: it holds what
// the rejection of tail corners takes from sigma_hat (measured: the mean
// ratio is 0.996 in every component, both setups) and fails on a covariance
// off by a factor of 2 (sigma x 1.41 or x 0.71) or on a wrong noise model
// (an added robot component). The mean NEES was 11.7 (eye_in_hand) and 11.6
// (eye_to_hand) over 20 runs, window [8.72, 15.93].
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/pose_error.h"
#include "core/sim/synthetic_scene.h"
#include "refine/crlb.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::MeanChiSquareWindow;
using testing::NormalQuantile;
using testing::UnderSanitizer;

constexpr double kPixelNoise = 0.3;
constexpr int kViews = 10;

class CalibrateNees : public ::testing::TestWithParam<Setup> {};

TEST_P(CalibrateNees, MeanNeesInItsWindowAndSigmaAtTheCramerRaoBound) {
  const int runs_per_seed = UnderSanitizer() ? 8 : 20;
  for (const uint64_t seed : testing::MonteCarloSeeds(31)) {
    SCOPED_TRACE("scene seed " + std::to_string(seed));
    SceneOptions scene;
    scene.setup = GetParam();
    scene.views = kViews;
    scene.pixel_noise = 0.0;
    scene.seed = seed;
    Dataset clean;
    SceneTruth truth;
    std::string error;
    ASSERT_TRUE(SynthesizeScene(scene, &clean, &truth, &error)) << error;

    CrlbOptions crlb_options;
    crlb_options.pixel_sigma = kPixelNoise;
    Eigen::Matrix<double, 12, 12> bound;
    ASSERT_TRUE(CramerRaoBound(clean, truth, crlb_options, &bound, &error))
        << error;
    const Eigen::Matrix<double, 12, 1> crlb_sigma =
        bound.diagonal().cwiseSqrt();

    CalibrateOptions options;  // the defaults, robot_noise auto included
    options.leave_one_out = false;

    const int runs = runs_per_seed;
    double nees_sum = 0.0;
    Eigen::Matrix<double, 12, 1> sigma_sum, sigma_sq_sum;
    sigma_sum.setZero();
    sigma_sq_sum.setZero();
    for (int run = 0; run < runs; ++run) {
      Dataset dataset = clean;
      AddPixelNoise(kPixelNoise, &dataset);
      CalibrateOutput out;
      ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
      ASSERT_TRUE(out.result.refined.has_value());
      ASSERT_TRUE(out.result.uncertainty.has_value());
      const Uncertainty& u = *out.result.uncertainty;
      ASSERT_GE(u.covariance.rows(), 12);
      ASSERT_GE(u.covariance_labels.size(), 12u);
      const bool in_hand = GetParam() == Setup::kEyeInHand;
      ASSERT_EQ(u.covariance_labels[0], in_hand ? "flange_from_camera.rx"
                                                : "flange_from_target.rx");
      ASSERT_EQ(u.covariance_labels[11], in_hand ? "base_from_target.tz"
                                                 : "base_from_camera.tz");
      Eigen::Matrix<double, 12, 1> e;
      e << PoseTangentError(out.result.refined->robot_side, truth.robot_side),
          PoseTangentError(out.result.refined->world_side, truth.world_side);
      // Marginal of the 12 pose coordinates (the file's first 12 rows).
      const Eigen::Matrix<double, 12, 12> p =
          u.covariance.topLeftCorner(12, 12);
      nees_sum += e.dot(p.ldlt().solve(e));
      const Eigen::Matrix<double, 12, 1> sigma = p.diagonal().cwiseSqrt();
      sigma_sum += sigma;
      sigma_sq_sum += sigma.cwiseProduct(sigma);
    }

    // trials * mean NEES is chi2(12 * trials) when the reported covariance
    // is the errors' covariance (two-sided, false alarm 1e-3).
    const testing::Window nees_window = MeanChiSquareWindow(12, runs);
    const double mean_nees = nees_sum / runs;
    EXPECT_TRUE(nees_window.Contains(mean_nees))
        << "mean NEES " << mean_nees << " over " << runs << " runs, window "
        << nees_window;

    // The 12 sigma ratios, each at 1e-3 / 12 (Bonferroni) for the scatter.
    const double z = NormalQuantile(1.0 - 0.5 * testing::kFalseAlarmRate / 12);
    for (int k = 0; k < 12; ++k) {
      SCOPED_TRACE("component " + std::to_string(k));
      const double mean = sigma_sum[k] / runs;
      const double var =
          std::max(0.0, sigma_sq_sum[k] / runs - mean * mean) * runs /
          (runs - 1.0);
      const double half_width = z * std::sqrt(var / runs) / mean;
      EXPECT_LT(half_width, 0.075) << "the mean sigma is not tight";
      const double ratio = mean / crlb_sigma[k];
      EXPECT_GT(ratio, 0.85) << "reported " << mean << " bound "
                             << crlb_sigma[k];
      EXPECT_LT(ratio, 1.15) << "reported " << mean << " bound "
                             << crlb_sigma[k];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Setups, CalibrateNees,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand),
                         [](const ::testing::TestParamInfo<Setup>& info) {
                           return info.param == Setup::kEyeInHand
                                      ? std::string("EyeInHand")
                                      : std::string("EyeToHand");
                         });

}  // namespace
}  // namespace handeye
