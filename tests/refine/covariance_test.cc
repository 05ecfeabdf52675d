// The reported covariance against the Monte-Carlo scatter of the estimate
// and against the Cramer-Rao bound from the Jacobian at the truth.
#include "refine/covariance.h"

#include <cstdlib>
#include <string>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "refine/crlb.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::AddPixelNoise;
using testing::MakeScene;
using testing::PerturbedStart;
using testing::PoseError;
using testing::UnderSanitizer;
using testing::Window;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;

struct MonteCarlo {
  double nees_reported = 0.0;  // mean e^T P_reported^-1 e
  double nees_crlb = 0.0;      // mean e^T CRLB^-1 e
  Eigen::MatrixXd crlb;
  Eigen::MatrixXd mean_reported;
  Eigen::Matrix<double, 12, 1> mean_squared_error =
      Eigen::Matrix<double, 12, 1>::Zero();
};

void RunMonteCarlo(Setup setup, uint64_t seed, int trials, MonteCarlo* mc) {
  Dataset truth_dataset;
  SceneTruth truth;
  MakeScene(setup, 20, false, &truth_dataset, &truth, seed);

  // The Cramer-Rao bound: the inverse information at the truth, for the
  // known pixel sigma (refine/crlb.h).
  {
    CrlbOptions options;
    options.pixel_sigma = kPixelNoise;
    Eigen::Matrix<double, 12, 12> bound;
    std::string error;
    ASSERT_TRUE(CramerRaoBound(truth_dataset, truth, options, &bound, &error))
        << error;
    mc->crlb = bound;
  }
  const Eigen::MatrixXd crlb_info = mc->crlb.inverse();
  mc->mean_reported = Eigen::MatrixXd::Zero(12, 12);
  // The pixel-only model, whose covariance the bound is: on these exact
  // robot poses the default (robot_noise auto) keeps exactly this model
  // (NoiseModelTest.CleanRobotKeepsThePixelOnlyAnswer) at ~50x the cost.
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 1.0 * kDeg, 0.01),
                       options, &result, &summary))
        << summary.message;
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    const Eigen::MatrixXd& p = result.covariance.covariance;
    const Eigen::Matrix<double, 12, 1> e = PoseError(result, truth);
    mc->nees_reported += e.dot(p.ldlt().solve(e)) / trials;
    mc->nees_crlb += e.dot(crlb_info * e) / trials;
    mc->mean_reported += p / trials;
    mc->mean_squared_error += e.cwiseAbs2() / trials;
  }
}

class MonteCarloTest : public ::testing::TestWithParam<Setup> {};

// The windows are those of refine-is-efficient-and-Gaussian at
// testing::kFalseAlarmRate (tests/stat_windows.h), sized to the trials run:
// the mean NEES of the 12-vector, against the reported covariance and
// against the bound, in [chi2(a/2; 12 N), chi2(1 - a/2; 12 N)] / N, and
// each component's RMSE / sqrt(CRLB) in the square root of the chi2(N) / N
// window at a / 12. Both sides: an inflated covariance fails as a shrunken
// one does.
TEST_P(MonteCarloTest, ReportedCovarianceMatchesTheScatter) {
  const int trials = UnderSanitizer() ? 25 : testing::LongTests() ? 300 : 100;
  const Window nees_window = testing::MeanChiSquareWindow(12, trials);
  const Window ratio_window =
      testing::RmseRatioWindow(trials, testing::kFalseAlarmRate / 12.0);
  for (uint64_t seed : testing::MonteCarloSeeds(7)) {
    SCOPED_TRACE("scene seed " + std::to_string(seed));
    MonteCarlo mc;
    RunMonteCarlo(GetParam(), seed, trials, &mc);
    if (HasFatalFailure()) return;
    EXPECT_TRUE(nees_window.Contains(mc.nees_reported))
        << mc.nees_reported << " outside " << nees_window;
    EXPECT_TRUE(nees_window.Contains(mc.nees_crlb))
        << mc.nees_crlb << " outside " << nees_window;
    // The reported standard deviations are those of the bound (sigma_hat
    // is estimated from ~2000 residuals, so within a few percent).
    for (int i = 0; i < 12; ++i) {
      const double ratio =
          std::sqrt(mc.mean_reported(i, i) / mc.crlb(i, i));
      EXPECT_NEAR(ratio, 1.0, 0.1) << i;
    }
    // The refinement reaches the bound, component by component.
    double mean_ratio = 0.0;
    for (int i = 0; i < 12; ++i) {
      const double ratio =
          std::sqrt(mc.mean_squared_error[i] / mc.crlb(i, i));
      EXPECT_TRUE(ratio_window.Contains(ratio))
          << "component " << i << ": " << ratio << " outside "
          << ratio_window;
      mean_ratio += ratio / 12.0;
    }
    // Kept in the XML report (--gtest_output=xml) for the benchmark tables.
    const std::string suffix = seed == 7 ? "" : "_seed" + std::to_string(seed);
    RecordProperty("rmse_over_sqrt_crlb_mean" + suffix,
                   std::to_string(mean_ratio));
    RecordProperty("nees_reported" + suffix, std::to_string(mc.nees_reported));
    RecordProperty("nees_crlb" + suffix, std::to_string(mc.nees_crlb));
  }
}

