// The closed form on rotations about one common axis with translations
// across it (a SCARA, a palletiser): status underdetermined, X and Y right
// except one translation, the shift of both along the axis, which is the
// reported direction; the held unknown's component along it is zero.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/core/closed_form_test_util.h"

namespace handeye {
namespace {

using testing::AddNoise;
using testing::AllOptions;
using testing::Describe;
using testing::MakeProblem;
using testing::Problem;
using testing::Uniform;
using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180.0;

// A_i = R0 Rot(w, theta_i) with the flange moved across the axis; the
// relative B motions turn about v = R_X^T w in the camera frame.
Problem MakeOneAxisProblem(int n, const Eigen::Vector3d& v) {
  Problem p = MakeProblem(n, 40.0 * kDeg);
  const Eigen::Matrix3d r0 = testing::RandomRotation();
  const Eigen::Vector3d w = p.x.RotationMatrix() * v;
  for (int i = 0; i < n; ++i) {
    p.a[i].rotation = Eigen::Quaterniond(
        Eigen::Matrix3d(r0 * ExpSO3(w * Uniform(-1.5, 1.5))));
    p.b[i] = p.y.Inverse() * p.a[i] * p.x;
  }
  return p;
}

// The translation error of (x, y) against the truth must lie along the
// reported direction [d_X; d_Y], with the held component zero.
void ExpectAlongDirection(const Problem& p, const Rigid3d& x,
                          const Rigid3d& y, const ClosedFormSummary& summary,
                          bool hold_y, double tolerance) {
  Eigen::Matrix<double, 6, 1> error;
  error << x.translation - p.x.translation, y.translation - p.y.translation;
  const Eigen::Matrix<double, 6, 1>& d = summary.undetermined_translation;
  ASSERT_NEAR(d.norm(), 1.0, 1e-9);
  const Eigen::Matrix<double, 6, 1> across = error - d.dot(error) * d;
  EXPECT_LT(across.norm(), tolerance) << error.transpose();
  // The held unknown's component along the direction is zero.
  const Eigen::Vector3d held = hold_y ? y.translation : x.translation;
  const Eigen::Vector3d dh = d.segment<3>(hold_y ? 3 : 0);
  EXPECT_LT(std::abs(held.dot(dh.normalized())), tolerance);
}

TEST(ClosedFormOneAxis, SolvesAllButTheTranslationAlongTheAxis) {
  const Eigen::Vector3d v(0.0, 0.0, 1.0);
  for (const bool hold_y : {false, true}) {
    const Problem p = MakeOneAxisProblem(8, v);
    for (ClosedFormOptions options : AllOptions()) {
      SCOPED_TRACE(Describe(options) + (hold_y ? ", hold Y" : ", hold X"));
      options.one_axis_hold_y = hold_y;
      Rigid3d x, y;
      ClosedFormSummary summary;
      ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x, &y, &summary))
          << summary.message;
      EXPECT_EQ(summary.status, ClosedFormStatus::kUnderdetermined);
      EXPECT_TRUE(summary.Usable());
      EXPECT_THAT(summary.message, HasSubstr("underdetermined"));
      EXPECT_THAT(summary.message, HasSubstr("[0.00, 0.00, 1.00]"));
      EXPECT_LT(RotationDistance(x.RotationMatrix(), p.x.RotationMatrix()),
                1e-8);
      EXPECT_LT(RotationDistance(y.RotationMatrix(), p.y.RotationMatrix()),
                1e-8);
      ExpectAlongDirection(p, x, y, summary, hold_y, 1e-8);
      // The direction is (w in A's frame of X, its image in Y's frame).
      const Eigen::Vector3d w = p.x.RotationMatrix() * v;
      EXPECT_GT(std::abs(summary.undetermined_translation.head<3>()
                             .normalized()
                             .dot(w)),
                1.0 - 1e-9);
    }
  }
}

TEST(ClosedFormOneAxis, UnderNoiseTheErrorStaysNearTheDirection) {
  const Problem clean = MakeOneAxisProblem(20, Eigen::Vector3d(0, 0, 1));
  Problem p = clean;
  AddNoise(0.02 * kDeg, 0.0002, &p);
  Rigid3d x, y;
  ClosedFormSummary summary;
  ASSERT_TRUE(SolveAxyb(p.a, p.b, ClosedFormOptions(), &x, &y, &summary))
      << summary.message;
  EXPECT_EQ(summary.status, ClosedFormStatus::kUnderdetermined);
  // 0.02 deg over ~0.8 m levers and 0.2 mm: a few mm across the direction
  // at most; the turn about the axis to a fraction of a degree.
  EXPECT_LT(RotationDistance(x.RotationMatrix(), p.x.RotationMatrix()),
            0.2 * kDeg);
  ExpectAlongDirection(clean, x, y, summary, false, 5e-3);
}

}  // namespace
}  // namespace handeye
