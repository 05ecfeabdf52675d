#include "core/camera_jacobian.h"

#include <algorithm>
#include <cmath>

namespace handeye {
namespace {

// d(mx, my) / d point (2 x 3) and d(mx, my) / d distortion (2 x 8) of one
// model at a point inside its valid region, with (mx, my).
struct Normalised {
  double mx = 0.0, my = 0.0;
  Eigen::Matrix<double, 2, 3> d_point = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Matrix<double, 2, 8> d_dist = Eigen::Matrix<double, 2, 8>::Zero();
};

// (mx, my) = (x, y) / den with the gradients of den.
void Quotient(const Eigen::Vector3d& p, double den,
              const Eigen::Vector3d& d_den_point, Normalised* n) {
  n->mx = p.x() / den;
  n->my = p.y() / den;
  const double inv = 1.0 / den;
  n->d_point.row(0) = -n->mx * inv * d_den_point.transpose();
  n->d_point.row(1) = -n->my * inv * d_den_point.transpose();
  n->d_point(0, 0) += inv;
  n->d_point(1, 1) += inv;
}

bool PinholeRadTan(const double* d, const Eigen::Vector3d& p, Normalised* n) {
  if (!(p.z() > 0.0)) return false;
  const double inv_z = 1.0 / p.z();
  const double x = p.x() * inv_z, y = p.y() * inv_z;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1.0 + d[0] * r2 + d[1] * r4 + d[4] * r6;
  const double den = 1.0 + d[5] * r2 + d[6] * r4 + d[7] * r6;
  const double radial = num / den;
  n->mx = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  n->my = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  const double powers[3] = {r2, r4, r6};
  const int numerator[3] = {0, 1, 4}, denominator[3] = {5, 6, 7};
  for (int i = 0; i < 3; ++i) {
    n->d_dist(0, numerator[i]) = x * powers[i] / den;
    n->d_dist(1, numerator[i]) = y * powers[i] / den;
    n->d_dist(0, denominator[i]) = -x * radial * powers[i] / den;
    n->d_dist(1, denominator[i]) = -y * radial * powers[i] / den;
  }
  n->d_dist(0, 2) = 2.0 * x * y;
  n->d_dist(1, 2) = r2 + 2.0 * y * y;
  n->d_dist(0, 3) = r2 + 2.0 * x * x;
  n->d_dist(1, 3) = 2.0 * x * y;
  const double d_num = d[0] + 2.0 * d[1] * r2 + 3.0 * d[4] * r4;
  const double d_den = d[5] + 2.0 * d[6] * r2 + 3.0 * d[7] * r4;
  const double d_radial = (d_num - radial * d_den) / den;
  Eigen::Matrix2d dm;  // d(mx, my) / d(x, y)
  dm(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * d[2] * y + 6.0 * d[3] * x;
  dm(0, 1) = 2.0 * x * y * d_radial + 2.0 * d[2] * x + 2.0 * d[3] * y;
  dm(1, 0) = dm(0, 1);
  dm(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * d[2] * y + 2.0 * d[3] * x;
  Eigen::Matrix<double, 2, 3> dxy;
  dxy << inv_z, 0.0, -x * inv_z, 0.0, inv_z, -y * inv_z;
  n->d_point = dm * dxy;
  return true;
}

bool KannalaBrandt(const double* d, const Eigen::Vector3d& p, Normalised* n) {
  const double r2 = p.x() * p.x() + p.y() * p.y();
  if (r2 <= internal::kAxisEpsilon2 * p.z() * p.z()) {
    if (!(p.z() > 0.0)) return false;
    const double inv_z = 1.0 / p.z();
    n->mx = p.x() * inv_z;
    n->my = p.y() * inv_z;
    n->d_point << inv_z, 0.0, -n->mx * inv_z, 0.0, inv_z, -n->my * inv_z;
    return true;
  }
  const double r = std::sqrt(r2);
  const double theta = std::atan2(r, p.z());
  const double t2 = theta * theta;
  const double slope =
      1.0 + t2 * (3.0 * d[0] + t2 * (5.0 * d[1] + t2 * (7.0 * d[2] +
                                                        t2 * 9.0 * d[3])));
  if (!(slope > 0.0)) return false;
  const double theta_d =
      theta * (1.0 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3]))));
  const double g = theta_d / r;
  n->mx = g * p.x();
  n->my = g * p.y();
  const double rho2 = r2 + p.z() * p.z();
  // dg/dx = a x, dg/dy = a y, dg/dz = -slope / rho2.
  const double a = slope * p.z() / (r2 * rho2) - g / r2;
  const double gz = -slope / rho2;
  n->d_point << g + a * p.x() * p.x(), a * p.x() * p.y(), p.x() * gz,
      a * p.x() * p.y(), g + a * p.y() * p.y(), p.y() * gz;
  double power = theta * t2;  // theta^3, ^5, ^7, ^9
  for (int i = 0; i < 4; ++i) {
    n->d_dist(0, i) = p.x() / r * power;
    n->d_dist(1, i) = p.y() / r * power;
    power *= t2;
  }
  return true;
}

