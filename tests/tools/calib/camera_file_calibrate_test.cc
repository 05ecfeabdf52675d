// --intrinsics=FILE end to end at the library level: the same
// Kannala-Brandt camera given as the dataset's own intrinsics, as a Kalibr
// camchain and as a ROS camera_info file (written here, every number with
// 17 significant digits) gives the same calibration to 1e-9; and a
// wide-angle dataset without intrinsics is calibrated from its views.
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/pose_error.h"
#include "core/sim/scene_camera.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/camera_file.h"
#include "tests/io/io_test_util.h"
#include "tests/test_util.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

using testing::TempDir;

std::string G(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

void WideDataset(double pixel_noise, Dataset* dataset, SceneTruth* truth) {
  SceneOptions options;
  options.views = 20;
  options.pixel_noise = pixel_noise;
  options.use_joints = false;
  options.seed = 31;
  options.min_distance = 0.25;
  options.max_distance = 0.6;
  std::string error;
  ASSERT_TRUE(SceneCameraForFov(CameraModelType::kKannalaBrandt, 190.0, 1280,
                                1024, &options.camera, &error))
      << error;
  ASSERT_TRUE(SynthesizeScene(options, dataset, truth, &error)) << error;
}

void ExpectSameCalibration(const CalibrateOutput& a, const CalibrateOutput& b) {
  ASSERT_TRUE(a.result.refined.has_value());
  ASSERT_TRUE(b.result.refined.has_value());
  const RefinedSolution& x = *a.result.refined;
  const RefinedSolution& y = *b.result.refined;
  EXPECT_LT((x.robot_side.Matrix() - y.robot_side.Matrix()).norm(), 1e-9);
  EXPECT_LT((x.world_side.Matrix() - y.world_side.Matrix()).norm(), 1e-9);
  ASSERT_TRUE(a.result.uncertainty.has_value());
  ASSERT_TRUE(b.result.uncertainty.has_value());
  EXPECT_NEAR(a.result.uncertainty->sigma_px, b.result.uncertainty->sigma_px,
              1e-9);
  EXPECT_LT((a.result.uncertainty->covariance -
             b.result.uncertainty->covariance)
                .norm(),
            1e-9);
}

TEST(CameraFileCalibrate, CamchainAndCameraInfoMatchTheDatasetsIntrinsics) {
  Dataset dataset;
  SceneTruth truth;
  WideDataset(0.3, &dataset, &truth);
  const CameraModel& c = *dataset.camera;
  const std::vector<double>& k = c.distortion;
  TempDir dir;
  const std::string camchain = dir.Write(
      "camchain.yaml",
      "cam0:\n  camera_model: pinhole\n  distortion_model: equidistant\n"
      "  distortion_coeffs: [" + G(k[0]) + ", " + G(k[1]) + ", " + G(k[2]) +
          ", " + G(k[3]) + "]\n  intrinsics: [" + G(c.fx) + ", " + G(c.fy) +
          ", " + G(c.cx) + ", " + G(c.cy) + "]\n  resolution: [1280, 1024]\n");
  const std::string info = dir.Write(
      "camera_info.yaml",
      "image_width: 1280\nimage_height: 1024\ncamera_matrix:\n  rows: 3\n"
      "  cols: 3\n  data: [" + G(c.fx) + ", 0, " + G(c.cx) + ", 0, " +
          G(c.fy) + ", " + G(c.cy) + ", 0, 0, 1]\n"
          "distortion_model: equidistant\ndistortion_coefficients:\n"
          "  rows: 1\n  cols: 4\n  data: [" + G(k[0]) + ", " + G(k[1]) +
          ", " + G(k[2]) + ", " + G(k[3]) + "]\n");
  CalibrateOptions options;
  options.leave_one_out = false;
  CalibrateOutput own;
  std::string error;
  ASSERT_TRUE(Calibrate(options, dataset, &own, &error)) << error;
  for (const std::string& path : {camchain, info}) {
    // The dataset's camera replaced by something else first: the file's
    // camera must be what the run uses.
    Dataset from_file = dataset;
    from_file.camera->model = CameraModelType::kPinhole;
    from_file.camera->distortion.clear();
    from_file.camera->fx *= 2.0;
    CameraFile file;
    ASSERT_TRUE(ReadCameraFile(path, &file, &error)) << error;
    ASSERT_TRUE(ApplyCameraFile(file, path, &from_file, &error)) << error;
    EXPECT_EQ(from_file.camera->model, CameraModelType::kKannalaBrandt);
    CalibrateOutput out;
    ASSERT_TRUE(Calibrate(options, from_file, &out, &error)) << path << error;
    ExpectSameCalibration(own, out);
  }
}

// No intrinsics in the dataset: the pipeline calibrates the 190 deg lens
// from the views first, then refines them with the hand-eye
// (--refine_intrinsics: covariance rows camera.fx .. camera.k4); the
// hand-eye lands within 4 of its standard deviations of the truth on every
// component.
TEST(CameraFileCalibrate, WideAngleIntrinsicsFromTheViews) {
  Dataset dataset;
  SceneTruth truth;
  WideDataset(0.3, &dataset, &truth);
  dataset.camera->fx = dataset.camera->fy = 0.0;
  dataset.camera->distortion.clear();
  CalibrateOptions options;
  options.leave_one_out = false;
  options.refine_options.refine_intrinsics = true;
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  ASSERT_TRUE(out.intrinsics.performed);
  ASSERT_EQ(out.intrinsics.parameters.size(), 8u);
  EXPECT_EQ(out.intrinsics.parameters[4].name, "k1");
  ASSERT_TRUE(out.result.refined.has_value());
  ASSERT_TRUE(out.result.uncertainty.has_value());
  const Eigen::MatrixXd& p = out.result.uncertainty->covariance;
  ASSERT_GE(p.rows(), 20);
  const std::vector<std::string>& labels =
      out.result.uncertainty->covariance_labels;
  EXPECT_NE(std::find(labels.begin(), labels.end(), "camera.k4"),
            labels.end());
  EXPECT_NE(std::find(labels.begin(), labels.end(), "camera.fx"),
            labels.end());
  Eigen::Matrix<double, 12, 1> e;
  e << PoseTangentError(out.result.refined->robot_side, truth.robot_side),
      PoseTangentError(out.result.refined->world_side, truth.world_side);
  for (int i = 0; i < 12; ++i) {
    EXPECT_LT(std::abs(e[i]), 4.0 * std::sqrt(p(i, i)) + 1e-12)
        << out.result.uncertainty->covariance_labels[i];
  }
}

}  // namespace
}  // namespace handeye
