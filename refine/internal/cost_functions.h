// Cost functors of the robot-world hand-eye refinement (A_i X = Y B_i).
//
// Parameter blocks (see refine/pose_manifold.h for the pose layout):
//   robot_side   7  flange_from_camera (eye_in_hand) | flange_from_target
//   world_side   7  base_from_target   (eye_in_hand) | base_from_camera
//   base_from_flange 7  a measured robot pose (held constant unless the
//                   robot-noise option frees it, with a PoseCorrectionPrior)
//   intrinsics   4  [fx fy cx cy], pixels
//   distortion   8  the model's coefficients, then zeros (core/camera.h:
//                   opencv k1 k2 p1 p2 k3 k4 k5 k6, kannala_brandt k1..k4,
//                   ...); the model itself is held by each functor
//                   (ObservedCorner::model, default opencv = pinhole when
//                   the coefficients are zero)
//   dh_offsets   4N (da, dalpha, dd, dtheta) per joint, core/kinematics.h
//   joint_correction N  per-view joint reading corrections, radians
//
// The chains (formats.md):
//   eye_in_hand: camera_from_target = (flange_from_camera)^-1
//                                     (base_from_flange_i)^-1 base_from_target
//   eye_to_hand: camera_from_target = (base_from_camera)^-1 base_from_flange_i
//                                     flange_from_target
// Corner residuals are (projected - observed) / pixel_sigma (whitened, so the
// covariance comes out in real units). A corner at or behind the camera makes
// the functor return false, so Ceres rejects the step.
// The costs on whole poses (pose-only samples, the noise priors) are in
// refine/internal/pose_costs.h, included here.
#ifndef HANDEYE_REFINE_INTERNAL_COST_FUNCTIONS_H_
#define HANDEYE_REFINE_INTERNAL_COST_FUNCTIONS_H_

#include <array>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>
#include <glog/logging.h>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "refine/internal/pose_costs.h"
#include "refine/pose_manifold.h"

namespace handeye {

inline constexpr int kIntrinsicsSize = 4;
inline constexpr int kDistortionSize = 8;

namespace internal {

// Projects `corner_in_target` through the chain of `setup`, with the robot
// pose given as base_from_flange = (r_bf, t_bf), and writes the whitened
// residual through the camera `model`. Returns false behind the camera or
// outside the model's valid region.
template <typename T>
bool CornerResidual(Setup setup,
                    CameraModelType model,
                    const T* robot_side,
                    const T* world_side,
                    const Matrix3<T>& r_bf,
                    const Vector3<T>& t_bf,
                    const T* intrinsics,
                    const T* distortion,
                    const Eigen::Vector3d& corner_in_target,
                    const Eigen::Vector2d& observed_uv,
                    double inv_sigma,
                    T* residuals) {
  const Rigid3<T> robot = RigidFromParameters(robot_side);
  const Rigid3<T> world = RigidFromParameters(world_side);
  const Vector3<T> corner = corner_in_target.cast<T>();
  Vector3<T> corner_in_camera;
  if (setup == Setup::kEyeInHand) {
    // robot = flange_from_camera, world = base_from_target.
    const Vector3<T> in_base = world * corner;
    const Vector3<T> in_flange = r_bf.transpose() * (in_base - t_bf);
    corner_in_camera =
        robot.rotation.conjugate() * (in_flange - robot.translation);
  } else {
    // robot = flange_from_target, world = base_from_camera.
    const Vector3<T> in_base = r_bf * (robot * corner) + t_bf;
    corner_in_camera =
        world.rotation.conjugate() * (in_base - world.translation);
  }
  T uv[2];
  if (!ProjectPoint(model, intrinsics, distortion, corner_in_camera, uv)) {
    return false;
  }
  residuals[0] = (uv[0] - T(observed_uv.x())) * T(inv_sigma);
  residuals[1] = (uv[1] - T(observed_uv.y())) * T(inv_sigma);
  return true;
}

// The observation every corner functor holds: the setup, the corner on the
// target, its observed pixel, 1 / pixel_sigma and the camera model;
// Residual() is CornerResidual with them.
struct ObservedCorner {
  ObservedCorner(Setup setup,
             const Eigen::Vector3d& corner_in_target,
             const Eigen::Vector2d& observed_uv,
             double pixel_sigma,
             CameraModelType model = CameraModelType::kOpenCv)
      : setup(setup),
        corner_in_target(corner_in_target),
        observed_uv(observed_uv),
        inv_sigma(1.0 / pixel_sigma),
        model(model) {}

