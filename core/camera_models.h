// The wide-angle projections of core/camera.h, templated for autodiff:
// intrinsics = [fx fy cx cy], distortion = the model's coefficients (the
// first entries of the 8-entry block), point in the camera frame. Each
// returns false outside the model's valid region, where the projection is
// not one-to-one or not defined; a caller refuses such a point (by corner
// id) instead of using a meaningless pixel.
//
// All map the point to a normalised (mx, my) and then u = fx mx + cx,
// v = fy my + cy.
#ifndef HANDEYE_CORE_CAMERA_MODELS_H_
#define HANDEYE_CORE_CAMERA_MODELS_H_

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace handeye {
namespace internal {

// Below this squared distance from the optical axis (relative to z^2) the
// Kannala-Brandt factor theta_d / r is replaced by its limit 1 / z.
inline constexpr double kAxisEpsilon2 = 1e-18;

template <typename T>
void ToPixel(const T* intrinsics, const T& mx, const T& my, T* uv) {
  uv[0] = intrinsics[0] * mx + intrinsics[2];
  uv[1] = intrinsics[1] * my + intrinsics[3];
}

// The double sphere's and the enhanced unified model's w1: the limit of
// the one-to-one region (Usenko et al. 2018, eq. 43, 45).
template <typename T>
T UnifiedAlphaLimit(const T& alpha) {
  return alpha > T(0.5) ? (T(1.0) - alpha) / alpha : alpha / (T(1.0) - alpha);
}

}  // namespace internal

// Kannala & Brandt 2006 (equidistant; OpenCV fisheye, Kalibr pinhole-equi):
// theta = atan2(r, z), r = |(x, y)|, theta_d = theta (1 + k1 theta^2 +
// k2 theta^4 + k3 theta^6 + k4 theta^8), (mx, my) = theta_d (x, y) / r.
// Valid where theta_d increases with theta (d theta_d / d theta > 0): past
// that the lens folds back onto pixels it already used. Any theta < pi
// otherwise, so the field of view may exceed 180 deg.
template <typename T>
bool ProjectKannalaBrandt(const T* intrinsics, const T* d,
                          const Eigen::Matrix<T, 3, 1>& p, T* uv) {
  using std::atan2;
  using std::sqrt;
  const T r2 = p.x() * p.x() + p.y() * p.y();
  if (r2 <= T(internal::kAxisEpsilon2) * p.z() * p.z()) {
    if (!(p.z() > T(0.0))) return false;
    internal::ToPixel(intrinsics, T(p.x() / p.z()), T(p.y() / p.z()), uv);
    return true;
  }
  const T r = sqrt(r2);
  const T theta = atan2(r, p.z());
  const T t2 = theta * theta;
  const T slope =
      T(1.0) + t2 * (T(3.0) * d[0] +
                     t2 * (T(5.0) * d[1] +
                           t2 * (T(7.0) * d[2] + t2 * T(9.0) * d[3])));
  if (!(slope > T(0.0))) return false;
  const T theta_d =
      theta * (T(1.0) + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3]))));
  const T scale = theta_d / r;
  internal::ToPixel(intrinsics, T(scale * p.x()), T(scale * p.y()), uv);
  return true;
}

// Double sphere (Usenko, Demmel & Cremers 2018, eq. 40-45): d1 = |p|,
// k = xi d1 + z, d2 = |(x, y, k)|, (mx, my) = (x, y) / (alpha d2 +
// (1 - alpha) k). Valid where z > -w2 d1.
template <typename T>
bool ProjectDoubleSphere(const T* intrinsics, const T* d,
                         const Eigen::Matrix<T, 3, 1>& p, T* uv) {
  using std::sqrt;
  const T& xi = d[0];
  const T& alpha = d[1];
  const T r2 = p.x() * p.x() + p.y() * p.y();
  const T d1 = sqrt(r2 + p.z() * p.z());
  const T w1 = internal::UnifiedAlphaLimit(alpha);
  const T w2 = (w1 + xi) / sqrt(T(2.0) * w1 * xi + xi * xi + T(1.0));
  if (!(p.z() > -w2 * d1)) return false;
  const T k = xi * d1 + p.z();
  const T d2 = sqrt(r2 + k * k);
  const T norm = alpha * d2 + (T(1.0) - alpha) * k;
  if (!(norm > T(0.0))) return false;
  internal::ToPixel(intrinsics, T(p.x() / norm), T(p.y() / norm), uv);
  return true;
}

// Enhanced unified camera model (Khomutenko et al. 2016; Usenko et al.
// 2018, eq. 34-39): rho = sqrt(beta r^2 + z^2), (mx, my) = (x, y) /
// (alpha rho + (1 - alpha) z). Valid where z > -w rho (w: UnifiedAlphaLimit).
template <typename T>
bool ProjectEucm(const T* intrinsics, const T* d,
                 const Eigen::Matrix<T, 3, 1>& p, T* uv) {
  using std::sqrt;
  const T& alpha = d[0];
  const T& beta = d[1];
  if (!(beta > T(0.0))) return false;
  const T r2 = p.x() * p.x() + p.y() * p.y();
  const T rho = sqrt(beta * r2 + p.z() * p.z());
  if (!(p.z() > -internal::UnifiedAlphaLimit(alpha) * rho)) return false;
  const T norm = alpha * rho + (T(1.0) - alpha) * p.z();
  if (!(norm > T(0.0))) return false;
  internal::ToPixel(intrinsics, T(p.x() / norm), T(p.y() / norm), uv);
  return true;
}

// Mei & Rives 2007 (unified model with radial-tangential distortion; Kalibr
// omni-radtan): (mx, my) = (x, y) / (z + xi |p|), then OpenCV's k1 k2 p1 p2
// on (mx, my). Valid where z / |p| > -min(xi, 1 / xi) (the rays that meet
// the unit sphere once, seen from the projection centre) and where the
// radial distortion still increases with the radius.
template <typename T>
bool ProjectMei(const T* intrinsics, const T* d,
                const Eigen::Matrix<T, 3, 1>& p, T* uv) {
  using std::sqrt;
  const T& xi = d[0];
  const T& k1 = d[1];
  const T& k2 = d[2];
  const T& p1 = d[3];
  const T& p2 = d[4];
  const T norm_p = sqrt(p.squaredNorm());
  const T limit = xi > T(1.0) ? T(1.0) / xi : xi;
  if (!(p.z() > -limit * norm_p)) return false;
  const T den = p.z() + xi * norm_p;
  if (!(den > T(0.0))) return false;
  const T x = p.x() / den, y = p.y() / den;
  const T r2 = x * x + y * y;
  if (!(T(1.0) + r2 * (T(3.0) * k1 + T(5.0) * k2 * r2) > T(0.0))) {
    return false;
  }
  const T radial = T(1.0) + k1 * r2 + k2 * r2 * r2;
  const T xd = x * radial + T(2.0) * p1 * x * y + p2 * (r2 + T(2.0) * x * x);
  const T yd = y * radial + p1 * (r2 + T(2.0) * y * y) + T(2.0) * p2 * x * y;
  internal::ToPixel(intrinsics, xd, yd, uv);
  return true;
}

}  // namespace handeye

#endif  // HANDEYE_CORE_CAMERA_MODELS_H_
