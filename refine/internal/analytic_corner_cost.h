// FixedCameraCornerCost (cost_functions.h) with hand-derived Jacobians: the
// common case of a refinement (robot poses as measured, intrinsics known),
// where the Jets of the autodiff functor were ~60% of the solve time.
//
// Same residual, same ambient Jacobians (2 x 7 per pose block, before
// Ceres applies RigidRightManifold's PlusJacobian): the chain is
// differentiated exactly as it is evaluated, with Eigen's quaternion-vector
// product q * v = v + 2 w (u x v) + 2 u x (u x v) (q = [u, w], valid for any
// q, not only unit ones) and the pinhole + distortion projection
// differentiated by hand too (ProjectCorner).
// tests/refine/cost_functions_test.cc checks it against the autodiff
// functor and by GradientChecker.
#ifndef HANDEYE_REFINE_INTERNAL_ANALYTIC_CORNER_COST_H_
#define HANDEYE_REFINE_INTERNAL_ANALYTIC_CORNER_COST_H_

#include <algorithm>
#include <vector>

#include <Eigen/Core>
#include <ceres/jet.h>
#include <ceres/sized_cost_function.h>
#include <glog/logging.h>

#include "core/camera.h"
#include "core/camera_jacobian.h"
#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/rotation.h"
#include "refine/internal/cost_functions.h"
#include "refine/pose_manifold.h"

namespace handeye {

namespace internal {

// The linear map v -> q * v of Eigen's formula, q = [u, w]:
// I + 2 w Hat(u) + 2 Hat(u)^2, written out entry by entry (each entry of
// Hat(u)^2 is one product, or the negated sum of two squares on the
// diagonal, so the numbers are those of the matrix expression).
inline Eigen::Matrix3d QuaternionProductMatrix(const Eigen::Vector3d& u,
                                               double w) {
  const double c = 2.0 * w;
  const double x = u.x(), y = u.y(), z = u.z();
  const double xy = 2.0 * (x * y), xz = 2.0 * (x * z), yz = 2.0 * (y * z);
  Eigen::Matrix3d m;
  m << 1.0 - 2.0 * (z * z + y * y), -(c * z) + xy, c * y + xz,
      c * z + xy, 1.0 - 2.0 * (z * z + x * x), -(c * x) + yz,
      -(c * y) + xz, c * x + yz, 1.0 - 2.0 * (y * y + x * x);
  return m;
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

// CornerInCamera's chain at one parameter point: what is the same for
// every corner of a view (the two sides' rotations and their products
// with base_from_flange) is computed once, at construction.
class CornerChain {
 public:
  CornerChain(Setup setup, const double* robot, const double* world,
              const Eigen::Matrix3d& r_bf, const Eigen::Vector3d& t_bf)
      : setup_(setup),
        u_r_(robot[0], robot[1], robot[2]),
        t_r_(robot[4], robot[5], robot[6]),
        u_w_(world[0], world[1], world[2]),
        t_w_(world[4], world[5], world[6]),
        w_r_(robot[3]),
        w_w_(world[3]),
        r_bf_(r_bf),
        t_bf_(t_bf) {
    if (setup_ == Setup::kEyeInHand) {
      // robot = flange_from_camera, world = base_from_target:
      // camera = conj(q_r) * (R_bf^T (q_w * p + t_w - t_bf) - t_r).
      inner_ = QuaternionProductMatrix(u_w_, w_w_);
      outer_ = QuaternionProductMatrix(-u_r_, w_r_);
      dt_inner_ = outer_ * r_bf_.transpose();  // d/dt_w
    } else {
      // robot = flange_from_target, world = base_from_camera:
      // camera = conj(q_w) * (R_bf (q_r * p + t_r) + t_bf - t_w).
      inner_ = QuaternionProductMatrix(u_r_, w_r_);
      outer_ = QuaternionProductMatrix(-u_w_, w_w_);
      dt_inner_ = outer_ * r_bf_;  // d/dt_r
    }
  }

  // The corner `p` (target frame) in the camera frame and, when `d` is not
  // null, CornerInCamera's derivatives.
  Eigen::Vector3d Corner(const Eigen::Vector3d& p, bool with_flange,
                         CornerInCameraJacobian* d) const {
    if (setup_ == Setup::kEyeInHand) {
      const Eigen::Vector3d s = inner_ * p + t_w_ - t_bf_;
      const Eigen::Vector3d v = r_bf_.transpose() * s - t_r_;
      if (d != nullptr) {
        d->dq_r = ConjugateProductJacobian(u_r_, w_r_, v);
        d->dt_r = -outer_;
        d->dt_w = dt_inner_;
        d->dq_w = dt_inner_ * QuaternionProductJacobian(u_w_, w_w_, p);
        if (with_flange) {
          // (R^T s)_c = sum_r R(r, c) s_r.
          for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) {
              d->d_rotation.col(3 * c + r) = outer_.col(c) * s[r];
            }
          }
          d->d_translation = -dt_inner_;
        }
      }
      return outer_ * v;
    }
    const Eigen::Vector3d a = inner_ * p + t_r_;
    const Eigen::Vector3d v = r_bf_ * a + t_bf_ - t_w_;
    if (d != nullptr) {
      d->dq_w = ConjugateProductJacobian(u_w_, w_w_, v);
      d->dt_w = -outer_;
      d->dt_r = dt_inner_;
      d->dq_r = dt_inner_ * QuaternionProductJacobian(u_r_, w_r_, p);
      if (with_flange) {
        // (R a)_r = sum_c R(r, c) a_c.
        for (int c = 0; c < 3; ++c) {
          for (int r = 0; r < 3; ++r) {
            d->d_rotation.col(3 * c + r) = outer_.col(r) * a[c];
          }
        }
        d->d_translation = outer_;
      }
    }
    return outer_ * v;
  }

