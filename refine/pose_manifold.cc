#include "refine/pose_manifold.h"

#include <cmath>

#include "core/rotation.h"

namespace handeye {

namespace {

using RowMajor76 = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;
using RowMajor67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

Eigen::Quaterniond QuaternionOf(const double* x) {
  return Eigen::Quaterniond(x[3], x[0], x[1], x[2]);
}

}  // namespace

bool RigidRightManifold::Plus(const double* x, const double* delta,
                              double* x_plus_delta) const {
  const Eigen::Quaterniond q =
      (QuaternionOf(x) *
       QuaternionExp(Eigen::Vector3d(delta[0], delta[1], delta[2])))
          .normalized();
  x_plus_delta[0] = q.x();
  x_plus_delta[1] = q.y();
  x_plus_delta[2] = q.z();
  x_plus_delta[3] = q.w();
  for (int i = 0; i < 3; ++i) x_plus_delta[4 + i] = x[4 + i] + delta[3 + i];
  return true;
}

bool RigidRightManifold::PlusJacobian(const double* x,
                                      double* jacobian) const {
  // d/dw of q * [1, w/2] at w = 0: the vector part is
  // 0.5 (q_w I + [q_v]x) w, the scalar part -0.5 q_v . w.
  Eigen::Map<RowMajor76> j(jacobian);
  j.setZero();
  const Eigen::Vector3d v(x[0], x[1], x[2]);
  const double w = x[3];
  Eigen::Matrix3d hat;
  hat << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  j.block<3, 3>(0, 0) = 0.5 * (w * Eigen::Matrix3d::Identity() + hat);
  j.block<1, 3>(3, 0) = -0.5 * v.transpose();
  j.block<3, 3>(4, 3).setIdentity();
  return true;
}

bool RigidRightManifold::Minus(const double* y, const double* x,
                               double* y_minus_x) const {
  const Eigen::Vector3d w =
      QuaternionLog(QuaternionOf(x).conjugate() * QuaternionOf(y));
  for (int i = 0; i < 3; ++i) {
    y_minus_x[i] = w[i];
    y_minus_x[3 + i] = y[4 + i] - x[4 + i];
  }
  return true;
}

bool RigidRightManifold::MinusJacobian(const double* x,
                                       double* jacobian) const {
  // d/dy of 2 vec(q_x^-1 * q_y) at y = x: the vector part of conj(q) * p is
  // (q_w I - [q_v]x) p_v - p_w q_v.
  Eigen::Map<RowMajor67> j(jacobian);
  j.setZero();
  const Eigen::Vector3d v(x[0], x[1], x[2]);
  const double w = x[3];
  Eigen::Matrix3d hat;
  hat << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  j.block<3, 3>(0, 0) = 2.0 * (w * Eigen::Matrix3d::Identity() - hat);
  j.block<3, 1>(0, 3) = -2.0 * v;
  j.block<3, 3>(3, 4).setIdentity();
  return true;
}

}  // namespace handeye
