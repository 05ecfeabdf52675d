#include "refine/internal/cost_functions.h"

#include <cmath>
#include <memory>
#include <vector>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/rotation.h"
#include "refine/internal/analytic_corner_cost.h"
#include "refine/internal/kinematic_corner_cost.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::Gaussian;
using testing::RandomRigid;
using testing::RandomRotationInBall;
using testing::Uniform;

constexpr int kJoints = 6;

// A consistent scene for one corner: the camera looks at the target 0.5 m
// ahead; the unknowns follow from the chain of the setup.
struct OneCorner {
  Setup setup = Setup::kEyeInHand;
  double robot_side[7], world_side[7], base_from_flange[7];
  double intrinsics[4] = {1400.0, 1390.0, 799.5, 599.5};
  double distortion[8] = {-0.12, 0.05, 4e-4, -3e-4, 0.01, 0.0, 0.0, 0.0};
  double dh[4 * kJoints];
  double joint_correction[kJoints];
  std::array<double, kJoints> joints;
  Eigen::Vector3d corner_in_target;
  Eigen::Vector2d uv;
  std::shared_ptr<const RobotModel> robot =
      std::make_shared<const RobotModel>(PaperRobot());
};

OneCorner MakeCorner(Setup setup) {
  OneCorner s;
  s.setup = setup;
  for (int i = 0; i < kJoints; ++i) {
    s.joints[i] = Uniform(-1.0, 1.0);
    s.joint_correction[i] = Gaussian(1e-3);
  }
  for (double& d : s.dh) d = Gaussian(1e-3);
  double q[kJoints];
  for (int i = 0; i < kJoints; ++i) q[i] = s.joints[i] + s.joint_correction[i];
  const Rigid3d bf = Rigid3d::FromMatrix(
      ForwardKinematicsMatrix<double>(*s.robot, q, s.dh));
  Rigid3ToParameters(bf, s.base_from_flange);
  const Rigid3d robot = RandomRigid(0.1);
  const Rigid3d camera_from_target(
      Eigen::Quaterniond(RandomRotationInBall(0.5)),
      Eigen::Vector3d(Uniform(-0.1, 0.1), Uniform(-0.1, 0.1), 0.5));
  const Rigid3d world = setup == Setup::kEyeInHand
                            ? bf * robot * camera_from_target
                            : bf * robot * camera_from_target.Inverse();
  Rigid3ToParameters(robot, s.robot_side);
  Rigid3ToParameters(world, s.world_side);
  s.corner_in_target = Eigen::Vector3d(Uniform(-0.1, 0.1),
                                       Uniform(-0.1, 0.1), 0.0);
  CameraModel camera;
  camera.model = CameraModelType::kOpenCv;
  camera.fx = s.intrinsics[0];
  camera.fy = s.intrinsics[1];
  camera.cx = s.intrinsics[2];
  camera.cy = s.intrinsics[3];
  camera.distortion.assign(s.distortion, s.distortion + 8);
  EXPECT_TRUE(Project(camera, camera_from_target * s.corner_in_target, &s.uv));
  return s;
}

// Probes `cost` at `parameters` through `manifolds` and checks the residual
// at the truth is zero.
void CheckCost(const ceres::CostFunction& cost,
               const std::vector<double*>& parameters,
               const std::vector<const ceres::Manifold*>& manifolds,
               double zero_tolerance) {
  std::vector<double> residuals(cost.num_residuals());
  ASSERT_TRUE(cost.Evaluate(parameters.data(), residuals.data(), nullptr));
  for (double r : residuals) EXPECT_NEAR(r, 0.0, zero_tolerance);
  // Away from the truth too: perturb every block a little.
  std::vector<std::vector<double>> moved(parameters.size());
  std::vector<double*> moved_ptrs;
  for (size_t b = 0; b < parameters.size(); ++b) {
    const int size = cost.parameter_block_sizes()[b];
    moved[b].assign(parameters[b], parameters[b] + size);
    if (manifolds[b] != nullptr) {
      std::vector<double> delta(manifolds[b]->TangentSize());
      for (double& d : delta) d = Gaussian(1e-2);
      manifolds[b]->Plus(parameters[b], delta.data(), moved[b].data());
    } else {
      for (double& v : moved[b]) v += Gaussian(1e-4) * (1.0 + std::abs(v));
    }
    moved_ptrs.push_back(moved[b].data());
  }
  // GradientChecker differentiates by Ridders' method; its default initial
  // step (1e-2 of the value) is too coarse for a perspective projection and
  // leaves errors of 1e-4, while 1e-3 gives ~1e-11. Its own verdict is
  // purely relative, so entries that are zero up to round-off fail it;
  // compare its tangent-space Jacobians against the block's scale instead.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-3;
  ceres::GradientChecker checker(&cost, &manifolds, numeric);
  const std::vector<double*>* points[] = {&parameters, &moved_ptrs};
  for (const std::vector<double*>* at : points) {
    ceres::GradientChecker::ProbeResults results;
    checker.Probe(at->data(), 1e-6, &results);
    ASSERT_TRUE(results.return_value);
    ASSERT_EQ(results.local_jacobians.size(), parameters.size());
    for (size_t b = 0; b < parameters.size(); ++b) {
      const ceres::Matrix& analytic = results.local_jacobians[b];
      const ceres::Matrix& numeric_j = results.local_numeric_jacobians[b];
      const double scale = 1.0 + analytic.cwiseAbs().maxCoeff();
      EXPECT_LT((analytic - numeric_j).cwiseAbs().maxCoeff(), 1e-7 * scale)
          << "block " << b << "\n" << results.error_log;
    }
  }
}

