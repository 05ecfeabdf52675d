// The wide-angle camera models of core/camera_models.h: projection by hand
// at a few points, the analytic Jacobians of core/camera_jacobian.h against
// Ceres' Jets of the templated projection, unprojection round trips over a
// 200 deg field of view, and the valid regions.
#include <cmath>
#include <random>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/camera_jacobian.h"
#include "core/camera_unproject.h"
#include "core/sim/scene_camera.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

CameraModel Typical(CameraModelType model) {
  CameraModel camera;
  std::string error;
  EXPECT_TRUE(SceneCameraForFov(model, 200.0, 1280, 1024, &camera, &error))
      << error;
  camera.fy = 0.97 * camera.fx;  // unequal focal lengths catch mixed axes
  camera.cy += 3.0;
  return camera;
}

// A point at angle `theta` from the optical axis, azimuth `phi`, range r.
Eigen::Vector3d Ray(double theta, double phi, double range) {
  return range * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                 std::sin(theta) * std::sin(phi),
                                 std::cos(theta));
}

class WideModelTest : public ::testing::TestWithParam<CameraModelType> {};

// The analytic derivatives (point, intrinsics, distortion) against Jets of
// ProjectPoint over points up to 100 deg off the axis (200 deg FOV).
TEST_P(WideModelTest, AnalyticJacobiansMatchJets) {
  const CameraModel camera = Typical(GetParam());
  const double k[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
  const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera);
  using Jet = ceres::Jet<double, 15>;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double theta = (trial == 0 ? 1e-12 : unit(rng) * 100.0) * kDeg;
    const Eigen::Vector3d p = Ray(theta, 2.0 * M_PI * unit(rng),
                                  0.2 + 3.0 * unit(rng));
    double uv[2], d_intrinsics[8], d_distortion[16];
    ProjectionPointJacobian d_point;
    ASSERT_TRUE(ProjectWithJacobian(camera.model, k, d.data(), p, uv,
                                    &d_point, d_intrinsics, d_distortion))
        << "theta " << theta / kDeg;
    Jet jk[4], jd[8], juv[2];
    Eigen::Matrix<Jet, 3, 1> jp;
    for (int i = 0; i < 3; ++i) jp[i] = Jet(p[i], i);
    for (int i = 0; i < 4; ++i) jk[i] = Jet(k[i], 3 + i);
    for (int i = 0; i < 8; ++i) jd[i] = Jet(d[i], 7 + i);
    ASSERT_TRUE(ProjectPoint<Jet>(camera.model, jk, jd, jp, juv));
    for (int r = 0; r < 2; ++r) {
      EXPECT_NEAR(uv[r], juv[r].a, 1e-9);
      const double scale = 1e-9 * (1.0 + juv[r].v.cwiseAbs().maxCoeff());
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(d_point(r, i), juv[r].v[i], scale) << r << " p" << i;
      }
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(d_intrinsics[4 * r + i], juv[r].v[3 + i], scale);
      }
      for (int i = 0; i < 8; ++i) {
        EXPECT_NEAR(d_distortion[8 * r + i], juv[r].v[7 + i], scale)
            << r << " d" << i << " theta " << theta / kDeg;
      }
    }
  }
}

// Unproject inverts Project over the whole 200 deg field of view.
TEST_P(WideModelTest, UnprojectInvertsProjectTo200Degrees) {
  const CameraModel camera = Typical(GetParam());
  for (double theta = 0.0; theta <= 100.0; theta += 2.5) {
    for (double phi = 0.0; phi < 360.0; phi += 40.0) {
      const Eigen::Vector3d ray = Ray(theta * kDeg, phi * kDeg, 1.0);
      Eigen::Vector2d uv;
      ASSERT_TRUE(Project(camera, 2.5 * ray, &uv)) << theta << " " << phi;
      Eigen::Vector3d back;
      ASSERT_TRUE(Unproject(camera, uv, &back)) << theta << " " << phi;
      EXPECT_NEAR((back - ray).norm(), 0.0, 1e-9) << theta << " " << phi;
    }
  }
  // The ray fov/2 = 100 deg off the axis lands on the image's edge.
  Eigen::Vector2d edge;
  ASSERT_TRUE(Project(camera, Ray(100.0 * kDeg, 0.0, 1.0), &edge));
  EXPECT_NEAR(edge.x(), camera.width - 0.5, 1e-9);
}

// Straight behind the camera is outside every model's valid region.
TEST_P(WideModelTest, RefusesThePointBehindTheCamera) {
  const CameraModel camera = Typical(GetParam());
  Eigen::Vector2d uv;
  EXPECT_FALSE(Project(camera, Ray(179.0 * kDeg, 0.3, 1.0), &uv));
  EXPECT_FALSE(Project(camera, Eigen::Vector3d(0.0, 0.0, -1.0), &uv));
}

INSTANTIATE_TEST_SUITE_P(Models, WideModelTest,
                         ::testing::Values(CameraModelType::kKannalaBrandt,
                                           CameraModelType::kDoubleSphere,
                                           CameraModelType::kEucm,
                                           CameraModelType::kMei));

