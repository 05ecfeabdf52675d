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

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::AddPixelNoise;
using testing::MakeScene;
using testing::PerturbedStart;
using testing::PoseError;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;

bool LongTests() { return std::getenv("HANDEYE_LONG_TESTS") != nullptr; }

struct MonteCarlo {
  double nees_reported = 0.0;  // mean e^T P_reported^-1 e
  double nees_crlb = 0.0;      // mean e^T CRLB^-1 e
  Eigen::MatrixXd crlb;
  Eigen::MatrixXd mean_reported;
  Eigen::Matrix<double, 12, 1> mean_squared_error =
      Eigen::Matrix<double, 12, 1>::Zero();
};

void RunMonteCarlo(Setup setup, int trials, MonteCarlo* mc) {
  Dataset truth_dataset;
  SceneTruth truth;
  MakeScene(setup, 20, false, &truth_dataset, &truth);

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
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 1.0 * kDeg, 0.01),
                       RefineOptions(), &result, &summary))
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

TEST_P(MonteCarloTest, ReportedCovarianceMatchesTheScatter) {
  const int trials = LongTests() ? 300 : 100;
  const double band = 0.2;
  MonteCarlo mc;
  RunMonteCarlo(GetParam(), trials, &mc);
  if (HasFatalFailure()) return;
  EXPECT_GT(mc.nees_reported, (1.0 - band) * 12.0);
  EXPECT_LT(mc.nees_reported, (1.0 + band) * 12.0);
  EXPECT_GT(mc.nees_crlb, (1.0 - band) * 12.0);
  EXPECT_LT(mc.nees_crlb, (1.0 + band) * 12.0);
  // The reported standard deviations are those of the bound (sigma_hat is
  // estimated from ~2000 residuals, so within a few percent).
  for (int i = 0; i < 12; ++i) {
    const double ratio =
        std::sqrt(mc.mean_reported(i, i) / mc.crlb(i, i));
    EXPECT_NEAR(ratio, 1.0, 0.1) << i;
  }
  // The refinement reaches the bound: RMSE / sqrt(CRLB) per component of X
  // and Y averages within [0.9, 1.1], none above 1.3.
  double mean_ratio = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double ratio = std::sqrt(mc.mean_squared_error[i] / mc.crlb(i, i));
    EXPECT_LT(ratio, 1.3) << mc.crlb.rows() << " component " << i;
    mean_ratio += ratio / 12.0;
  }
  EXPECT_GT(mean_ratio, 0.9);
  EXPECT_LT(mean_ratio, 1.1);
  // Kept in the XML report (--gtest_output=xml) for the benchmark tables.
  RecordProperty("rmse_over_sqrt_crlb_mean", std::to_string(mean_ratio));
  RecordProperty("nees_reported", std::to_string(mc.nees_reported));
  RecordProperty("nees_crlb", std::to_string(mc.nees_crlb));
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
  // The target origin's 3-sigma ellipsoid is the tx..tz block.
  const Eigen::Vector3d expected =
      ThreeSigmaSemiAxesMm(c.covariance.block<3, 3>(9, 9));
  EXPECT_NEAR(c.target_origin_semi_axes_mm[0], expected[0], 1e-9);
  EXPECT_GT(c.target_origin_semi_axes_mm[0], 0.0);
  EXPECT_GE(c.target_origin_semi_axes_mm[0], c.target_origin_semi_axes_mm[2]);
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
