// The corner residual through the forward kinematics, with the kinematics
// evaluated once per view instead of once per corner.
//
// JointsCornerCost / CorrectedJointsCornerCost (cost_functions.h) are the
// reference: each corner differentiates the whole chain FK(q + dq; DH +
// offsets) with Jets of 56 derivatives, which makes the forward kinematics
// ~95% of a DH or joint-correction refinement, repeated identically for
// every corner of a view. Here the chain rule is split at base_from_flange:
//   * ViewKinematics computes base_from_flange of one view and its 12 x
//     (4N + N) Jacobian with respect to the DH offsets and the view's joint
//     correction, and keeps the last result keyed on the parameter values
//     (so every corner of the view at the same parameter point shares it;
//     a new point, e.g. a trial step, recomputes it).
//   * KinematicCornerCost differentiates the projection with respect to
//     robot_side, world_side, the 12 entries of base_from_flange and, when
//     they are refined, intrinsics and distortion (Jets of 26 or 38), then
//     multiplies by the kinematic Jacobian. Residuals and Jacobians are
//     those of the reference functors (tests/refine/cost_functions_test.cc
//     checks both).
#ifndef HANDEYE_REFINE_KINEMATIC_CORNER_COST_H_
#define HANDEYE_REFINE_KINEMATIC_CORNER_COST_H_

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <ceres/jet.h>
#include <glog/logging.h>

#include "core/kinematics.h"
#include "refine/cost_functions.h"
#include "refine/pose_manifold.h"

namespace handeye {

// base_from_flange = FK(joints + joint_correction; nominal + dh_offsets) of
// one view, as the 12 entries of its top 3 x 4 block in column-major order
// (rotation columns, then translation), with its Jacobian: columns 0..4N-1
// with respect to the DH offsets, 4N..5N-1 to the joint correction.
// Thread-safe; the cache holds the last parameter point evaluated.
template <int kNumJoints>
class ViewKinematics {
 public:
  static constexpr int kDhSize = kDhParametersPerJoint * kNumJoints;
  static constexpr int kDerivatives = kDhSize + kNumJoints;
  using Pose = Eigen::Matrix<double, 12, 1>;
  using Jacobian = Eigen::Matrix<double, 12, kDerivatives>;

  ViewKinematics(std::shared_ptr<const RobotModel> robot,
                 const std::array<double, kNumJoints>& joints)
      : robot_(std::move(robot)), joints_(joints) {
    CHECK(robot_ != nullptr);
    CHECK_EQ(robot_->NumJoints(), kNumJoints);
  }

  // `joint_correction` may be null (zero). `jacobian` may be null.
  void Evaluate(const double* dh_offsets, const double* joint_correction,
                Pose* pose, Jacobian* jacobian) const {
    std::array<double, kDerivatives> key;
    std::copy(dh_offsets, dh_offsets + kDhSize, key.begin());
    for (int i = 0; i < kNumJoints; ++i) {
      key[kDhSize + i] = joint_correction != nullptr ? joint_correction[i] : 0;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const bool hit = valid_ && key == key_;
    if (!hit || (jacobian != nullptr && !has_jacobian_)) {
      Compute(key, jacobian != nullptr);
    }
    *pose = pose_;
    if (jacobian != nullptr) *jacobian = jacobian_;
  }

 private:
  void Compute(const std::array<double, kDerivatives>& key,
               bool with_jacobian) const {
    if (with_jacobian) {
      using Jet = ceres::Jet<double, kDerivatives>;
      Jet dh[kDhSize], q[kNumJoints];
      for (int i = 0; i < kDhSize; ++i) dh[i] = Jet(key[i], i);
      for (int i = 0; i < kNumJoints; ++i) {
        q[i] = Jet(joints_[i] + key[kDhSize + i], kDhSize + i);
      }
      const Matrix4<Jet> m = ForwardKinematicsMatrix<Jet>(*robot_, q, dh);
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 3; ++r) {
          pose_[3 * c + r] = m(r, c).a;
          jacobian_.row(3 * c + r) = m(r, c).v.transpose();
        }
      }
    } else {
      double q[kNumJoints];
      for (int i = 0; i < kNumJoints; ++i) q[i] = joints_[i] + key[kDhSize + i];
      const Matrix4<double> m =
          ForwardKinematicsMatrix<double>(*robot_, q, key.data());
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 3; ++r) pose_[3 * c + r] = m(r, c);
      }
    }
    key_ = key;
    valid_ = true;
    has_jacobian_ = with_jacobian;
  }

  std::shared_ptr<const RobotModel> robot_;
  std::array<double, kNumJoints> joints_;
  mutable std::mutex mutex_;
  mutable bool valid_ = false;
  mutable bool has_jacobian_ = false;
  mutable std::array<double, kDerivatives> key_{};
  mutable Pose pose_ = Pose::Zero();
  mutable Jacobian jacobian_ = Jacobian::Zero();
};

