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
//     correction (analytically, any N), and keeps the last result keyed on
//     the parameter values
//     (so every corner of the view at the same parameter point shares it;
//     a new point, e.g. a trial step, recomputes it).
//   * KinematicCornerCost differentiates the projection with respect to
//     robot_side, world_side, the 12 entries of base_from_flange and, when
//     they are refined, intrinsics and distortion (Jets of 38; by hand,
//     analytic_corner_cost.h, when the camera is fixed), then multiplies by
//     the kinematic Jacobian. Residuals and Jacobians are
//     those of the reference functors (tests/refine/cost_functions_test.cc
//     checks both).
#ifndef HANDEYE_REFINE_INTERNAL_KINEMATIC_CORNER_COST_H_
#define HANDEYE_REFINE_INTERNAL_KINEMATIC_CORNER_COST_H_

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
#include "refine/internal/analytic_corner_cost.h"
#include "refine/internal/cost_functions.h"
#include "refine/pose_manifold.h"

namespace handeye {

// base_from_flange = FK(joints + joint_correction; nominal + dh_offsets) of
// one view, as the 12 entries of its top 3 x 4 block in column-major order
// (rotation columns, then translation), with its Jacobian: columns 0..4N-1
// with respect to the DH offsets, 4N..5N-1 to the joint correction. Any
// chain length, revolute and prismatic joints (the analytic Jacobian of
// ForwardKinematicsWithJacobian). Thread-safe; the cache holds the last
// parameter point evaluated.
class ViewKinematics {
 public:
  using Pose = Eigen::Matrix<double, 12, 1>;
  using Jacobian = Eigen::Matrix<double, 12, Eigen::Dynamic>;

  ViewKinematics(std::shared_ptr<const RobotModel> robot,
                 std::vector<double> joints)
      : robot_(std::move(robot)), joints_(std::move(joints)) {
    CHECK(robot_ != nullptr);
    CHECK_EQ(robot_->NumJoints(), static_cast<int>(joints_.size()));
    num_joints_ = robot_->NumJoints();
    dh_size_ = KinematicParametersPerJoint(*robot_) * num_joints_;
    key_.assign(dh_size_ + num_joints_, 0.0);
    jacobian_ = Jacobian::Zero(12, dh_size_ + num_joints_);
  }

  int num_joints() const { return num_joints_; }
  int dh_size() const { return dh_size_; }
  int num_derivatives() const { return dh_size_ + num_joints_; }

  // The pose; `joint_correction` may be null (zero). `with_jacobian`:
  // ChainRule at the same point follows, so the Jacobian is computed along
  // (one pass of the chain).
  void EvaluatePose(const double* dh_offsets, const double* joint_correction,
                    bool with_jacobian, Pose* pose) const {
    std::lock_guard<std::mutex> lock(mutex_);
    Update(dh_offsets, joint_correction, with_jacobian);
    *pose = pose_;
  }

  // The chain rule through the kinematics without copying its Jacobian:
  // `d_pose` (kRows x 12, row-major: a residual's derivative with respect
  // to the 12 pose entries) times the Jacobian's offset columns into
  // `d_dh` (kRows x 4N) and its correction columns into `d_correction`
  // (kRows x N), both row-major, each may be null.
  template <int kRows>
  void ChainRule(const double* dh_offsets, const double* joint_correction,
                 const Eigen::Matrix<double, kRows, 12, Eigen::RowMajor>& d_pose,
                 double* d_dh, double* d_correction) const {
    using RowMajor =
        Eigen::Matrix<double, kRows, Eigen::Dynamic, Eigen::RowMajor>;
    std::lock_guard<std::mutex> lock(mutex_);
    Update(dh_offsets, joint_correction, /*with_jacobian=*/true);
    if (d_dh != nullptr) {
      Eigen::Map<RowMajor>(d_dh, kRows, dh_size_).noalias() =
          d_pose * jacobian_.leftCols(dh_size_);
    }
    if (d_correction != nullptr) {
      Eigen::Map<RowMajor>(d_correction, kRows, num_joints_).noalias() =
          d_pose * jacobian_.rightCols(num_joints_);
    }
  }

