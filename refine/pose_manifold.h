// A right-perturbation manifold for rigid transforms, so that Ceres' tangent
// space *is* the covariance tangent of formats.md and no conversion is needed.
//
// Parameter layout of a pose block, 7 doubles:
//   [qx qy qz qw tx ty tz]
// i.e. the unit quaternion in Eigen's storage order [x y z w] followed by the
// translation in metres. Rigid3ToParameters / RigidFromParameters are the only
// places that pack and unpack this layout.
//
// Tangent, 6 doubles: [rx ry rz tx ty tz] with
//   R <- R * Exp([rx ry rz])   (rotation vector, radians, applied on the right)
//   t <- t + [tx ty tz]        (metres)
// Unlike ceres::EigenQuaternionManifold (left perturbation, rotating by twice
// the tangent's norm), a covariance taken in this tangent is directly the one
// result.yaml reports: no factor 2, no R^T ... R conjugation.
#ifndef HANDEYE_REFINE_POSE_MANIFOLD_H_
#define HANDEYE_REFINE_POSE_MANIFOLD_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/manifold.h>

#include "core/pose_error.h"  // PoseTangentError: Minus of two poses
#include "core/rigid3.h"
#include "core/rotation.h"

namespace handeye {

inline constexpr int kPoseParameterSize = 7;
inline constexpr int kPoseTangentSize = 6;

// Packs a pose into the 7-double layout above (the quaternion is normalised).
inline void Rigid3ToParameters(const Rigid3d& pose, double* parameters) {
  const Eigen::Quaterniond q = pose.rotation.normalized();
  parameters[0] = q.x();
  parameters[1] = q.y();
  parameters[2] = q.z();
  parameters[3] = q.w();
  parameters[4] = pose.translation.x();
  parameters[5] = pose.translation.y();
  parameters[6] = pose.translation.z();
}

// Unpacks the 7-double layout; templated so cost functors can use it on Jets.
template <typename T>
Rigid3<T> RigidFromParameters(const T* parameters) {
  // Eigen's (w, x, y, z) constructor; storage stays [x y z w].
  return Rigid3<T>(Eigen::Quaternion<T>(parameters[3], parameters[0],
                                        parameters[1], parameters[2]),
                   Vector3<T>(parameters[4], parameters[5], parameters[6]));
}

inline Rigid3d ParametersToRigid3(const double* parameters) {
  Rigid3d pose = RigidFromParameters<double>(parameters);
  pose.rotation.normalize();
  return pose;
}

// With Exp = QuaternionExp and Log = QuaternionLog of core/rotation.h:
// Plus(x, d)  = [q * Exp(d.head<3>()), t + d.tail<3>()]
// Minus(y, x) = [Log(q_x^-1 * q_y), t_y - t_x]
// PlusJacobian and MinusJacobian are evaluated at d = 0 / y = x, where
// MinusJacobian * PlusJacobian = I_6.
class RigidRightManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseParameterSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override;
  // 7 x 6, row-major.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  // 6 x 7, row-major.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_POSE_MANIFOLD_H_
