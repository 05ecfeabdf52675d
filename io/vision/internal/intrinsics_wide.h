// The intrinsics of a wide-angle camera (core/camera.h IsWideAngle) from
// views of a planar target, for CalibrateIntrinsics (io/vision/intrinsics.h),
// where OpenCV has no such model: a bundle adjustment of fx fy cx cy, the
// model's coefficients and one pose per view, Levenberg-Marquardt on the
// pixel residuals with the poses eliminated by the Schur complement (the
// analytic Jacobians of core/camera_jacobian.h), started from the image
// centre, the model's InitialDistortion and the focal length whose
// per-view PnP (internal/pnp_rays.h) fits best.
#ifndef HANDEYE_IO_VISION_INTERNAL_INTRINSICS_WIDE_H_
#define HANDEYE_IO_VISION_INTERNAL_INTRINSICS_WIDE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/dataset.h"
#include "io/vision/intrinsics.h"

namespace handeye {
namespace internal {

// `points`: the target's corners (ids index it); `views`: the corners of
// each view, all of them usable (CalibrateIntrinsics has filtered them).
// Fills camera->fx .. cy and distortion, and summary's rms_px,
// per_view_rms_px and parameters (names fx fy cx cy, then
// DistortionNames). Fails (false, *error) when no focal length lets the
// views be posed, or the solution is not finite.
bool CalibrateWideAngle(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<std::vector<CornerObservation>>& views,
                        CameraModel* camera, IntrinsicsSummary* summary,
                        std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_VISION_INTERNAL_INTRINSICS_WIDE_H_
