// Held parameters in refine/: the pose manifold with held coordinates, and
// the undetermined-direction test of refine/internal/identifiability.h at its
// threshold (a test that fails if the threshold moves by a factor of 2).
#include <array>
#include <cmath>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "refine/fixed_parameters.h"
#include "refine/internal/identifiability.h"
#include "refine/pose_manifold.h"
#include "refine/internal/pose_subset_manifold.h"
#include "refine/refinement.h"

namespace handeye {
namespace {

TEST(PoseSubsetManifold, HeldCoordinatesDoNotMove) {
  const Rigid3d pose = Rigid3d::FromRotationTranslation(
      ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.5)), Eigen::Vector3d(0.1, -0.2, 0.07));
  double x[kPoseParameterSize];
  Rigid3ToParameters(pose, x);
  const PoseSubsetManifold manifold({false, false, false, false, false, true});
  ASSERT_EQ(manifold.TangentSize(), 5);
  const double delta[5] = {0.01, -0.02, 0.03, 0.004, -0.005};
  double moved[kPoseParameterSize];
  ASSERT_TRUE(manifold.Plus(x, delta, moved));
  EXPECT_EQ(moved[6], x[6]);  // tz held exactly
  EXPECT_NE(moved[4], x[4]);
  // Minus undoes Plus; the Jacobians are the full manifold's, columns of
  // the free coordinates.
  double back[5];
  ASSERT_TRUE(manifold.Minus(moved, x, back));
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(back[k], delta[k], 1e-12);
  double full[kPoseParameterSize * kPoseTangentSize];
  double subset[kPoseParameterSize * 5];
  ASSERT_TRUE(RigidRightManifold().PlusJacobian(x, full));
  ASSERT_TRUE(manifold.PlusJacobian(x, subset));
  for (int r = 0; r < kPoseParameterSize; ++r) {
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(subset[r * 5 + k], full[r * kPoseTangentSize + k]);
    }
  }
}

// r = J p with the columns (1, 0) and (cos e, sin e), both of unit norm:
// the normalised Jacobian's smallest singular value is sqrt(1 - cos e).
struct TwoColumnCost {
  explicit TwoColumnCost(double e) : c(std::cos(e)), s(std::sin(e)) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = p[0] + T(c) * p[1];
    r[1] = T(s) * p[1];
    return true;
  }
  double c, s;
};

// Whether the test names an undetermined direction when the smallest
// singular value is `sigma`.
bool NamesADirection(double sigma, double tolerance) {
  const double e = std::acos(1.0 - sigma * sigma);
  double p[2] = {0.3, -0.1};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<TwoColumnCost, 2, 2>(
          new TwoColumnCost(e)),
      nullptr, p);
  LabeledBlock block;
  block.values_ptr = p;
  block.block_name = "b";
  block.names = {"b.p", "b.q"};
  block.units = {"", ""};
  block.to_human = {1.0, 1.0};
  block.values = {p[0], p[1]};
  block.free = {true, true};
  IdentifiabilityOptions options;
  options.tolerance = tolerance;
  std::vector<UndeterminedDirection> out;
  std::string error;
  EXPECT_TRUE(FindUndeterminedDirections(&problem, {block}, options, &out,
                                         &error))
      << error;
  if (out.size() == 1) {
    // The direction trades the two: p = -cos(e) q, near (1, -1) / sqrt 2.
    EXPECT_EQ(out[0].weights.size(), 2u);
    EXPECT_LT(out[0].weights[0] * out[0].weights[1], 0.0);
  }
  return !out.empty();
}

TEST(UndeterminedDirection, NamedBelowTheThresholdNotAbove) {
  // The tolerance the refinement uses; 0.7 and 1.4 of it: a threshold
  // halved loses the first, doubled names the second.
  const double tolerance = RefineOptions().identifiability_tolerance;
  EXPECT_EQ(tolerance, 1e-6);
  EXPECT_TRUE(NamesADirection(0.7 * tolerance, tolerance));
  EXPECT_FALSE(NamesADirection(1.4 * tolerance, tolerance));
  EXPECT_FALSE(NamesADirection(0.01, tolerance));
}

TEST(DirectionText, LargestIsOneSignsKept) {
  EXPECT_EQ(DirectionText({"a.tz", "b.tz"}, {0.7071, 0.7071}), "a.tz + b.tz");
  EXPECT_EQ(DirectionText({"a.tz", "b.tz"}, {-0.7071, 0.7071}), "a.tz - b.tz");
  EXPECT_EQ(DirectionText({"a.tz", "b.tz"}, {0.4, 0.8}), "0.50 a.tz + b.tz");
}

}  // namespace
}  // namespace handeye
