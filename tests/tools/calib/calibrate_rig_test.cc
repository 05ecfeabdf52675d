// The rig pipeline (tools/calib/calibrate_rig.h) on simulated rigs against
// their ground truth: a camera labelled with the target half-turned, the
// leave-one-sample-out scatter against the noise, the QA verdict per camera
// and an outlier view of one camera rejected by sample and camera.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/pose_error.h"
#include "core/rig.h"
#include "core/rotation.h"
#include "core/sim/synthetic_rig.h"
#include "tests/test_util.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

constexpr double kPixelSigma = 0.3;

Dataset Scene(Setup setup, int views, uint64_t seed) {
  RigSceneOptions o;
  o.setup = setup;
  o.num_views = views;
  o.pixel_noise = kPixelSigma;
  o.geometry_seed = seed;
  o.noise_seed = seed + 100;
  return MakeRigScene(o);
}

CalibrateOptions Options(bool leave_one_out) {
  CalibrateOptions options;
  options.leave_one_out = leave_one_out;
  return options;
}

const ResultParameter* Row(const CalibrationResult& r,
                           const std::string& name) {
  for (const ResultParameter& p : r.uncertainty->parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// The derived transform against the truth, each component within 5 sigma.
void ExpectDerivedNearTruth(const Dataset& d, const CalibrationResult& r) {
  ASSERT_TRUE(r.rig.has_value());
  ASSERT_EQ(r.rig->derived.size(), 1u);
  const Rigid3d truth = CameraFromCamera(d.ground_truth->cameras[0].second,
                                         d.ground_truth->cameras[1].second);
  const Eigen::Matrix<double, 6, 1> e =
      PoseTangentError(r.rig->derived[0].pose, truth);
  const char* const axes[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (int i = 0; i < 6; ++i) {
    const ResultParameter* p = Row(r, r.rig->derived[0].name + "." + axes[i]);
    ASSERT_NE(p, nullptr);
    const double std_si = p->stddev * (i < 3 ? M_PI / 180.0 : 1e-3);
    EXPECT_LT(std::abs(e[i]), 5.0 * std_si) << axes[i];
  }
}

// The detector labels a 9x6 chessboard either way round: camera 'right'
// sees it half-turned in every view (corner id k -> 53 - k) and camera
// 'left' in one view. The pipeline brings both to one labelling, and the
// camera-to-camera transform is the true one.
TEST(CalibrateRigTest, AlignsACameraThatSeesTheTargetHalfTurned) {
  Dataset d = Scene(Setup::kEyeInHand, 12, 5);
  ASSERT_TRUE(d.target.has_value());
  const int last = d.target->cols * d.target->rows - 1;
  ASSERT_EQ(last, 53);
  for (size_t i = 0; i < d.samples.size(); ++i) {
    for (CameraView& v : d.samples[i].views) {
      if (v.camera != "right" && !(v.camera == "left" && i == 4)) continue;
      for (CornerObservation& c : v.corners) c.id = last - c.id;
    }
  }
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(false), d, &out, &error)) << error;
  std::string text;
  for (const std::string& line : out.lines) text += line + "\n";
  EXPECT_THAT(text, HasSubstr("camera 'right': target labelling turned"));
  EXPECT_THAT(text, HasSubstr("1 relabelled"));
  ExpectDerivedNearTruth(d, out.result);
  EXPECT_LT(out.result.residuals.rms_px, 2.0 * kPixelSigma);
}

// Leave-one-sample-out on a stereo pair: every row of every transform gets
// its jackknife scatter, and that scatter agrees with the covariance's
// sigma (the median ratio over the 24 rows near 1; the jackknife of 15
// folds scatters by about 1/sqrt(14) per row). The QA verdict checks each
// camera's reprojection RMS, which is the noise's sigma sqrt(2) (per-corner
// Euclidean), and passes.
TEST(CalibrateRigTest, LeaveOneSampleOutAndQaVerdictOnAStereoPair) {
  const Dataset d = Scene(Setup::kEyeInHand, 15, 7);
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(true), d, &out, &error)) << error;
  const CalibrationResult& r = out.result;
  ASSERT_TRUE(r.uncertainty.has_value());
  std::vector<double> ratios;
  for (const ResultParameter& p : r.uncertainty->parameters) {
    ASSERT_TRUE(p.jackknife_std.has_value()) << p.name;
    ASSERT_GT(*p.jackknife_std, 0.0) << p.name;
    ratios.push_back(p.stddev / *p.jackknife_std);
  }
  ASSERT_EQ(ratios.size(), 24u);
  std::nth_element(ratios.begin(), ratios.begin() + 12, ratios.end());
  EXPECT_GT(ratios[12], 0.7);
  EXPECT_LT(ratios[12], 1.4);
  ASSERT_TRUE(r.report.has_value());
  EXPECT_EQ(r.report->leave_one_out.size(), 30u);  // 15 poses x 2 cameras
  // Every corner of every camera in the report, named "<sample>/<camera>",
  // its residual the noise's (per axis sigma).
  ASSERT_EQ(r.report->corners.size(), 15u * 2u * 54u);
  double sum = 0.0;
  int right = 0;
  for (const CornerResidual& c : r.report->corners) {
    sum += c.du * c.du + c.dv * c.dv;
    right += c.sample_id.size() > 6 &&
             c.sample_id.compare(c.sample_id.size() - 6, 6, "/right") == 0;
  }
  EXPECT_EQ(right, 15 * 54);
  EXPECT_NEAR(std::sqrt(sum / (2.0 * r.report->corners.size())), kPixelSigma,
              0.03);
  const QaVerdict& qa = r.report->qa;
  EXPECT_TRUE(qa.pass) << qa.summary;
  int cameras = 0;
  for (const QaCheck& c : qa.checks) {
    if (c.name.rfind("reprojection RMS (camera ", 0) != 0) continue;
    ++cameras;
    EXPECT_NEAR(c.value, kPixelSigma * std::sqrt(2.0), 0.05) << c.name;
  }
  EXPECT_EQ(cameras, 2);
  // A tighter reprojection limit fails on the camera.
  CalibrateOptions strict = Options(false);
  strict.qa.max_rms_px = 0.2;
  CalibrateOutput failed;
  ASSERT_TRUE(Calibrate(strict, d, &failed, &error)) << error;
  EXPECT_FALSE(failed.result.report->qa.pass);
  EXPECT_THAT(failed.result.report->qa.summary,
              HasSubstr("reprojection RMS (camera left)"));
  EXPECT_THAT(failed.result.report->qa.summary, HasSubstr("the camera"));
}

