// Motion diversity of the views a calibration used: how well the robot's
// relative rotations spread over the three axes, and advice on what to add.
#ifndef HANDEYE_TOOLS_CALIB_MOTION_DIVERSITY_H_
#define HANDEYE_TOOLS_CALIB_MOTION_DIVERSITY_H_

#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "tools/calib/pipeline.h"

namespace handeye {

// Motion diversity of the used views. `rotations`: the relative robot
// rotation between consecutive used views (A_next^-1 A_prev of AX = YB: in
// the flange frame for eye_in_hand, the base frame for eye_to_hand). The
// weakest direction: the eigenvector of least eigenvalue of
// sum over all pairs of w w^T, w the rotation vector of the relative camera
// motion camera_j_from_camera_i (the camera frame), its share the
// eigenvalue over the trace (1/3 for an even spread). Advice names the
// camera axis (x right, y down, z the optical axis) and the motion to add
// when the share is below 5%, the largest rotation under 15 deg, or the
// closed form is weak.
MotionDiversity ComputeMotionDiversity(Setup setup,
                                       const std::vector<ViewRecord>& records,
                                       const ClosedFormSummary& chosen);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_MOTION_DIVERSITY_H_
