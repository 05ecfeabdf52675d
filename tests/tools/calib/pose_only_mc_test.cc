// Pose-only samples (base_from_flange and a measured camera_from_target, no
// corners) through Calibrate(), Monte Carlo: one geometry (40 eye-in-hand
// pairs), fresh pose noise per trial (0.1 deg and 1 mm per axis). The
// reported covariance must cover the error: the mean NEES of the 12
// unknowns' components within the chi-square window of the trials run, and
// each component's RMSE over its mean reported std within the RMSE-ratio
// window (the 12 sharing the false-alarm rate). 25 trials (HANDEYE_LONG_
// TESTS: 100): a covariance 2x too small (NEES x4) or too large fails.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/pose_error.h"
#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "tests/stat_windows.h"
#include "tests/test_util.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(PoseOnlyMonteCarlo, CovarianceCoversTheError) {
  SceneOptions options;
  options.setup = Setup::kEyeInHand;
  options.views = 40;
  options.use_joints = false;
  options.seed = 29;
  Dataset geometry;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(options, &geometry, nullptr, &error)) << error;
  const GroundTruth truth = *geometry.ground_truth;
  geometry.target.reset();
  geometry.camera.reset();

  const int trials = testing::LongTests() ? 100 : 25;
  double nees = 0.0;
  Eigen::Matrix<double, 12, 1> sum2 = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Matrix<double, 12, 1> var = Eigen::Matrix<double, 12, 1>::Zero();
  CalibrateOptions calibrate;
  calibrate.leave_one_out = false;
  calibrate.refine_options.robot_noise = RobotNoise::kNone;
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = geometry;
    for (Sample& s : dataset.samples) {
      s.corners.clear();
      const Rigid3d exact =
          (*s.base_from_flange * truth.robot_side).Inverse() *
          truth.world_side;
      s.camera_from_target = Rigid3d::FromRotationTranslation(
          exact.RotationMatrix() *
              ExpSO3(testing::GaussianVector(0.1 * kDeg)),
          exact.translation + testing::GaussianVector(1e-3));
    }
    CalibrateOutput out;
    ASSERT_TRUE(Calibrate(calibrate, dataset, &out, &error)) << error;
    ASSERT_TRUE(out.refine_result.covariance.ok());
    Eigen::Matrix<double, 12, 1> e;
    e << PoseTangentError(out.refine_result.robot_side, truth.robot_side),
        PoseTangentError(out.refine_result.world_side, truth.world_side);
    const Eigen::MatrixXd c =
        out.refine_result.covariance.covariance.topLeftCorner(12, 12);
    nees += e.dot(c.ldlt().solve(e));
    sum2 += e.cwiseAbs2();
    var += c.diagonal();
  }
  const testing::Window nees_window =
      testing::MeanChiSquareWindow(12, trials, testing::kFalseAlarmRate / 2);
  EXPECT_TRUE(nees_window.Contains(nees / trials))
      << "mean NEES " << nees / trials << " not in " << nees_window;
  const testing::Window rmse_window =
      testing::RmseRatioWindow(trials, testing::kFalseAlarmRate / 24);
  for (int i = 0; i < 12; ++i) {
    const double ratio = std::sqrt(sum2[i] / var[i]);
    EXPECT_TRUE(rmse_window.Contains(ratio))
        << "component " << i << ": RMSE / std " << ratio << " not in "
        << rmse_window;
  }
}

}  // namespace
}  // namespace handeye
