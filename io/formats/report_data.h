// What the QA report shows beyond result.yaml's core keys (io/formats/result_io.h).
// `handeye calibrate` fills it and writes it under the `report:` key of
// result.yaml, so that `handeye report --result=R` can rebuild the page from
// the file alone. Units are those of the file: pixels, degrees and
// millimetres as the field names say.
#ifndef HANDEYE_IO_FORMATS_REPORT_DATA_H_
#define HANDEYE_IO_FORMATS_REPORT_DATA_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

// One intrinsic parameter with its standard deviation (fx, fy, cx, cy in
// px; distortion coefficients unitless).
struct IntrinsicUncertainty {
  std::string name;  // fx | fy | cx | cy | k1 | k2 | p1 | p2 | k3 | ...
  double value = 0.0;
  double stddev = 0.0;  // key `std`
};

struct ReportCamera {
  // Where the intrinsics came from: "dataset" (given), "calibrated" (from
  // the dataset's own views by this run) or "refined" (refined jointly).
  std::string source = "dataset";
  CameraModel camera;
  double calibration_rms_px = 0.0;  // when calibrated
  std::vector<IntrinsicUncertainty> intrinsics;  // when calibrated
  // The camera-model check (tools/calib/calibrate_noise.h
  // CheckCameraDistortion): empty when it did not run; else what the
  // refit with lens distortion gave, and whether it makes an unmodelled
  // distortion the likelier cause of the estimated robot error.
  std::string distortion_check;
  bool distortion_suspect = false;
};

// One row of the comparison table: a closed form or the refinement.
struct MethodComparison {
  std::string method;  // dq_two_step | ... | shah | refined
  std::string status;  // the closed form's status, or the refinement's
  bool ok = false;     // false: the method gave no answer (`message` says why)
  std::string message;
  double rms_px = 0.0;      // per-corner reprojection RMS on the used views
  double loo_rms_px = -1.0;  // mean leave-one-view-out RMS; < 0: not computed
  // Errors against the dataset's ground truth, when it has one.
  bool has_truth_error = false;
  double robot_side_rotation_error_deg = 0.0;
  double robot_side_translation_error_mm = 0.0;
  double world_side_rotation_error_deg = 0.0;
  double world_side_translation_error_mm = 0.0;
};

// One corner's residual at the final estimate (observed minus predicted).
struct CornerResidual {
  std::string sample_id;
  int corner_id = 0;
  double u = 0.0, v = 0.0;    // observed, pixels
  double du = 0.0, dv = 0.0;  // observed - predicted, pixels
  bool kept = true;           // false: rejected as an outlier
};

// The rotation of one relative robot motion between consecutive used views
// (A_i of AX = YB, in the flange frame for eye_in_hand, the base frame for
// eye_to_hand): unit axis and angle.
struct MotionRotation {
  std::string from_id, to_id;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angle_deg = 0.0;
};

struct MotionDiversity {
  std::vector<MotionRotation> rotations;
  double gap = 0.0;  // of the chosen closed form
  double rho = 0.0;
  // The direction (in the camera frame) least excited by the rotations,
  // and its share of the rotation energy (0: never rotated about it).
  Eigen::Vector3d weakest_axis_camera = Eigen::Vector3d::UnitX();
  double weakest_axis_share = 0.0;
  std::string advice;  // words for the user; empty when the motion is fine
};

// Leave-one-view-out: each used view held out in turn, the calibration
// solved on the others, the held-out view's reprojection RMS; for a
// pose-only sample (pose = true) the held-out pose's residual instead: the
// rotation angle (deg) and translation length (mm) of measured^-1 *
// predicted camera_from_target.
struct LeaveOneOutRow {
  std::string id;
  double closed_form_rms_px = 0.0;
  double refined_rms_px = -1.0;  // < 0: refinement off
  bool pose = false;
  double closed_form_rot_deg = -1.0;  // < 0: the closed form failed
  double closed_form_trans_mm = -1.0;
  double refined_rot_deg = -1.0;  // < 0: refinement off
  double refined_trans_mm = -1.0;
};

// A per-view correction of the robot measurement the data asked for
// (--joint_sigma_deg / --pose_sigma_deg), as a rotation and a translation.
struct ViewCorrection {
  std::string id;
  double rotation_deg = 0.0;
  double translation_mm = 0.0;
};

struct QaCheck {
  std::string name;  // e.g. "reprojection RMS"
  double value = 0.0;
  double limit = 0.0;
  std::string unit;  // px | deg | mm
  bool pass = true;
  // Why the check could not be evaluated (then value is NaN and pass is
  // false), e.g. "no covariance: refinement off"; empty otherwise.
  std::string note;
  // False: the check does not apply to these data ("n/a", e.g. the
  // reprojection RMS of pose-only samples): value NaN, pass true, the note
  // says why. Key `applies`, written only when false.
  bool applies = true;
};

// The QA check that a robot noise component is one a robot can have
// (tools/calib/plausibility.h); the report's robot sentence reads it.
inline constexpr char kPlausibleRobotNoiseCheck[] = "plausible robot noise";

struct QaVerdict {
  bool pass = true;
  std::vector<QaCheck> checks;
  std::string summary;  // one line, e.g. "PASS: 3 of 3 checks"
};

// One robot pose the plan suggests collecting next (tools/calib/plan.h),
// with the largest standard deviations of the two unknowns predicted after
// adding it and every suggestion above it.
struct SuggestedView {
  std::string id;
  Rigid3d base_from_flange;       // SI
  std::vector<double> joints;     // radians; empty when sampled as a pose
  int corners = 0;                // predicted usable corners
  double max_rotation_std_deg = 0.0;
  double max_translation_std_mm = 0.0;
};

// The views that would most help when the QA verdict fails on a standard
// deviation (issue: "which data to collect"); absent otherwise.
struct NextViews {
  bool present = false;
  double current_max_rotation_std_deg = 0.0;  // in the plan's model
  double current_max_translation_std_mm = 0.0;
  std::string candidates;  // how the candidates were drawn
  std::vector<SuggestedView> views;  // in the order to collect them
  std::vector<std::string> notes;    // e.g. why fewer than asked
};

struct ReportData {
  std::string dataset_description;  // e.g. "dataset.yaml (16 views)"
  std::string target_description;   // e.g. "chessboard 9x6, 25.0 mm"
  int views_total = 0;
  ReportCamera camera;
  // A camera rig's cameras (id, model as used by the answer), in the
  // dataset's order; empty for one camera. Key `cameras`.
  std::vector<std::pair<std::string, CameraModel>> cameras;
  std::vector<MethodComparison> methods;  // five closed forms, then refined
  std::vector<CornerResidual> corners;
  MotionDiversity motion;
  std::vector<LeaveOneOutRow> leave_one_out;
  std::vector<ViewCorrection> corrections;
  // 3-sigma semi-axes (mm, descending) of the target origin in the base
  // frame through the calibrated chain, and their directions (columns).
  bool has_target_origin = false;
  Eigen::Vector3d target_origin_semi_axes_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d target_origin_axes = Eigen::Matrix3d::Identity();
  QaVerdict qa;
  NextViews next_views;
};

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_REPORT_DATA_H_