class CornerCostTest : public ::testing::TestWithParam<Setup> {};

TEST_P(CornerCostTest, PoseCornerCostZeroAtTruthAndGradientsMatch) {
  OneCorner s = MakeCorner(GetParam());
  std::unique_ptr<ceres::CostFunction> cost(PoseCornerCost::Create(
      s.setup, s.corner_in_target, s.uv, 0.5));
  const RigidRightManifold pose;
  CheckCost(*cost,
            {s.robot_side, s.world_side, s.base_from_flange, s.intrinsics,
             s.distortion},
            {&pose, &pose, &pose, nullptr, nullptr}, 1e-9);
}

TEST_P(CornerCostTest, FixedCameraCornerCostAgreesWithPoseCornerCost) {
  OneCorner s = MakeCorner(GetParam());
  std::unique_ptr<ceres::CostFunction> cost(FixedCameraCornerCost::Create(
      s.setup, ParametersToRigid3(s.base_from_flange), s.intrinsics,
      s.distortion, s.corner_in_target, s.uv, 0.5));
  const RigidRightManifold pose;
  CheckCost(*cost, {s.robot_side, s.world_side}, {&pose, &pose}, 1e-9);
  // Same residual and Jacobians as variant (a) away from the truth.
  std::unique_ptr<ceres::CostFunction> full(PoseCornerCost::Create(
      s.setup, s.corner_in_target, s.uv + Eigen::Vector2d(3.0, -2.0), 0.5));
  std::unique_ptr<ceres::CostFunction> fixed(FixedCameraCornerCost::Create(
      s.setup, ParametersToRigid3(s.base_from_flange), s.intrinsics,
      s.distortion, s.corner_in_target, s.uv + Eigen::Vector2d(3.0, -2.0),
      0.5));
  const double* p_full[] = {s.robot_side, s.world_side, s.base_from_flange,
                            s.intrinsics, s.distortion};
  double r_full[2], r_fixed[2], j_full[2][14], j_fixed[2][14];
  double j_unused[3][2 * 8];
  double* jac_full[] = {j_full[0], j_full[1], j_unused[0], j_unused[1],
                        j_unused[2]};
  double* jac_fixed[] = {j_fixed[0], j_fixed[1]};
  ASSERT_TRUE(full->Evaluate(p_full, r_full, jac_full));
  ASSERT_TRUE(fixed->Evaluate(p_full, r_fixed, jac_fixed));
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_full[i], r_fixed[i], 1e-9);
  for (int b = 0; b < 2; ++b) {
    for (int k = 0; k < 14; ++k) EXPECT_NEAR(j_full[b][k], j_fixed[b][k], 1e-6);
  }
}

