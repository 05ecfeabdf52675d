// The one-step leave-one-view-out estimates (refine/refinement.h,
// LeaveOneOutStep) against two independent derivations on a small seeded
// scene whose only free parameters are the two unknowns:
//   * the formula itself, delta_v = (H - H_v)^-1 g_v, with H, H_v and g_v
//     formed here from a finite-difference Jacobian of the corner
//     residuals (projection through the chain, in pixels) on a chart of
//     this file's own (R Exp(w), t + dt), with the leverage and Cook's
//     distance from the same dense matrices;
//   * an actual refit without the view, which the one-step estimate must
//     match to second order in its move.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/axyb_mapping.h"
#include "core/camera.h"
#include "core/rotation.h"
#include "core/target.h"
#include "refine/pose_manifold.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::MakeScene;

// The chart of this test: the 12-vector [w_robot, dt_robot, w_world,
// dt_world] moves (R, t) to (R Exp(w), t + dt).
void ApplyChart(const Eigen::Matrix<double, 12, 1>& theta, Rigid3d* robot,
                Rigid3d* world) {
  *robot = Rigid3d::FromRotationTranslation(
      robot->RotationMatrix() * ExpSO3(theta.segment<3>(0)),
      robot->translation + theta.segment<3>(3));
  *world = Rigid3d::FromRotationTranslation(
      world->RotationMatrix() * ExpSO3(theta.segment<3>(6)),
      world->translation + theta.segment<3>(9));
}

// The corner residuals of `sample` (projected - measured, pixels, u then v
// per corner) through the chain at `theta` from (robot, world).
Eigen::VectorXd CornerResiduals(const Dataset& dataset, const Sample& sample,
                                const Rigid3d& robot, const Rigid3d& world,
                                const Eigen::Matrix<double, 12, 1>& theta) {
  Rigid3d r = robot, w = world;
  ApplyChart(theta, &r, &w);
  Rigid3d base_from_flange;
  EXPECT_TRUE(SampleBaseFromFlange(dataset, sample, &base_from_flange));
  const Rigid3d camera_from_target =
      SceneCameraFromTarget(dataset.setup, r, w, base_from_flange);
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*dataset.target);
  Eigen::VectorXd out(2 * sample.corners.size());
  for (size_t c = 0; c < sample.corners.size(); ++c) {
    Eigen::Vector2d uv;
    EXPECT_TRUE(Project(*dataset.camera,
                        camera_from_target * points[sample.corners[c].id],
                        &uv));
    out.segment<2>(2 * c) = uv - sample.corners[c].uv;
  }
  return out;
}

// The view's Jacobian (central differences) and residuals at the solution.
void ViewJacobian(const Dataset& dataset, const Sample& sample,
                  const Rigid3d& robot, const Rigid3d& world,
                  Eigen::MatrixXd* jacobian, Eigen::VectorXd* residuals) {
  const Eigen::Matrix<double, 12, 1> zero =
      Eigen::Matrix<double, 12, 1>::Zero();
  *residuals = CornerResiduals(dataset, sample, robot, world, zero);
  jacobian->resize(residuals->size(), 12);
  const double h = 1e-7;
  for (int k = 0; k < 12; ++k) {
    Eigen::Matrix<double, 12, 1> step = zero;
    step[k] = h;
    jacobian->col(k) = (CornerResiduals(dataset, sample, robot, world, step) -
                        CornerResiduals(dataset, sample, robot, world, -step)) /
                       (2.0 * h);
  }
}

struct Scene {
  Dataset dataset;
  RefineOptions options;
  RefineResult full;
  RefineSummary summary;
};

// 12 views, 0.3 px noise, every view kept (no rejection), the robot poses
// exact: the free parameters are the two unknowns only.
void SolveScene(Scene* scene) {
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 12, /*use_joints=*/false, &scene->dataset,
            &truth, /*seed=*/11);
  AddPixelNoise(0.3, &scene->dataset);
  scene->options.leave_one_out_steps = true;
  scene->options.compute_covariance = false;
  scene->options.outlier_k = 0.0;
  scene->options.robot_noise = RobotNoise::kNone;
  ASSERT_TRUE(Refine(scene->dataset,
                     RefineInput{truth.robot_side, truth.world_side},
                     scene->options, &scene->full, &scene->summary))
      << scene->summary.message;
  ASSERT_EQ(scene->full.leave_one_out.size(), scene->dataset.samples.size());
}

Eigen::Vector3d RotationPart(const Eigen::Matrix<double, 6, 1>& e) {
  return e.head<3>();
}
Eigen::Vector3d TranslationPart(const Eigen::Matrix<double, 6, 1>& e) {
  return e.tail<3>();
}

