// The target's pose in one view from its detected corners (PnP).
#ifndef HANDEYE_IO_VISION_PNP_H_
#define HANDEYE_IO_VISION_PNP_H_

#include <string>
#include <vector>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

// camera_from_target from the corners of one view: p_in_camera =
// camera_from_target * corner_in_target (core/target.h's points, metres).
// A planar target (all corners at z = 0) is solved by OpenCV's IPPE
// (Collins & Bartoli 2014), anything else by SQPnP; both are then refined
// by Levenberg-Marquardt on the reprojection error (cv::solvePnPRefineLM)
// through the camera's distortion model. *rms_px (may be null) is the RMS
// over corners of the Euclidean reprojection error in pixels, computed with
// core/camera.h's model.
//
// Fails (false, *error set) for a camera without intrinsics, fewer than 4
// corners, an id that is not on the target or appears twice, a solver
// failure, or a solution that puts a corner at or behind the camera.
bool EstimateCameraFromTarget(const CameraModel& camera,
                              const TargetSpec& target,
                              const std::vector<CornerObservation>& corners,
                              Rigid3d* camera_from_target,
                              double* rms_px,
                              std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_PNP_H_
