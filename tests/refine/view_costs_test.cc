// The per-view residual blocks of the refinement: ViewFixedCameraCornersCost
// and StackedCost row by row against the autodiff corner functor
// (FixedCameraCornerCost, Jets: the independent derivation), at a
// consistent scene and away from it, in both setups.
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/rigid3.h"
#include "refine/internal/analytic_corner_cost.h"
#include "refine/internal/cost_functions.h"
#include "refine/pose_manifold.h"
#include "refine/internal/stacked_cost.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::Gaussian;
using testing::RandomRigid;
using testing::RandomRotationInBall;
using testing::Uniform;

constexpr int kCorners = 7;

// One view: the camera 0.5 m in front of the target, kCorners corners on
// the board, observed with noise (so the residuals are not zero).
struct View {
  Setup setup;
  Rigid3d base_from_flange;
  double robot_side[7], world_side[7];
  double intrinsics[4] = {1400.0, 1390.0, 799.5, 599.5};
  double distortion[8] = {-0.12, 0.05, 4e-4, -3e-4, 0.01, 0.002, 0.0, 0.001};
  std::vector<Eigen::Vector3d> in_target;
  std::vector<Eigen::Vector2d> uv;
};

View MakeView(Setup setup) {
  View v;
  v.setup = setup;
  v.base_from_flange = RandomRigid(0.5);
  const Rigid3d robot = RandomRigid(0.1);
  const Rigid3d camera_from_target(
      Eigen::Quaterniond(RandomRotationInBall(0.5)),
      Eigen::Vector3d(Uniform(-0.05, 0.05), Uniform(-0.05, 0.05), 0.5));
  const Rigid3d world =
      setup == Setup::kEyeInHand
          ? v.base_from_flange * robot * camera_from_target
          : v.base_from_flange * robot * camera_from_target.Inverse();
  Rigid3ToParameters(robot, v.robot_side);
  Rigid3ToParameters(world, v.world_side);
  for (int k = 0; k < kCorners; ++k) {
    v.in_target.emplace_back(Uniform(-0.1, 0.1), Uniform(-0.1, 0.1), 0.0);
    v.uv.emplace_back(Uniform(300.0, 1300.0), Uniform(200.0, 1000.0));
  }
  return v;
}

// Moves both poses along their manifold.
void Move(View* v) {
  const RigidRightManifold pose;
  double delta[6], moved[7];
  for (double* block : {v->robot_side, v->world_side}) {
    for (double& d : delta) d = Gaussian(1e-2);
    pose.Plus(block, delta, moved);
    std::copy(moved, moved + 7, block);
  }
}

class ViewCostTest : public ::testing::TestWithParam<Setup> {};

TEST_P(ViewCostTest, ViewFixedCameraCornersCostIsTheCornersFunctors) {
  View v = MakeView(GetParam());
  const double sigma = 0.4;
  const ViewFixedCameraCornersCost view_cost(v.setup, v.base_from_flange,
                                             v.intrinsics, v.distortion,
                                             v.in_target, v.uv, sigma);
  ASSERT_EQ(view_cost.num_residuals(), 2 * kCorners);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) Move(&v);
    const double* p[] = {v.robot_side, v.world_side};
    std::vector<double> r(2 * kCorners), j0(2 * kCorners * 7),
        j1(2 * kCorners * 7);
    double* jac[] = {j0.data(), j1.data()};
    ASSERT_TRUE(view_cost.Evaluate(p, r.data(), jac));
    std::vector<double> r_only(2 * kCorners), j1_only(2 * kCorners * 7);
    double* world_only[] = {nullptr, j1_only.data()};
    ASSERT_TRUE(view_cost.Evaluate(p, r_only.data(), world_only));
    for (int k = 0; k < kCorners; ++k) {
      std::unique_ptr<ceres::CostFunction> reference(
          FixedCameraCornerCost::Create(v.setup, v.base_from_flange,
                                        v.intrinsics, v.distortion,
                                        v.in_target[k], v.uv[k], sigma));
      double r_ref[2], j_ref[2][14];
      double* jac_ref[] = {j_ref[0], j_ref[1]};
      ASSERT_TRUE(reference->Evaluate(p, r_ref, jac_ref));
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(r[2 * k + i], r_ref[i], 1e-9 * (1.0 + std::abs(r_ref[i])));
        EXPECT_EQ(r_only[2 * k + i], r[2 * k + i]);
      }
      for (int e = 0; e < 14; ++e) {
        const double tol = 1e-9 * (1.0 + std::abs(j_ref[0][e]));
        EXPECT_NEAR(j0[14 * k + e], j_ref[0][e], tol) << "corner " << k;
        EXPECT_NEAR(j1[14 * k + e], j_ref[1][e],
                    1e-9 * (1.0 + std::abs(j_ref[1][e])))
            << "corner " << k;
        EXPECT_EQ(j1_only[14 * k + e], j1[14 * k + e]);
      }
    }
  }
}

