// Unprojection: the ray of a pixel, for every model of core/camera.h.
#ifndef HANDEYE_CORE_CAMERA_UNPROJECT_H_
#define HANDEYE_CORE_CAMERA_UNPROJECT_H_

#include <Eigen/Core>

#include "core/camera.h"

namespace handeye {

// The unit ray (camera frame) whose projection is `uv`: closed form for
// the double sphere and the enhanced unified model (Usenko et al. 2018),
// Newton's method on theta for Kannala-Brandt and on the radial-tangential
// distortion for opencv and mei. Returns false when the pixel is outside
// the model's image of its valid region (e.g. past a fisheye's image
// circle, or where the distortion folds over), or when the ray found does
// not project back onto `uv` within 1e-6 px.
bool Unproject(const CameraModel& camera, const Eigen::Vector2d& uv,
               Eigen::Vector3d* ray);

}  // namespace handeye

#endif  // HANDEYE_CORE_CAMERA_UNPROJECT_H_
