// FixedCameraCornerCost (cost_functions.h) with hand-derived Jacobians: the
// common case of a refinement (robot poses as measured, intrinsics known),
// where the Jets of the autodiff functor were ~60% of the solve time.
//
// Same residual, same ambient Jacobians (2 x 7 per pose block, before
// Ceres applies RigidRightManifold's PlusJacobian): the chain is
// differentiated exactly as it is evaluated, with Eigen's quaternion-vector
// product q * v = v + 2 w (u x v) + 2 u x (u x v) (q = [u, w], valid for any
// q, not only unit ones) and the pinhole + distortion projection
// differentiated with Jets of 3 (the corner in the camera frame only).
// tests/refine/cost_functions_test.cc checks it against the autodiff
// functor and by GradientChecker.
#ifndef HANDEYE_REFINE_ANALYTIC_CORNER_COST_H_
#define HANDEYE_REFINE_ANALYTIC_CORNER_COST_H_

#include <Eigen/Core>
#include <ceres/jet.h>
#include <ceres/sized_cost_function.h>
#include <glog/logging.h>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/rotation.h"
#include "refine/cost_functions.h"
#include "refine/pose_manifold.h"

namespace handeye {

namespace internal {

// The linear map v -> q * v of Eigen's formula, q = [u, w].
inline Eigen::Matrix3d QuaternionProductMatrix(const Eigen::Vector3d& u,
                                               double w) {
  const Eigen::Matrix3d h = Hat(u);
  return Eigen::Matrix3d::Identity() + 2.0 * w * h + 2.0 * h * h;
}

// d(q * v) / d[x y z w] (3 x 4) of the same formula.
inline Eigen::Matrix<double, 3, 4> QuaternionProductJacobian(
    const Eigen::Vector3d& u, double w, const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 3, 4> j;
  // u x (u x v) = u (u.v) - v (u.u).
  j.leftCols<3>() = -2.0 * w * Hat(v) +
                    2.0 * (u * v.transpose() +
                           u.dot(v) * Eigen::Matrix3d::Identity() -
                           2.0 * v * u.transpose());
  j.col(3) = 2.0 * u.cross(v);
  return j;
}

// The same for the conjugate [-u, w]: d(conj(q) * v) / d[x y z w].
inline Eigen::Matrix<double, 3, 4> ConjugateProductJacobian(
    const Eigen::Vector3d& u, double w, const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 3, 4> j = QuaternionProductJacobian(-u, w, v);
  j.leftCols<3>() *= -1.0;
  return j;
}

}  // namespace internal

// Blocks: robot_side 7, world_side 7 (layout of pose_manifold.h).
// Residuals: 2, whitened by pixel_sigma. Returns false behind the camera.
class AnalyticFixedCameraCornerCost
    : public ceres::SizedCostFunction<2, kPoseParameterSize,
                                      kPoseParameterSize> {
 public:
  // `intrinsics` (4) and `distortion` (8) are copied.
  AnalyticFixedCameraCornerCost(Setup setup, const Rigid3d& base_from_flange,
                                const double* intrinsics,
                                const double* distortion,
                                const Eigen::Vector3d& corner_in_target,
                                const Eigen::Vector2d& observed_uv,
                                double pixel_sigma)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma),
        fixed_(base_from_flange, intrinsics, distortion) {
    CHECK_GT(pixel_sigma, 0.0);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* robot = parameters[0];
    const double* world = parameters[1];
    const Eigen::Vector3d u_r(robot[0], robot[1], robot[2]);
    const Eigen::Vector3d t_r(robot[4], robot[5], robot[6]);
    const Eigen::Vector3d u_w(world[0], world[1], world[2]);
    const Eigen::Vector3d t_w(world[4], world[5], world[6]);
    const double w_r = robot[3], w_w = world[3];
    const Eigen::Vector3d& p = corner_.corner_in_target;

    // Corner in the camera, and its derivatives: d/dq (3 x 4), d/dt (3 x 3)
    // for the robot side (r) and the world side (w).
    Eigen::Vector3d in_camera;
    Eigen::Matrix<double, 3, 4> dq_r, dq_w;
    Eigen::Matrix3d dt_r, dt_w;
    const bool derivatives = jacobians != nullptr;
    if (corner_.setup == Setup::kEyeInHand) {
      // robot = flange_from_camera, world = base_from_target:
      // camera = conj(q_r) * (R_bf^T (q_w * p + t_w - t_bf) - t_r).
      const Eigen::Vector3d in_flange =
          fixed_.r_bf.transpose() *
          (internal::QuaternionProductMatrix(u_w, w_w) * p + t_w - fixed_.t_bf);
      const Eigen::Vector3d v = in_flange - t_r;
      const Eigen::Matrix3d m_r = internal::QuaternionProductMatrix(-u_r, w_r);
      in_camera = m_r * v;
      if (derivatives) {
        dq_r = internal::ConjugateProductJacobian(u_r, w_r, v);
        dt_r = -m_r;
        dt_w = m_r * fixed_.r_bf.transpose();
        dq_w = dt_w * internal::QuaternionProductJacobian(u_w, w_w, p);
      }
    } else {
      // robot = flange_from_target, world = base_from_camera:
      // camera = conj(q_w) * (R_bf (q_r * p + t_r) + t_bf - t_w).
      const Eigen::Vector3d in_base =
          fixed_.r_bf *
              (internal::QuaternionProductMatrix(u_r, w_r) * p + t_r) +
          fixed_.t_bf;
      const Eigen::Vector3d v = in_base - t_w;
      const Eigen::Matrix3d m_w = internal::QuaternionProductMatrix(-u_w, w_w);
      in_camera = m_w * v;
      if (derivatives) {
        dq_w = internal::ConjugateProductJacobian(u_w, w_w, v);
        dt_w = -m_w;
        dt_r = m_w * fixed_.r_bf;
        dq_r = dt_r * internal::QuaternionProductJacobian(u_r, w_r, p);
      }
    }

    if (!derivatives) {
      double uv[2];
      if (!ProjectPoint<double>(fixed_.intrinsics, fixed_.distortion, in_camera,
                                uv)) {
        return false;
      }
      residuals[0] = (uv[0] - corner_.observed_uv.x()) * corner_.inv_sigma;
      residuals[1] = (uv[1] - corner_.observed_uv.y()) * corner_.inv_sigma;
      return true;
    }
    using Jet = ceres::Jet<double, 3>;
    Jet intrinsics[kIntrinsicsSize], distortion[kDistortionSize];
    for (int i = 0; i < kIntrinsicsSize; ++i) {
      intrinsics[i] = Jet(fixed_.intrinsics[i]);
    }
    for (int i = 0; i < kDistortionSize; ++i) {
      distortion[i] = Jet(fixed_.distortion[i]);
    }
    const Vector3<Jet> point(Jet(in_camera.x(), 0), Jet(in_camera.y(), 1),
                             Jet(in_camera.z(), 2));
    Jet uv[2];
    if (!ProjectPoint<Jet>(intrinsics, distortion, point, uv)) return false;
    residuals[0] = (uv[0].a - corner_.observed_uv.x()) * corner_.inv_sigma;
    residuals[1] = (uv[1].a - corner_.observed_uv.y()) * corner_.inv_sigma;
    Eigen::Matrix<double, 2, 3> d_uv;
    d_uv.row(0) = uv[0].v.transpose() * corner_.inv_sigma;
    d_uv.row(1) = uv[1].v.transpose() * corner_.inv_sigma;
    const auto write = [&](double* out, const Eigen::Matrix<double, 3, 4>& dq,
                           const Eigen::Matrix3d& dt) {
      if (out == nullptr) return;
      Eigen::Map<Eigen::Matrix<double, 2, kPoseParameterSize, Eigen::RowMajor>>
          j(out);
      j.leftCols<4>() = d_uv * dq;
      j.rightCols<3>() = d_uv * dt;
    };
    write(jacobians[0], dq_r, dt_r);
    write(jacobians[1], dq_w, dt_w);
    return true;
  }

 private:
  internal::ObservedCorner corner_;
  internal::FixedRobotAndCamera fixed_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_ANALYTIC_CORNER_COST_H_