// Eye-to-hand, one view of camera 'right' shifted by 10 px: rejected as an
// outlier view named "<sample>/right" in the residuals, the other views
// used, and the answer still the truth's.
TEST(CalibrateRigTest, RejectsAnOutlierViewOfOneStaticCamera) {
  Dataset d = Scene(Setup::kEyeToHand, 12, 9);
  const std::string bad = d.samples[3].id + "/" + d.samples[3].views[1].camera;
  ASSERT_EQ(d.samples[3].views[1].camera, "right");
  for (CornerObservation& c : d.samples[3].views[1].corners) {
    c.uv += Eigen::Vector2d(-6.0, 8.0);
  }
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(false), d, &out, &error)) << error;
  int rejected = 0;
  for (const ResultSampleResidual& s : out.result.residuals.samples) {
    if (s.status == "used") continue;
    ++rejected;
    EXPECT_EQ(s.id, bad);
    EXPECT_EQ(s.status, "rejected");
    EXPECT_THAT(s.reason, HasSubstr("outlier view"));
  }
  EXPECT_EQ(rejected, 1);
  ExpectDerivedNearTruth(d, out.result);
}

// --refine_intrinsics on a rig through the pipeline: camera 'left' given
// with fy 1.5% off comes back within 5 sigma of its true fy (the row
// "left.fy"), and the returned dataset carries the refined model.
TEST(CalibrateRigTest, RefinesTheIntrinsicsOfEachCamera) {
  Dataset d = Scene(Setup::kEyeInHand, 16, 11);
  const double true_fy = d.cameras[0].model.fy;
  d.cameras[0].model.fy *= 1.015;
  CalibrateOptions options = Options(false);
  options.refine_options.refine_intrinsics = true;
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(options, d, &out, &error)) << error;
  const ResultParameter* fy = Row(out.result, "left.fy");
  ASSERT_NE(fy, nullptr);
  EXPECT_EQ(fy->unit, "px");
  EXPECT_LT(std::abs(out.dataset.cameras[0].model.fy - true_fy),
            5.0 * fy->stddev);
  EXPECT_LT(5.0 * fy->stddev, 0.015 * true_fy);
  EXPECT_NE(Row(out.result, "right.cx"), nullptr);
  ExpectDerivedNearTruth(d, out.result);
}

// --robot_noise pose on a rig whose recorded robot poses carry errors of
// 0.1 deg and 0.5 mm per axis (one per sample, shared by both cameras):
// result.noise is "pose" with the robot components near those sigmas, the
// QA verdict checks them, and auto detects the robot error (the
// likelihood-ratio test named in chosen_by) and picks the same model.
TEST(CalibrateRigTest, PoseNoiseModelOnARig) {
  Dataset d = Scene(Setup::kEyeInHand, 18, 13);
  for (Sample& sample : d.samples) {
    const Rigid3d truth = *sample.base_from_flange;
    sample.base_from_flange = Rigid3d::FromRotationTranslation(
        truth.RotationMatrix() *
            ExpSO3(testing::GaussianVector(0.1 * M_PI / 180.0)),
        truth.translation + testing::GaussianVector(0.5e-3));
  }
  CalibrateOptions options = Options(false);
  options.refine_options.robot_noise = RobotNoise::kPose;
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(options, d, &out, &error)) << error;
  ASSERT_TRUE(out.result.noise.has_value());
  EXPECT_EQ(out.result.noise->model, "pose");
  int robot = 0;
  for (const ResultNoiseComponent& c : out.result.noise->components) {
    if (c.name == "robot.rotation") {
      ++robot;
      EXPECT_NEAR(c.sigma, 0.1, 0.045);
      EXPECT_EQ(c.unit, "deg");
    } else if (c.name == "robot.translation") {
      ++robot;
      EXPECT_NEAR(c.sigma, 0.5, 0.225);
      EXPECT_EQ(c.unit, "mm");
    }
  }
  EXPECT_EQ(robot, 2);
  // The page's per-corner residuals are those of the answer: at the
  // corrected robot poses, so their RMS is the refinement's.
  ASSERT_TRUE(out.result.report.has_value());
  EXPECT_NEAR(ResidualRms(out.result.report->corners, /*kept_only=*/true),
              out.result.residuals.rms_px, 1e-3 * out.result.residuals.rms_px);
  bool robot_check = false;
  for (const QaCheck& c : out.result.report->qa.checks) {
    robot_check |= c.name == "robot error rotation" && c.applies;
  }
  EXPECT_TRUE(robot_check);
  CalibrateOutput automatic;
  ASSERT_TRUE(Calibrate(Options(false), d, &automatic, &error)) << error;
  EXPECT_EQ(automatic.result.noise->model, "pose");
  EXPECT_THAT(automatic.result.noise->chosen_by,
              HasSubstr("robot noise detected: -2 log(L_none / L_pose)"));
}

}  // namespace
}  // namespace handeye
