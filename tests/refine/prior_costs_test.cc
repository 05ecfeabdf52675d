// The correction priors: the joint and the pose correction's whitening
// against hand-computed residuals, and their Jacobians against numeric
// differences.
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/rigid3.h"
#include "refine/internal/cost_functions.h"
#include "refine/pose_manifold.h"
#include "tests/refine/kinematic_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::RandomRigid;

constexpr int kJoints = 6;

TEST(PriorTest, JointCorrectionPriorWhitensAndGradientsMatch) {
  double dq[kJoints] = {1e-3, -2e-3, 0.0, 5e-4, 1e-4, -1e-4};
  std::unique_ptr<ceres::CostFunction> cost(
      JointCorrectionPrior<kJoints>::Create(1e-3));
  const double* parameters[] = {dq};
  double residuals[kJoints];
  ASSERT_TRUE(cost->Evaluate(parameters, residuals, nullptr));
  for (int i = 0; i < kJoints; ++i) EXPECT_NEAR(residuals[i], dq[i] / 1e-3, 1e-12);
  EXPECT_LT(testing::MaxJacobianError(*cost, {dq}, {nullptr}), 1e-6);
}

TEST(PriorTest, PoseCorrectionPriorZeroAtMeasuredAndGradientsMatch) {
  const Rigid3d measured = RandomRigid(1.0);
  std::unique_ptr<ceres::CostFunction> cost(PoseCorrectionPrior::Create(
      measured, 1e-3, 2e-3));
  double at[7];
  Rigid3ToParameters(measured, at);
  const RigidRightManifold pose;
  {
    const double* parameters[] = {at};
    double residuals[6];
    ASSERT_TRUE(cost->Evaluate(parameters, residuals, nullptr));
    for (double r : residuals) EXPECT_NEAR(r, 0.0, 1e-9);
    EXPECT_LT(testing::MaxJacobianError(*cost, {at}, {&pose}), 1e-6);
  }
  // A right perturbation d gives residual [w / sigma_r, dt / sigma_t].
  const double delta[6] = {1e-3, -2e-3, 3e-3, 1e-3, 2e-3, -4e-3};
  double moved[7];
  pose.Plus(at, delta, moved);
  const double* parameters[] = {moved};
  double residuals[6];
  ASSERT_TRUE(cost->Evaluate(parameters, residuals, nullptr));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(residuals[i], delta[i] / 1e-3, 1e-9);
    EXPECT_NEAR(residuals[3 + i], delta[3 + i] / 2e-3, 1e-9);
  }
}

}  // namespace
}  // namespace handeye
