#include "core/dual_quaternion.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::RandomRigid;
using testing::Rigid3Near;

Eigen::Vector4d RandomUnitQuat() {
  return QuaternionToWxyz(Eigen::Quaterniond(testing::RandomRotation()));
}

TEST(QuatMatrices, MatchTheHamiltonProduct) {
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector4d p = RandomUnitQuat(), q = RandomUnitQuat();
    const Eigen::Quaterniond expected =
        WxyzToQuaternion(q) * WxyzToQuaternion(p);
    EXPECT_LT((QuatLeft(q) * p - QuaternionToWxyz(expected)).norm(), 1e-14);
    EXPECT_LT((QuatRight(p) * q - QuaternionToWxyz(expected)).norm(), 1e-14);
    // Q_L and Q_R commute; Q_R(q*) Q_L(q) = diag(1, R(q)).
    EXPECT_LT((QuatLeft(q) * QuatRight(p) - QuatRight(p) * QuatLeft(q)).norm(),
              1e-14);
    Eigen::Matrix4d diag = Eigen::Matrix4d::Zero();
    diag(0, 0) = 1.0;
    diag.bottomRightCorner<3, 3>() = WxyzToQuaternion(q).toRotationMatrix();
    EXPECT_LT((QuatRight(QuatConjugate(q)) * QuatLeft(q) - diag).norm(), 1e-14);
  }
}

TEST(DualQuaternion, RoundTripsAndComposesLikeTransforms) {
  for (int i = 0; i < 50; ++i) {
    const Rigid3d a = RandomRigid(2.0), b = RandomRigid(2.0);
    const DualQuaternion qa = DualQuaternion::FromRigid(a);
    const DualQuaternion qb = DualQuaternion::FromRigid(b);
    EXPECT_NEAR(qa.real.norm(), 1.0, 1e-14);
    EXPECT_NEAR(qa.real.dot(qa.dual), 0.0, 1e-14);
    EXPECT_THAT(qa.ToRigid(), Rigid3Near(a, 1e-13, 1e-13));
    EXPECT_THAT((qa * qb).ToRigid(), Rigid3Near(a * b, 1e-13, 1e-13));
    EXPECT_THAT((-qa).ToRigid(), Rigid3Near(a, 1e-13, 1e-13));
    EXPECT_THAT(qa.Conjugate().ToRigid(), Rigid3Near(a.Inverse(), 1e-13, 1e-13));
    // Table 2: a b = L(a) b = R(b) a.
    EXPECT_LT((qa.LeftMatrix() * qb.Vector() - (qa * qb).Vector()).norm(),
              1e-13);
    EXPECT_LT((qb.RightMatrix() * qa.Vector() - (qa * qb).Vector()).norm(),
              1e-13);
    // Dual orthogonality: R(q)^T R(q) = I in the dual sense.
    const Matrix8d r = qa.RightMatrix();
    EXPECT_LT((DualTranspose(r) * r - Matrix8d::Identity()).norm(), 1e-13);
  }
}

}  // namespace
}  // namespace handeye
