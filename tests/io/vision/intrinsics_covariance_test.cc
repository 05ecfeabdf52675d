// The full covariance of calibrated intrinsics (io/vision/intrinsics.h
// IntrinsicsSummary::covariance): its diagonal against OpenCV's own
// standard deviations (an independent computation from the full Jacobian),
// and against the scatter of the estimates over repeated noisy views.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/rotation.h"
#include "core/target.h"
#include "io/vision/intrinsics.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

CameraModel Truth() {
  CameraModel c;
  c.width = 1280;
  c.height = 960;
  c.model = CameraModelType::kOpenCv;
  c.fx = 1000.0;
  c.fy = 1002.0;
  c.cx = 641.0;
  c.cy = 478.0;
  c.distortion = {-0.1, 0.04, 3e-4, -2e-4, 0.0};
  return c;
}

TargetSpec Board() {
  TargetSpec t;
  t.type = TargetType::kChessboard;
  t.cols = 9;
  t.rows = 6;
  t.square = 0.03;
  return t;
}

// 8 views of the board at spread tilts, corners with N(0, sigma^2) noise.
std::vector<std::vector<CornerObservation>> Views(const CameraModel& camera,
                                                  double sigma,
                                                  std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const std::vector<Eigen::Vector3d> points = CornersInTarget(Board());
  const Eigen::Vector3d centre(0.12, 0.075, 0.0);
  std::vector<std::vector<CornerObservation>> views;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * M_PI * i / 8.0;
    const Eigen::Vector3d axis(std::cos(a), std::sin(a), 0.0);
    const Eigen::Matrix3d r = ExpSO3(0.45 * axis) * ExpSO3({0, 0, 0.2 * i});
    const Eigen::Vector3d t =
        Eigen::Vector3d(0.03 * std::cos(a), 0.02 * std::sin(a), 0.55) -
        r * centre;
    std::vector<CornerObservation> view;
    for (size_t k = 0; k < points.size(); ++k) {
      Eigen::Vector2d uv;
      EXPECT_TRUE(Project(camera, r * points[k] + t, &uv));
      view.push_back({static_cast<int>(k),
                      uv + Eigen::Vector2d(noise(*rng), noise(*rng))});
    }
    views.push_back(view);
  }
  return views;
}

bool Calibrate(const std::vector<std::vector<CornerObservation>>& views,
               CameraModel* camera, IntrinsicsSummary* summary) {
  const CameraModel truth = Truth();
  camera->width = truth.width;
  camera->height = truth.height;
  camera->model = CameraModelType::kOpenCv;
  std::string error;
  return CalibrateIntrinsics(Board(), views, IntrinsicsOptions(), camera,
                             summary, &error);
}

TEST(IntrinsicsCovariance, DiagonalIsOpenCvsStandardDeviations) {
  std::mt19937_64 rng(5);
  CameraModel camera;
  IntrinsicsSummary summary;
  ASSERT_TRUE(Calibrate(Views(Truth(), 0.3, &rng), &camera, &summary));
  const int n = static_cast<int>(summary.parameters.size());
  ASSERT_EQ(n, 9);  // fx fy cx cy k1 k2 p1 p2 k3
  ASSERT_EQ(summary.covariance.rows(), n);
  ASSERT_EQ(summary.covariance.cols(), n);
  EXPECT_LT((summary.covariance - summary.covariance.transpose()).norm(),
            1e-12 * summary.covariance.norm());
  // OpenCV scales its standard deviations by sum |e|^2 / (corners -
  // parameters), not by the residual rows' degrees of freedom (2 corners -
  // parameters): the same Jacobian otherwise, so the ratio is fixed (the
  // scatter test below says which scale is right).
  const double corners = summary.corners_used;
  const double p = 4 + 5 + 6 * summary.views_used;
  const double opencv_scale = std::sqrt((corners - p) / (2 * corners - p));
  for (int i = 0; i < n; ++i) {
    const double expected = summary.parameters[i].stddev * opencv_scale;
    EXPECT_NEAR(std::sqrt(summary.covariance(i, i)), expected, 0.02 * expected)
        << summary.parameters[i].name;
  }
  // fx and fy move together on a planar target: the off-diagonal is there.
  const Eigen::MatrixXd& c = summary.covariance;
  EXPECT_GT(c(0, 1) / std::sqrt(c(0, 0) * c(1, 1)), 0.5);
}

// The covariance is that of the estimates: the mean NEES of fx fy cx cy
// over independent noise draws in its chi-square window.
TEST(IntrinsicsCovariance, CoversTheScatterOfTheEstimates) {
  const int trials = 40;
  std::mt19937_64 rng(11);
  const CameraModel truth = Truth();
  double nees = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    CameraModel camera;
    IntrinsicsSummary summary;
    ASSERT_TRUE(Calibrate(Views(truth, 0.3, &rng), &camera, &summary));
    Eigen::Vector4d e(camera.fx - truth.fx, camera.fy - truth.fy,
                      camera.cx - truth.cx, camera.cy - truth.cy);
    const Eigen::Matrix4d p = summary.covariance.topLeftCorner(4, 4);
    nees += e.dot(p.ldlt().solve(e));
  }
  const testing::Window window = testing::MeanChiSquareWindow(4, trials);
  EXPECT_TRUE(window.Contains(nees / trials))
      << "mean NEES " << nees / trials << ", window " << window;
}

}  // namespace
}  // namespace handeye