 private:
  Setup setup_;
  Eigen::Vector3d u_r_, t_r_, u_w_, t_w_;
  double w_r_, w_w_;
  Eigen::Matrix3d r_bf_;
  Eigen::Vector3d t_bf_;
  Eigen::Matrix3d inner_, outer_, dt_inner_;
};

inline Eigen::Vector3d CornerInCamera(Setup setup, const double* robot,
                                      const double* world,
                                      const Eigen::Matrix3d& r_bf,
                                      const Eigen::Vector3d& t_bf,
                                      const Eigen::Vector3d& p,
                                      bool with_flange,
                                      CornerInCameraJacobian* d) {
  return CornerChain(setup, robot, world, r_bf, t_bf)
      .Corner(p, with_flange, d);
}

// The whitened residual of the corner at `in_camera` through the camera
// (intrinsics 4, distortion 8, fixed) and, when `d_uv` is not null, its
// derivative with respect to in_camera (2 x 3): ProjectPoint's pinhole and
// rational + tangential distortion differentiated by hand (the residual is
// ProjectPoint<double>'s). The wide-angle models (corner.model) take
// core/camera_jacobian.h's derivatives. False behind the camera or outside
// the model's valid region.
inline bool ProjectCorner(const double* intrinsics, const double* distortion,
                          const Eigen::Vector3d& in_camera,
                          const ObservedCorner& corner, double* residuals,
                          Eigen::Matrix<double, 2, 3>* d_uv,
                          double* d_intrinsics = nullptr,
                          double* d_distortion = nullptr) {
  double uv[2];
  if (IsWideAngle(corner.model)) {
    ProjectionPointJacobian d_point;
    if (!ProjectWithJacobian(corner.model, intrinsics, distortion, in_camera,
                             uv, d_uv != nullptr ? &d_point : nullptr,
                             d_intrinsics, d_distortion)) {
      return false;
    }
    const double s = corner.inv_sigma;
    residuals[0] = (uv[0] - corner.observed_uv.x()) * s;
    residuals[1] = (uv[1] - corner.observed_uv.y()) * s;
    if (d_uv != nullptr) *d_uv = d_point * s;
    if (d_intrinsics != nullptr) {
      for (int i = 0; i < 2 * kIntrinsicsSize; ++i) d_intrinsics[i] *= s;
    }
    if (d_distortion != nullptr) {
      for (int i = 0; i < 2 * kDistortionSize; ++i) d_distortion[i] *= s;
    }
    return true;
  }
  if (!ProjectPoint<double>(intrinsics, distortion, in_camera, uv)) {
    return false;
  }
  residuals[0] = (uv[0] - corner.observed_uv.x()) * corner.inv_sigma;
  residuals[1] = (uv[1] - corner.observed_uv.y()) * corner.inv_sigma;
  if (d_uv == nullptr && d_intrinsics == nullptr && d_distortion == nullptr) {
    return true;
  }
  const double* k = distortion;  // k1 k2 p1 p2 k3 k4 k5 k6
  const double inv_z = 1.0 / in_camera.z();
  const double x = in_camera.x() * inv_z, y = in_camera.y() * inv_z;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1.0 + k[0] * r2 + k[1] * r4 + k[4] * r6;
  const double den = 1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6;
  const double radial = num / den;
  const double s = corner.inv_sigma;
  if (d_intrinsics != nullptr || d_distortion != nullptr) {
    // Row-major 2 x 4 and 2 x 8 (the blocks' layouts), whitened.
    const double xd = x * radial + 2.0 * k[2] * x * y +
                      k[3] * (r2 + 2.0 * x * x);
    const double yd = y * radial + k[2] * (r2 + 2.0 * y * y) +
                      2.0 * k[3] * x * y;
    if (d_intrinsics != nullptr) {
      const double j[8] = {xd * s, 0.0, s, 0.0, 0.0, yd * s, 0.0, s};
      std::copy(j, j + 8, d_intrinsics);
    }
    if (d_distortion != nullptr) {
      const double fu = intrinsics[0] * s, fv = intrinsics[1] * s;
      // d radial / d(k1 k2 k3) and d(k4 k5 k6).
      const double powers[3] = {r2, r4, r6};
      const int numerator[3] = {0, 1, 4}, denominator[3] = {5, 6, 7};
      for (int i = 0; i < 3; ++i) {
        const double up = powers[i] / den, down = -radial * powers[i] / den;
        d_distortion[numerator[i]] = fu * x * up;
        d_distortion[8 + numerator[i]] = fv * y * up;
        d_distortion[denominator[i]] = fu * x * down;
        d_distortion[8 + denominator[i]] = fv * y * down;
      }
      d_distortion[2] = fu * 2.0 * x * y;
      d_distortion[8 + 2] = fv * (r2 + 2.0 * y * y);
      d_distortion[3] = fu * (r2 + 2.0 * x * x);
      d_distortion[8 + 3] = fv * 2.0 * x * y;
    }
    if (d_uv == nullptr) return true;
  }
  // d radial / d r2.
  const double d_num = k[0] + 2.0 * k[1] * r2 + 3.0 * k[4] * r4;
  const double d_den = k[5] + 2.0 * k[6] * r2 + 3.0 * k[7] * r4;
  const double d_radial = (d_num - radial * d_den) / den;
  // d(xd, yd) / d(x, y).
  const double xx = radial + 2.0 * x * x * d_radial + 2.0 * k[2] * y +
                    6.0 * k[3] * x;
  const double xy = 2.0 * x * y * d_radial + 2.0 * k[2] * x + 2.0 * k[3] * y;
  const double yy = radial + 2.0 * y * y * d_radial + 6.0 * k[2] * y +
                    2.0 * k[3] * x;
  // d(u, v) / d(x, y), whitened; (x, y) = (X / Z, Y / Z).
  const double ux = intrinsics[0] * xx * s, uy = intrinsics[0] * xy * s;
  const double vx = intrinsics[1] * xy * s, vy = intrinsics[1] * yy * s;
  *d_uv << ux * inv_z, uy * inv_z, -(ux * x + uy * y) * inv_z,
      vx * inv_z, vy * inv_z, -(vx * x + vy * y) * inv_z;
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
                                double pixel_sigma,
                                CameraModelType model =
                                    CameraModelType::kOpenCv)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma, model),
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