TEST_P(CornerCostTest, AnalyticFixedCameraCornerCostAgreesWithAutodiff) {
  OneCorner s = MakeCorner(GetParam());
  const Rigid3d bf = ParametersToRigid3(s.base_from_flange);
  const AnalyticFixedCameraCornerCost at_truth(
      s.setup, bf, s.intrinsics, s.distortion, s.corner_in_target, s.uv, 0.5);
  const RigidRightManifold pose;
  CheckCost(at_truth, {s.robot_side, s.world_side}, {&pose, &pose}, 1e-9);
  // Same residual and ambient Jacobians as the autodiff functor, at the
  // truth and away from it (another observation, moved poses).
  const Eigen::Vector2d uv = s.uv + Eigen::Vector2d(3.0, -2.0);
  std::unique_ptr<ceres::CostFunction> autodiff(FixedCameraCornerCost::Create(
      s.setup, bf, s.intrinsics, s.distortion, s.corner_in_target, uv, 0.5));
  const AnalyticFixedCameraCornerCost analytic(
      s.setup, bf, s.intrinsics, s.distortion, s.corner_in_target, uv, 0.5);
  double moved_robot[7], moved_world[7];
  const double delta_robot[6] = {1e-2, -2e-2, 5e-3, 3e-3, -1e-3, 2e-3};
  const double delta_world[6] = {-1e-2, 1e-2, 2e-2, -2e-3, 1e-3, 4e-3};
  pose.Plus(s.robot_side, delta_robot, moved_robot);
  pose.Plus(s.world_side, delta_world, moved_world);
  for (const bool moved : {false, true}) {
    const double* p[] = {moved ? moved_robot : s.robot_side,
                         moved ? moved_world : s.world_side};
    double r_auto[2], r_analytic[2], j_auto[2][14], j_analytic[2][14];
    double* jac_auto[] = {j_auto[0], j_auto[1]};
    double* jac_analytic[] = {j_analytic[0], j_analytic[1]};
    ASSERT_TRUE(autodiff->Evaluate(p, r_auto, jac_auto));
    ASSERT_TRUE(analytic.Evaluate(p, r_analytic, jac_analytic));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_analytic[i], r_auto[i], 1e-9);
    for (int b = 0; b < 2; ++b) {
      for (int k = 0; k < 14; ++k) {
        EXPECT_NEAR(j_analytic[b][k], j_auto[b][k],
                    1e-9 * (1.0 + std::abs(j_auto[b][k])))
            << "block " << b << " entry " << k;
      }
    }
    // One block's Jacobian only.
    double* only_world[] = {nullptr, j_analytic[1]};
    ASSERT_TRUE(analytic.Evaluate(p, r_analytic, only_world));
    ASSERT_TRUE(analytic.Evaluate(p, r_analytic, nullptr));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_analytic[i], r_auto[i], 1e-9);
  }
}

// ProjectCorner's hand-made derivative of the projection against Jets of
// ProjectPoint (the independent derivation), with every distortion term of
// the rational model non-zero, at points across the image.
TEST(CornerCostTest, ProjectCornerDerivativeMatchesJets) {
  const double intrinsics[4] = {1400.0, 1390.0, 799.5, 599.5};
  const double distortion[8] = {-0.12, 0.05, 4e-4, -3e-4,
                                0.01,  0.02, -0.004, 0.003};
  const internal::ObservedCorner corner(Setup::kEyeInHand,
                                        Eigen::Vector3d::Zero(),
                                        Eigen::Vector2d(700.0, 500.0), 0.5);
  using Jet = ceres::Jet<double, 3>;
  Jet k[4], d[8];
  for (int i = 0; i < 4; ++i) k[i] = Jet(intrinsics[i]);
  for (int i = 0; i < 8; ++i) d[i] = Jet(distortion[i]);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.01, -0.02, 0.5), Eigen::Vector3d(-0.2, 0.15, 0.6),
        Eigen::Vector3d(0.3, 0.25, 0.7), Eigen::Vector3d(-0.25, -0.3, 0.9)}) {
    double residuals[2];
    Eigen::Matrix<double, 2, 3> d_uv;
    ASSERT_TRUE(internal::ProjectCorner(intrinsics, distortion, p, corner,
                                        residuals, &d_uv));
    const Eigen::Matrix<Jet, 3, 1> point(Jet(p.x(), 0), Jet(p.y(), 1),
                                         Jet(p.z(), 2));
    Jet uv[2];
    ASSERT_TRUE(ProjectPoint<Jet>(k, d, point, uv));
    for (int r = 0; r < 2; ++r) {
      EXPECT_NEAR(residuals[r],
                  (uv[r].a - corner.observed_uv[r]) * corner.inv_sigma, 1e-9);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(d_uv(r, c), uv[r].v[c] * corner.inv_sigma,
                    1e-9 * std::abs(uv[r].v[c] * corner.inv_sigma))
            << r << ", " << c;
      }
    }
  }
}

