// Rotation utilities: branch-safe matrix -> quaternion, the rotation angle by
// atan2, the SO(3) exponential and logarithm (on matrices and on
// quaternions; the one definition the project uses, refine/ included), and
// re-orthonormalisation.
#ifndef HANDEYE_CORE_ROTATION_H_
#define HANDEYE_CORE_ROTATION_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace handeye {

// Degrees per radian and back: the one conversion between the SI inside
// and the degrees of reports and flags.
inline constexpr double kRadToDeg = 180.0 / M_PI;
inline constexpr double kDegToRad = M_PI / 180.0;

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
// inverse (the rotation vector with angle in [0, pi], QuaternionLog of the
// matrix's quaternion).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotvec);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r);

// The same maps on unit quaternions: QuaternionExp(w) =
// [cos(|w|/2), sin(|w|/2) w/|w|] rotates by |w| about w, and QuaternionLog
// is its inverse, choosing the shorter of q and -q (angle in [0, pi]).
Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& rotvec);

// Templated so that cost functors can take it on automatic-differentiation
// scalars (ceres::Jet): only +, -, *, /, <, sqrt and atan2 are used, found by
// argument-dependent lookup. `q` need not be normalised (the log of q and
// of c q, c > 0, are the same). With q = [w, v] and w >= 0,
//   Log(q) = 2 atan2(|v|, w) / |v| * v,
// and below |v| = 1e-10 |q| the factor is its series 2/w (1 - |v|^2 / 3w^2),
// which has no 0/0 at the identity, so derivatives there are exact.
template <typename T>
Eigen::Matrix<T, 3, 1> QuaternionLog(const Eigen::Quaternion<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  Eigen::Quaternion<T> q = q_in.normalized();
  if (q.w() < T(0.0)) q.coeffs() = -q.coeffs();  // the shorter rotation
  const Eigen::Matrix<T, 3, 1> v = q.vec();
  const T s2 = v.squaredNorm();
  T scale;
  if (s2 < T(1e-20)) {
    scale = T(2.0) / q.w() * (T(1.0) - s2 / (T(3.0) * q.w() * q.w()));
  } else {
    const T s = sqrt(s2);
    scale = T(2.0) * atan2(s, q.w()) / s;
  }
  return scale * v;
}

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
