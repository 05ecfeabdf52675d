#include "core/dual_quaternion.h"

#include "core/rotation.h"

namespace handeye {

Eigen::Matrix4d QuatLeft(const Eigen::Vector4d& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix4d m;
  m << w, -x, -y, -z,  //
      x, w, -z, y,     //
      y, z, w, -x,     //
      z, -y, x, w;
  return m;
}

Eigen::Matrix4d QuatRight(const Eigen::Vector4d& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix4d m;
  m << w, -x, -y, -z,  //
      x, w, z, -y,     //
      y, -z, w, x,     //
      z, y, -x, w;
  return m;
}

Eigen::Vector4d QuatMultiply(const Eigen::Vector4d& a,
                             const Eigen::Vector4d& b) {
  return QuatLeft(a) * b;
}

Eigen::Vector4d QuatConjugate(const Eigen::Vector4d& q) {
  return Eigen::Vector4d(q[0], -q[1], -q[2], -q[3]);
}

DualQuaternion DualQuaternion::FromRigid(const Rigid3d& transform) {
  const Eigen::Vector4d q =
      QuaternionToWxyz(QuaternionFromMatrix(transform.RotationMatrix()));
  const Eigen::Vector4d t(0.0, transform.translation.x(),
                          transform.translation.y(), transform.translation.z());
  return DualQuaternion(q, 0.5 * QuatMultiply(t, q));
}

Rigid3d DualQuaternion::ToRigid() const {
  const double norm = real.norm();
  const Eigen::Vector4d q = real / norm;
  const Eigen::Vector4d d = dual / norm;
  const Eigen::Vector4d t = 2.0 * QuatMultiply(d, QuatConjugate(q));
  return Rigid3d(WxyzToQuaternion(q), t.tail<3>());
}

DualQuaternion DualQuaternion::operator*(const DualQuaternion& other) const {
  return DualQuaternion(
      QuatMultiply(real, other.real),
      QuatMultiply(real, other.dual) + QuatMultiply(dual, other.real));
}

DualQuaternion DualQuaternion::Conjugate() const {
  return DualQuaternion(QuatConjugate(real), QuatConjugate(dual));
}

Vector8d DualQuaternion::Vector() const {
  Vector8d v;
  v << real, dual;
  return v;
}

Matrix8d DualQuaternion::LeftMatrix() const {
  Matrix8d m = Matrix8d::Zero();
  m.topLeftCorner<4, 4>() = QuatLeft(real);
  m.bottomRightCorner<4, 4>() = QuatLeft(real);
  m.bottomLeftCorner<4, 4>() = QuatLeft(dual);
  return m;
}

Matrix8d DualQuaternion::RightMatrix() const {
  Matrix8d m = Matrix8d::Zero();
  m.topLeftCorner<4, 4>() = QuatRight(real);
  m.bottomRightCorner<4, 4>() = QuatRight(real);
  m.bottomLeftCorner<4, 4>() = QuatRight(dual);
  return m;
}

Matrix8d DualTranspose(const Matrix8d& m) {
  Matrix8d out = Matrix8d::Zero();
  out.topLeftCorner<4, 4>() = m.topLeftCorner<4, 4>().transpose();
  out.bottomRightCorner<4, 4>() = m.topLeftCorner<4, 4>().transpose();
  out.bottomLeftCorner<4, 4>() = m.bottomLeftCorner<4, 4>().transpose();
  return out;
}

}  // namespace handeye