TEST(LeaveOneOutSteps, EveryFoldIsTheDenseFormulaOfTheNormalEquations) {
  Scene scene;
  SolveScene(&scene);
  const Dataset& dataset = scene.dataset;
  const size_t views = dataset.samples.size();
  std::vector<Eigen::MatrixXd> h_view(views);
  std::vector<Eigen::VectorXd> g_view(views);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(12, 12);
  double sum_squares = 0.0;
  int rows = 0;
  for (size_t v = 0; v < views; ++v) {
    Eigen::MatrixXd j;
    Eigen::VectorXd r;
    ViewJacobian(dataset, dataset.samples[v], scene.full.robot_side,
                 scene.full.world_side, &j, &r);
    h_view[v] = j.transpose() * j;
    g_view[v] = j.transpose() * r;
    h += h_view[v];
    sum_squares += r.squaredNorm();
    rows += static_cast<int>(r.size());
  }
  // The pixel sigma the refinement estimated, from the residuals here.
  const double sigma2 = sum_squares / (rows - 12);
  ASSERT_NEAR(std::sqrt(sigma2), scene.summary.sigma_px,
              1e-6 * scene.summary.sigma_px);

  int influential = 0;
  for (size_t v = 0; v < views; ++v) {
    const LeaveOneOutStep& step = scene.full.leave_one_out[v];
    ASSERT_EQ(step.sample_id, dataset.samples[v].id);
    ASSERT_TRUE(step.ok) << step.sample_id;
    const Eigen::Matrix<double, 12, 1> delta =
        (h - h_view[v]).llt().solve(g_view[v]);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eigen(
        h_view[v], h, Eigen::EigenvaluesOnly);
    const double leverage = eigen.eigenvalues().maxCoeff();
    const double cook = delta.dot(h * delta) / (12.0 * sigma2);
    // Invariant under the choice of chart; only the finite differences
    // separate the two.
    EXPECT_NEAR(step.leverage, leverage, 1e-6 * leverage) << step.sample_id;
    EXPECT_NEAR(step.cook, cook, 1e-5 * cook) << step.sample_id;
    const bool expect_influential =
        leverage > kLeaveOneOutMaxLeverage ||
        cook > std::max(kLeaveOneOutMaxCook / views, kLeaveOneOutMinCook);
    EXPECT_EQ(step.influential, expect_influential) << step.sample_id;
    if (step.influential) ++influential;

    // The estimate: the two charts agree to first order, so the stepped
    // poses differ by O(|delta|^2), far below the move itself; H^-1 g_v in
    // place of (H - H_v)^-1 g_v would be off by about the leverage
    // (0.17 to 0.63 here) of the move.
    Rigid3d robot = scene.full.robot_side, world = scene.full.world_side;
    ApplyChart(delta, &robot, &world);
    const Eigen::Matrix<double, 6, 1> robot_error =
        PoseTangentError(step.robot_side, robot);
    const Eigen::Matrix<double, 6, 1> world_error =
        PoseTangentError(step.world_side, world);
    const double rotation_move =
        std::hypot(delta.segment<3>(0).norm(), delta.segment<3>(6).norm());
    const double translation_move =
        std::hypot(delta.segment<3>(3).norm(), delta.segment<3>(9).norm());
    EXPECT_LT(std::hypot(RotationPart(robot_error).norm(),
                         RotationPart(world_error).norm()),
              1e-3 * rotation_move)
        << step.sample_id;
    EXPECT_LT(std::hypot(TranslationPart(robot_error).norm(),
                         TranslationPart(world_error).norm()),
              1e-3 * translation_move)
        << step.sample_id;
  }
  // Twelve views: a few carry more than half of the information in some
  // direction (leverage up to ~0.6), so both sides of the criterion are
  // checked.
  EXPECT_GT(influential, 0);
  EXPECT_LT(influential, static_cast<int>(views));
}

TEST(LeaveOneOutSteps, EveryFoldMatchesTheRefitWithoutItsViewToSecondOrder) {
  Scene scene;
  SolveScene(&scene);
  RefineOptions refit_options = scene.options;
  refit_options.leave_one_out_steps = false;
  for (size_t v = 0; v < scene.dataset.samples.size(); ++v) {
    const LeaveOneOutStep& step = scene.full.leave_one_out[v];
    ASSERT_TRUE(step.ok) << step.sample_id;
    Dataset without = scene.dataset;
    without.samples.erase(without.samples.begin() + v);
    RefineResult refit;
    RefineSummary summary;
    ASSERT_TRUE(Refine(without,
                       RefineInput{scene.full.robot_side,
                                   scene.full.world_side},
                       refit_options, &refit, &summary))
        << summary.message;
    Eigen::Matrix<double, 12, 1> move, error;
    move << PoseTangentError(scene.full.robot_side, refit.robot_side),
        PoseTangentError(scene.full.world_side, refit.world_side);
    error << PoseTangentError(step.robot_side, refit.robot_side),
        PoseTangentError(step.world_side, refit.world_side);
    // Second order: the step's error relative to the move is of the order
    // of the move (1e-5 to 1e-4 rad and m here) measured against the scale
    // on which the model is nonlinear (radians; the chain's lever arms,
    // ~1 m): at most 7e-4 on this scene. Allowed 1e-2, far below what
    // H^-1 g_v in place of (H - H_v)^-1 g_v would give (off by about the
    // leverage, 0.17 to 0.63 here).
    const Eigen::Vector3d parts[4] = {error.segment<3>(0), error.segment<3>(3),
                                      error.segment<3>(6), error.segment<3>(9)};
    const Eigen::Vector3d moves[4] = {move.segment<3>(0), move.segment<3>(3),
                                      move.segment<3>(6), move.segment<3>(9)};
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT(parts[k].norm(), 1e-2 * moves[k].norm() + 1e-12)
          << step.sample_id << " part " << k << ": move "
          << moves[k].norm() << ", error " << parts[k].norm();
    }
  }
}

}  // namespace
}  // namespace handeye
