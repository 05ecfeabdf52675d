#include "core/rotation.h"

#include <cmath>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::RandomRotation;

TEST(QuaternionFromMatrix, RoundTripsOnEveryShepperdBranch) {
  // Rotations by ~pi about each axis force the x, y and z pivots.
  std::vector<Eigen::Matrix3d> rotations = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(M_PI - 1e-3, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
  };
  for (int i = 0; i < 200; ++i) rotations.push_back(RandomRotation());
  for (const Eigen::Matrix3d& r : rotations) {
    const Eigen::Quaterniond q = QuaternionFromMatrix(r);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((q.toRotationMatrix() - r).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(RotationAngle, ExactNearZeroAndPi) {
  for (double angle : {0.0, 1e-9, 1e-6, 0.3, 2.0, M_PI - 1e-7, M_PI}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
    const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_NEAR(RotationAngle(r), angle, 1e-15 + 1e-12 * angle);
    EXPECT_NEAR(RotationAngle(Eigen::Quaterniond(r)), angle,
                1e-15 + 1e-12 * angle);
  }
  // acos((tr - 1) / 2) would give ~1e-8 here; atan2 keeps 1e-12.
  const Eigen::Matrix3d tiny =
      Eigen::AngleAxisd(1e-12, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(RotationAngle(tiny), 1e-12, 1e-20);
}

TEST(ExpLogSO3, AreInverse) {
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d r = RandomRotation();
    const Eigen::Vector3d w = LogSO3(r);
    EXPECT_LE(w.norm(), M_PI + 1e-12);
    EXPECT_LT((ExpSO3(w) - r).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_LT(LogSO3(Eigen::Matrix3d::Identity()).norm(), 1e-300);
}

TEST(Orthonormalize, ReportsTheDeviationAndFixesIt) {
  const Eigen::Matrix3d r = RandomRotation();
  double deviation = -1.0;
  bool reflected = true;
  EXPECT_LT((Orthonormalize(r, &deviation, &reflected) - r).norm(), 1e-14);
  EXPECT_LT(deviation, 1e-14);
  EXPECT_FALSE(reflected);

  // Printed to 4 decimals, as robot controllers do.
  const Eigen::Matrix3d rounded = (r * 1e4).array().round() / 1e4;
  const Eigen::Matrix3d fixed = Orthonormalize(rounded, &deviation);
  EXPECT_GT(deviation, 1e-6);
  EXPECT_LT(deviation, 1e-3);
  EXPECT_LT((fixed.transpose() * fixed - Eigen::Matrix3d::Identity()).norm(),
            1e-14);
  EXPECT_NEAR(fixed.determinant(), 1.0, 1e-14);
  EXPECT_LT(RotationDistance(fixed, r), 1e-4);

  Orthonormalize(-r, &deviation, &reflected);
  EXPECT_TRUE(reflected);
}

// The rotation vector of q by Eigen's own angle-axis conversion, an
// independent derivation of the log (angle 2 atan2(|v|, |w|), axis signed by
// w).
Eigen::Vector3d AngleAxisLog(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q.normalized());
  return aa.angle() * aa.axis();
}

// Angles from 0 to pi, including the ends and their neighbourhoods.
const double kAngles[] = {0.0,
                          1e-15,
                          1e-12,
                          1e-10,
                          1e-8,
                          1e-6,
                          1e-3,
                          0.5,
                          2.0,
                          3.0,
                          M_PI - 1e-6,
                          M_PI};

TEST(QuaternionExp, MatchesEigenAngleAxisNearZeroAndPi) {
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    for (double angle : kAngles) {
      const Eigen::Quaterniond q = QuaternionExp(angle * axis);
      const Eigen::Quaterniond expected(Eigen::AngleAxisd(angle, axis));
      EXPECT_LT((q.coeffs() - expected.coeffs()).cwiseAbs().maxCoeff(), 1e-15)
          << angle;
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    }
  }
}

TEST(QuaternionLog, MatchesEigenAngleAxisNearZeroAndPi) {
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    for (double angle : kAngles) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
      const Eigen::Vector3d expected = angle * axis;
      // q and -q are the same rotation; a scaled q the same unit quaternion.
      for (const Eigen::Quaterniond& p :
           {q,
            Eigen::Quaterniond(-q.coeffs()),
            Eigen::Quaterniond(3.0 * q.coeffs())}) {
        const Eigen::Vector3d w = QuaternionLog(p);
        EXPECT_LE(w.norm(), M_PI + 1e-15);
        if (angle < M_PI - 1e-3) {
          EXPECT_LT((w - expected).norm(), 1e-15 + 1e-14 * angle) << angle;
          EXPECT_LT((w - AngleAxisLog(p)).norm(), 1e-15 + 1e-14 * angle);
        } else {
          // Near pi, w and -w differ by ~2 pi yet are nearly the same
          // rotation: compare as rotations, and the angle.
          EXPECT_NEAR(w.norm(), angle, 1e-14) << angle;
          EXPECT_LT(RotationDistance(ExpSO3(w), ExpSO3(expected)), 1e-14);
        }
      }
    }
  }
}

TEST(QuaternionLog, IsTheInverseOfQuaternionExpAndAgreesWithLogSO3) {
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d r = RandomRotation();
    const Eigen::Vector3d w = LogSO3(r);
    EXPECT_LT((QuaternionLog(QuaternionExp(w)) - w).norm(), 1e-13);
    EXPECT_LT((QuaternionExp(w).toRotationMatrix() - r).cwiseAbs().maxCoeff(),
              1e-14);
    EXPECT_LT((QuaternionLog(Eigen::Quaterniond(r)) - w).norm(), 1e-13);
  }
}

