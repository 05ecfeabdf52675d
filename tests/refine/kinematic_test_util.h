// Helpers of the kinematic-chain refinement tests (DH and URDF chains): the
// GradientChecker comparison of the chain costs'
// analytic Jacobians, and the names and reasons of the fixed parameters.
#ifndef HANDEYE_TESTS_REFINE_KINEMATIC_TEST_UTIL_H_
#define HANDEYE_TESTS_REFINE_KINEMATIC_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "core/kinematics.h"
#include "refine/internal/kinematic_corner_cost.h"
#include "refine/pose_manifold.h"
#include "refine/refinement.h"
#include "tests/core/urdf_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace testing {

// Max over the probes of |analytic - numeric| relative to the block's
// scale, through ceres::GradientChecker (tangent-space Jacobians).
inline double MaxJacobianError(
    const ceres::CostFunction& cost, const std::vector<double*>& parameters,
    const std::vector<const ceres::Manifold*>& manifolds) {
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-3;
  ceres::GradientChecker checker(&cost, &manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), 1e-6, &results);
  double worst = 0.0;
  for (size_t b = 0; b < parameters.size(); ++b) {
    const Eigen::MatrixXd& a = results.local_jacobians[b];
    const Eigen::MatrixXd& n = results.local_numeric_jacobians[b];
    const double scale = std::max(1.0, n.cwiseAbs().maxCoeff());
    worst = std::max(worst, (a - n).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

// The corner and pose costs of `robot` at joints `q` (eye_in_hand, a random
// camera and target), with and without joint corrections: their analytic
// Jacobians, the chain's `offsets` included, match numeric ones to 1e-6.
inline void ExpectKinematicCostJacobiansMatch(
    const std::shared_ptr<const RobotModel>& robot,
    const std::vector<double>& q, std::vector<double> offsets) {
  const auto view = std::make_shared<const ViewKinematics>(robot, q);
  std::vector<double> correction(q.size());
  for (double& v : correction) v = Gaussian(1e-3);
  const Rigid3d bf = ForwardKinematics(*robot, q);
  const Rigid3d x = RandomRigid(0.1);
  const Rigid3d camera_from_target(
      Eigen::Quaterniond(RandomRotationInBall(0.3)),
      Eigen::Vector3d(0.02, -0.01, 0.5));
  const Rigid3d y = bf * x * camera_from_target;  // eye_in_hand
  double robot_side[7], world_side[7];
  Rigid3ToParameters(x, robot_side);
  Rigid3ToParameters(y, world_side);
  double intrinsics[4] = {800, 805, 320, 240};
  double distortion[8] = {-0.1, 0.02, 1e-4, -2e-4, 0, 0, 0, 0};
  const RigidRightManifold pose;
  for (bool corrected : {false, true}) {
    const KinematicCornerCost corner(Setup::kEyeInHand, view, corrected,
                                     Eigen::Vector3d(0.03, 0.02, 0),
                                     Eigen::Vector2d(330, 250), 0.5);
    std::vector<double*> p = {robot_side, world_side, intrinsics, distortion,
                              offsets.data()};
    std::vector<const ceres::Manifold*> m = {&pose, &pose, nullptr, nullptr,
                                             nullptr};
    if (corrected) {
      p.push_back(correction.data());
      m.push_back(nullptr);
    }
    EXPECT_LT(MaxJacobianError(corner, p, m), 1e-6) << corrected;
    const KinematicPoseCost pose_cost(Setup::kEyeInHand, view, corrected,
                                      RandomRigid(0.5), 1e-3, 1e-3);
    std::vector<double*> pp = {robot_side, world_side, offsets.data()};
    std::vector<const ceres::Manifold*> pm = {&pose, &pose, nullptr};
    if (corrected) {
      pp.push_back(correction.data());
      pm.push_back(nullptr);
    }
    EXPECT_LT(MaxJacobianError(pose_cost, pp, pm), 1e-6) << corrected;
  }
}

inline std::set<std::string> FixedNames(const RefineSummary& summary) {
  std::set<std::string> out;
  for (const FixedParameter& f : summary.fixed) out.insert(f.name);
  return out;
}

inline std::string FixedReason(const RefineSummary& summary,
                               const std::string& name) {
  for (const FixedParameter& f : summary.fixed) {
    if (f.name == name) return f.reason;
  }
  return "";
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_REFINE_KINEMATIC_TEST_UTIL_H_