 private:
  // Recomputes the cache unless it holds this parameter point (with the
  // Jacobian when asked). Called with the mutex held.
  void Update(const double* dh_offsets, const double* joint_correction,
              bool with_jacobian) const {
    bool hit = valid_ && (has_jacobian_ || !with_jacobian) &&
               std::equal(dh_offsets, dh_offsets + dh_size_, key_.begin());
    for (int i = 0; hit && i < num_joints_; ++i) {
      hit = key_[dh_size_ + i] ==
            (joint_correction != nullptr ? joint_correction[i] : 0.0);
    }
    if (hit) return;
    std::vector<double> key(dh_offsets, dh_offsets + dh_size_);
    key.resize(dh_size_ + num_joints_, 0.0);
    if (joint_correction != nullptr) {
      std::copy(joint_correction, joint_correction + num_joints_,
                key.begin() + dh_size_);
    }
    Compute(key, with_jacobian);
  }

  void Compute(const std::vector<double>& key, bool with_jacobian) const {
    std::vector<double> q(num_joints_);
    for (int i = 0; i < num_joints_; ++i) q[i] = joints_[i] + key[dh_size_ + i];
    Eigen::Matrix4d m;
    std::vector<Eigen::Matrix4d> d_dh, d_q;
    ForwardKinematicsWithJacobian(*robot_, q.data(), key.data(), &m,
                                  with_jacobian ? &d_dh : nullptr,
                                  with_jacobian ? &d_q : nullptr);
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 3; ++r) pose_[3 * c + r] = m(r, c);
    }
    if (with_jacobian) {
      for (int j = 0; j < dh_size_ + num_joints_; ++j) {
        const Eigen::Matrix4d& d =
            j < dh_size_ ? d_dh[j] : d_q[j - dh_size_];
        for (int c = 0; c < 4; ++c) {
          for (int r = 0; r < 3; ++r) jacobian_(3 * c + r, j) = d(r, c);
        }
      }
    }
    key_ = key;
    valid_ = true;
    has_jacobian_ = with_jacobian;
  }

  std::shared_ptr<const RobotModel> robot_;
  std::vector<double> joints_;
  int num_joints_ = 0;
  int dh_size_ = 0;
  mutable std::mutex mutex_;
  mutable bool valid_ = false;
  mutable bool has_jacobian_ = false;
  mutable std::vector<double> key_;
  mutable Pose pose_ = Pose::Zero();
  mutable Jacobian jacobian_;
};

