// A Gaussian prior on the two unknowns of the refinement (calibrate
// --prior=R): a stored estimate and its covariance enter the new problem as
// one residual block, so that a few new views update a calibration instead
// of replacing it.
//
// Tangent (formats.md, refine/pose_manifold.h): per transform
// [rx ry rz tx ty tz] with R <- R Exp([rx ry rz]) and t <- t + [tx ty tz],
// robot_side first, then world_side (the order of result.yaml's covariance
// labels). The residual, 12 rows,
//   r = L [Log(R0^T R), t - t0]_robot_side ; [...]_world_side
// with L^T L = P^-1 (L upper triangular, the Cholesky factor of the
// information): |r|^2 is the Mahalanobis distance of the current estimate
// from the stored one, whitened in real units (radians, metres), so the
// corners must be whitened by their actual noise to weigh right against it
// (the refinement does so whenever a prior is present).
#ifndef HANDEYE_REFINE_UNKNOWNS_PRIOR_H_
#define HANDEYE_REFINE_UNKNOWNS_PRIOR_H_

#include <string>

#include <Eigen/Core>
#include <ceres/autodiff_cost_function.h>

#include "core/rigid3.h"
#include "core/rotation.h"
#include "refine/pose_manifold.h"

namespace handeye {

inline constexpr int kUnknownsTangentSize = 12;
using Matrix12d = Eigen::Matrix<double, kUnknownsTangentSize,
                                kUnknownsTangentSize>;
using Vector12d = Eigen::Matrix<double, kUnknownsTangentSize, 1>;

struct UnknownsPrior {
  Rigid3d robot_side;  // flange_from_camera | flange_from_target
  Rigid3d world_side;  // base_from_target | base_from_camera
  // Upper triangular, L^T L = covariance^-1 (tangent above, SI).
  Matrix12d sqrt_information = Matrix12d::Identity();
};

// The prior of `covariance` (12 x 12, the tangent above, SI) at the two
// transforms. False with *error when the covariance is not symmetric
// positive definite (a stored result whose covariance was degenerate).
bool MakeUnknownsPrior(const Rigid3d& robot_side, const Rigid3d& world_side,
                       const Eigen::MatrixXd& covariance, UnknownsPrior* prior,
                       std::string* error);

// The 12-vector [Log(R0^T R), t - t0] of each transform against the
// prior's (new minus stored, the tangent above).
Vector12d UnknownsDisplacement(const Rigid3d& robot_side_from,
                               const Rigid3d& world_side_from,
                               const Rigid3d& robot_side_to,
                               const Rigid3d& world_side_to);

// The prior's residual block. Blocks: robot_side 7, world_side 7.
class UnknownsPriorCost {
 public:
  explicit UnknownsPriorCost(const UnknownsPrior& prior) : prior_(prior) {
    prior_.robot_side.rotation.normalize();
    prior_.world_side.rotation.normalize();
  }

  static ceres::CostFunction* Create(const UnknownsPrior& prior) {
    return new ceres::AutoDiffCostFunction<UnknownsPriorCost,
                                           kUnknownsTangentSize,
                                           kPoseParameterSize,
                                           kPoseParameterSize>(
        new UnknownsPriorCost(prior));
  }

  template <typename T>
  bool operator()(const T* const robot_side, const T* const world_side,
                  T* residuals) const {
    T d[kUnknownsTangentSize];
    Tangent(prior_.robot_side, RigidFromParameters(robot_side), d);
    Tangent(prior_.world_side, RigidFromParameters(world_side), d + 6);
    for (int i = 0; i < kUnknownsTangentSize; ++i) {
      residuals[i] = T(0.0);
      for (int j = i; j < kUnknownsTangentSize; ++j) {
        residuals[i] += T(prior_.sqrt_information(i, j)) * d[j];
      }
    }
    return true;
  }

 private:
  template <typename T>
  static void Tangent(const Rigid3d& stored, const Rigid3<T>& pose, T* d) {
    const Rigid3<T> s = stored.Cast<T>();
    const Vector3<T> w = QuaternionLog<T>(s.rotation.conjugate() *
                                          pose.rotation);
    for (int i = 0; i < 3; ++i) {
      d[i] = w[i];
      d[3 + i] = pose.translation[i] - s.translation[i];
    }
  }

  UnknownsPrior prior_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_UNKNOWNS_PRIOR_H_