// The pose-correction corner by hand against the autodiff PoseCornerCost:
// residual and ambient Jacobians of the two unknowns and of the free
// base_from_flange, at the truth and at moved poses, and of the intrinsics
// and the distortion.
TEST_P(CornerCostTest, AnalyticPoseCornerCostAgreesWithAutodiff) {
  OneCorner s = MakeCorner(GetParam());
  // The rational model's denominator too.
  s.distortion[5] = 0.02;
  s.distortion[6] = -0.004;
  s.distortion[7] = 0.003;
  const RigidRightManifold pose;
  const Eigen::Vector2d uv = s.uv + Eigen::Vector2d(-2.0, 4.0);
  std::unique_ptr<ceres::CostFunction> autodiff(
      PoseCornerCost::Create(s.setup, s.corner_in_target, uv, 0.5));
  const AnalyticPoseCornerCost analytic(s.setup, s.corner_in_target, uv, 0.5);
  double moved[3][7];
  const double delta[3][6] = {{1e-2, -2e-2, 5e-3, 3e-3, -1e-3, 2e-3},
                              {-1e-2, 1e-2, 2e-2, -2e-3, 1e-3, 4e-3},
                              {2e-2, 1e-2, -1e-2, 1e-3, 2e-3, -3e-3}};
  pose.Plus(s.robot_side, delta[0], moved[0]);
  pose.Plus(s.world_side, delta[1], moved[1]);
  pose.Plus(s.base_from_flange, delta[2], moved[2]);
  for (const bool at_moved : {false, true}) {
    const double* p[] = {at_moved ? moved[0] : s.robot_side,
                         at_moved ? moved[1] : s.world_side,
                         at_moved ? moved[2] : s.base_from_flange,
                         s.intrinsics, s.distortion};
    double r_auto[2], r_analytic[2], j_auto[3][14], j_analytic[3][14];
    double* jac_auto[] = {j_auto[0], j_auto[1], j_auto[2], nullptr, nullptr};
    double* jac_analytic[] = {j_analytic[0], j_analytic[1], j_analytic[2],
                              nullptr, nullptr};
    ASSERT_TRUE(autodiff->Evaluate(p, r_auto, jac_auto));
    ASSERT_TRUE(analytic.Evaluate(p, r_analytic, jac_analytic));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_analytic[i], r_auto[i], 1e-9);
    for (int b = 0; b < 3; ++b) {
      for (int k = 0; k < 14; ++k) {
        EXPECT_NEAR(j_analytic[b][k], j_auto[b][k],
                    1e-9 * (1.0 + std::abs(j_auto[b][k])))
            << "block " << b << " entry " << k;
      }
    }
    ASSERT_TRUE(analytic.Evaluate(p, r_analytic, nullptr));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_analytic[i], r_auto[i], 1e-9);
    // The camera's Jacobians (2 x 4 intrinsics, 2 x 8 distortion).
    double j_k[8], j_k_auto[8], j_d[16], j_d_auto[16];
    double* with_camera[] = {nullptr, nullptr, nullptr, j_k, j_d};
    double* with_camera_auto[] = {nullptr, nullptr, nullptr, j_k_auto,
                                  j_d_auto};
    ASSERT_TRUE(analytic.Evaluate(p, r_analytic, with_camera));
    ASSERT_TRUE(autodiff->Evaluate(p, r_auto, with_camera_auto));
    for (int k = 0; k < 8; ++k) {
      EXPECT_NEAR(j_k[k], j_k_auto[k], 1e-9 * (1.0 + std::abs(j_k_auto[k])))
          << "intrinsics entry " << k;
    }
    for (int k = 0; k < 16; ++k) {
      EXPECT_NEAR(j_d[k], j_d_auto[k], 1e-9 * (1.0 + std::abs(j_d_auto[k])))
          << "distortion entry " << k;
    }
  }
}