  template <typename T>
  bool Residual(const T* robot_side,
                const T* world_side,
                const Matrix3<T>& r_bf,
                const Vector3<T>& t_bf,
                const T* intrinsics,
                const T* distortion,
                T* residuals) const {
    return CornerResidual<T>(setup,
                             model,
                             robot_side,
                             world_side,
                             r_bf,
                             t_bf,
                             intrinsics,
                             distortion,
                             corner_in_target,
                             observed_uv,
                             inv_sigma,
                             residuals);
  }

  Setup setup;
  Eigen::Vector3d corner_in_target;
  Eigen::Vector2d observed_uv;
  double inv_sigma;
  CameraModelType model;
};

// A measured base_from_flange and a known camera, stored in the functor
// (FixedCameraCornerCost and AnalyticFixedCameraCornerCost).
struct FixedRobotAndCamera {
  // `intrinsics` (4) and `distortion` (8) are copied.
  FixedRobotAndCamera(const Rigid3d& base_from_flange,
                      const double* k,
                      const double* d)
      : r_bf(base_from_flange.rotation.normalized().toRotationMatrix()),
        t_bf(base_from_flange.translation) {
    for (int i = 0; i < kIntrinsicsSize; ++i) intrinsics[i] = k[i];
    for (int i = 0; i < kDistortionSize; ++i) distortion[i] = d[i];
  }

  Eigen::Matrix3d r_bf;
  Eigen::Vector3d t_bf;
  double intrinsics[kIntrinsicsSize];
  double distortion[kDistortionSize];
};

// The robot of variants (b) and (c): base_from_flange = FK(q + dq; nominal DH
// + dh_offsets) for one view's joint readings q. `robot` is shared by all
// views and must have kNumJoints joints.
template <int kNumJoints>
class JointsChain {
 public:
  static constexpr int kDhSize = kDhParametersPerJoint * kNumJoints;

  JointsChain(std::shared_ptr<const RobotModel> robot,
              const std::array<double, kNumJoints>& joints)
      : robot_(std::move(robot)), joints_(joints) {
    CHECK(robot_ != nullptr);
    CHECK_EQ(robot_->NumJoints(), kNumJoints);
  }

  // The corner residual with base_from_flange from the chain;
  // `joint_correction` (dq) may be null (zero).
  template <typename T>
  bool Residual(const ObservedCorner& corner,
                const T* robot_side,
                const T* world_side,
                const T* intrinsics,
                const T* distortion,
                const T* dh_offsets,
                const T* joint_correction,
                T* residuals) const {
    T q[kNumJoints];
    for (int i = 0; i < kNumJoints; ++i) {
      q[i] = T(joints_[i]);
      if (joint_correction != nullptr) q[i] += joint_correction[i];
    }
    const Matrix4<T> bf = ForwardKinematicsMatrix<T>(*robot_, q, dh_offsets);
    return corner.Residual<T>(robot_side,
                              world_side,
                              bf.template block<3, 3>(0, 0),
                              bf.template block<3, 1>(0, 3),
                              intrinsics,
                              distortion,
                              residuals);
  }

