// Pose-only samples through the whole pipeline (Calibrate() and
// result.yaml): 40 pairs of base_from_flange and a measured
// camera_from_target, one of them a gross outlier. The pair must be
// rejected by id with its reason in result.yaml's residuals.samples, and
// the answer must equal the answer without that pair. Leave-one-out holds
// out each pose and scores it against a residual computed here by hand.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/pose_error.h"
#include "core/rotation.h"
#include "io/formats/result_io.h"
#include "tests/stat_windows.h"
#include "tests/test_util.h"
#include "core/sim/synthetic_scene.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRotationNoise = 0.1 * kDeg;  // per axis
constexpr double kTranslationNoise = 1e-3;     // m per axis
constexpr int kBad = 11;

// 40 eye-in-hand pose pairs: the truth's camera_from_target, written by hand
// ((base_from_flange flange_from_camera)^-1 base_from_target), with noise;
// no corners, no target, no camera.
Dataset PoseOnlyDataset() {
  SceneOptions options;
  options.setup = Setup::kEyeInHand;
  options.views = 40;
  options.use_joints = false;  // base_from_flange samples
  options.seed = 23;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, nullptr, &error)) << error;
  const GroundTruth& truth = *dataset.ground_truth;
  for (Sample& s : dataset.samples) {
    EXPECT_TRUE(s.base_from_flange.has_value());
    s.corners.clear();
    const Rigid3d exact =
        (*s.base_from_flange * truth.robot_side).Inverse() * truth.world_side;
    s.camera_from_target = Rigid3d::FromRotationTranslation(
        exact.RotationMatrix() *
            ExpSO3(testing::GaussianVector(kRotationNoise)),
        exact.translation + testing::GaussianVector(kTranslationNoise));
  }
  dataset.target.reset();
  dataset.camera.reset();
  return dataset;
}

// One pair moved by 12 deg and 120 mm.
void MakeOutlier(Sample* sample) {
  Rigid3d& pose = *sample->camera_from_target;
  pose = Rigid3d::FromRotationTranslation(
      pose.RotationMatrix() *
          ExpSO3(Eigen::Vector3d(3.0, -1.0, 2.0).normalized() * 12 * kDeg),
      pose.translation + Eigen::Vector3d(0.08, -0.06, 0.07));
}

CalibrateOptions Options(bool leave_one_out) {
  CalibrateOptions options;
  options.leave_one_out = leave_one_out;
  return options;
}

TEST(PoseOnly, GrossOutlierPairIsRejectedByIdInTheResultFile) {
  const Dataset clean = PoseOnlyDataset();
  Dataset with_outlier = clean;
  MakeOutlier(&with_outlier.samples[kBad]);
  const std::string bad_id = with_outlier.samples[kBad].id;
  Dataset without = clean;
  without.samples.erase(without.samples.begin() + kBad);

  CalibrateOutput a, b;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(false), with_outlier, &a, &error)) << error;
  ASSERT_TRUE(Calibrate(Options(false), without, &b, &error)) << error;

  // Through result.yaml's text, as a user reads it.
  CalibrationResult read;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseResult(ResultToYaml(a.result), "result.yaml", &read,
                          &warnings, &error))
      << error;
  EXPECT_TRUE(warnings.empty());
  int rejected = 0;
  bool found = false;
  for (const ResultSampleResidual& s : read.residuals.samples) {
    EXPECT_TRUE(s.pose) << s.id;
    if (s.status != "used") ++rejected;
    if (s.id != bad_id) {
      EXPECT_EQ(s.status, "used") << s.id << ": " << s.reason;
      continue;
    }
    found = true;
    EXPECT_EQ(s.status, "rejected");
    EXPECT_NE(s.reason.find("outlier pose"), std::string::npos) << s.reason;
    // Its own residual in degrees and millimetres: the 12 deg / 125 mm
    // it was moved by, give or take the noise and the fit.
    EXPECT_NEAR(s.rot_deg, 12.0, 1.0);
    EXPECT_NEAR(s.trans_mm, 1e3 * std::sqrt(0.08 * 0.08 + 0.06 * 0.06 +
                                            0.07 * 0.07),
                15.0);
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(rejected, 1);

  // The same answer as without the pair: within 1e-3 of its sigma.
  ASSERT_TRUE(a.refine_result.covariance.ok());
  Eigen::Matrix<double, 12, 1> difference;
  difference << PoseTangentError(a.refine_result.robot_side,
                                 b.refine_result.robot_side),
      PoseTangentError(a.refine_result.world_side,
                       b.refine_result.world_side);
  const Eigen::MatrixXd& covariance = a.refine_result.covariance.covariance;
  for (int i = 0; i < 12; ++i) {
    EXPECT_LT(std::abs(difference[i]), 1e-3 * std::sqrt(covariance(i, i)))
        << a.refine_result.covariance.labels[i];
  }
  // And the truth within 5 sigma.
  const GroundTruth& truth = *clean.ground_truth;
  Eigen::Matrix<double, 12, 1> error_to_truth;
  error_to_truth << PoseTangentError(a.refine_result.robot_side,
                                     truth.robot_side),
      PoseTangentError(a.refine_result.world_side, truth.world_side);
  for (int i = 0; i < 12; ++i) {
    EXPECT_LT(std::abs(error_to_truth[i]), 5.0 * std::sqrt(covariance(i, i)))
        << a.refine_result.covariance.labels[i];
  }
}

