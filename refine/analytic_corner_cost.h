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

// The corner in the camera frame through robot_side (7), world_side (7)
// and a base_from_flange given as rotation r_bf and translation t_bf, and,
// when `d` is not null, its derivatives: d/dq (3 x 4) and d/dt (3 x 3) of
// each side and, when `with_flange`, d/d r_bf (3 x 9, column k = entry
// (k % 3, k / 3), the column-major layout of ViewKinematics::Pose) and
// d/d t_bf (3 x 3). The chain is differentiated exactly as it is evaluated.
struct CornerInCameraJacobian {
  Eigen::Matrix<double, 3, 4> dq_r, dq_w;
  Eigen::Matrix3d dt_r, dt_w;
  Eigen::Matrix<double, 3, 9> d_rotation;
  Eigen::Matrix3d d_translation;
};

inline Eigen::Vector3d CornerInCamera(Setup setup, const double* robot,
                                      const double* world,
                                      const Eigen::Matrix3d& r_bf,
                                      const Eigen::Vector3d& t_bf,
                                      const Eigen::Vector3d& p,
                                      bool with_flange,
                                      CornerInCameraJacobian* d) {
  const Eigen::Vector3d u_r(robot[0], robot[1], robot[2]);
  const Eigen::Vector3d t_r(robot[4], robot[5], robot[6]);
  const Eigen::Vector3d u_w(world[0], world[1], world[2]);
  const Eigen::Vector3d t_w(world[4], world[5], world[6]);
  const double w_r = robot[3], w_w = world[3];
  if (setup == Setup::kEyeInHand) {
    // robot = flange_from_camera, world = base_from_target:
    // camera = conj(q_r) * (R_bf^T (q_w * p + t_w - t_bf) - t_r).
    const Eigen::Vector3d s =
        QuaternionProductMatrix(u_w, w_w) * p + t_w - t_bf;
    const Eigen::Vector3d v = r_bf.transpose() * s - t_r;
    const Eigen::Matrix3d m_r = QuaternionProductMatrix(-u_r, w_r);
    if (d != nullptr) {
      d->dq_r = ConjugateProductJacobian(u_r, w_r, v);
      d->dt_r = -m_r;
      d->dt_w = m_r * r_bf.transpose();
      d->dq_w = d->dt_w * QuaternionProductJacobian(u_w, w_w, p);
      if (with_flange) {
        // (R^T s)_c = sum_r R(r, c) s_r.
        for (int c = 0; c < 3; ++c) {
          for (int r = 0; r < 3; ++r) {
            d->d_rotation.col(3 * c + r) = m_r.col(c) * s[r];
          }
        }
        d->d_translation = -d->dt_w;
      }
    }
    return m_r * v;
  }
  // robot = flange_from_target, world = base_from_camera:
  // camera = conj(q_w) * (R_bf (q_r * p + t_r) + t_bf - t_w).
  const Eigen::Vector3d a = QuaternionProductMatrix(u_r, w_r) * p + t_r;
  const Eigen::Vector3d v = r_bf * a + t_bf - t_w;
  const Eigen::Matrix3d m_w = QuaternionProductMatrix(-u_w, w_w);
  if (d != nullptr) {
    d->dq_w = ConjugateProductJacobian(u_w, w_w, v);
    d->dt_w = -m_w;
    d->dt_r = m_w * r_bf;
    d->dq_r = d->dt_r * QuaternionProductJacobian(u_r, w_r, p);
    if (with_flange) {
      // (R a)_r = sum_c R(r, c) a_c.
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
          d->d_rotation.col(3 * c + r) = m_w.col(r) * a[c];
        }
      }
      d->d_translation = m_w;
    }
  }
  return m_w * v;
}

// The whitened residual of the corner at `in_camera` through the camera
// (intrinsics 4, distortion 8, fixed) and, when `d_uv` is not null, its
// derivative with respect to in_camera (2 x 3, by Jets of 3). False behind
// the camera.
inline bool ProjectCorner(const double* intrinsics, const double* distortion,
                          const Eigen::Vector3d& in_camera,
                          const ObservedCorner& corner, double* residuals,
                          Eigen::Matrix<double, 2, 3>* d_uv) {
  if (d_uv == nullptr) {
    double uv[2];
    if (!ProjectPoint<double>(intrinsics, distortion, in_camera, uv)) {
      return false;
    }
    residuals[0] = (uv[0] - corner.observed_uv.x()) * corner.inv_sigma;
    residuals[1] = (uv[1] - corner.observed_uv.y()) * corner.inv_sigma;
    return true;
  }
  using Jet = ceres::Jet<double, 3>;
  Jet k[kIntrinsicsSize], dist[kDistortionSize];
  for (int i = 0; i < kIntrinsicsSize; ++i) k[i] = Jet(intrinsics[i]);
  for (int i = 0; i < kDistortionSize; ++i) dist[i] = Jet(distortion[i]);
  const Vector3<Jet> point(Jet(in_camera.x(), 0), Jet(in_camera.y(), 1),
                           Jet(in_camera.z(), 2));
  Jet uv[2];
  if (!ProjectPoint<Jet>(k, dist, point, uv)) return false;
  residuals[0] = (uv[0].a - corner.observed_uv.x()) * corner.inv_sigma;
  residuals[1] = (uv[1].a - corner.observed_uv.y()) * corner.inv_sigma;
  d_uv->row(0) = uv[0].v.transpose() * corner.inv_sigma;
  d_uv->row(1) = uv[1].v.transpose() * corner.inv_sigma;
  return true;
}

// d(residual) / d(pose block, 7 ambient) = d_uv * [dq dt], row-major 2 x 7.
inline void WritePoseJacobian(const Eigen::Matrix<double, 2, 3>& d_uv,
                              const Eigen::Matrix<double, 3, 4>& dq,
                              const Eigen::Matrix3d& dt, double* out) {
  if (out == nullptr) return;
  Eigen::Map<Eigen::Matrix<double, 2, kPoseParameterSize, Eigen::RowMajor>> j(
      out);
  j.leftCols<4>() = d_uv * dq;
  j.rightCols<3>() = d_uv * dt;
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
    if (jacobians == nullptr) {
      const Eigen::Vector3d in_camera = internal::CornerInCamera(
          corner_.setup, parameters[0], parameters[1], fixed_.r_bf,
          fixed_.t_bf, corner_.corner_in_target, false, nullptr);
      return internal::ProjectCorner(fixed_.intrinsics, fixed_.distortion,
                                     in_camera, corner_, residuals, nullptr);
    }
    internal::CornerInCameraJacobian d;
    const Eigen::Vector3d in_camera = internal::CornerInCamera(
        corner_.setup, parameters[0], parameters[1], fixed_.r_bf, fixed_.t_bf,
        corner_.corner_in_target, false, &d);
    Eigen::Matrix<double, 2, 3> d_uv;
    if (!internal::ProjectCorner(fixed_.intrinsics, fixed_.distortion,
                                 in_camera, corner_, residuals, &d_uv)) {
      return false;
    }
    internal::WritePoseJacobian(d_uv, d.dq_r, d.dt_r, jacobians[0]);
    internal::WritePoseJacobian(d_uv, d.dq_w, d.dt_w, jacobians[1]);
    return true;
  }

 private:
  internal::ObservedCorner corner_;
  internal::FixedRobotAndCamera fixed_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_ANALYTIC_CORNER_COST_H_
