// Rotation utilities: branch-safe matrix -> quaternion, the rotation angle by
// atan2, the SO(3) exponential and logarithm, and re-orthonormalisation.
#ifndef HANDEYE_CORE_ROTATION_H_
#define HANDEYE_CORE_ROTATION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace handeye {

// Shepperd's method: picks the largest of (trace, R00, R11, R22) as the
// pivot, so no branch divides by a small number. Returns a unit quaternion
// whose sign is arbitrary (callers that sum quaternions must align signs).
// `r` is assumed orthonormal (see Orthonormalize).
Eigen::Quaterniond QuaternionFromMatrix(const Eigen::Matrix3d& r);

// Angle of a rotation in [0, pi]:
//   atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2).
// Unlike acos((tr R - 1) / 2), exact to machine precision near 0 and pi.
double RotationAngle(const Eigen::Matrix3d& r);
double RotationAngle(const Eigen::Quaterniond& q);

// Angle of a^T b: the geodesic distance between two rotations, radians.
double RotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// SO(3) exponential of a rotation vector (axis * angle, radians), and its
// inverse (the rotation vector with angle in [0, pi]).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotvec);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r);

// Skew-symmetric matrix: Hat(a) * b = a x b.
Eigen::Matrix3d Hat(const Eigen::Vector3d& a);

// Nearest rotation (Frobenius norm) to `m` by SVD, with det = +1. When
// `deviation` is given, it receives ||m^T m - I||_max, i.e. how far the input
// was from a rotation (0 for an exact rotation). When `det_negative` is
// given it is set if m had a negative determinant (a reflection, which no
// re-orthonormalisation makes a valid input).
Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& m,
                               double* deviation = nullptr,
                               bool* det_negative = nullptr);

}  // namespace handeye

#endif  // HANDEYE_CORE_ROTATION_H_
