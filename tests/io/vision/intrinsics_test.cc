// Intrinsics from ~15 rendered views of a chessboard: the recovered camera
// against the one that rendered them, and the reported standard deviations
// against the actual error.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/vision/detect.h"
#include "io/vision/intrinsics.h"
#include "io/vision/render.h"
#include "tests/io/vision/board_views.h"

namespace handeye {
namespace {

using testing::TestCamera;
using testing::TestTarget;
using testing::ViewPose;

// Detected corners of `n` views at spread tilts, rolls and offsets.
std::vector<std::vector<CornerObservation>> RenderedViews(
    const CameraModel& camera, const TargetSpec& target, int n) {
  std::vector<std::vector<CornerObservation>> views;
  for (int i = 0; i < n; ++i) {
    const double tilt = 0.25 + 0.5 * ((i * 7) % n) / n;
    const double roll = -0.6 + 1.2 * ((i * 5) % n) / n;
    const Eigen::Vector2d offset(0.05 * std::cos(2.4 * i),
                                 0.04 * std::sin(2.4 * i));
    Rigid3d pose = ViewPose(target, tilt, roll, 0.42 + 0.02 * (i % 3), offset);
    // Alternate the tilt axis's sign so the views see the board from both
    // sides of the optical axis.
    if (i % 2 == 1) {
      pose = ViewPose(target, -tilt, roll, 0.42 + 0.02 * (i % 3), offset);
    }
    RenderOptions render;
    render.blur_sigma_px = 0.8;
    render.noise_sigma = 3.0;
    render.light_gradient = 0.15;
    render.vignette = 0.2;
    render.seed = 100 + i;
    cv::Mat image;
    std::string error;
    EXPECT_TRUE(RenderTarget(camera, target, pose, render, &image, &error))
        << error;
    std::vector<CornerObservation> corners;
    if (DetectTarget(image, target, DetectOptions(), &corners, &error)) {
      views.push_back(corners);
    }
  }
  return views;
}

TEST(CalibrateIntrinsics, RecoversTheRenderingCamera) {
  const CameraModel truth = TestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  const auto views = RenderedViews(truth, target, 15);
  ASSERT_GE(views.size(), 14u);

  CameraModel camera;
  camera.width = truth.width;
  camera.height = truth.height;
  camera.model = CameraModelType::kOpenCv;  // k1 k2 p1 p2 k3
  IntrinsicsSummary summary;
  std::string error;
  ASSERT_TRUE(CalibrateIntrinsics(target, views, IntrinsicsOptions(), &camera,
                                  &summary, &error))
      << error;
  EXPECT_EQ(summary.views_used, static_cast<int>(views.size()));
  EXPECT_LT(summary.rms_px, 0.2);
  EXPECT_GT(summary.rms_px, 0.005);
  ASSERT_EQ(summary.parameters.size(), 9u);
  ASSERT_EQ(camera.distortion.size(), 5u);
  const double true_values[9] = {truth.fx,
                                 truth.fy,
                                 truth.cx,
                                 truth.cy,
                                 truth.distortion[0],
                                 truth.distortion[1],
                                 truth.distortion[2],
                                 truth.distortion[3],
                                 truth.distortion[4]};
  const char* names[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  for (int i = 0; i < 9; ++i) {
    const IntrinsicUncertainty& p = summary.parameters[i];
    EXPECT_EQ(p.name, names[i]);
    EXPECT_GT(p.stddev, 0.0) << p.name;
    // Consistent with the error: within 4 sigma of the truth (the corner
    // errors of a rendered view are not quite independent, hence not 3).
    EXPECT_LE(std::abs(p.value - true_values[i]), 4.0 * p.stddev)
        << p.name << " = " << p.value << " +- " << p.stddev << ", truth "
        << true_values[i];
  }
  // And useful: the focal length to 0.3%, the principal point to 2 px.
  EXPECT_LT(summary.parameters[0].stddev, 0.003 * truth.fx);
  EXPECT_NEAR(camera.fx, truth.fx, 0.003 * truth.fx);
  EXPECT_NEAR(camera.cx, truth.cx, 2.0);
  EXPECT_NEAR(camera.cy, truth.cy, 2.0);
}

TEST(CalibrateIntrinsics, PinholeEstimatesNoDistortion) {
  CameraModel truth = TestCamera();
  truth.model = CameraModelType::kPinhole;
  truth.distortion.clear();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  const auto views = RenderedViews(truth, target, 8);
  CameraModel camera;
  camera.width = truth.width;
  camera.height = truth.height;
  camera.model = CameraModelType::kPinhole;
  IntrinsicsSummary summary;
  std::string error;
  ASSERT_TRUE(CalibrateIntrinsics(target, views, IntrinsicsOptions(), &camera,
                                  &summary, &error))
      << error;
  EXPECT_TRUE(camera.distortion.empty());
  EXPECT_EQ(summary.parameters.size(), 4u);
  EXPECT_NEAR(camera.fy, truth.fy, 0.005 * truth.fy);
}

TEST(CalibrateIntrinsics, TooFewViewsIsUndetermined) {
  const CameraModel truth = TestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  auto views = RenderedViews(truth, target, 3);
  views.push_back({});  // a view without a board
  CameraModel camera;
  camera.width = truth.width;
  camera.height = truth.height;
  camera.model = CameraModelType::kOpenCv;
  IntrinsicsSummary summary;
  std::string error;
  EXPECT_FALSE(CalibrateIntrinsics(target, views, IntrinsicsOptions(), &camera,
                                   &summary, &error));
  EXPECT_NE(error.find("intrinsics undetermined: 3 of 4 views"),
            std::string::npos)
      << error;
  EXPECT_FALSE(camera.HasIntrinsics());

  TargetSpec cube;
  cube.type = TargetType::kPoints;
  cube.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_FALSE(CalibrateIntrinsics(cube, views, IntrinsicsOptions(), &camera,
                                   &summary, &error));
  EXPECT_NE(error.find("planar"), std::string::npos) << error;
}

}  // namespace
}  // namespace handeye
