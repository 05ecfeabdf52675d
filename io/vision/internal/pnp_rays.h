// PnP for the wide-angle camera models (core/camera.h IsWideAngle): the
// corners' rays (core/camera_unproject.h) seen by a virtual pinhole camera
// looking along their mean direction, solved as EstimateCameraFromTarget
// solves a pinhole view, then refined by Levenberg-Marquardt on the
// model's reprojection error in pixels (core/camera_jacobian.h).
#ifndef HANDEYE_IO_VISION_INTERNAL_PNP_RAYS_H_
#define HANDEYE_IO_VISION_INTERNAL_PNP_RAYS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"

namespace handeye {
namespace internal {

// `points` (target frame) and their observed pixels `uv` (ids for the
// messages) -> camera_from_target. Fails (false, *error naming the corner
// id) for a pixel the model cannot unproject, corners spread over more
// than a hemisphere around their mean ray, or a solver failure.
bool EstimatePoseFromRays(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& points,
                          const std::vector<Eigen::Vector2d>& uv,
                          const std::vector<int>& ids,
                          Rigid3d* camera_from_target, std::string* error);

// Levenberg-Marquardt on sum |project(camera_from_target * points[i]) -
// uv[i]|^2 over the pose (rotation perturbed on the left). False (the pose
// left as it was) when a point leaves the model's valid region at the
// start.
bool RefinePosePixels(const CameraModel& camera,
                      const std::vector<Eigen::Vector3d>& points,
                      const std::vector<Eigen::Vector2d>& uv,
                      Rigid3d* camera_from_target);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_VISION_INTERNAL_PNP_RAYS_H_