 private:
  std::shared_ptr<const RobotModel> robot_;
  std::array<double, kNumJoints> joints_;
};

}  // namespace internal

// Variant (a): base_from_flange is a measured pose, passed as a parameter
// block (constant unless the robot-noise nuisance frees it).
// Blocks: robot_side 7, world_side 7, base_from_flange 7, intrinsics 4,
// distortion 8. Residuals: 2.
class PoseCornerCost {
 public:
  PoseCornerCost(Setup setup,
                 const Eigen::Vector3d& corner_in_target,
                 const Eigen::Vector2d& observed_uv,
                 double pixel_sigma,
                 CameraModelType model = CameraModelType::kOpenCv)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma, model) {}

  static ceres::CostFunction* Create(
      Setup setup, const Eigen::Vector3d& corner_in_target,
      const Eigen::Vector2d& observed_uv, double pixel_sigma,
      CameraModelType model = CameraModelType::kOpenCv) {
    CHECK_GT(pixel_sigma, 0.0);
    return new ceres::AutoDiffCostFunction<PoseCornerCost,
                                           2,
                                           kPoseParameterSize,
                                           kPoseParameterSize,
                                           kPoseParameterSize,
                                           kIntrinsicsSize,
                                           kDistortionSize>(
        new PoseCornerCost(setup, corner_in_target, observed_uv, pixel_sigma,
                           model));
  }

  template <typename T>
  bool operator()(const T* const robot_side, const T* const world_side,
                  const T* const base_from_flange, const T* const intrinsics,
                  const T* const distortion, T* residuals) const {
    const Rigid3<T> bf = RigidFromParameters(base_from_flange);
    return corner_.Residual<T>(robot_side, world_side, bf.RotationMatrix(),
                               bf.translation, intrinsics, distortion,
                               residuals);
  }

 private:
  internal::ObservedCorner corner_;
};

// Variant (a) with everything but the two unknowns held fixed: the
// measured base_from_flange and the camera are stored in the functor, so the
// autodiff carries 14 derivatives instead of 33 (the common case: robot
// poses as measured, intrinsics known). Blocks: robot_side 7, world_side 7.
class FixedCameraCornerCost {
 public:
  FixedCameraCornerCost(Setup setup, const Rigid3d& base_from_flange,
                        const double* intrinsics, const double* distortion,
                        const Eigen::Vector3d& corner_in_target,
                        const Eigen::Vector2d& observed_uv, double pixel_sigma,
                        CameraModelType model = CameraModelType::kOpenCv)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma, model),
        fixed_(base_from_flange, intrinsics, distortion) {}

  // `intrinsics` (4) and `distortion` (8) are copied.
  static ceres::CostFunction* Create(Setup setup,
                                     const Rigid3d& base_from_flange,
                                     const double* intrinsics,
                                     const double* distortion,
                                     const Eigen::Vector3d& corner_in_target,
                                     const Eigen::Vector2d& observed_uv,
                                     double pixel_sigma,
                                     CameraModelType model =
                                         CameraModelType::kOpenCv) {
    CHECK_GT(pixel_sigma, 0.0);
    return new ceres::AutoDiffCostFunction<FixedCameraCornerCost, 2,
                                           kPoseParameterSize,
                                           kPoseParameterSize>(
        new FixedCameraCornerCost(setup, base_from_flange, intrinsics,
                                  distortion, corner_in_target, observed_uv,
                                  pixel_sigma, model));
  }

  template <typename T>
  bool operator()(const T* const robot_side, const T* const world_side,
                  T* residuals) const {
    T intrinsics[kIntrinsicsSize], distortion[kDistortionSize];
    for (int i = 0; i < kIntrinsicsSize; ++i) {
      intrinsics[i] = T(fixed_.intrinsics[i]);
    }
    for (int i = 0; i < kDistortionSize; ++i) {
      distortion[i] = T(fixed_.distortion[i]);
    }
    return corner_.Residual<T>(robot_side, world_side, fixed_.r_bf.cast<T>(),
                               fixed_.t_bf.cast<T>(), intrinsics, distortion,
                               residuals);
  }

 private:
  internal::ObservedCorner corner_;
  internal::FixedRobotAndCamera fixed_;
};