// Prior on a per-view joint correction of any length: dq_i / sigma_i, one
// residual per joint (sigma in radians, or metres for prismatic joints).
class JointCorrectionPriorN : public ceres::CostFunction {
 public:
  explicit JointCorrectionPriorN(std::vector<double> sigmas) {
    for (double s : sigmas) {
      CHECK_GT(s, 0.0);
      inv_sigma_.push_back(1.0 / s);
    }
    set_num_residuals(static_cast<int>(inv_sigma_.size()));
    mutable_parameter_block_sizes()->push_back(
        static_cast<int32_t>(inv_sigma_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = static_cast<int>(inv_sigma_.size());
    for (int i = 0; i < n; ++i) residuals[i] = parameters[0][i] * inv_sigma_[i];
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      std::fill(jacobians[0], jacobians[0] + n * n, 0.0);
      for (int i = 0; i < n; ++i) jacobians[0][i * n + i] = inv_sigma_[i];
    }
    return true;
  }

 private:
  std::vector<double> inv_sigma_;
};

namespace internal {

// The whitened corner residual with base_from_flange given as 12 numbers
// (the layout of ViewKinematics::Pose), differentiated by forward-mode Jets
// with respect to robot_side (7), world_side (7), base_from_flange (12) and,
// when `kWithCamera`, intrinsics (4) and distortion (8): 26 or 38
// derivatives. `d_*` are row-major 2 x size, each may be null.
template <bool kWithCamera>
bool DifferentiateFlangePoseCorner(
    Setup setup, CameraModelType model,
    const Eigen::Vector3d& corner_in_target,
    const Eigen::Vector2d& observed_uv, double inv_sigma,
    const double* robot_side, const double* world_side,
    const double* intrinsics, const double* distortion,
    const double* base_from_flange, double* residuals, double* d_robot,
    double* d_world, double* d_intrinsics, double* d_distortion,
    double* d_pose) {
  if constexpr (!kWithCamera) {
    // The camera fixed: the same chain differentiated by hand
    // (analytic_corner_cost.h), a fraction of the Jets' cost.
    const Eigen::Map<const Eigen::Matrix<double, 3, 4>> m(base_from_flange);
    const Eigen::Matrix3d r_bf = m.block<3, 3>(0, 0);
    const Eigen::Vector3d t_bf = m.col(3);
    ObservedCorner corner(setup, corner_in_target, observed_uv, 1.0, model);
    corner.inv_sigma = inv_sigma;
    CornerInCameraJacobian d;
    const Eigen::Vector3d in_camera =
        CornerInCamera(setup, robot_side, world_side, r_bf, t_bf,
                       corner_in_target, d_pose != nullptr, &d);
    Eigen::Matrix<double, 2, 3> d_uv;
    if (!ProjectCorner(intrinsics, distortion, in_camera, corner, residuals,
                       &d_uv)) {
      return false;
    }
    WritePoseJacobian(d_uv, d.dq_r, d.dt_r, d_robot);
    WritePoseJacobian(d_uv, d.dq_w, d.dt_w, d_world);
    if (d_pose != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, 12, Eigen::RowMajor>> j(d_pose);
      j.leftCols<9>() = d_uv * d.d_rotation;
      j.rightCols<3>() = d_uv * d.d_translation;
    }
    return true;
  }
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
  if (!CornerResidual<Jet>(setup, model, robot, world, m.template block<3, 3>(0, 0),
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
class KinematicCornerCost : public ceres::CostFunction {
 public:
  using Kinematics = ViewKinematics;

  KinematicCornerCost(Setup setup, std::shared_ptr<const Kinematics> view,
                      bool with_correction,
                      const Eigen::Vector3d& corner_in_target,
                      const Eigen::Vector2d& observed_uv, double pixel_sigma,
                      CameraModelType model = CameraModelType::kOpenCv)
      : view_(std::move(view)),
        model_(model),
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
              kDistortionSize, view_->dh_size()};
    if (with_correction_) sizes->push_back(view_->num_joints());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* correction = with_correction_ ? parameters[5] : nullptr;
    const bool kinematic_jacobian =
        jacobians != nullptr &&
        (jacobians[4] != nullptr ||
         (with_correction_ && jacobians[5] != nullptr));
    Kinematics::Pose pose;
    view_->EvaluatePose(parameters[4], correction, kinematic_jacobian, &pose);
    if (jacobians == nullptr) {
      const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 4>>(
                                    pose.data())
                                    .template block<3, 3>(0, 0);
      const Eigen::Vector3d t(pose[9], pose[10], pose[11]);
      return internal::CornerResidual<double>(
          setup_, model_, parameters[0], parameters[1], r, t, parameters[2],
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
                  setup_, model_, corner_in_target_, observed_uv_, inv_sigma_,
                  parameters[0], parameters[1], parameters[2], parameters[3],
                  pose.data(), residuals, jacobians[0], jacobians[1],
                  jacobians[2], jacobians[3], d_pose_ptr)
            : internal::DifferentiateFlangePoseCorner<false>(
                  setup_, model_, corner_in_target_, observed_uv_, inv_sigma_,
                  parameters[0], parameters[1], parameters[2], parameters[3],
                  pose.data(), residuals, jacobians[0], jacobians[1], nullptr,
                  nullptr, d_pose_ptr);
    if (!ok) return false;
    if (!kinematic_jacobian) return true;
    // Only the blocks asked for (the offsets are constant unless refined).
    view_->ChainRule<2>(parameters[4], correction, d_pose, jacobians[4],
                        with_correction_ ? jacobians[5] : nullptr);
    return true;
  }

 private:
  std::shared_ptr<const Kinematics> view_;
  CameraModelType model_;
  bool with_correction_;
  Setup setup_;
  Eigen::Vector3d corner_in_target_;
  Eigen::Vector2d observed_uv_;
  double inv_sigma_;
};

// PoseObservationCost (a measured camera_from_target, 6 residuals) with
// base_from_flange through the view's kinematics, for pose-only samples
// with joints (e.g. a positioner carrying the target past a fixed camera).
// Blocks: robot_side 7, world_side 7, dh_offsets 4N (+ joint_correction N
// when with_correction).
class KinematicPoseCost : public ceres::CostFunction {
 public:
  KinematicPoseCost(Setup setup, std::shared_ptr<const ViewKinematics> view,
                    bool with_correction, const Rigid3d& camera_from_target,
                    double sigma_rotation_rad, double sigma_translation_m)
      : view_(std::move(view)),
        with_correction_(with_correction),
        observation_(setup, camera_from_target, sigma_rotation_rad,
                     sigma_translation_m) {
    CHECK(view_ != nullptr);
    set_num_residuals(6);
    std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
    *sizes = {kPoseParameterSize, kPoseParameterSize, view_->dh_size()};
    if (with_correction_) sizes->push_back(view_->num_joints());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    constexpr int kSize = 2 * kPoseParameterSize + 12;
    using Jet = ceres::Jet<double, kSize>;
    const double* correction = with_correction_ ? parameters[3] : nullptr;
    const bool kinematic_jacobian =
        jacobians != nullptr &&
        (jacobians[2] != nullptr ||
         (with_correction_ && jacobians[3] != nullptr));
    ViewKinematics::Pose pose;
    view_->EvaluatePose(parameters[2], correction, kinematic_jacobian, &pose);
    Jet robot[kPoseParameterSize], world[kPoseParameterSize], m[12];
    for (int i = 0; i < kPoseParameterSize; ++i) {
      robot[i] = Jet(parameters[0][i], i);
      world[i] = Jet(parameters[1][i], kPoseParameterSize + i);
    }
    for (int i = 0; i < 12; ++i) {
      m[i] = Jet(pose[i], 2 * kPoseParameterSize + i);
    }
    const Eigen::Map<const Eigen::Matrix<Jet, 3, 4>> bf(m);
    const Eigen::Quaternion<Jet> q(Eigen::Matrix<Jet, 3, 3>(bf.leftCols(3)));
    const Jet packed[kPoseParameterSize] = {q.x(), q.y(), q.z(), q.w(),
                                            bf(0, 3), bf(1, 3), bf(2, 3)};
    Jet r[6];
    if (!observation_(robot, world, packed, r)) return false;
    for (int k = 0; k < 6; ++k) residuals[k] = r[k].a;
    if (jacobians == nullptr) return true;
    Eigen::Matrix<double, 6, 12, Eigen::RowMajor> d_pose;
    for (int k = 0; k < 6; ++k) {
      for (int i = 0; i < kPoseParameterSize; ++i) {
        if (jacobians[0] != nullptr) {
          jacobians[0][k * kPoseParameterSize + i] = r[k].v[i];
        }
        if (jacobians[1] != nullptr) {
          jacobians[1][k * kPoseParameterSize + i] =
              r[k].v[kPoseParameterSize + i];
        }
      }
      for (int i = 0; i < 12; ++i) {
        d_pose(k, i) = r[k].v[2 * kPoseParameterSize + i];
      }
    }
    if (!kinematic_jacobian) return true;
    view_->ChainRule<6>(parameters[2], correction, d_pose, jacobians[2],
                        with_correction_ ? jacobians[3] : nullptr);
    return true;
  }

 private:
  std::shared_ptr<const ViewKinematics> view_;
  bool with_correction_;
  PoseObservationCost observation_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_KINEMATIC_CORNER_COST_H_
