// refine/crlb checked once against a Fisher matrix built without any of the
// refinement's cost functors or manifolds: every corner projected through
// the camera model from camera_from_target written out here as 4 x 4
// matrices of the A X = Y B chain, differentiated by central differences
// in the tangent convention of the bound ([Log(R_ref^T R), t - t_ref] of X,
// then of Y), so that the bound the Monte-Carlo tests lean on is not the
// estimator checking itself.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/rotation.h"
#include "core/target.h"
#include "refine/crlb.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

Eigen::Matrix4d Homogeneous(const Eigen::Matrix3d& r,
                            const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r;
  m.topRightCorner<3, 1>() = t;
  return m;
}

// X and Y moved by the 12-vector delta: R Exp(w), t + dt.
void Moved(const Rigid3d& pose, const Eigen::Matrix<double, 6, 1>& delta,
           Eigen::Matrix4d* m) {
  *m = Homogeneous(pose.RotationMatrix() * ExpSO3(delta.head<3>()),
                   pose.translation + delta.tail<3>());
}

// All projected corners of all views, stacked [u0 v0 u1 v1 ...], at the
// truth moved by delta.
Eigen::VectorXd Projections(const Dataset& dataset, const SceneTruth& truth,
                            const Vector12d& delta) {
  Eigen::Matrix4d x, y;
  Moved(truth.robot_side, delta.head<6>(), &x);
  Moved(truth.world_side, delta.tail<6>(), &y);
  const std::vector<Eigen::Vector3d> corners =
      CornersInTarget(*dataset.target);
  std::vector<double> uv;
  for (const Sample& sample : dataset.samples) {
    const SceneView* view = nullptr;
    for (const SceneView& v : truth.views) {
      if (v.id == sample.id) view = &v;
    }
    EXPECT_NE(view, nullptr) << sample.id;
    if (view == nullptr) continue;
    const Eigen::Matrix4d b = Homogeneous(
        view->base_from_flange.RotationMatrix(),
        view->base_from_flange.translation);
    // Eye in hand: base_from_flange * flange_from_camera * camera_from_target
    // = base_from_target. Eye to hand: base_from_camera * camera_from_target
    // = base_from_flange * flange_from_target.
    const Eigen::Matrix4d camera_from_target =
        dataset.setup == Setup::kEyeInHand
            ? Eigen::Matrix4d((b * x).inverse() * y)
            : Eigen::Matrix4d(y.inverse() * b * x);
    for (const CornerObservation& c : sample.corners) {
      const Eigen::Vector4d p =
          camera_from_target * corners[c.id].homogeneous();
      Eigen::Vector2d projected;
      EXPECT_TRUE(Project(*dataset.camera, p.head<3>(), &projected));
      uv.push_back(projected.x());
      uv.push_back(projected.y());
    }
  }
  return Eigen::Map<Eigen::VectorXd>(uv.data(), uv.size());
}

TEST(CrlbIndependentTest, MatchesTheInverseOfANumericFisherMatrix) {
  constexpr double kSigma = 0.3;
  for (handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    for (bool use_joints : {false, true}) {
      SCOPED_TRACE(std::string(SetupName(setup)) +
                   (use_joints ? " joints" : " poses"));
      Dataset dataset;
      SceneTruth truth;
      testing::MakeScene(setup, 12, use_joints, &dataset, &truth);
      if (HasFatalFailure()) return;
      const Eigen::VectorXd at_truth =
          Projections(dataset, truth, Vector12d::Zero());
      Eigen::MatrixXd jacobian(at_truth.size(), 12);
      for (int k = 0; k < 12; ++k) {
        // Radians and metres: 1e-6 of each keeps the truncation error of
        // the central difference ~1e-12 of the derivative.
        const double h = 1e-6;
        Vector12d d = Vector12d::Zero();
        d[k] = h;
        jacobian.col(k) =
            (Projections(dataset, truth, d) - Projections(dataset, truth, -d)) /
            (2.0 * h);
      }
      const Matrix12d fisher =
          jacobian.transpose() * jacobian / (kSigma * kSigma);
      const Matrix12d numeric = fisher.inverse();

      CrlbOptions options;
      options.pixel_sigma = kSigma;
      Matrix12d bound;
      std::string error;
      ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &bound, &error))
          << error;
      // Entrywise, relative to the geometric mean of the diagonals.
      double worst = 0.0;
      for (int i = 0; i < 12; ++i) {
        for (int k = 0; k < 12; ++k) {
          const double scale = std::sqrt(numeric(i, i) * numeric(k, k));
          worst = std::max(worst,
                           std::abs(bound(i, k) - numeric(i, k)) / scale);
        }
      }
      EXPECT_LT(worst, 1e-5);
      // And the bound is not trivially small or large: a few arcminutes and
      // tenths of a millimetre at 0.3 px over 12 views.
      EXPECT_GT(std::sqrt(numeric(0, 0)), 1e-6);
      EXPECT_LT(std::sqrt(numeric(0, 0)), 1e-2);
    }
  }
}

}  // namespace
}  // namespace handeye
