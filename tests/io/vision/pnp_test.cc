#include "io/vision/pnp.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/vision/detect.h"
#include "io/vision/render.h"
#include "tests/io/vision/board_views.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::Gaussian;
using testing::Rigid3Near;
using testing::TestCamera;
using testing::TestTarget;
using testing::TrueCorners;
using testing::ViewPose;

std::vector<CornerObservation> Observe(const CameraModel& camera,
                                       const TargetSpec& target,
                                       const Rigid3d& pose,
                                       double sigma_px) {
  std::vector<CornerObservation> corners;
  const std::vector<Eigen::Vector2d> truth = TrueCorners(camera, target, pose);
  for (size_t id = 0; id < truth.size(); ++id) {
    CornerObservation c;
    c.id = static_cast<int>(id);
    c.uv = truth[id] + Eigen::Vector2d(Gaussian(sigma_px), Gaussian(sigma_px));
    corners.push_back(c);
  }
  return corners;
}

TEST(EstimateCameraFromTarget, ExactCornersGiveTheExactPose) {
  const CameraModel camera = TestCamera();
  for (TargetType type : {TargetType::kChessboard,
                          TargetType::kCircles,
                          TargetType::kAsymmetricCircles}) {
    const TargetSpec target = TestTarget(type);
    for (double tilt : {0.0, 0.5, 1.0}) {
      const Rigid3d pose = ViewPose(target, tilt, 0.7);
      Rigid3d estimate;
      double rms = -1.0;
      std::string error;
      ASSERT_TRUE(EstimateCameraFromTarget(camera,
                                           target,
                                           Observe(camera, target, pose, 0.0),
                                           &estimate,
                                           &rms,
                                           &error))
          << error;
      EXPECT_THAT(estimate, Rigid3Near(pose, 1e-8, 1e-9));
      EXPECT_LT(rms, 1e-6);
    }
  }
}

// Planar PnP's rotation error grows like sigma / (f sqrt(N)) * (Z / L)^2
// (the tilt trades against a sideways shift to first order): at 0.2 px a
// milliradian needs a board of L ~ 0.2 m half-diagonal at Z = 0.45 m seen by
// f ~ 1200 px (max over 200 such trials: 6e-4 rad, 0.1 mm).
TEST(EstimateCameraFromTarget, WithinAMilliradianAndAMillimetreAtTwoTenths) {
  CameraModel camera = TestCamera();
  camera.width = 1280;
  camera.height = 960;
  camera.fx = 1220.0;
  camera.fy = 1216.0;
  camera.cx = 639.4;
  camera.cy = 481.2;
  TargetSpec target = TestTarget(TargetType::kChessboard);
  target.cols = 12;
  target.rows = 9;
  target.square = 0.03;
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid3d pose =
        ViewPose(target, 0.4 + 0.02 * trial, 0.3 * trial, 0.45);
    Rigid3d estimate;
    double rms = 0.0;
    std::string error;
    ASSERT_TRUE(EstimateCameraFromTarget(camera,
                                         target,
                                         Observe(camera, target, pose, 0.2),
                                         &estimate,
                                         &rms,
                                         &error))
        << error;
    EXPECT_THAT(estimate, Rigid3Near(pose, 1e-3, 1e-3)) << "trial " << trial;
    EXPECT_GT(rms, 0.1);
    EXPECT_LT(rms, 0.35);
  }
}

TEST(EstimateCameraFromTarget, RecoversThePoseOfARenderedView) {
  const CameraModel camera = TestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  const Rigid3d pose = ViewPose(target, 0.6, -0.2);
  RenderOptions render;
  render.blur_sigma_px = 0.8;
  render.noise_sigma = 3.0;
  render.light_gradient = 0.15;
  render.vignette = 0.2;
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(RenderTarget(camera, target, pose, render, &image, &error));
  std::vector<CornerObservation> corners;
  ASSERT_TRUE(DetectTarget(image, target, DetectOptions(), &corners, &error))
      << error;
  Rigid3d estimate;
  double rms = 0.0;
  ASSERT_TRUE(EstimateCameraFromTarget(
      camera, target, corners, &estimate, &rms, &error))
      << error;
  EXPECT_THAT(estimate, Rigid3Near(pose, 1e-3, 1e-3));
  EXPECT_LT(rms, 0.2);
}

TEST(EstimateCameraFromTarget, SubsetsAndNonPlanarPoints) {
  const CameraModel camera = TestCamera();
  const TargetSpec board = TestTarget(TargetType::kChessboard);
  const Rigid3d pose = ViewPose(board, 0.5, 0.1);
  std::vector<CornerObservation> corners = Observe(camera, board, pose, 0.0);
  // Every fifth corner only, out of order.
  std::vector<CornerObservation> subset;
  for (size_t i = 0; i < corners.size(); i += 5) subset.push_back(corners[i]);
  std::reverse(subset.begin(), subset.end());
  Rigid3d estimate;
  std::string error;
  ASSERT_TRUE(EstimateCameraFromTarget(
      camera, board, subset, &estimate, nullptr, &error))
      << error;
  EXPECT_THAT(estimate, Rigid3Near(pose, 1e-8, 1e-9));

  TargetSpec points;
  points.type = TargetType::kPoints;
  for (int i = 0; i < 12; ++i) {
    points.points.emplace_back(
        0.03 * (i % 4), 0.04 * (i / 4), 0.02 * ((i * 7) % 3));
  }
  const Rigid3d pose3 = ViewPose(points, 0.3, -0.4, 0.5);
  ASSERT_TRUE(EstimateCameraFromTarget(camera,
                                       points,
                                       Observe(camera, points, pose3, 0.0),
                                       &estimate,
                                       nullptr,
                                       &error))
      << error;
  EXPECT_THAT(estimate, Rigid3Near(pose3, 1e-7, 1e-8));
}

TEST(EstimateCameraFromTarget, RefusesBadInput) {
  const CameraModel camera = TestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  const Rigid3d pose = ViewPose(target, 0.3, 0.0);
  const std::vector<CornerObservation> all = Observe(camera, target, pose, 0.0);
  Rigid3d estimate;
  std::string error;

  std::vector<CornerObservation> three(all.begin(), all.begin() + 3);
  EXPECT_FALSE(EstimateCameraFromTarget(
      camera, target, three, &estimate, nullptr, &error));
  EXPECT_NE(error.find("at least 4"), std::string::npos) << error;

  std::vector<CornerObservation> twice = all;
  twice[7].id = 3;
  EXPECT_FALSE(EstimateCameraFromTarget(
      camera, target, twice, &estimate, nullptr, &error));
  EXPECT_NE(error.find("twice"), std::string::npos) << error;

  std::vector<CornerObservation> outside = all;
  outside[7].id = 54;
  EXPECT_FALSE(EstimateCameraFromTarget(
      camera, target, outside, &estimate, nullptr, &error));
  EXPECT_NE(error.find("54"), std::string::npos) << error;

  CameraModel uncalibrated = camera;
  uncalibrated.fx = 0.0;
  EXPECT_FALSE(EstimateCameraFromTarget(
      uncalibrated, target, all, &estimate, nullptr, &error));
  EXPECT_NE(error.find("intrinsics"), std::string::npos) << error;
}

}  // namespace
}  // namespace handeye