// Every kept corner of one view as one residual block: residuals 2K (the
// corners' AnalyticFixedCameraCornerCost residuals in order), blocks
// robot_side 7, world_side 7. The chain's per-view part (CornerChain) is
// computed once per evaluation instead of once per corner. Returns false
// when any corner is behind the camera. Without a robust loss only: Ceres
// applies a loss to a block's whole norm.
class ViewFixedCameraCornersCost : public ceres::CostFunction {
 public:
  // `intrinsics` (4) and `distortion` (8) are copied; `corners_in_target`
  // and `observed_uv` pair up.
  ViewFixedCameraCornersCost(Setup setup, const Rigid3d& base_from_flange,
                             const double* intrinsics,
                             const double* distortion,
                             const std::vector<Eigen::Vector3d>& corners_in_target,
                             const std::vector<Eigen::Vector2d>& observed_uv,
                             double pixel_sigma,
                             CameraModelType model = CameraModelType::kOpenCv)
      : setup_(setup), fixed_(base_from_flange, intrinsics, distortion) {
    CHECK_GT(pixel_sigma, 0.0);
    CHECK_EQ(corners_in_target.size(), observed_uv.size());
    CHECK(!corners_in_target.empty());
    for (size_t k = 0; k < corners_in_target.size(); ++k) {
      corners_.emplace_back(setup, corners_in_target[k], observed_uv[k],
                            pixel_sigma, model);
    }
    set_num_residuals(2 * static_cast<int>(corners_.size()));
    *mutable_parameter_block_sizes() = {kPoseParameterSize,
                                        kPoseParameterSize};
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const internal::CornerChain chain(setup_, parameters[0], parameters[1],
                                      fixed_.r_bf, fixed_.t_bf);
    internal::CornerInCameraJacobian d;
    Eigen::Matrix<double, 2, 3> d_uv;
    for (size_t k = 0; k < corners_.size(); ++k) {
      const internal::ObservedCorner& corner = corners_[k];
      double* r = residuals + 2 * k;
      const Eigen::Vector3d in_camera = chain.Corner(
          corner.corner_in_target, false, jacobians != nullptr ? &d : nullptr);
      if (!internal::ProjectCorner(fixed_.intrinsics, fixed_.distortion,
                                   in_camera, corner, r,
                                   jacobians != nullptr ? &d_uv : nullptr)) {
        return false;
      }
      if (jacobians == nullptr) continue;
      const size_t offset = 2 * kPoseParameterSize * k;
      if (jacobians[0] != nullptr) {
        internal::WritePoseJacobian(d_uv, d.dq_r, d.dt_r,
                                    jacobians[0] + offset);
      }
      if (jacobians[1] != nullptr) {
        internal::WritePoseJacobian(d_uv, d.dq_w, d.dt_w,
                                    jacobians[1] + offset);
      }
    }
    return true;
  }

