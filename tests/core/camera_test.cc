#include "core/camera.h"

#include <cmath>

#include <gtest/gtest.h>

namespace handeye {
namespace {

CameraModel TestCamera() {
  CameraModel camera;
  camera.width = 1600;
  camera.height = 1200;
  camera.fx = 1400.0;
  camera.fy = 1300.0;
  camera.cx = 799.5;
  camera.cy = 599.5;
  return camera;
}

// Pinhole: u = fx x / z + cx, v = fy y / z + cy.
TEST(Project, PinholeByHand) {
  const CameraModel camera = TestCamera();
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.2, -0.1, 2.0), &uv));
  EXPECT_NEAR(uv.x(), 1400.0 * 0.1 + 799.5, 1e-12);    // 939.5
  EXPECT_NEAR(uv.y(), 1300.0 * -0.05 + 599.5, 1e-12);  // 534.5
  // The principal point is where the optical axis lands.
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.0, 0.0, 0.7), &uv));
  EXPECT_EQ(uv, Eigen::Vector2d(799.5, 599.5));
}

// x = 0.1, y = -0.2 (z = 1): r2 = 0.05, r4 = 0.0025, r6 = 1.25e-4.
// k1 = -0.12, k2 = 0.05, p1 = 4e-4, p2 = -3e-4, k3 = 0.01:
//   radial = 1 - 0.006 + 0.000125 + 0.00000125 = 0.99412625
//   xd = 0.1 radial + 2 p1 x y + p2 (r2 + 2 x^2)
//      = 0.099412625 - 0.000016 - 0.000021 = 0.099375625
//   yd = -0.2 radial + p1 (r2 + 2 y^2) + 2 p2 x y
//      = -0.19882525 + 0.000052 + 0.000012 = -0.19876125
//   u = 1400 xd + 799.5 = 938.625875, v = 1300 yd + 599.5 = 341.110375.
TEST(Project, OpenCvRadialTangentialByHand) {
  CameraModel camera = TestCamera();
  camera.model = CameraModelType::kOpenCv;
  camera.distortion = {-0.12, 0.05, 4e-4, -3e-4, 0.01};
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.1, -0.2, 1.0), &uv));
  EXPECT_NEAR(uv.x(), 938.625875, 1e-9);
  EXPECT_NEAR(uv.y(), 341.110375, 1e-9);
  // Only the direction matters: the same ray twice as far.
  Eigen::Vector2d far;
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.2, -0.4, 2.0), &far));
  EXPECT_NEAR((far - uv).norm(), 0.0, 1e-12);
}

// The rational model divides by (1 + k4 r2 + k5 r4 + k6 r6): with k1 = k4
// the radial factor is exactly 1.
TEST(Project, RationalTermsDivide) {
  CameraModel camera = TestCamera();
  camera.model = CameraModelType::kOpenCv;
  camera.distortion = {0.1, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0};
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.1, -0.2, 1.0), &uv));
  EXPECT_NEAR(uv.x(), 939.5, 1e-12);
  EXPECT_NEAR(uv.y(), 339.5, 1e-12);
  // k4 alone: radial = 1 / (1 + 0.1 * 0.05) = 1 / 1.005.
  camera.distortion = {0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0};
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.1, -0.2, 1.0), &uv));
  EXPECT_NEAR(uv.x(), 1400.0 * 0.1 / 1.005 + 799.5, 1e-12);
}

TEST(Project, FourParameterDistortionIsPadded) {
  CameraModel camera = TestCamera();
  camera.model = CameraModelType::kOpenCv;
  camera.distortion = {-0.12, 0.05, 4e-4, -3e-4};
  const Eigen::Matrix<double, 8, 1> padded = PaddedDistortion(camera);
  EXPECT_EQ(padded[3], -3e-4);
  for (int i = 4; i < 8; ++i) EXPECT_EQ(padded[i], 0.0);
}

TEST(Project, RefusesPointsAtOrBehindTheCamera) {
  const CameraModel camera = TestCamera();
  Eigen::Vector2d uv;
  EXPECT_FALSE(Project(camera, Eigen::Vector3d(0.1, 0.1, 0.0), &uv));
  EXPECT_FALSE(Project(camera, Eigen::Vector3d(0.1, 0.1, -1.0), &uv));
  EXPECT_FALSE(Project(camera, Eigen::Vector3d(0.0, 0.0, std::nan("")), &uv));
}

}  // namespace
}  // namespace handeye