// Kannala-Brandt by hand: theta = 45 deg, k = (0.1, 0, 0, 0): theta_d =
// theta (1 + 0.1 theta^2); (mx, my) = theta_d (x, y) / r.
TEST(KannalaBrandt, ByHandAndFoldOverRefused) {
  CameraModel camera;
  camera.model = CameraModelType::kKannalaBrandt;
  camera.fx = 300.0;
  camera.fy = 310.0;
  camera.cx = 640.0;
  camera.cy = 512.0;
  camera.distortion = {0.1, 0.0, 0.0, 0.0};
  const double theta = M_PI / 4.0;
  const double theta_d = theta * (1.0 + 0.1 * theta * theta);
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(camera, Eigen::Vector3d(0.6, 0.8, 1.0), &uv));
  EXPECT_NEAR(uv.x(), 300.0 * theta_d * 0.6 + 640.0, 1e-9);
  EXPECT_NEAR(uv.y(), 310.0 * theta_d * 0.8 + 512.0, 1e-9);
  // k1 = -0.2: d theta_d / d theta = 1 - 0.6 theta^2 < 0 past 1.29 rad.
  camera.distortion = {-0.2, 0.0, 0.0, 0.0};
  EXPECT_TRUE(Project(camera, Ray(70.0 * kDeg, 0.0, 1.0), &uv));
  EXPECT_FALSE(Project(camera, Ray(80.0 * kDeg, 0.0, 1.0), &uv));
}

// Double sphere by hand at xi = 0, alpha = 0.5: (mx, my) = (x, y) /
// (0.5 |p| + 0.5 z), the stereographic projection (2 tan(theta / 2)).
TEST(DoubleSphere, StereographicAtXiZeroAlphaHalf) {
  CameraModel camera;
  camera.model = CameraModelType::kDoubleSphere;
  camera.fx = camera.fy = 1.0;
  camera.distortion = {0.0, 0.5};
  for (double theta : {10.0, 60.0, 120.0, 170.0}) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(Project(camera, Ray(theta * kDeg, 0.0, 2.0), &uv));
    EXPECT_NEAR(uv.x(), 2.0 * std::tan(0.5 * theta * kDeg), 1e-12);
  }
  // xi = -0.2, alpha = 0.6: w1 = 2/3, w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 +
  // 1); valid while z / |p| > -w2.
  camera.distortion = {-0.2, 0.6};
  const double w1 = 0.4 / 0.6;
  const double w2 = (w1 - 0.2) / std::sqrt(2.0 * w1 * -0.2 + 0.04 + 1.0);
  const double limit = std::acos(-w2);
  Eigen::Vector2d uv;
  EXPECT_TRUE(Project(camera, Ray(limit - 1e-6, 0.0, 1.0), &uv));
  EXPECT_FALSE(Project(camera, Ray(limit + 1e-6, 0.0, 1.0), &uv));
}

// Mei at xi = 1, no distortion: (x, y) / (z + |p|), also stereographic
// (tan(theta / 2)); a pixel past the radial distortion's fold is refused.
TEST(Mei, UnifiedByHandAndUnprojectRefusesPastTheImage) {
  CameraModel camera;
  camera.model = CameraModelType::kMei;
  camera.fx = camera.fy = 1.0;
  camera.distortion = {1.0, 0.0, 0.0, 0.0, 0.0};
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(camera, Ray(100.0 * kDeg, 0.0, 3.0), &uv));
  EXPECT_NEAR(uv.x(), std::tan(50.0 * kDeg), 1e-12);
  camera.distortion = {1.0, -0.3, 0.0, 0.0, 0.0};
  Eigen::Vector3d ray;
  // r (1 - 0.3 r^2) peaks at r = 1 / sqrt(0.9) (value 0.703): beyond it no
  // ray lands.
  EXPECT_FALSE(Unproject(camera, Eigen::Vector2d(0.75, 0.0), &ray));
  EXPECT_TRUE(Unproject(camera, Eigen::Vector2d(0.5, 0.0), &ray));
}

// Enhanced unified at alpha = 0.5, beta = 1 is the double sphere at
// xi = 0, alpha = 0.5 (both stereographic).
TEST(Eucm, MatchesTheDoubleSphereWhereTheyCoincide) {
  CameraModel eucm, ds;
  eucm.model = CameraModelType::kEucm;
  ds.model = CameraModelType::kDoubleSphere;
  eucm.fx = eucm.fy = ds.fx = ds.fy = 400.0;
  eucm.distortion = {0.5, 1.0};
  ds.distortion = {0.0, 0.5};
  for (double theta : {5.0, 45.0, 95.0, 150.0}) {
    Eigen::Vector2d a, b;
    const Eigen::Vector3d p = Ray(theta * kDeg, 0.7, 1.5);
    ASSERT_TRUE(Project(eucm, p, &a));
    ASSERT_TRUE(Project(ds, p, &b));
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
  }
}

TEST(CameraModelNames, RoundTripAndDistortionNames) {
  for (CameraModelType m :
       {CameraModelType::kPinhole, CameraModelType::kOpenCv,
        CameraModelType::kKannalaBrandt, CameraModelType::kDoubleSphere,
        CameraModelType::kEucm, CameraModelType::kMei}) {
    CameraModelType parsed;
    ASSERT_TRUE(ParseCameraModelName(CameraModelName(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  EXPECT_EQ(DistortionNames(CameraModelType::kMei, 8),
            (std::vector<std::string>{"xi", "k1", "k2", "p1", "p2"}));
  EXPECT_EQ(DistortionNames(CameraModelType::kOpenCv, 5).back(), "k3");
  EXPECT_FALSE(IsValidDistortionSize(CameraModelType::kEucm, 3, nullptr));
}

}  // namespace
}  // namespace handeye
