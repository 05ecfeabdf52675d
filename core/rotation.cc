#include "core/rotation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace handeye {

Eigen::Quaterniond QuaternionFromMatrix(const Eigen::Matrix3d& r) {
  const double trace = r.trace();
  double w, x, y, z;
  // Pick the pivot with the largest magnitude (Shepperd 1978).
  if (trace >= r(0, 0) && trace >= r(1, 1) && trace >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + trace));
    w = 0.25 * s;
    x = (r(2, 1) - r(1, 2)) / s;
    y = (r(0, 2) - r(2, 0)) / s;
    z = (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double s =
        2.0 * std::sqrt(std::max(0.0, 1.0 + r(0, 0) - r(1, 1) - r(2, 2)));
    w = (r(2, 1) - r(1, 2)) / s;
    x = 0.25 * s;
    y = (r(0, 1) + r(1, 0)) / s;
    z = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) >= r(2, 2)) {
    const double s =
        2.0 * std::sqrt(std::max(0.0, 1.0 + r(1, 1) - r(0, 0) - r(2, 2)));
    w = (r(0, 2) - r(2, 0)) / s;
    x = (r(0, 1) + r(1, 0)) / s;
    y = 0.25 * s;
    z = (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s =
        2.0 * std::sqrt(std::max(0.0, 1.0 + r(2, 2) - r(0, 0) - r(1, 1)));
    w = (r(1, 0) - r(0, 1)) / s;
    x = (r(0, 2) + r(2, 0)) / s;
    y = (r(1, 2) + r(2, 1)) / s;
    z = 0.25 * s;
  }
  Eigen::Quaterniond q(w, x, y, z);
  q.normalize();
  return q;
}

namespace {
Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0),
                         m(1, 0) - m(0, 1));
}
}  // namespace

double RotationAngle(const Eigen::Matrix3d& r) {
  const double s = 0.5 * Vee(r).norm();
  const double c = 0.5 * (r.trace() - 1.0);
  return std::atan2(s, c);
}

double RotationAngle(const Eigen::Quaterniond& q) {
  // 2 * atan2(|v|, |w|) is exact near 0 and independent of the sign of q.
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

double RotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return RotationAngle(Eigen::Matrix3d(a.transpose() * b));
}

Eigen::Matrix3d Hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotvec) {
  const double angle = rotvec.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + Hat(rotvec);
  return Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix();
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r) {
  // Through the quaternion: stable for all angles including pi.
  return QuaternionLog(QuaternionFromMatrix(r));
}

Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& rotvec) {
  const double theta = rotvec.norm();
  // sin(theta/2)/theta, by its Taylor series below 1e-4 rad where the
  // truncation error (theta^4/3840) is far below machine precision.
  const double half_sinc = theta < 1e-4
                               ? 0.5 - theta * theta / 48.0
                               : std::sin(0.5 * theta) / theta;
  const Eigen::Vector3d v = half_sinc * rotvec;
  return Eigen::Quaterniond(std::cos(0.5 * theta), v.x(), v.y(), v.z());
}

Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& m, double* deviation,
                               bool* det_negative) {
  if (deviation != nullptr) {
    *deviation =
        (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  }
  if (det_negative != nullptr) *det_negative = m.determinant() < 0.0;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) {
    d(2, 2) = -1.0;
  }
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace handeye
