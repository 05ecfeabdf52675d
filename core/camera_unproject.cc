#include "core/camera_unproject.h"

#include <cmath>

#include "core/camera_jacobian.h"

namespace handeye {
namespace {

// Inverts OpenCV's radial-tangential distortion of a normalised point
// ((xd, yd) -> (x, y), d the 8-entry block) by Newton's method from (xd,
// yd). False when it does not converge or lands where the model folds.
bool UndistortRadTan(const double* d, double xd, double yd, double* x,
                     double* y) {
  const double unit[4] = {1.0, 1.0, 0.0, 0.0};
  double px = xd, py = yd;
  for (int iteration = 0; iteration < 50; ++iteration) {
    double uv[2];
    ProjectionPointJacobian j;
    if (!ProjectWithJacobian(CameraModelType::kOpenCv, unit, d,
                             Eigen::Vector3d(px, py, 1.0), uv, &j, nullptr,
                             nullptr)) {
      return false;
    }
    const double rx = uv[0] - xd, ry = uv[1] - yd;
    const double det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
    if (!(det > 1e-12)) return false;
    if (rx * rx + ry * ry < 1e-26) {
      *x = px;
      *y = py;
      return true;
    }
    px -= (j(1, 1) * rx - j(0, 1) * ry) / det;
    py -= (-j(1, 0) * rx + j(0, 0) * ry) / det;
    if (!std::isfinite(px) || !std::isfinite(py)) return false;
  }
  return false;
}

// theta with theta (1 + k1 theta^2 + ... + k4 theta^8) = theta_d, on the
// increasing branch.
bool SolveTheta(const double* k, double theta_d, double* theta) {
  double t = theta_d;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double t2 = t * t;
    const double f =
        t * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])))) -
        theta_d;
    const double slope =
        1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] +
                                                          t2 * 9.0 * k[3])));
    if (!(slope > 0.0)) return false;
    const double step = f / slope;
    t -= step;
    if (!std::isfinite(t) || t < 0.0 || t >= M_PI) return false;
    if (std::abs(step) < 1e-15) {
      *theta = t;
      return true;
    }
  }
  return false;
}

bool UnprojectNormalised(CameraModelType model, const double* d, double mx,
                         double my, Eigen::Vector3d* ray) {
  const double r2 = mx * mx + my * my;
  switch (model) {
    case CameraModelType::kPinhole:
    case CameraModelType::kOpenCv: {
      double x, y;
      if (!UndistortRadTan(d, mx, my, &x, &y)) return false;
      *ray = Eigen::Vector3d(x, y, 1.0);
      return true;
    }
    case CameraModelType::kKannalaBrandt: {
      const double theta_d = std::sqrt(r2);
      if (theta_d < 1e-15) {
        *ray = Eigen::Vector3d(mx, my, 1.0);
        return true;
      }
      double theta;
      if (!SolveTheta(d, theta_d, &theta)) return false;
      const double s = std::sin(theta) / theta_d;
      *ray = Eigen::Vector3d(s * mx, s * my, std::cos(theta));
      return true;
    }
    case CameraModelType::kDoubleSphere: {
      // Usenko et al. 2018, eq. 46-50.
      const double xi = d[0], alpha = d[1];
      const double radicand = 1.0 - (2.0 * alpha - 1.0) * r2;
      if (!(radicand >= 0.0)) return false;
      const double mz = (1.0 - alpha * alpha * r2) /
                        (alpha * std::sqrt(radicand) + 1.0 - alpha);
      const double inner = mz * mz + (1.0 - xi * xi) * r2;
      if (!(inner >= 0.0)) return false;
      const double k = (mz * xi + std::sqrt(inner)) / (mz * mz + r2);
      *ray = Eigen::Vector3d(k * mx, k * my, k * mz - xi);
      return true;
    }
    case CameraModelType::kEucm: {
      // Usenko et al. 2018, eq. 37-39 (with beta).
      const double alpha = d[0], beta = d[1];
      const double radicand = 1.0 - (2.0 * alpha - 1.0) * beta * r2;
      if (!(radicand >= 0.0)) return false;
      const double mz = (1.0 - beta * alpha * alpha * r2) /
                        (alpha * std::sqrt(radicand) + 1.0 - alpha);
      *ray = Eigen::Vector3d(mx, my, mz);
      return true;
    }
    case CameraModelType::kMei: {
      const double radtan[8] = {d[1], d[2], d[3], d[4], 0.0, 0.0, 0.0, 0.0};
      double x, y;
      if (!UndistortRadTan(radtan, mx, my, &x, &y)) return false;
      const double xi = d[0];
      const double q2 = x * x + y * y;
      const double inner = 1.0 + (1.0 - xi * xi) * q2;
      if (!(inner >= 0.0)) return false;
      const double f = (xi + std::sqrt(inner)) / (1.0 + q2);
      *ray = Eigen::Vector3d(f * x, f * y, f - xi);
      return true;
    }
  }
  return false;
}

}  // namespace

bool Unproject(const CameraModel& camera, const Eigen::Vector2d& uv,
               Eigen::Vector3d* ray) {
  if (!camera.HasIntrinsics()) return false;
  const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera);
  const double mx = (uv.x() - camera.cx) / camera.fx;
  const double my = (uv.y() - camera.cy) / camera.fy;
  Eigen::Vector3d r;
  if (!UnprojectNormalised(camera.model, d.data(), mx, my, &r)) return false;
  const double n = r.norm();
  if (!(n > 0.0) || !r.allFinite()) return false;
  r /= n;
  Eigen::Vector2d back;
  if (!Project(camera, r, &back) || !((back - uv).norm() <= 1e-6)) {
    return false;
  }
  *ray = r;
  return true;
}

}  // namespace handeye