TEST_P(ViewCostTest, StackedCostRowsAreThePartsRows) {
  const View v = MakeView(GetParam());
  std::vector<std::unique_ptr<ceres::CostFunction>> parts;
  for (int k = 0; k < kCorners; ++k) {
    parts.emplace_back(FixedCameraCornerCost::Create(
        v.setup, v.base_from_flange, v.intrinsics, v.distortion,
        v.in_target[k], v.uv[k], 0.3));
  }
  const StackedCost stacked(std::move(parts));
  ASSERT_EQ(stacked.num_residuals(), 2 * kCorners);
  const double* p[] = {v.robot_side, v.world_side};
  std::vector<double> r(2 * kCorners), j0(2 * kCorners * 7),
      j1(2 * kCorners * 7);
  double* jac[] = {j0.data(), j1.data()};
  ASSERT_TRUE(stacked.Evaluate(p, r.data(), jac));
  for (int k = 0; k < kCorners; ++k) {
    // Each part again on its own: the same numbers at its rows.
    std::unique_ptr<ceres::CostFunction> part(FixedCameraCornerCost::Create(
        v.setup, v.base_from_flange, v.intrinsics, v.distortion,
        v.in_target[k], v.uv[k], 0.3));
    double r_part[2], j_part[2][14];
    double* jac_part[] = {j_part[0], j_part[1]};
    ASSERT_TRUE(part->Evaluate(p, r_part, jac_part));
    for (int i = 0; i < 2; ++i) EXPECT_EQ(r[2 * k + i], r_part[i]);
    for (int e = 0; e < 14; ++e) {
      EXPECT_EQ(j0[14 * k + e], j_part[0][e]);
      EXPECT_EQ(j1[14 * k + e], j_part[1][e]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Setups, ViewCostTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

// A view whose last corner is behind the camera fails as a whole, as the
// corner's own cost does.
TEST(ViewCostTest, ACornerBehindTheCameraFailsTheView) {
  View v = MakeView(Setup::kEyeInHand);
  v.in_target.back() = Eigen::Vector3d(0.0, 0.0, 0.0);
  // Put the last corner 1 m behind the camera along the target normal.
  Rigid3d robot = ParametersToRigid3(v.robot_side);
  const Rigid3d world = ParametersToRigid3(v.world_side);
  const Rigid3d camera_from_target =
      (v.base_from_flange * robot).Inverse() * world;
  v.in_target.back() =
      camera_from_target.Inverse() * Eigen::Vector3d(0.0, 0.0, -1.0);
  const ViewFixedCameraCornersCost view_cost(v.setup, v.base_from_flange,
                                             v.intrinsics, v.distortion,
                                             v.in_target, v.uv, 1.0);
  std::unique_ptr<ceres::CostFunction> last(FixedCameraCornerCost::Create(
      v.setup, v.base_from_flange, v.intrinsics, v.distortion,
      v.in_target.back(), v.uv.back(), 1.0));
  const double* p[] = {v.robot_side, v.world_side};
  std::vector<double> r(2 * kCorners);
  double r_last[2];
  EXPECT_FALSE(last->Evaluate(p, r_last, nullptr));
  EXPECT_FALSE(view_cost.Evaluate(p, r.data(), nullptr));
  // Without it, the view evaluates.
  v.in_target.pop_back();
  v.uv.pop_back();
  const ViewFixedCameraCornersCost rest(v.setup, v.base_from_flange,
                                        v.intrinsics, v.distortion,
                                        v.in_target, v.uv, 1.0);
  EXPECT_TRUE(rest.Evaluate(p, r.data(), nullptr));
}

}  // namespace
}  // namespace handeye