INSTANTIATE_TEST_SUITE_P(Setups, MonteCarloTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

TEST(CovarianceReportTest, LabelsUnitsAndTargetOrigin) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 12, false, &dataset, &truth);
  AddPixelNoise(kPixelNoise, &dataset);
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 1.0 * kDeg, 0.01),
                     RefineOptions(), &result, &summary));
  const CovarianceReport& c = result.covariance;
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c.labels.size(), 12u);
  EXPECT_EQ(c.labels[0], "flange_from_camera.rx");
  EXPECT_EQ(c.labels[5], "flange_from_camera.tz");
  EXPECT_EQ(c.labels[6], "base_from_target.rx");
  EXPECT_EQ(c.labels[11], "base_from_target.tz");
  EXPECT_EQ(c.parameters[0].unit, "deg");
  EXPECT_EQ(c.parameters[3].unit, "mm");
  // Human units: std in deg and mm from the SI covariance.
  EXPECT_NEAR(c.parameters[0].std,
              std::sqrt(c.covariance(0, 0)) * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(c.parameters[9].std, std::sqrt(c.covariance(9, 9)) * 1e3,
              1e-12);
  EXPECT_NEAR(c.parameters[9].value, truth.world_side.translation.x() * 1e3,
              5.0);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(c.correlation(i, i), 1.0, 1e-12);
  // The target origin's 3-sigma ellipsoid is the tx..tz block: its
  // semi-axes are 3 sqrt(eigenvalue) in mm, descending (derived here from
  // the eigenvalues, not through ThreeSigmaSemiAxesMm, which the report
  // itself uses).
  const Eigen::Matrix3d block = c.covariance.block<3, 3>(9, 9);
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(block).eigenvalues();
  for (int k = 0; k < 3; ++k) {
    const double expected = 3.0 * std::sqrt(eigenvalues[2 - k]) * 1e3;
    EXPECT_NEAR(c.target_origin_semi_axes_mm[k], expected, 1e-9 * expected)
        << k;
  }
  EXPECT_GT(c.target_origin_semi_axes_mm[2], 0.0);
  EXPECT_NEAR(summary.sigma_px, kPixelNoise, 0.03);
}

// A toy problem with two parameters the data cannot separate: the
// covariance reports rank deficiency instead of aborting.
struct SumCost {
  explicit SumCost(double y) : y(y) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = a[0] + b[0] - T(y);
    return true;
  }
  double y;
};

TEST(CovarianceReportTest, RankDeficiencyIsAStatus) {
  double a = 1.0, b = 2.0;
  ceres::Problem problem;
  for (double y : {3.0, 3.1, 2.9}) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SumCost, 1, 1, 1>(new SumCost(y)),
        nullptr, &a, &b);
  }
  LabeledBlock la, lb;
  for (auto* l : {&la, &lb}) {
    l->block_name = l == &la ? "a" : "b";
    l->values_ptr = l == &la ? &a : &b;
    l->names = {l->block_name + ".x"};
    l->units = {""};
    l->to_human = {1.0};
    l->values = {*l->values_ptr};
    l->free = {true};
  }
  CovarianceReport report;
  EXPECT_FALSE(ComputeCovariance(&problem, {la, lb}, CovarianceOptions(),
                                 &report));
  EXPECT_EQ(report.status, "rank_deficient");
  EXPECT_THAT(report.message, HasSubstr("rank deficient"));
  // Without b it is fine: var(a) = 1 / 3.
  problem.SetParameterBlockConstant(&b);
  EXPECT_TRUE(ComputeCovariance(&problem, {la, lb}, CovarianceOptions(),
                                &report));
  ASSERT_EQ(report.labels.size(), 1u);
  EXPECT_NEAR(report.covariance(0, 0), 1.0 / 3.0, 1e-12);
}

}  // namespace
}  // namespace handeye
