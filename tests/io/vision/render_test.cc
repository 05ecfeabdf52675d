#include "io/vision/render.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/io/vision/board_views.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::TestCamera;
using testing::TestTarget;
using testing::Uniform;
using testing::ViewPose;

TEST(UndistortNormalized, InvertsTheForwardModel) {
  const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(TestCamera());
  // A rational model too (k4..k6).
  Eigen::Matrix<double, 8, 1> rational;
  rational << 0.3, -0.1, 1e-3, -2e-3, 0.02, 0.25, -0.05, 0.01;
  for (const Eigen::Matrix<double, 8, 1>& coefficients : {d, rational}) {
    for (int i = 0; i < 500; ++i) {
      const double x = Uniform(-0.6, 0.6), y = Uniform(-0.45, 0.45);
      const double intrinsics[4] = {1.0, 1.0, 0.0, 0.0};
      double uv[2];
      ASSERT_TRUE(ProjectPoint<double>(
          intrinsics, coefficients.data(), Eigen::Vector3d(x, y, 1.0), uv));
      double ux = uv[0], uy = uv[1];  // the distorted point as the guess
      ASSERT_TRUE(
          UndistortNormalized(coefficients.data(), uv[0], uv[1], &ux, &uy));
      EXPECT_NEAR(ux, x, 1e-11);
      EXPECT_NEAR(uy, y, 1e-11);
    }
  }
}

TEST(UndistortNormalized, RefusesWhereTheModelFolds) {
  // k1 = -0.5: r (1 - 0.5 r^2) peaks at r = 0.816 (rd = 0.544); beyond that
  // a distorted radius has a second, folded pre-image.
  Eigen::Matrix<double, 8, 1> d = Eigen::Matrix<double, 8, 1>::Zero();
  d[0] = -0.5;
  double x = 1.2, y = 0.0;  // start beyond the fold
  const double rd = 1.2 * (1.0 - 0.5 * 1.44);
  EXPECT_FALSE(UndistortNormalized(d.data(), rd, 0.0, &x, &y));
  x = 0.0;
  y = 0.6;  // from the inside: the unfolded pre-image
  const double rd2 = 0.6 * (1.0 - 0.5 * 0.36);
  ASSERT_TRUE(UndistortNormalized(d.data(), 0.0, rd2, &x, &y));
  EXPECT_NEAR(y, 0.6, 1e-12);
}

// A fronto-parallel chessboard through a pinhole camera: the centre of every
// square shows its colour ((-s, -s) black), the paper margin is white and the
// scene behind is the background level.
TEST(RenderTarget, DrawsTheChessboardWhereItProjects) {
  CameraModel camera = TestCamera();
  camera.distortion.clear();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  const Rigid3d pose = ViewPose(target, 0.0, 0.0, 0.5);
  RenderOptions options;
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(RenderTarget(camera, target, pose, options, &image, &error))
      << error;
  ASSERT_EQ(image.type(), CV_8UC1);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  const double s = target.square;
  auto grey_at = [&](double x, double y) {
    Eigen::Vector2d uv;
    Project(camera, pose * Eigen::Vector3d(x, y, 0.0), &uv);
    return static_cast<int>(
        image.at<unsigned char>(static_cast<int>(std::lround(uv.y())),
                                static_cast<int>(std::lround(uv.x()))));
  };
  for (int j = 0; j <= target.rows; ++j) {
    for (int i = 0; i <= target.cols; ++i) {
      const int expected = (i + j) % 2 == 0 ? 30 : 225;
      EXPECT_EQ(grey_at((i - 0.5) * s, (j - 0.5) * s), expected)
          << "square " << i << ", " << j;
    }
  }
  EXPECT_EQ(grey_at(-1.5 * s, -1.5 * s), 225);  // margin
  EXPECT_EQ(grey_at(-2.5 * s, 3 * s), 90);      // background
  EXPECT_EQ(grey_at((target.cols + 1.5) * s, 3 * s), 90);
}

