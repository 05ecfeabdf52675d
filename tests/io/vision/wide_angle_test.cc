// PnP, intrinsics calibration and rendering through the wide-angle camera
// models (core/camera.h IsWideAngle) at 190 deg of field of view.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/camera_unproject.h"
#include "core/rotation.h"
#include "core/sim/scene_camera.h"
#include "core/sim/synthetic_scene.h"
#include "io/vision/intrinsics.h"
#include "io/vision/pnp.h"
#include "io/vision/render.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::Gaussian;

constexpr double kDeg = M_PI / 180.0;

// 20 views of the 9 x 6 scene board through a 190 deg lens of `model`,
// the corners exact.
void WideScene(CameraModelType model, Dataset* dataset, SceneTruth* truth) {
  SceneOptions options;
  options.views = 20;
  options.pixel_noise = 0.0;
  options.use_joints = false;
  options.seed = 5;
  options.min_distance = 0.2;
  options.max_distance = 0.5;
  // Tilted and off-axis views: they determine the distortion.
  options.max_off_axis = 60.0 * kDeg;
  std::string error;
  ASSERT_TRUE(SceneCameraForFov(model, 190.0, 1280, 1024, &options.camera,
                                &error))
      << error;
  ASSERT_TRUE(SynthesizeScene(options, dataset, truth, &error)) << error;
}

class WideVisionTest : public ::testing::TestWithParam<CameraModelType> {};

// Exact corners give the true pose; the pinhole path is not involved.
TEST_P(WideVisionTest, PnpThroughRaysRecoversThePose) {
  Dataset dataset;
  SceneTruth truth;
  WideScene(GetParam(), &dataset, &truth);
  ASSERT_EQ(dataset.samples.size(), truth.views.size());
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    const Sample& sample = dataset.samples[i];
    Rigid3d pose;
    double rms = -1.0;
    std::string error;
    ASSERT_TRUE(EstimateCameraFromTarget(*dataset.camera, *dataset.target,
                                         sample.corners, &pose, &rms, &error))
        << sample.id << ": " << error;
    ASSERT_EQ(truth.views[i].id, sample.id);
    const Rigid3d expected = truth.views[i].camera_from_target;
    EXPECT_LT(RotationDistance(pose.RotationMatrix(),
                               expected.RotationMatrix()),
              1e-8)
        << sample.id;
    EXPECT_LT((pose.translation - expected.translation).norm(), 1e-9)
        << sample.id;
    EXPECT_LT(rms, 1e-6);
  }
}

// A pixel no ray of the model reaches (far outside its image circle) is
// refused by its corner id.
TEST_P(WideVisionTest, PnpRefusesACornerOutsideTheValidRegionById) {
  Dataset dataset;
  SceneTruth truth;
  WideScene(GetParam(), &dataset, &truth);
  std::vector<CornerObservation> corners = dataset.samples[0].corners;
  corners[3].uv = Eigen::Vector2d(1e5, -1e5);
  Rigid3d pose;
  std::string error;
  ASSERT_FALSE(EstimateCameraFromTarget(*dataset.camera, *dataset.target,
                                        corners, &pose, nullptr, &error));
  EXPECT_NE(error.find("corner id " + std::to_string(corners[3].id)),
            std::string::npos)
      << error;
  EXPECT_NE(error.find(CameraModelName(GetParam())), std::string::npos)
      << error;
}

// The intrinsics from the views (no intrinsics given): every parameter
// within 4 of its reported standard deviations of the truth at 0.3 px.
TEST_P(WideVisionTest, IntrinsicsFromTheViewsWithinFourSigma) {
  Dataset dataset;
  SceneTruth truth;
  WideScene(GetParam(), &dataset, &truth);
  std::vector<std::vector<CornerObservation>> views;
  for (const Sample& sample : dataset.samples) {
    std::vector<CornerObservation> corners = sample.corners;
    for (CornerObservation& c : corners) {
      c.uv += Eigen::Vector2d(Gaussian(0.3), Gaussian(0.3));
    }
    views.push_back(corners);
  }
  CameraModel camera;
  camera.model = GetParam();
  camera.width = dataset.camera->width;
  camera.height = dataset.camera->height;
  IntrinsicsSummary summary;
  std::string error;
  ASSERT_TRUE(CalibrateIntrinsics(*dataset.target, views, IntrinsicsOptions(),
                                  &camera, &summary, &error))
      << error;
  // Per-corner Euclidean RMS: sqrt(2) x the per-axis sigma.
  EXPECT_NEAR(summary.rms_px, 0.3 * std::sqrt(2.0), 0.05);
  const CameraModel& t = truth.camera;
  std::vector<double> expected = {t.fx, t.fy, t.cx, t.cy};
  expected.insert(expected.end(), t.distortion.begin(), t.distortion.end());
  ASSERT_EQ(summary.parameters.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const IntrinsicUncertainty& p = summary.parameters[i];
    EXPECT_GT(p.stddev, 0.0) << p.name;
    EXPECT_LT(std::abs(p.value - expected[i]), 4.0 * p.stddev)
        << p.name << " = " << p.value << " +- " << p.stddev << ", truth "
        << expected[i];
  }
  EXPECT_EQ(summary.parameters[4].name,
            DistortionNames(GetParam(), 8).front());
}

// A rendered chessboard through the lens: the centre of each square shows
// its colour where the model projects it, also far off the axis.
TEST_P(WideVisionTest, RenderDrawsTheBoardThroughTheModel) {
  CameraModel camera;
  std::string error;
  ASSERT_TRUE(SceneCameraForFov(GetParam(), 190.0, 640, 512, &camera, &error))
      << error;
  TargetSpec target;
  target.type = TargetType::kChessboard;
  target.cols = 9;
  target.rows = 6;
  target.square = 0.03;
  // The board 70 deg off the axis, facing the camera.
  const Eigen::Matrix3d r =
      ExpSO3(Eigen::Vector3d(0.0, -70.0 * kDeg, 0.0));
  const Eigen::Vector3d centre(4 * target.square, 2.5 * target.square, 0.0);
  const Eigen::Vector3d at = r * Eigen::Vector3d(0.0, 0.0, 0.3);
  const Rigid3d pose = Rigid3d::FromRotationTranslation(r, at - r * centre);
  cv::Mat image;
  ASSERT_TRUE(RenderTarget(camera, target, pose, RenderOptions(), &image,
                           &error))
      << error;
  const double s = target.square;
  for (int j = 0; j <= target.rows; ++j) {
    for (int i = 0; i <= target.cols; ++i) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(Project(camera,
                          pose * Eigen::Vector3d((i - 0.5) * s, (j - 0.5) * s,
                                                 0.0),
                          &uv));
      const int grey = image.at<unsigned char>(
          static_cast<int>(std::lround(uv.y())),
          static_cast<int>(std::lround(uv.x())));
      EXPECT_EQ(grey, (i + j) % 2 == 0 ? 30 : 225) << i << ", " << j;
    }
  }
  // Outside the image circle (the image's corner at 190 deg across the
  // width): the background.
  Eigen::Vector3d ray;
  if (!Unproject(camera, Eigen::Vector2d(0.0, 0.0), &ray)) {
    EXPECT_EQ(image.at<unsigned char>(0, 0), 90);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, WideVisionTest,
                         ::testing::Values(CameraModelType::kKannalaBrandt,
                                           CameraModelType::kDoubleSphere,
                                           CameraModelType::kEucm,
                                           CameraModelType::kMei));

}  // namespace
}  // namespace handeye