TEST(CornerCostTest, AnalyticFixedCameraCornerCostBehindTheCameraIsFalse) {
  OneCorner s = MakeCorner(Setup::kEyeInHand);
  Rigid3d robot = ParametersToRigid3(s.robot_side);
  robot.rotation = robot.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(
                                        M_PI, Eigen::Vector3d::UnitX()));
  Rigid3ToParameters(robot, s.robot_side);
  const AnalyticFixedCameraCornerCost cost(
      s.setup, ParametersToRigid3(s.base_from_flange), s.intrinsics,
      s.distortion, s.corner_in_target, s.uv, 1.0);
  const double* parameters[] = {s.robot_side, s.world_side};
  double residuals[2];
  EXPECT_FALSE(cost.Evaluate(parameters, residuals, nullptr));
}

TEST_P(CornerCostTest, JointsCornerCostZeroAtTruthAndGradientsMatch) {
  OneCorner s = MakeCorner(GetParam());
  // Fold the joint correction into the readings for variant (b).
  std::array<double, kJoints> q = s.joints;
  for (int i = 0; i < kJoints; ++i) q[i] += s.joint_correction[i];
  std::unique_ptr<ceres::CostFunction> cost(
      JointsCornerCost<kJoints>::Create(s.setup, s.robot, q,
                                        s.corner_in_target, s.uv, 0.5));
  const RigidRightManifold pose;
  CheckCost(*cost,
            {s.robot_side, s.world_side, s.intrinsics, s.distortion, s.dh},
            {&pose, &pose, nullptr, nullptr, nullptr}, 1e-8);
}

TEST_P(CornerCostTest, CorrectedJointsCornerCostZeroAtTruthAndGradientsMatch) {
  OneCorner s = MakeCorner(GetParam());
  std::unique_ptr<ceres::CostFunction> cost(
      CorrectedJointsCornerCost<kJoints>::Create(
          s.setup, s.robot, s.joints, s.corner_in_target, s.uv, 0.5));
  const RigidRightManifold pose;
  CheckCost(*cost,
            {s.robot_side, s.world_side, s.intrinsics, s.distortion, s.dh,
             s.joint_correction},
            {&pose, &pose, nullptr, nullptr, nullptr, nullptr}, 1e-8);
}

TEST_P(CornerCostTest, KinematicCornerCostZeroAtTruthAndGradientsMatch) {
  OneCorner s = MakeCorner(GetParam());
  const auto view =
      std::make_shared<const ViewKinematics>(
          s.robot, std::vector<double>(s.joints.begin(), s.joints.end()));
  const KinematicCornerCost cost(s.setup, view, true,
                                          s.corner_in_target, s.uv, 0.5);
  const RigidRightManifold pose;
  CheckCost(cost,
            {s.robot_side, s.world_side, s.intrinsics, s.distortion, s.dh,
             s.joint_correction},
            {&pose, &pose, nullptr, nullptr, nullptr, nullptr}, 1e-8);
}

