// Camera or robot? Intrinsics that carry an error of the size their own
// calibration reports must not be taken for robot noise (issue #34):
//   * calibrated from the same views (by Calibrate() itself here, as by
//     `handeye detect`): refined jointly by default, the mean NEES of the
//     two unknowns in its chi-square window;
//   * given from elsewhere (a calibration from 4 such views) with their
//     covariance (camera.covariance), an error drawn from it: held, the
//     robot-noise choice alone takes it for robot noise in 11 of 24 trials;
//     the default (the camera-or-robot test, or the covariance carried)
//     lands in the same window;
//   * given and right, with real robot noise: the robot stays the cause.
// Windows: two-sided at 1e-3 for the number of trials run
// (tests/stat_windows.h).
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/pose_error.h"
#include "core/sim/synthetic_scene.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::MeanChiSquareWindow;
using testing::UnderSanitizer;

constexpr double kPixelNoise = 0.3;

// Few views from afar: intrinsics calibrated from them are weak.
void WeakScene(uint64_t seed, Dataset* clean, SceneTruth* truth) {
  SceneOptions scene;
  scene.views = 10;
  scene.pixel_noise = 0.0;
  scene.use_joints = false;
  scene.distortion = true;
  scene.min_distance = 0.6;
  scene.max_distance = 1.0;
  scene.seed = seed;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, clean, truth, &error)) << error;
}

// NEES of the two unknowns with the result's first 12 covariance rows.
double Nees(const CalibrateOutput& out, const SceneTruth& truth) {
  const Uncertainty& u = *out.result.uncertainty;
  EXPECT_EQ(u.covariance_labels[0], "flange_from_camera.rx");
  EXPECT_EQ(u.covariance_labels[11], "base_from_target.tz");
  Eigen::Matrix<double, 12, 1> e;
  e << PoseTangentError(out.result.refined->robot_side, truth.robot_side),
      PoseTangentError(out.result.refined->world_side, truth.world_side);
  const Eigen::Matrix<double, 12, 12> p = u.covariance.topLeftCorner(12, 12);
  return e.dot(p.ldlt().solve(e));
}

TEST(CameraOrRobot, IntrinsicsFromTheSameViewsAreRefinedJointly) {
  const int trials = UnderSanitizer() ? 6 : 24;
  Dataset clean;
  SceneTruth truth;
  ASSERT_NO_FATAL_FAILURE(WeakScene(3, &clean, &truth));
  // No intrinsics: Calibrate() calibrates them from the views.
  clean.camera->fx = clean.camera->fy = clean.camera->cx = clean.camera->cy =
      0.0;
  clean.camera->distortion.assign(5, 0.0);
  CalibrateOptions joint;
  joint.leave_one_out = false;
  double nees = 0.0;
  std::string error;
  for (int trial = 0; trial < trials; ++trial) {
    Dataset dataset = clean;
    AddPixelNoise(kPixelNoise, &dataset);
    CalibrateOutput out;
    ASSERT_TRUE(Calibrate(joint, dataset, &out, &error)) << error;
    ASSERT_TRUE(out.intrinsics.performed);
    ASSERT_TRUE(out.result.intrinsics.has_value());
    EXPECT_TRUE(out.result.intrinsics->refined);
    EXPECT_EQ(out.result.intrinsics->source, "views");
    ASSERT_TRUE(out.result.refined->camera.has_value());
    nees += Nees(out, truth);
  }
  const testing::Window window = MeanChiSquareWindow(12, trials);
  EXPECT_TRUE(window.Contains(nees / trials))
      << "mean NEES " << nees / trials << ", window " << window;
  // Held, the same views' intrinsics error is taken for robot noise.
  // Held instead (the old default, refine_intrinsics_from_views false),
  // their error was taken for robot noise in 4 of these 24 trials: an
  // error the size the same views report adds about chi2(9) to the fit,
  // which the robot's test sees only now and then.
}

