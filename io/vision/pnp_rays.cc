#include "io/vision/internal/pnp_rays.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>

#include "core/camera_jacobian.h"
#include "core/camera_unproject.h"
#include "core/rotation.h"
#include "io/vision/cv_pose.h"

namespace handeye {
namespace internal {
namespace {

// Sum of squared pixel errors; false when a point is outside the model.
bool Cost(const CameraModel& camera, const std::vector<Eigen::Vector3d>& points,
          const std::vector<Eigen::Vector2d>& uv, const Rigid3d& pose,
          double* cost) {
  double sum = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d p;
    if (!Project(camera, pose * points[i], &p)) return false;
    sum += (p - uv[i]).squaredNorm();
  }
  *cost = sum;
  return true;
}

// A rotation whose third row is `axis` (unit): virtual_from_camera.
Eigen::Matrix3d LookAlong(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d helper = std::abs(axis.x()) < 0.9
                                     ? Eigen::Vector3d::UnitX()
                                     : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d a = axis.cross(helper).normalized();
  const Eigen::Vector3d b = axis.cross(a);
  Eigen::Matrix3d r;
  r.row(0) = a.transpose();
  r.row(1) = b.transpose();
  r.row(2) = axis.transpose();
  return r;
}

}  // namespace

bool RefinePosePixels(const CameraModel& camera,
                      const std::vector<Eigen::Vector3d>& points,
                      const std::vector<Eigen::Vector2d>& uv,
                      Rigid3d* camera_from_target) {
  const double intrinsics[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
  const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera);
  Rigid3d pose = *camera_from_target;
  double cost;
  if (!Cost(camera, points, uv, pose, &cost)) return false;
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 50 && lambda < 1e10; ++iteration) {
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d p = pose * points[i];
      double projected[2];
      ProjectionPointJacobian dp;
      if (!ProjectWithJacobian(camera.model, intrinsics, d.data(), p,
                               projected, &dp, nullptr, nullptr)) {
        return false;
      }
      // p = Exp(w) R x + t + dt: dp/dw = -[R x]_x, dp/dt = I.
      Eigen::Matrix<double, 2, 6> j;
      j.leftCols<3>() = -dp * Hat(p - pose.translation);
      j.rightCols<3>() = dp;
      const Eigen::Vector2d r(projected[0] - uv[i].x(),
                              projected[1] - uv[i].y());
      h += j.transpose() * j;
      g += j.transpose() * r;
    }
    bool improved = false;
    while (!improved && lambda < 1e10) {
      Eigen::Matrix<double, 6, 6> damped = h;
      damped.diagonal() *= 1.0 + lambda;
      const Eigen::Matrix<double, 6, 1> step = damped.ldlt().solve(-g);
      Rigid3d next = pose;
      next.rotation =
          Eigen::Quaterniond(ExpSO3(step.head<3>()) * pose.RotationMatrix());
      next.translation = pose.translation + step.tail<3>();
      double next_cost;
      if (step.allFinite() && Cost(camera, points, uv, next, &next_cost) &&
          next_cost < cost) {
        const bool converged = cost - next_cost < 1e-14 * (1.0 + cost);
        pose = next;
        cost = next_cost;
        lambda = std::max(lambda * 0.1, 1e-12);
        improved = true;
        if (converged) lambda = 1e10;
      } else {
        lambda *= 10.0;
      }
    }
  }
  *camera_from_target = pose;
  return true;
}

bool EstimatePoseFromRays(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& points,
                          const std::vector<Eigen::Vector2d>& uv,
                          const std::vector<int>& ids,
                          Rigid3d* camera_from_target, std::string* error) {
  std::vector<Eigen::Vector3d> rays(points.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!Unproject(camera, uv[i], &rays[i])) {
      *error = "corner id " + std::to_string(ids[i]) + " at (" +
               std::to_string(uv[i].x()) + ", " + std::to_string(uv[i].y()) +
               ") is outside the valid region of the " +
               CameraModelName(camera.model) + " camera";
      return false;
    }
    mean += rays[i];
  }
  if (!(mean.norm() > 1e-9)) {
    *error = "the corners' rays have no mean direction";
    return false;
  }
  const Eigen::Matrix3d virtual_from_camera = LookAlong(mean.normalized());
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  bool planar = true;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = virtual_from_camera * rays[i];
    if (!(q.z() > 0.05)) {
      *error = "corner id " + std::to_string(ids[i]) +
               " is more than 87 deg from the corners' mean ray (a target "
               "spread over a hemisphere)";
      return false;
    }
    object.emplace_back(points[i].x(), points[i].y(), points[i].z());
    image.emplace_back(q.x() / q.z(), q.y() / q.z());
    planar = planar && std::abs(points[i].z()) <= 1e-12;
  }
  const cv::Matx33d k = cv::Matx33d::eye();
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, k, cv::noArray(), rvec, tvec, false,
                      planar ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_SQPNP)) {
      *error = "PnP found no pose for the corners' rays";
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = std::string("PnP failed in OpenCV: ") + e.what();
    return false;
  }
  Rigid3d virtual_from_target;
  if (!PoseFromCv(rvec, tvec, &virtual_from_target)) {
    *error = "PnP returned a non-finite pose";
    return false;
  }
  const Eigen::Matrix3d camera_from_virtual = virtual_from_camera.transpose();
  Rigid3d pose(Eigen::Quaterniond(camera_from_virtual *
                                  virtual_from_target.RotationMatrix()),
               camera_from_virtual * virtual_from_target.translation);
  if (!RefinePosePixels(camera, points, uv, &pose)) {
    *error = "the rays' pose puts a corner outside the valid region of the " +
             std::string(CameraModelName(camera.model)) + " camera";
    return false;
  }
  *camera_from_target = pose;
  return true;
}

}  // namespace internal
}  // namespace handeye