// The shared-kinematics functor against the reference functors, away from
// the truth: same residuals, same Jacobians, with and without the joint
// correction, and with the kinematics cached by a first evaluation at the
// same point (a second corner of the view) or at another one.
TEST_P(CornerCostTest, KinematicCornerCostAgreesWithTheReference) {
  OneCorner s = MakeCorner(GetParam());
  const Eigen::Vector2d uv = s.uv + Eigen::Vector2d(2.0, -3.0);
  const auto view =
      std::make_shared<const ViewKinematics>(
          s.robot, std::vector<double>(s.joints.begin(), s.joints.end()));
  for (const bool corrected : {true, false}) {
    std::unique_ptr<ceres::CostFunction> reference;
    std::array<double, kJoints> q = s.joints;
    if (corrected) {
      reference.reset(CorrectedJointsCornerCost<kJoints>::Create(
          s.setup, s.robot, s.joints, s.corner_in_target, uv, 0.5));
    } else {
      for (int i = 0; i < kJoints; ++i) q[i] += s.joint_correction[i];
      reference.reset(JointsCornerCost<kJoints>::Create(
          s.setup, s.robot, q, s.corner_in_target, uv, 0.5));
    }
    const auto uncorrected_view =
        std::make_shared<const ViewKinematics>(
            s.robot, std::vector<double>(q.begin(), q.end()));
    const KinematicCornerCost cost(
        s.setup, corrected ? view : uncorrected_view, corrected,
        s.corner_in_target, uv, 0.5);
    const int blocks = corrected ? 6 : 5;
    const double* parameters[] = {s.robot_side, s.world_side, s.intrinsics,
                                  s.distortion, s.dh, s.joint_correction};
    std::vector<std::vector<double>> j_ref(blocks), j_new(blocks);
    std::vector<double*> p_ref, p_new;
    for (int b = 0; b < blocks; ++b) {
      j_ref[b].assign(2 * cost.parameter_block_sizes()[b], 0.0);
      j_new[b].assign(2 * cost.parameter_block_sizes()[b], 0.0);
      p_ref.push_back(j_ref[b].data());
      p_new.push_back(j_new[b].data());
    }
    double r_ref[2], r_new[2], r_cached[2];
    ASSERT_TRUE(reference->Evaluate(parameters, r_ref, p_ref.data()));
    ASSERT_TRUE(cost.Evaluate(parameters, r_cached, nullptr));  // no Jacobian
    ASSERT_TRUE(cost.Evaluate(parameters, r_new, p_new.data()));
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(r_new[i], r_ref[i], 1e-9);
      EXPECT_NEAR(r_cached[i], r_ref[i], 1e-9);
    }
    for (int b = 0; b < blocks; ++b) {
      for (size_t k = 0; k < j_ref[b].size(); ++k) {
        EXPECT_NEAR(j_new[b][k], j_ref[b][k],
                    1e-9 * (1.0 + std::abs(j_ref[b][k])))
            << "block " << b << " entry " << k;
      }
    }
    // Without the camera's Jacobians (its blocks constant): the others are
    // unchanged.
    std::vector<double*> p_no_camera = p_new;
    p_no_camera[2] = p_no_camera[3] = nullptr;
    for (int b = 0; b < blocks; ++b) {
      if (b != 2 && b != 3) j_new[b].assign(j_new[b].size(), 0.0);
    }
    ASSERT_TRUE(cost.Evaluate(parameters, r_new, p_no_camera.data()));
    for (int b = 0; b < blocks; ++b) {
      if (b == 2 || b == 3) continue;
      for (size_t k = 0; k < j_ref[b].size(); ++k) {
        EXPECT_NEAR(j_new[b][k], j_ref[b][k],
                    1e-9 * (1.0 + std::abs(j_ref[b][k])))
            << "block " << b << " entry " << k << " (camera constant)";
      }
    }
    // Another DH point: the cache must not answer for it.
    double dh[4 * kJoints];
    for (int i = 0; i < 4 * kJoints; ++i) dh[i] = s.dh[i] + 1e-3;
    const double* moved[] = {s.robot_side, s.world_side, s.intrinsics,
                             s.distortion, dh, s.joint_correction};
    ASSERT_TRUE(reference->Evaluate(moved, r_ref, nullptr));
    ASSERT_TRUE(cost.Evaluate(moved, r_new, nullptr));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(r_new[i], r_ref[i], 1e-9);
  }
}

TEST_P(CornerCostTest, PoseObservationCostZeroAtTruthAndGradientsMatch) {
  OneCorner s = MakeCorner(GetParam());
  const Rigid3d robot = ParametersToRigid3(s.robot_side);
  const Rigid3d world = ParametersToRigid3(s.world_side);
  const Rigid3d bf = ParametersToRigid3(s.base_from_flange);
  const Rigid3d camera_from_target =
      s.setup == Setup::kEyeInHand ? robot.Inverse() * bf.Inverse() * world
                                   : world.Inverse() * bf * robot;
  std::unique_ptr<ceres::CostFunction> cost(PoseObservationCost::Create(
      s.setup, camera_from_target, 1e-3, 1e-3));
  const RigidRightManifold pose;
  CheckCost(*cost, {s.robot_side, s.world_side, s.base_from_flange},
            {&pose, &pose, &pose}, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Setups, CornerCostTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

TEST(CornerCostTest, BehindTheCameraReturnsFalse) {
  OneCorner s = MakeCorner(Setup::kEyeInHand);
  // Turn the camera around: rotate flange_from_camera by pi about x.
  Rigid3d robot = ParametersToRigid3(s.robot_side);
  robot.rotation = robot.rotation *
                   Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  Rigid3ToParameters(robot, s.robot_side);
  std::unique_ptr<ceres::CostFunction> cost(PoseCornerCost::Create(
      s.setup, s.corner_in_target, s.uv, 1.0));
  const double* parameters[] = {s.robot_side, s.world_side,
                                s.base_from_flange, s.intrinsics,
                                s.distortion};
  double residuals[2];
  EXPECT_FALSE(cost->Evaluate(parameters, residuals, nullptr));
}

}  // namespace
}  // namespace handeye