// Variant (b): base_from_flange = FK(q_i; nominal DH + dh_offsets).
// Blocks: robot_side 7, world_side 7, intrinsics 4, distortion 8,
// dh_offsets 4N. Residuals: 2. `robot` is shared by all views and must have
// kNumJoints joints.
template <int kNumJoints>
class JointsCornerCost {
 public:
  static constexpr int kDhSize = internal::JointsChain<kNumJoints>::kDhSize;

  JointsCornerCost(Setup setup, std::shared_ptr<const RobotModel> robot,
                   const std::array<double, kNumJoints>& joints,
                   const Eigen::Vector3d& corner_in_target,
                   const Eigen::Vector2d& observed_uv, double pixel_sigma)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma),
        chain_(std::move(robot), joints) {}

  static ceres::CostFunction* Create(
      Setup setup, std::shared_ptr<const RobotModel> robot,
      const std::array<double, kNumJoints>& joints,
      const Eigen::Vector3d& corner_in_target,
      const Eigen::Vector2d& observed_uv, double pixel_sigma) {
    CHECK_GT(pixel_sigma, 0.0);
    return new ceres::AutoDiffCostFunction<JointsCornerCost, 2,
                                           kPoseParameterSize,
                                           kPoseParameterSize, kIntrinsicsSize,
                                           kDistortionSize, kDhSize>(
        new JointsCornerCost(setup, std::move(robot), joints,
                             corner_in_target, observed_uv, pixel_sigma));
  }

  template <typename T>
  bool operator()(const T* const robot_side, const T* const world_side,
                  const T* const intrinsics, const T* const distortion,
                  const T* const dh_offsets, T* residuals) const {
    return chain_.template Residual<T>(corner_, robot_side, world_side,
                                       intrinsics, distortion, dh_offsets,
                                       nullptr, residuals);
  }

 private:
  internal::ObservedCorner corner_;
  internal::JointsChain<kNumJoints> chain_;
};

// Variant (c): base_from_flange = FK(q_i + dq_i; nominal DH + dh_offsets)
// with a per-view joint correction dq_i (pair it with JointCorrectionPrior).
// Blocks: robot_side 7, world_side 7, intrinsics 4, distortion 8,
// dh_offsets 4N, joint_correction N. Residuals: 2.
template <int kNumJoints>
class CorrectedJointsCornerCost {
 public:
  static constexpr int kDhSize = internal::JointsChain<kNumJoints>::kDhSize;

  CorrectedJointsCornerCost(Setup setup,
                            std::shared_ptr<const RobotModel> robot,
                            const std::array<double, kNumJoints>& joints,
                            const Eigen::Vector3d& corner_in_target,
                            const Eigen::Vector2d& observed_uv,
                            double pixel_sigma)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma),
        chain_(std::move(robot), joints) {}

  static ceres::CostFunction* Create(
      Setup setup, std::shared_ptr<const RobotModel> robot,
      const std::array<double, kNumJoints>& joints,
      const Eigen::Vector3d& corner_in_target,
      const Eigen::Vector2d& observed_uv, double pixel_sigma) {
    CHECK_GT(pixel_sigma, 0.0);
    return new ceres::AutoDiffCostFunction<
        CorrectedJointsCornerCost, 2, kPoseParameterSize, kPoseParameterSize,
        kIntrinsicsSize, kDistortionSize, kDhSize, kNumJoints>(
        new CorrectedJointsCornerCost(setup, std::move(robot), joints,
                                      corner_in_target, observed_uv,
                                      pixel_sigma));
  }

  template <typename T>
  bool operator()(const T* const robot_side, const T* const world_side,
                  const T* const intrinsics, const T* const distortion,
                  const T* const dh_offsets, const T* const joint_correction,
                  T* residuals) const {
    return chain_.template Residual<T>(corner_, robot_side, world_side,
                                       intrinsics, distortion, dh_offsets,
                                       joint_correction, residuals);
  }

 private:
  internal::ObservedCorner corner_;
  internal::JointsChain<kNumJoints> chain_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_COST_FUNCTIONS_H_
