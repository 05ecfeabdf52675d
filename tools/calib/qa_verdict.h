// The QA verdict of a calibration result: the final reprojection RMS and
// the largest standard deviations of the two unknowns against limits.
#ifndef HANDEYE_TOOLS_CALIB_QA_VERDICT_H_
#define HANDEYE_TOOLS_CALIB_QA_VERDICT_H_

#include "io/formats/report_data.h"
#include "io/formats/result_io.h"

namespace handeye {

// Thresholds of the QA verdict (`--qa_max_*`).
struct QaLimits {
  double max_rms_px = 1.0;
  double max_rotation_std_deg = 0.1;
  double max_translation_std_mm = 1.0;
  // The smallest acceptable std / jackknife scatter of any of the 12
  // components of the two unknowns (`--qa_min_sigma_ratio`).
  double min_sigma_ratio = 0.5;
  // Pose-only samples: the RMS over the used samples of the rotation (deg)
  // and translation (mm) residual of camera_from_target.
  double max_pose_rotation_deg = 0.5;
  double max_pose_translation_mm = 5.0;
  // The estimated robot error (result.noise): robot.rotation (deg),
  // robot.translation (mm), the largest of robot.joint1 .. N (deg, the
  // revolute joints).
  double max_robot_rotation_deg = 0.5;
  double max_robot_translation_mm = 5.0;
  double max_robot_joint_deg = 0.1;
  // Plausibility (tools/calib/plausibility.h; cause "the data's
  // conventions"): the largest robot noise any robot has
  // (`--qa_max_robot_deg`, `--qa_max_robot_mm`); a flange turning at least
  // plausible_turn_deg must move at least min_plausible_travel_mm; PnP's
  // camera-target distances within a factor max_distance_ratio of the
  // answer's; cameras and targets within max_distance_from_base_m.
  double max_plausible_robot_deg = 1.0;
  double max_plausible_robot_mm = 10.0;
  double plausible_turn_deg = 20.0;
  double min_plausible_travel_mm = 3.0;
  double max_distance_ratio = 2.0;
  double max_distance_from_base_m = 20.0;
};

struct PlausibilityFacts;  // tools/calib/plausibility.h

// Checks the final reprojection RMS, and the largest rotation (deg) and
// translation (mm) standard deviation over the components (<frame>.rx ..
// .rz, .tx .. .tz) of both unknowns. A value equal to its limit passes.
// Each uncertainty row is read in its own unit: "deg" or "rad" for a
// rotation, "mm" or "m" for a translation, converted to deg and mm before
// the comparison. Checks that cannot be evaluated fail with a note (shown
// as "not available"): no covariance (refinement off, or it could not be
// computed) or a row in another unit for the stds. "sigma vs leave-one-out
// scatter": the smallest std / jackknife_std over the 12 components must be
// at least min_sigma_ratio (a reported sigma more than 1 / min_sigma_ratio
// times smaller than the scatter of the answer fails). A check that does
// not apply is "n/a" (applies false, not a failure): the reprojection RMS
// without corners, the sigma ratio when leave-one-out did not run, the
// pose-residual checks without pose-only samples, the robot checks without
// an estimated robot component. The robot components are read in their
// own units too (deg or rad, mm or m); another unit is "not available". Under a robot component the reprojection
// RMS is the corners' after the per-view corrections (the refinement's),
// what the camera explains. The summary names the cause of a failure: the
// camera (reprojection or pose residual), the robot (its estimated error)
// or the data (the stds: too few or too similar views; the sigma check).
// A camera rig (result.rig) is checked the same way on all its transforms:
// one reprojection RMS per camera ("reprojection RMS (camera <id>)", over
// its used views "<sample>/<id>"), and the stds and the sigma ratio over
// every camera's unknown, the shared one and every derived
// camera-to-camera transform (6 rows each).
// The plausibility checks (tools/calib/plausibility.h) are appended: the
// robot noise one from the result, the others from `facts` (n/a when null).
QaVerdict EvaluateQa(const CalibrationResult& result, const QaLimits& limits,
                     const PlausibilityFacts* facts = nullptr);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_QA_VERDICT_H_
