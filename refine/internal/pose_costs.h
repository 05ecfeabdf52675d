// Cost functors on whole poses (no corners): a measured camera_from_target
// of pose-only samples, and the priors of the robot-noise nuisances (a freed
// base_from_flange, per-view joint corrections). Residuals in the
// right-perturbation tangent of refine/pose_manifold.h (radians, metres).
// Included by refine/internal/cost_functions.h.
#ifndef HANDEYE_REFINE_INTERNAL_POSE_COSTS_H_
#define HANDEYE_REFINE_INTERNAL_POSE_COSTS_H_

#include <Eigen/Core>
#include <ceres/autodiff_cost_function.h>
#include <glog/logging.h>

#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/rotation.h"
#include "refine/pose_manifold.h"

namespace handeye {

namespace internal {

// The 6 residuals of a pose against a measured one in the right-perturbation
// tangent: [Log(R_meas^T R) * inv_sigma_rotation,
// (t - t_meas) * inv_sigma_translation] (radians, metres).
template <typename T>
void PoseResidual(const Rigid3d& measured_pose,
                  const Rigid3<T>& pose,
                  double inv_sigma_rotation,
                  double inv_sigma_translation,
                  T* residuals) {
  const Rigid3<T> measured = measured_pose.Cast<T>();
  const Vector3<T> w =
      QuaternionLog<T>(measured.rotation.conjugate() * pose.rotation);
  for (int i = 0; i < 3; ++i) {
    residuals[i] = w[i] * T(inv_sigma_rotation);
    residuals[3 + i] = (pose.translation[i] - measured.translation[i]) *
                       T(inv_sigma_translation);
  }
}

}  // namespace internal

// A measured camera_from_target (pose-only samples), 6 residuals:
//   [Log(R_meas^T R_pred) / sigma_rot, (t_pred - t_meas) / sigma_trans]
// in the right-perturbation tangent of formats.md (radians, metres).
// Blocks: robot_side 7, world_side 7, base_from_flange 7.
class PoseObservationCost {
 public:
  PoseObservationCost(Setup setup, const Rigid3d& camera_from_target,
                      double sigma_rotation_rad, double sigma_translation_m)
      : setup_(setup),
        camera_from_target_(camera_from_target),
        inv_sigma_rotation_(1.0 / sigma_rotation_rad),
        inv_sigma_translation_(1.0 / sigma_translation_m) {
    camera_from_target_.rotation.normalize();
  }

  static ceres::CostFunction* Create(Setup setup,
                                     const Rigid3d& camera_from_target,
                                     double sigma_rotation_rad,
                                     double sigma_translation_m) {
    CHECK_GT(sigma_rotation_rad, 0.0);
    CHECK_GT(sigma_translation_m, 0.0);
    return new ceres::AutoDiffCostFunction<PoseObservationCost, 6,
                                           kPoseParameterSize,
                                           kPoseParameterSize,
                                           kPoseParameterSize>(
        new PoseObservationCost(setup, camera_from_target, sigma_rotation_rad,
                                sigma_translation_m));
  }

  template <typename T>
  bool operator()(const T* const robot_side, const T* const world_side,
                  const T* const base_from_flange, T* residuals) const {
    const Rigid3<T> robot = RigidFromParameters(robot_side);
    const Rigid3<T> world = RigidFromParameters(world_side);
    const Rigid3<T> bf = RigidFromParameters(base_from_flange);
    const Rigid3<T> predicted =
        setup_ == Setup::kEyeInHand
            ? robot.Inverse() * bf.Inverse() * world
            : world.Inverse() * bf * robot;
    internal::PoseResidual<T>(camera_from_target_, predicted,
                              inv_sigma_rotation_, inv_sigma_translation_,
                              residuals);
    return true;
  }

 private:
  Setup setup_;
  Rigid3d camera_from_target_;
  double inv_sigma_rotation_;
  double inv_sigma_translation_;
};

// Prior on a per-view joint correction: dq / sigma (radians), N residuals.
template <int kNumJoints>
class JointCorrectionPrior {
 public:
  explicit JointCorrectionPrior(double sigma_rad)
      : inv_sigma_(1.0 / sigma_rad) {}

  static ceres::CostFunction* Create(double sigma_rad) {
    CHECK_GT(sigma_rad, 0.0);
    return new ceres::AutoDiffCostFunction<JointCorrectionPrior, kNumJoints,
                                           kNumJoints>(
        new JointCorrectionPrior(sigma_rad));
  }

  template <typename T>
  bool operator()(const T* const joint_correction, T* residuals) const {
    for (int i = 0; i < kNumJoints; ++i) {
      residuals[i] = joint_correction[i] * T(inv_sigma_);
    }
    return true;
  }

 private:
  double inv_sigma_;
};

// Prior tying a freed base_from_flange block to the measured pose (the
// robot-noise nuisance): [Log(R_meas^T R) / sigma_rot, (t - t_meas) /
// sigma_trans], radians and metres. Block: base_from_flange 7.
class PoseCorrectionPrior {
 public:
  PoseCorrectionPrior(const Rigid3d& measured_base_from_flange,
                      double sigma_rotation_rad, double sigma_translation_m)
      : measured_(measured_base_from_flange),
        inv_sigma_rotation_(1.0 / sigma_rotation_rad),
        inv_sigma_translation_(1.0 / sigma_translation_m) {
    measured_.rotation.normalize();
  }

  static ceres::CostFunction* Create(const Rigid3d& measured_base_from_flange,
                                     double sigma_rotation_rad,
                                     double sigma_translation_m) {
    CHECK_GT(sigma_rotation_rad, 0.0);
    CHECK_GT(sigma_translation_m, 0.0);
    return new ceres::AutoDiffCostFunction<PoseCorrectionPrior, 6,
                                           kPoseParameterSize>(
        new PoseCorrectionPrior(measured_base_from_flange, sigma_rotation_rad,
                                sigma_translation_m));
  }

  template <typename T>
  bool operator()(const T* const base_from_flange, T* residuals) const {
    const Rigid3<T> bf = RigidFromParameters(base_from_flange);
    internal::PoseResidual<T>(measured_, bf, inv_sigma_rotation_,
                              inv_sigma_translation_, residuals);
    return true;
  }

 private:
  Rigid3d measured_;
  double inv_sigma_rotation_;
  double inv_sigma_translation_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_POSE_COSTS_H_