namespace internal {

// The whitened corner residual with base_from_flange given as 12 numbers
// (the layout of ViewKinematics::Pose), differentiated by forward-mode Jets
// with respect to robot_side (7), world_side (7), base_from_flange (12) and,
// when `kWithCamera`, intrinsics (4) and distortion (8): 26 or 38
// derivatives. `d_*` are row-major 2 x size, each may be null.
template <bool kWithCamera>
bool DifferentiateFlangePoseCorner(
    Setup setup, const Eigen::Vector3d& corner_in_target,
    const Eigen::Vector2d& observed_uv, double inv_sigma,
    const double* robot_side, const double* world_side,
    const double* intrinsics, const double* distortion,
    const double* base_from_flange, double* residuals, double* d_robot,
    double* d_world, double* d_intrinsics, double* d_distortion,
    double* d_pose) {
  constexpr int kCamera = kWithCamera ? kIntrinsicsSize + kDistortionSize : 0;
  constexpr int kSize = 2 * kPoseParameterSize + 12 + kCamera;
  using Jet = ceres::Jet<double, kSize>;
  Jet robot[kPoseParameterSize], world[kPoseParameterSize], pose[12];
  Jet camera[kIntrinsicsSize + kDistortionSize];
  for (int i = 0; i < kPoseParameterSize; ++i) {
    robot[i] = Jet(robot_side[i], i);
    world[i] = Jet(world_side[i], kPoseParameterSize + i);
  }
  for (int i = 0; i < 12; ++i) {
    pose[i] = Jet(base_from_flange[i], 2 * kPoseParameterSize + i);
  }
  for (int i = 0; i < kIntrinsicsSize + kDistortionSize; ++i) {
    const double v = i < kIntrinsicsSize ? intrinsics[i]
                                         : distortion[i - kIntrinsicsSize];
    camera[i] = kWithCamera ? Jet(v, 2 * kPoseParameterSize + 12 + i) : Jet(v);
  }
  const Eigen::Map<const Eigen::Matrix<Jet, 3, 4>> m(pose);
  Jet r[2];
  if (!CornerResidual<Jet>(setup, robot, world, m.template block<3, 3>(0, 0),
                           m.col(3), camera, camera + kIntrinsicsSize,
                           corner_in_target, observed_uv, inv_sigma, r)) {
    return false;
  }
  for (int k = 0; k < 2; ++k) {
    residuals[k] = r[k].a;
    const auto copy = [&](double* out, int first, int size) {
      if (out == nullptr) return;
      for (int i = 0; i < size; ++i) out[k * size + i] = r[k].v[first + i];
    };
    copy(d_robot, 0, kPoseParameterSize);
    copy(d_world, kPoseParameterSize, kPoseParameterSize);
    copy(d_pose, 2 * kPoseParameterSize, 12);
    if (kWithCamera) {
      copy(d_intrinsics, 2 * kPoseParameterSize + 12, kIntrinsicsSize);
      copy(d_distortion, 2 * kPoseParameterSize + 12 + kIntrinsicsSize,
           kDistortionSize);
    }
  }
  return true;
}

}  // namespace internal