bool DoubleSphere(const double* d, const Eigen::Vector3d& p, Normalised* n) {
  const double xi = d[0], alpha = d[1];
  const double r2 = p.x() * p.x() + p.y() * p.y();
  const double d1 = std::sqrt(r2 + p.z() * p.z());
  const double w1 = internal::UnifiedAlphaLimit(alpha);
  const double w2 = (w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0);
  if (!(p.z() > -w2 * d1)) return false;
  const double k = xi * d1 + p.z();
  const double d2 = std::sqrt(r2 + k * k);
  const double den = alpha * d2 + (1.0 - alpha) * k;
  if (!(den > 0.0)) return false;
  const Eigen::Vector3d dk = xi * p / d1 + Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d dd2 =
      (Eigen::Vector3d(p.x(), p.y(), 0.0) + k * dk) / d2;
  Quotient(p, den, alpha * dd2 + (1.0 - alpha) * dk, n);
  const double den_xi = alpha * k * d1 / d2 + (1.0 - alpha) * d1;
  const double den_alpha = d2 - k;
  n->d_dist(0, 0) = -n->mx / den * den_xi;
  n->d_dist(1, 0) = -n->my / den * den_xi;
  n->d_dist(0, 1) = -n->mx / den * den_alpha;
  n->d_dist(1, 1) = -n->my / den * den_alpha;
  return true;
}

bool Eucm(const double* d, const Eigen::Vector3d& p, Normalised* n) {
  const double alpha = d[0], beta = d[1];
  if (!(beta > 0.0)) return false;
  const double r2 = p.x() * p.x() + p.y() * p.y();
  const double rho = std::sqrt(beta * r2 + p.z() * p.z());
  if (!(p.z() > -internal::UnifiedAlphaLimit(alpha) * rho)) return false;
  const double den = alpha * rho + (1.0 - alpha) * p.z();
  if (!(den > 0.0)) return false;
  const Eigen::Vector3d drho =
      Eigen::Vector3d(beta * p.x(), beta * p.y(), p.z()) / rho;
  Quotient(p, den, alpha * drho + (1.0 - alpha) * Eigen::Vector3d::UnitZ(), n);
  const double den_alpha = rho - p.z();
  const double den_beta = alpha * r2 / (2.0 * rho);
  n->d_dist(0, 0) = -n->mx / den * den_alpha;
  n->d_dist(1, 0) = -n->my / den * den_alpha;
  n->d_dist(0, 1) = -n->mx / den * den_beta;
  n->d_dist(1, 1) = -n->my / den * den_beta;
  return true;
}

bool Mei(const double* d, const Eigen::Vector3d& p, Normalised* n) {
  const double xi = d[0], k1 = d[1], k2 = d[2], p1 = d[3], p2 = d[4];
  const double norm_p = p.norm();
  const double limit = xi > 1.0 ? 1.0 / xi : xi;
  if (!(p.z() > -limit * norm_p)) return false;
  const double den = p.z() + xi * norm_p;
  if (!(den > 0.0)) return false;
  // The unified projection (x, y) = p.xy / den, then radial-tangential.
  Normalised u;
  Quotient(p, den, Eigen::Vector3d::UnitZ() + xi * p / norm_p, &u);
  const double x = u.mx, y = u.my;
  const double r2 = x * x + y * y;
  if (!(1.0 + r2 * (3.0 * k1 + 5.0 * k2 * r2) > 0.0)) return false;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  n->mx = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  n->my = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  const double d_radial = k1 + 2.0 * k2 * r2;
  Eigen::Matrix2d dm;
  dm(0, 0) = radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x;
  dm(0, 1) = 2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y;
  dm(1, 0) = dm(0, 1);
  dm(1, 1) = radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x;
  n->d_point = dm * u.d_point;
  // d/dxi through (x, y): d(x, y)/d xi = -(x, y) |p| / den.
  const Eigen::Vector2d dxy_xi(-x * norm_p / den, -y * norm_p / den);
  n->d_dist.col(0) = dm * dxy_xi;
  n->d_dist.col(1) << x * r2, y * r2;
  n->d_dist.col(2) << x * r2 * r2, y * r2 * r2;
  n->d_dist.col(3) << 2.0 * x * y, r2 + 2.0 * y * y;
  n->d_dist.col(4) << r2 + 2.0 * x * x, 2.0 * x * y;
  return true;
}

}  // namespace

bool ProjectWithJacobian(CameraModelType model, const double* intrinsics,
                         const double* distortion,
                         const Eigen::Vector3d& point, double* uv,
                         ProjectionPointJacobian* d_point,
                         double* d_intrinsics, double* d_distortion) {
  Normalised n;
  bool ok = false;
  switch (model) {
    case CameraModelType::kPinhole:
    case CameraModelType::kOpenCv:
      ok = PinholeRadTan(distortion, point, &n);
      break;
    case CameraModelType::kKannalaBrandt:
      ok = KannalaBrandt(distortion, point, &n);
      break;
    case CameraModelType::kDoubleSphere:
      ok = DoubleSphere(distortion, point, &n);
      break;
    case CameraModelType::kEucm:
      ok = Eucm(distortion, point, &n);
      break;
    case CameraModelType::kMei:
      ok = Mei(distortion, point, &n);
      break;
  }
  if (!ok) return false;
  const double fx = intrinsics[0], fy = intrinsics[1];
  uv[0] = fx * n.mx + intrinsics[2];
  uv[1] = fy * n.my + intrinsics[3];
  if (d_point != nullptr) {
    d_point->row(0) = fx * n.d_point.row(0);
    d_point->row(1) = fy * n.d_point.row(1);
  }
  if (d_intrinsics != nullptr) {
    const double j[8] = {n.mx, 0.0, 1.0, 0.0, 0.0, n.my, 0.0, 1.0};
    std::copy(j, j + 8, d_intrinsics);
  }
  if (d_distortion != nullptr) {
    for (int i = 0; i < 8; ++i) {
      d_distortion[i] = fx * n.d_dist(0, i);
      d_distortion[8 + i] = fy * n.d_dist(1, i);
    }
  }
  return true;
}

}  // namespace handeye
