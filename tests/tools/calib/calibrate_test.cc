// Calibrate() (tools/calib/calibrate.h) on simulated datasets, against the
// simulator's ground truth and statistics recomputed by hand.
#include "tools/calib/calibrate.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "tests/tools/calib/calib_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::HandSumSquares;
using testing::SimulatedDataset;


double StdOf(const CalibrationResult& result, const std::string& name) {
  for (const ResultParameter& p : result.uncertainty->parameters) {
    if (p.name == name) return p.stddev;
  }
  ADD_FAILURE() << "no uncertainty row " << name;
  return 0.0;
}

// Each component of the error of `estimate` against `truth` (rotation: the
// right-perturbation tangent Log(truth^-1 estimate) in deg; translation in
// mm) within 5 reported sigma. Twelve Gaussian components at 5 sigma fail
// together with a probability under 1e-5.
void ExpectWithinSigma(const CalibrationResult& result,
                       const std::string& name, const Rigid3d& estimate,
                       const Rigid3d& truth) {
  const Eigen::Vector3d rotation_deg =
      LogSO3(truth.RotationMatrix().transpose() * estimate.RotationMatrix()) *
      kRadToDeg;
  const Eigen::Vector3d translation_mm =
      1e3 * (estimate.translation - truth.translation);
  const char* const axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double sr = StdOf(result, name + ".r" + axes[i]);
    const double st = StdOf(result, name + ".t" + axes[i]);
    EXPECT_GT(sr, 0.0);
    EXPECT_GT(st, 0.0);
    EXPECT_LE(std::abs(rotation_deg[i]), 5.0 * sr) << name << ".r" << axes[i];
    EXPECT_LE(std::abs(translation_mm[i]), 5.0 * st) << name << ".t" << axes[i];
  }
}

TEST(Calibrate, RefinedEstimateIsWithinItsReportedSigmaOfTheTruth) {
  const Dataset dataset = SimulatedDataset(20, 0.3, 11);
  CalibrateOptions options;
  options.leave_one_out = false;
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  EXPECT_EQ(out.status, CalibrateStatus::kOk);
  ASSERT_TRUE(out.result.refined.has_value());
  ASSERT_TRUE(out.result.uncertainty.has_value());
  ASSERT_TRUE(out.result.report.has_value());
  EXPECT_EQ(out.runs.size(), 5u);
  const GroundTruth& truth = *dataset.ground_truth;
  ExpectWithinSigma(out.result, "flange_from_camera",
                    out.result.refined->robot_side, truth.robot_side);
  ExpectWithinSigma(out.result, "base_from_target",
                    out.result.refined->world_side, truth.world_side);
  // 0.3 px per axis: the per-corner Euclidean RMS is about 0.3 sqrt(2).
  EXPECT_NEAR(out.result.residuals.rms_px, 0.3 * std::sqrt(2.0), 0.05);
  EXPECT_TRUE(out.result.report->qa.pass) << out.result.report->qa.summary;
  ASSERT_FALSE(out.lines.empty());
  EXPECT_THAT(out.lines.back(), HasSubstr("QA PASS"));
  EXPECT_TRUE(out.result.report->leave_one_out.empty());
}

TEST(Calibrate, NoRefineMedianAndP95AreInterpolatedQuantilesOfTheCorners) {
  const Dataset dataset = SimulatedDataset(10, 0.5, 12);
  CalibrateOptions options;
  options.refine = false;
  options.leave_one_out = false;
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  EXPECT_FALSE(out.result.refined.has_value());
  const Rigid3d& x = out.result.closed_form.robot_side;
  const Rigid3d& y = out.result.closed_form.world_side;
  // Every corner's residual norm through the closed form, by hand.
  std::vector<double> norms;
  for (const Sample& sample : dataset.samples) {
    for (const CornerObservation& c : sample.corners) {
      Sample one = sample;
      one.corners = {c};
      int n = 0;
      norms.push_back(std::sqrt(HandSumSquares(dataset, one, x, y, &n)));
    }
  }
  std::sort(norms.begin(), norms.end());
  const auto quantile = [&norms](double p) {
    const double h = p * (norms.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(h));
    const size_t hi = std::min(lo + 1, norms.size() - 1);
    return norms[lo] + (h - lo) * (norms[hi] - norms[lo]);
  };
  // The report's residuals are rounded to 1e-4 px per axis.
  EXPECT_NEAR(out.result.residuals.p95_px, quantile(0.95), 2e-4);
  EXPECT_NEAR(out.result.residuals.median_px, quantile(0.5), 2e-4);
}

TEST(Calibrate, InvalidQaLimitIsBadInputNamingIt) {
  const Dataset dataset = SimulatedDataset(6, 0.3, 13);
  CalibrateOptions options;
  options.qa.max_rotation_std_deg = -1.0;
  CalibrateOutput out;
  std::string error;
  EXPECT_FALSE(Calibrate(options, dataset, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kBadInput);
  EXPECT_THAT(error, HasSubstr("qa_max_rotation_std_deg"));
  EXPECT_TRUE(out.lines.empty());
}

TEST(Calibrate, TwoViewsCannotDetermineTheAnswer) {
  const Dataset dataset = SimulatedDataset(2, 0.3, 14);
  CalibrateOptions options;
  CalibrateOutput out;
  std::string error;
  EXPECT_FALSE(Calibrate(options, dataset, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kUndetermined) << error;
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace handeye