 private:
  Setup setup_;
  internal::FixedRobotAndCamera fixed_;
  std::vector<internal::ObservedCorner> corners_;
};

// PoseCornerCost (cost_functions.h) with hand-derived Jacobians of the
// unknowns, of the view's base_from_flange (a free pose block: the per-view
// pose corrections) and of the intrinsics and distortion (refined, e.g. by
// the camera-model check). Blocks: robot_side 7, world_side 7,
// base_from_flange 7, intrinsics 4, distortion 8. Residuals: 2, whitened
// by pixel_sigma. Returns false behind the camera.
class AnalyticPoseCornerCost
    : public ceres::SizedCostFunction<2, kPoseParameterSize,
                                      kPoseParameterSize, kPoseParameterSize,
                                      kIntrinsicsSize, kDistortionSize> {
 public:
  AnalyticPoseCornerCost(Setup setup, const Eigen::Vector3d& corner_in_target,
                         const Eigen::Vector2d& observed_uv,
                         double pixel_sigma,
                         CameraModelType model = CameraModelType::kOpenCv)
      : corner_(setup, corner_in_target, observed_uv, pixel_sigma, model) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Rigid3d bf = RigidFromParameters(parameters[2]);
    const Eigen::Matrix3d r_bf = bf.RotationMatrix();
    const bool with_flange = jacobians != nullptr && jacobians[2] != nullptr;
    internal::CornerInCameraJacobian d;
    const Eigen::Vector3d in_camera = internal::CornerInCamera(
        corner_.setup, parameters[0], parameters[1], r_bf, bf.translation,
        corner_.corner_in_target, with_flange,
        jacobians != nullptr ? &d : nullptr);
    Eigen::Matrix<double, 2, 3> d_uv;
    if (!internal::ProjectCorner(parameters[3], parameters[4], in_camera,
                                 corner_, residuals,
                                 jacobians != nullptr ? &d_uv : nullptr,
                                 jacobians != nullptr ? jacobians[3] : nullptr,
                                 jacobians != nullptr ? jacobians[4]
                                                      : nullptr)) {
      return false;
    }
    if (jacobians == nullptr) return true;
    internal::WritePoseJacobian(d_uv, d.dq_r, d.dt_r, jacobians[0]);
    internal::WritePoseJacobian(d_uv, d.dq_w, d.dt_w, jacobians[1]);
    if (with_flange) {
      internal::WritePoseJacobian(
          d_uv, d.d_rotation * RotationMatrixJacobian(parameters[2]),
          d.d_translation, jacobians[2]);
    }
    return true;
  }

  // d vec(R) / d[x y z w] (9 x 4, R column-major) of Eigen's
  // Quaternion::toRotationMatrix at the block's quaternion.
  static Eigen::Matrix<double, 9, 4> RotationMatrixJacobian(const double* q) {
    const double x = 2.0 * q[0], y = 2.0 * q[1], z = 2.0 * q[2],
                 w = 2.0 * q[3];
    Eigen::Matrix<double, 9, 4> j;
    j << 0.0, -2.0 * y, -2.0 * z, 0.0,  // R00
        y, x, w, z,                      // R10
        z, -w, x, -y,                    // R20
        y, x, -w, -z,                    // R01
        -2.0 * x, 0.0, -2.0 * z, 0.0,    // R11
        w, z, y, x,                      // R21
        z, w, x, y,                      // R02
        -w, z, y, -x,                    // R12
        -2.0 * x, -2.0 * y, 0.0, 0.0;    // R22
    return j;
  }

 private:
  internal::ObservedCorner corner_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_ANALYTIC_CORNER_COST_H_