using Jet4 = ceres::Jet<double, 4>;

// QuaternionLog on Jets seeded with d/d(x, y, z, w); returns the 3 x 4
// Jacobian and checks the value against the double version.
Eigen::Matrix<double, 3, 4> JetJacobian(const Eigen::Quaterniond& q) {
  const Eigen::Quaternion<Jet4> qj(
      Jet4(q.w(), 3), Jet4(q.x(), 0), Jet4(q.y(), 1), Jet4(q.z(), 2));
  const Eigen::Matrix<Jet4, 3, 1> w = QuaternionLog(qj);
  const Eigen::Vector3d value = QuaternionLog(q);
  Eigen::Matrix<double, 3, 4> j;
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(w[r].a, value[r], 1e-15);
    j.row(r) = w[r].v.transpose();
  }
  return j;
}

TEST(QuaternionLog, JetDerivativeAtTheIdentityIsExact) {
  // Log([w, v]) = 2 v + O(|v|^3) about [1, 0]: d/dv = 2 I, d/dw = 0.
  const Eigen::Matrix<double, 3, 4> j =
      JetJacobian(Eigen::Quaterniond(1, 0, 0, 0));
  Eigen::Matrix<double, 3, 4> expected = Eigen::Matrix<double, 3, 4>::Zero();
  expected.leftCols<3>() = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_TRUE(j.allFinite());
  EXPECT_LT((j - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(QuaternionLog, JetDerivativeMatchesFiniteDifferences) {
  // Central differences of Eigen's angle-axis log in (x, y, z, w).
  for (double angle : {1e-6, 1e-3, 0.7, 2.5, M_PI - 1e-2}) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
    const Eigen::Matrix<double, 3, 4> j = JetJacobian(q);
    const double h = 1e-7;
    for (int c = 0; c < 4; ++c) {
      Eigen::Quaterniond plus = q, minus = q;
      plus.coeffs()[c] += h;
      minus.coeffs()[c] -= h;
      const Eigen::Vector3d numeric =
          (AngleAxisLog(plus) - AngleAxisLog(minus)) / (2.0 * h);
      EXPECT_LT((j.col(c) - numeric).norm(), 1e-6 * (1.0 + numeric.norm()))
          << angle << " " << c;
    }
  }
}

}  // namespace
}  // namespace handeye