TEST(RenderTarget, DrawsDotsOfTheGivenDiameter) {
  CameraModel camera = TestCamera();
  camera.distortion.clear();
  for (TargetType type :
       {TargetType::kCircles, TargetType::kAsymmetricCircles}) {
    const TargetSpec target = TestTarget(type);
    const Rigid3d pose = ViewPose(target, 0.0, 0.0, 0.5);
    RenderOptions options;
    options.dot_diameter = 0.5;
    options.background_level = options.white_level;  // count dots only
    cv::Mat image;
    std::string error;
    ASSERT_TRUE(RenderTarget(camera, target, pose, options, &image, &error));
    // Fronto-parallel at 0.5 m: each dot covers pi (d/2)^2 in pixels.
    const double dot_area = M_PI * std::pow(0.25 * target.square, 2.0) *
                            (camera.fx / 0.5) * (camera.fy / 0.5);
    double darkness = 0.0;
    for (int v = 0; v < image.rows; ++v) {
      for (int u = 0; u < image.cols; ++u) {
        darkness += (225.0 - image.at<unsigned char>(v, u)) / (225.0 - 30.0);
      }
    }
    EXPECT_NEAR(darkness / NumCorners(target), dot_area, 0.02 * dot_area)
        << TargetTypeName(type);
  }
}

TEST(RenderTarget, NoiseIsSeededAndLightingIsSmooth) {
  const CameraModel camera = TestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  const Rigid3d pose = ViewPose(target, 0.4, 0.2);
  RenderOptions options;
  options.noise_sigma = 3.0;
  options.seed = 11;
  cv::Mat a, b, c;
  std::string error;
  ASSERT_TRUE(RenderTarget(camera, target, pose, options, &a, &error));
  ASSERT_TRUE(RenderTarget(camera, target, pose, options, &b, &error));
  options.seed = 12;
  ASSERT_TRUE(RenderTarget(camera, target, pose, options, &c, &error));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);

  // Vignette only: the background at the corners is darker by the factor.
  Rigid3d away = pose;
  away.translation.z() = -1.0;  // behind the camera: background only
  RenderOptions vignette;
  vignette.vignette = 0.3;
  cv::Mat image;
  ASSERT_TRUE(RenderTarget(camera, target, away, vignette, &image, &error));
  EXPECT_NEAR(image.at<unsigned char>(0, 0), 90 * 0.7, 1.0);
  EXPECT_NEAR(image.at<unsigned char>(240, 320), 90, 1.0);
}

TEST(RenderTarget, RefusesWhatItCannotDraw) {
  const CameraModel camera = TestCamera();
  const Rigid3d pose = ViewPose(TestTarget(TargetType::kChessboard), 0, 0);
  cv::Mat image;
  std::string error;
  TargetSpec charuco = TestTarget(TargetType::kChessboard);
  charuco.type = TargetType::kCharuco;
  EXPECT_FALSE(
      RenderTarget(camera, charuco, pose, RenderOptions(), &image, &error));
  EXPECT_NE(error.find("charuco"), std::string::npos) << error;
  CameraModel no_intrinsics = camera;
  no_intrinsics.fx = 0.0;
  EXPECT_FALSE(RenderTarget(no_intrinsics,
                            TestTarget(TargetType::kCircles),
                            pose,
                            RenderOptions(),
                            &image,
                            &error));
  RenderOptions bad;
  bad.dot_diameter = 1.2;
  EXPECT_FALSE(RenderTarget(
      camera, TestTarget(TargetType::kCircles), pose, bad, &image, &error));
  EXPECT_NE(error.find("dot_diameter"), std::string::npos) << error;
  bad = RenderOptions();
  bad.supersampling = 0;
  EXPECT_FALSE(bad.IsValid(&error));
}

}  // namespace
}  // namespace handeye