// The corner residual of JointsCornerCost (with_correction false; blocks
// robot_side 7, world_side 7, intrinsics 4, distortion 8, dh_offsets 4N) or
// CorrectedJointsCornerCost (with_correction true; + joint_correction N),
// sharing the view's kinematics. Residuals: 2, whitened by pixel_sigma.
template <int kNumJoints>
class KinematicCornerCost : public ceres::CostFunction {
 public:
  using Kinematics = ViewKinematics<kNumJoints>;
  static constexpr int kDhSize = Kinematics::kDhSize;

  KinematicCornerCost(Setup setup, std::shared_ptr<const Kinematics> view,
                      bool with_correction,
                      const Eigen::Vector3d& corner_in_target,
                      const Eigen::Vector2d& observed_uv, double pixel_sigma)
      : view_(std::move(view)),
        with_correction_(with_correction),
        setup_(setup),
        corner_in_target_(corner_in_target),
        observed_uv_(observed_uv),
        inv_sigma_(1.0 / pixel_sigma) {
    CHECK(view_ != nullptr);
    CHECK_GT(pixel_sigma, 0.0);
    set_num_residuals(2);
    std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
    *sizes = {kPoseParameterSize, kPoseParameterSize, kIntrinsicsSize,
              kDistortionSize, kDhSize};
    if (with_correction_) sizes->push_back(kNumJoints);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* correction = with_correction_ ? parameters[5] : nullptr;
    const bool kinematic_jacobian =
        jacobians != nullptr &&
        (jacobians[4] != nullptr ||
         (with_correction_ && jacobians[5] != nullptr));
    typename Kinematics::Pose pose;
    typename Kinematics::Jacobian kinematics;
    view_->Evaluate(parameters[4], correction, &pose,
                    kinematic_jacobian ? &kinematics : nullptr);
    if (jacobians == nullptr) {
      const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 4>>(
                                    pose.data())
                                    .template block<3, 3>(0, 0);
      const Eigen::Vector3d t(pose[9], pose[10], pose[11]);
      return internal::CornerResidual<double>(
          setup_, parameters[0], parameters[1], r, t, parameters[2],
          parameters[3], corner_in_target_, observed_uv_, inv_sigma_,
          residuals);
    }
    // The camera's 12 derivatives only when it is refined (otherwise its
    // blocks are constant and Ceres asks for no Jacobian of them).
    Eigen::Matrix<double, 2, 12, Eigen::RowMajor> d_pose;
    double* d_pose_ptr = kinematic_jacobian ? d_pose.data() : nullptr;
    const bool ok =
        jacobians[2] != nullptr || jacobians[3] != nullptr
            ? internal::DifferentiateFlangePoseCorner<true>(
                  setup_, corner_in_target_, observed_uv_, inv_sigma_,
                  parameters[0], parameters[1], parameters[2], parameters[3],
                  pose.data(), residuals, jacobians[0], jacobians[1],
                  jacobians[2], jacobians[3], d_pose_ptr)
            : internal::DifferentiateFlangePoseCorner<false>(
                  setup_, corner_in_target_, observed_uv_, inv_sigma_,
                  parameters[0], parameters[1], parameters[2], parameters[3],
                  pose.data(), residuals, jacobians[0], jacobians[1], nullptr,
                  nullptr, d_pose_ptr);
    if (!ok) return false;
    if (!kinematic_jacobian) return true;
    const Eigen::Matrix<double, 2, Kinematics::kDerivatives> chain =
        d_pose * kinematics;
    if (jacobians[4] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, kDhSize, Eigen::RowMajor>> d_dh(
          jacobians[4]);
      d_dh = chain.template leftCols<kDhSize>();
    }
    if (with_correction_ && jacobians[5] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, kNumJoints, Eigen::RowMajor>>
          d_correction(jacobians[5]);
      d_correction = chain.template rightCols<kNumJoints>();
    }
    return true;
  }

 private:
  std::shared_ptr<const Kinematics> view_;
  bool with_correction_;
  Setup setup_;
  Eigen::Vector3d corner_in_target_;
  Eigen::Vector2d observed_uv_;
  double inv_sigma_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_KINEMATIC_CORNER_COST_H_
