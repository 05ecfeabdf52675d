#include "refine/pose_manifold.h"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::RandomRigid;
using testing::Uniform;

Eigen::Matrix<double, 7, 1> Parameters(const Rigid3d& pose) {
  Eigen::Matrix<double, 7, 1> p;
  Rigid3ToParameters(pose, p.data());
  return p;
}

Eigen::Matrix<double, 6, 1> RandomTangent(double scale) {
  Eigen::Matrix<double, 6, 1> d;
  for (int i = 0; i < 6; ++i) d[i] = Uniform(-scale, scale);
  return d;
}

TEST(RigidRightManifoldTest, CeresInvariantsHold) {
  using namespace ceres;  // NOLINT: the macro names Ceres' matchers bare.
  const RigidRightManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    const ceres::Vector x = Parameters(RandomRigid(1.0));
    ceres::Vector y = Parameters(RandomRigid(1.0));
    // q and -q are the same rotation and Minus takes the shorter way, so
    // Plus(x, Minus(y, x)) returns the representative on x's hemisphere.
    if (x.head<4>().dot(y.head<4>()) < 0.0) y.head<4>() = -y.head<4>();
    const ceres::Vector delta = RandomTangent(trial < 10 ? 1e-3 : 0.5);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

TEST(RigidRightManifoldTest, PlusIsRightPerturbationInFormatsTangent) {
  const RigidRightManifold manifold;
  const Rigid3d x = RandomRigid(1.0);
  const Eigen::Vector3d w(0.1, -0.2, 0.3), dt(0.01, 0.02, -0.03);
  Eigen::Matrix<double, 6, 1> delta;
  delta << w, dt;
  const Eigen::Matrix<double, 7, 1> px = Parameters(x);
  Eigen::Matrix<double, 7, 1> py;
  ASSERT_TRUE(manifold.Plus(px.data(), delta.data(), py.data()));
  const Rigid3d y = ParametersToRigid3(py.data());
  // R <- R Exp(w): rotates by |w|, not 2|w|, and on the right.
  const Eigen::Matrix3d expected = x.RotationMatrix() * ExpSO3(w);
  EXPECT_LT((y.RotationMatrix() - expected).norm(), 1e-12);
  EXPECT_LT((y.translation - (x.translation + dt)).norm(), 1e-12);
  // Minus inverts it, and PoseTangentError agrees.
  EXPECT_LT((PoseTangentError(y, x) - delta).norm(), 1e-12);
}

TEST(RigidRightManifoldTest, MinusChoosesTheShorterRotationForNegatedQuaternion) {
  const RigidRightManifold manifold;
  const Rigid3d x = RandomRigid(1.0);
  Eigen::Matrix<double, 7, 1> px = Parameters(x), py = px;
  py.head<4>() = -py.head<4>();  // the same rotation
  Eigen::Matrix<double, 6, 1> d;
  ASSERT_TRUE(manifold.Minus(py.data(), px.data(), d.data()));
  EXPECT_LT(d.norm(), 1e-12);
}

TEST(RigidRightManifoldTest, ExpLogRoundTripNearZeroAndPi) {
  for (double angle : {0.0, 1e-12, 1e-6, 1e-3, 1.0, 3.0, M_PI - 1e-6}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -3).normalized();
    const Eigen::Vector3d w = angle * axis;
    EXPECT_LT((QuaternionLog(QuaternionExp(w)) - w).norm(), 1e-10)
        << angle;
    EXPECT_LT((QuaternionExp(w).toRotationMatrix() - ExpSO3(w)).norm(), 1e-12)
        << angle;
  }
}

}  // namespace
}  // namespace handeye
