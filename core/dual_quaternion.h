// Hamilton quaternions as [w x y z] 4-vectors and unit dual quaternions
// (Daniilidis 1999; the paper's eq. 8 and Table 2).
//
//   q o p = QuatLeft(q) p = QuatRight(p) q            (Q_L, Q_R)
//   dual quaternion of (R, t):  q + eps q',  q' = 1/2 [0, t] o q
//   t = 2 vec(q' o q*)
//   (q1 + eps q1')(q2 + eps q2') = q1 q2 + eps (q1 q2' + q1' q2)
#ifndef HANDEYE_CORE_DUAL_QUATERNION_H_
#define HANDEYE_CORE_DUAL_QUATERNION_H_

#include <Eigen/Core>

#include "core/rigid3.h"

namespace handeye {

using Matrix8d = Eigen::Matrix<double, 8, 8>;
using Vector8d = Eigen::Matrix<double, 8, 1>;

// Q_L(q): q o p = Q_L(q) p.
Eigen::Matrix4d QuatLeft(const Eigen::Vector4d& q);
// Q_R(q): p o q = Q_R(q) p.
Eigen::Matrix4d QuatRight(const Eigen::Vector4d& q);
Eigen::Vector4d QuatMultiply(const Eigen::Vector4d& a,
                             const Eigen::Vector4d& b);
Eigen::Vector4d QuatConjugate(const Eigen::Vector4d& q);

struct DualQuaternion {
  Eigen::Vector4d real = Eigen::Vector4d(1, 0, 0, 0);
  Eigen::Vector4d dual = Eigen::Vector4d::Zero();

  DualQuaternion() = default;
  DualQuaternion(const Eigen::Vector4d& r, const Eigen::Vector4d& d)
      : real(r), dual(d) {}

  // The rotation's quaternion comes from the branch-safe conversion; its sign
  // is whatever that conversion gives (align signs before summing).
  static DualQuaternion FromRigid(const Rigid3d& transform);
  // Uses only the rotation part of `real` (normalised) and t = 2 vec(q' q*).
  Rigid3d ToRigid() const;

  DualQuaternion operator*(const DualQuaternion& other) const;
  // q* + eps q'*. For a unit dual quaternion this is the inverse.
  DualQuaternion Conjugate() const;
  DualQuaternion operator-() const { return {-real, -dual}; }

  Vector8d Vector() const;
  // 8x8 dual matrices of Table 2: a b = LeftMatrix(a) b = RightMatrix(b) a,
  // with blocks [[Q(q), 0], [Q(q'), Q(q)]].
  Matrix8d LeftMatrix() const;
  Matrix8d RightMatrix() const;
};

// The dual transpose of an 8x8 dual matrix [[M, 0], [M', M]]:
// [[M^T, 0], [M'^T, M^T]]. Not the plain 8x8 transpose.
Matrix8d DualTranspose(const Matrix8d& m);

}  // namespace handeye

#endif  // HANDEYE_CORE_DUAL_QUATERNION_H_