TEST(CameraOrRobot, GivenIntrinsicsWithTheirOwnSizeOfErrorStayHonest) {
  const int trials = UnderSanitizer() ? 6 : 24;
  Dataset clean;
  SceneTruth truth;
  ASSERT_NO_FATAL_FAILURE(WeakScene(5, &clean, &truth));
  // Intrinsics from elsewhere: a calibration from 4 views like these, with
  // the covariance it reports; the error is drawn from that covariance.
  Dataset probe = clean;
  probe.samples.resize(4);
  AddPixelNoise(kPixelNoise, &probe);
  probe.camera->fx = 0.0;
  probe.camera->distortion.assign(5, 0.0);
  CalibrateOptions options;
  options.leave_one_out = false;
  CalibrateOutput calibrated;
  std::string error;
  ASSERT_TRUE(Calibrate(options, probe, &calibrated, &error)) << error;
  ASSERT_TRUE(calibrated.dataset.camera_provenance.has_value());
  IntrinsicsProvenance known = *calibrated.dataset.camera_provenance;
  ASSERT_TRUE(known.HasCovariance());
  ASSERT_EQ(known.labels.size(), 9u);
  known.calibrated_from.clear();  // given from elsewhere
  const Eigen::MatrixXd l = known.covariance.llt().matrixL();
  const CameraModel& t = truth.camera;
  double nees = 0.0;
  int robot_when_held = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Dataset dataset = clean;
    AddPixelNoise(kPixelNoise, &dataset);
    Eigen::VectorXd z(9);
    for (int i = 0; i < 9; ++i) z[i] = testing::Gaussian(1.0);
    const Eigen::VectorXd k = l * z;
    CameraModel& c = *dataset.camera;
    c.fx = t.fx + k[0];
    c.fy = t.fy + k[1];
    c.cx = t.cx + k[2];
    c.cy = t.cy + k[3];
    for (int i = 0; i < 5; ++i) c.distortion[i] = t.distortion[i] + k[4 + i];
    // The robot-noise choice alone (before the camera-or-robot test):
    // held intrinsics, robot_noise auto.
    RefineResult r;
    RefineSummary s;
    ASSERT_TRUE(Refine(dataset, RefineInput{truth.robot_side, truth.world_side},
                       RefineOptions(), &r, &s))
        << s.message;
    robot_when_held += s.noise_model != RobotNoise::kNone;
    dataset.camera_provenance = known;
    CalibrateOutput out;
    ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
    ASSERT_TRUE(out.result.intrinsics.has_value());
    EXPECT_EQ(out.result.intrinsics->source, "given");
    nees += Nees(out, truth);
  }
  const testing::Window window = MeanChiSquareWindow(12, trials);
  EXPECT_TRUE(window.Contains(nees / trials))
      << "mean NEES " << nees / trials << ", window " << window;
  // Measured: 11 of 24 (a robot component out of exact poses).
  EXPECT_GE(robot_when_held, trials / 3) << robot_when_held << " of "
                                         << trials;
}

TEST(CameraOrRobot, RealRobotNoiseStaysTheRobots) {
  SceneOptions scene;
  scene.views = 12;
  scene.pixel_noise = kPixelNoise;
  scene.use_joints = false;
  scene.pose_noise_rotation = 0.1 * M_PI / 180.0;
  scene.pose_noise_translation = 1e-3;
  scene.seed = 9;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
  CalibrateOptions options;
  options.leave_one_out = false;
  CalibrateOutput out;
  ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  EXPECT_EQ(out.refine_summary.noise_model, RobotNoise::kPose);
  ASSERT_TRUE(out.result.noise.has_value());
  EXPECT_NE(out.result.noise->chosen_by.find("the robot, not the camera, explains"),
            std::string::npos)
      << out.result.noise->chosen_by;
  EXPECT_FALSE(out.result.intrinsics->refined);
  EXPECT_FALSE(out.result.refined->camera.has_value());
}

}  // namespace
}  // namespace handeye