// The held-out pose's residual of fold k, by hand: the fold's refined
// answer (solved without pair k) predicts pair k's camera_from_target.
TEST(PoseOnly, LeaveOneOutScoresTheHeldOutPose) {
  Dataset dataset = PoseOnlyDataset();
  dataset.samples.resize(12);
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(true), dataset, &out, &error)) << error;
  ASSERT_TRUE(out.result.report.has_value());
  const std::vector<LeaveOneOutRow>& rows = out.result.report->leave_one_out;
  ASSERT_EQ(rows.size(), dataset.samples.size());
  // Every pose row in deg / mm, none in px, and of the noise's size: a
  // held-out residual is the pair's own noise (0.1 deg, 1 mm per axis) plus
  // the fold's prediction error (12 unknowns fitted to the 66 residuals of
  // 11 pairs: a variance of about 12/66 of the noise's, 25% allowed), so
  // sum_k (residual_k / sigma)^2 / 36 over the 12 rows is chi2(36) / 36
  // inflated by at most 1.25: the window [0.40, 2.45] leaves out a noise
  // 2x off either way (0.23 or 3.7).
  double rot2 = 0.0, trans2 = 0.0, cf_rot2 = 0.0;
  for (const LeaveOneOutRow& r : rows) {
    EXPECT_TRUE(r.pose) << r.id;
    ASSERT_GE(r.closed_form_rot_deg, 0.0) << r.id;
    ASSERT_GE(r.refined_rot_deg, 0.0) << r.id;
    rot2 += std::pow(r.refined_rot_deg / 0.1, 2);
    trans2 += std::pow(r.refined_trans_mm / 1.0, 2);
    cf_rot2 += std::pow(r.closed_form_rot_deg / 0.1, 2);
  }
  const int n = static_cast<int>(rows.size());
  const testing::Window chi2 = testing::MeanChiSquareWindow(3, n);
  const testing::Window window = {chi2.lo / 3.0, 1.25 * chi2.hi / 3.0};
  EXPECT_TRUE(window.Contains(rot2 / (3 * n))) << rot2 / (3 * n) << window;
  EXPECT_TRUE(window.Contains(trans2 / (3 * n))) << trans2 / (3 * n)
                                                 << window;
  // The closed form predicts no better than the refinement.
  EXPECT_TRUE(window.Contains(cf_rot2 / (3 * n))) << cf_rot2 / (3 * n)
                                                  << window;
  // Fold 3 again, by hand.
  const size_t k = 3;
  Dataset without = dataset;
  without.samples.erase(without.samples.begin() + k);
  CalibrateOutput fold;
  CalibrateOptions options = Options(false);
  ASSERT_TRUE(Calibrate(options, without, &fold, &error)) << error;
  const Sample& held = dataset.samples[k];
  const Rigid3d predicted = (*held.base_from_flange *
                             fold.refine_result.robot_side)
                                .Inverse() *
                            fold.refine_result.world_side;
  const double rot_deg =
      RotationDistance(held.camera_from_target->RotationMatrix(),
                       predicted.RotationMatrix()) /
      kDeg;
  const double trans_mm =
      1e3 * (predicted.translation - held.camera_from_target->translation)
                .norm();
  EXPECT_EQ(rows[k].id, held.id);
  // The report's folds use a Huber loss and no covariance: the same
  // answer on clean data to well below the noise.
  EXPECT_NEAR(rows[k].refined_rot_deg, rot_deg, 0.02);
  EXPECT_NEAR(rows[k].refined_trans_mm, trans_mm, 0.2);
  // A held-out pose is predicted, not fitted: its residual is of the size
  // of the noise (0.1 deg, 1 mm per axis; sqrt(3) for the norm), not zero.
  EXPECT_GT(rows[k].refined_trans_mm, 0.0);
  EXPECT_LT(rows[k].refined_rot_deg, 1.0);
  EXPECT_LT(rows[k].refined_trans_mm, 10.0);
  // The jackknife scatter comes with pose-only data too, and it measures
  // what the reported std says: over n = 12 folds the jackknife variance
  // scatters about the true one as chi2(n - 1) / (n - 1) does, so std over
  // jackknife_std lies in the square root of that window (the 12
  // components sharing the false-alarm rate): [0.38, 1.9], a std 2x too
  // large (or a jackknife 2x too small) fails.
  ASSERT_TRUE(out.result.uncertainty.has_value());
  const double alpha = testing::kFalseAlarmRate / 12;
  const testing::Window ratio = {
      std::sqrt((n - 1) / testing::ChiSquareQuantile(1 - 0.5 * alpha, n - 1)),
      std::sqrt((n - 1) / testing::ChiSquareQuantile(0.5 * alpha, n - 1))};
  int compared = 0;
  for (const ResultParameter& p : out.result.uncertainty->parameters) {
    if (p.unit == "deg" || p.unit == "mm") {
      ASSERT_TRUE(p.jackknife_std.has_value()) << p.name;
      ASSERT_GT(*p.jackknife_std, 0.0) << p.name;
      EXPECT_TRUE(ratio.Contains(p.stddev / *p.jackknife_std))
          << p.name << ": " << p.stddev / *p.jackknife_std << " not in "
          << ratio;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);
}

}  // namespace
}  // namespace handeye
