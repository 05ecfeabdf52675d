#include "core/rotation.h"

#include <cmath>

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

}  // namespace
}  // namespace handeye
