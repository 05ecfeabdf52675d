// result.yaml in and out (io/formats/FORMATS.md, `handeye-result/1`).
//
// The file states its conventions in its header comment:
//  * frames: `b_from_a` maps points in a into b; units SI (metres, radians)
//    unless a key says otherwise (`_px` pixels, `_deg` degrees, the `unit`
//    of an uncertainty row);
//  * every pose is written in all of: matrix, t, q_wxyz (Hamilton, w first,
//    w >= 0) and rotvec (axis times angle, radians);
//  * the covariance tangent: per transform [rx ry rz tx ty tz] with
//    R <- R * Exp([rx ry rz]) (right perturbation, radians) and
//    t <- t + [tx ty tz] (metres), then robot and camera parameters in SI,
//    scaled by sigma_px^2.
// Setup-dependent keys use the frame names: `flange_from_camera` and
// `base_from_target` for eye_in_hand, `flange_from_target` and
// `base_from_camera` for eye_to_hand; the structs below hold them as
// robot_side / world_side (as core/dataset.h's GroundTruth does).
#ifndef HANDEYE_IO_FORMATS_RESULT_IO_H_
#define HANDEYE_IO_FORMATS_RESULT_IO_H_

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "io/formats/report_data.h"
#include "io/formats/working_point_io.h"

namespace handeye {

inline constexpr char kResultFormat[] = "handeye-result/1";

// The closed form's diagnostics (core/closed_form.h's ClosedFormSummary, in
// file units). Method and status are the names of ClosedFormMethodName /
// ClosedFormStatusName, kept as strings so io/ does not depend on the
// solvers.
struct ClosedFormDiagnostics {
  Eigen::Vector4d singular_values = Eigen::Vector4d::Zero();  // of C_r
  std::string status = "ok";  // ok | weak | degenerate | inconsistent
  std::string message;
  int num_poses = 0;
  double gap = 0.0;          // (s1 - s2) / n
  double rho = 0.0;          // (s1 - s2) / (n - s1)
  double phi_rms_deg = 0.0;  // rotation noise rms, degrees
  double predicted_rotation_error_deg = 0.0;
  double mean_rotation_residual_deg = 0.0;
  double mean_translation_residual_m = 0.0;
  // Degenerate motion: the rotation axis that is not determined; else zero.
  Eigen::Vector3d undetermined_axis = Eigen::Vector3d::Zero();
};

struct ClosedFormSolution {
  std::string method;  // dq_two_step | quat_two_step | dq_one_step | li | shah
  Rigid3d robot_side;  // flange_from_camera / flange_from_target
  Rigid3d world_side;  // base_from_target / base_from_camera
  ClosedFormDiagnostics diagnostics;
};

struct RefinedSolution {
  Rigid3d robot_side;
  Rigid3d world_side;
  std::optional<RobotModel> robot;    // when kinematics were refined
  std::optional<CameraModel> camera;  // when intrinsics were refined
};

// One free parameter in human units, e.g. {flange_from_camera.rx, ..., deg}.
struct ResultParameter {
  std::string name;
  double value = 0.0;
  double stddev = 0.0;  // key `std`
  std::string unit;
  // The leave-one-view-out scatter of the same component, same tangent and
  // unit (key `jackknife_std`); absent when leave-one-out did not run.
  std::optional<double> jackknife_std;
};

struct ResultFixedParameter {
  std::string name;
  std::string reason;
};

struct Uncertainty {
  double sigma_px = 0.0;  // a-posteriori residual std per image axis
  std::vector<ResultParameter> parameters;
  // Tangent-space covariance (convention above), SI, scaled by sigma_px^2;
  // square, one row per label.
  std::vector<std::string> covariance_labels;
  Eigen::MatrixXd covariance;
  std::vector<ResultFixedParameter> fixed;
};

// A direction the data do not determine and the value it was held at
// (`unobservable:`), and a parameter held at a value (`fixed:`); values SI.
struct ResultUnobservable {
  std::string direction;  // "flange_from_camera.tz - base_from_target.tz"
  std::vector<std::string> parameters;
  std::string fixed;
  double value = 0.0;
  std::string source;  // "--fix" | "none given: set to the closed form's value"
};
struct ResultHeldValue {
  std::string name;
  double value = 0.0;
  std::string source;
};

struct ResultSampleResidual {
  std::string id;
  double rms_px = 0.0;
  int corners = 0;
  std::string status = "used";  // e.g. used | rejected | no_detection
  std::string reason;
  // A pose-only sample (camera_from_target, no corners): its residual is
  // rot_deg / trans_mm (keys written instead of rms_px and corners).
  bool pose = false;
  double rot_deg = 0.0;
  double trans_mm = 0.0;
};

struct Residuals {
  double rms_px = 0.0;
  double median_px = 0.0;
  double p95_px = 0.0;
  std::vector<ResultSampleResidual> samples;
};

// One variance component of the noise model (`noise.components`), sigma and
// std in `unit` (px, deg, mm).
struct ResultNoiseComponent {
  std::string name;  // pixel | robot.rotation | robot.joint1 | ...
  double sigma = 0.0;
  double stddev = 0.0;  // key `std`; 0 when fixed
  std::string unit;
  bool estimated = false;  // false: fixed by a flag
};

// The noise model the final fit used (`noise`).
struct NoiseModelInfo {
  std::string model = "none";  // none | joints | pose
  std::string chosen_by;       // "flag" or the test that chose it
  std::vector<ResultNoiseComponent> components;
};

// How the calibration treated the camera's intrinsics (`intrinsics`):
// where they came from ("views": calibrated from the dataset's own views;
// "given"), whether they were refined jointly with the two unknowns, and
// why (one sentence: the source, the flag, or the camera-or-robot test).
struct IntrinsicsInfo {
  std::string source = "given";  // views | given
  bool refined = false;
  std::string reason;
  // Their covariance entered the answer's (held intrinsics of known
  // uncertainty).
  bool covariance_propagated = false;
};

struct SolverInfo {
  int iterations = 0;
  std::string termination;
  double seconds = 0.0;
};

// A transform under its frame name, e.g. {flange_from_left, ...}.
struct NamedTransform {
  std::string name;
  Rigid3d pose;
};

// A camera rig's answer (formats.md "Several cameras"): the per-camera
// unknowns (flange_from_<id> | base_from_<id>) and the shared one
// (base_from_target | flange_from_target) of the closed forms and of the
// refinement, and the camera-to-camera transforms <a>_from_<b>. When set,
// the file's closed_form and refined sections hold these names instead of
// robot_side / world_side, and `derived` is written.
struct RigSolution {
  std::vector<NamedTransform> closed_form;  // each camera's, then the shared
  std::vector<NamedTransform> refined;
  std::vector<NamedTransform> derived;
};

struct CalibrationResult {
  Setup setup = Setup::kEyeInHand;
  std::string dataset_path;
  std::string dataset_sha256;  // io/formats/sha256.h of the dataset file's bytes
  ClosedFormSolution closed_form;
  // The other closed forms, for comparison (`alternatives`).
  std::vector<ClosedFormSolution> alternatives;
  std::optional<RefinedSolution> refined;  // absent when refinement is off
  std::optional<Uncertainty> uncertainty;
  std::optional<NoiseModelInfo> noise;  // with the refinement
  std::optional<IntrinsicsInfo> intrinsics;  // corner data, refined
  // With the refinement: the undetermined directions (empty when the data
  // determine everything) and every held parameter.
  std::vector<ResultUnobservable> unobservable;
  std::vector<ResultHeldValue> fixed;
  Residuals residuals;
  std::optional<SolverInfo> solver;
  // Free-form snippets for other tools, keyed by name (`exports`), e.g.
  // StandardExports below.
  std::map<std::string, std::string> exports;
  // What the QA report shows beyond the keys above (`report`).
  std::optional<ReportData> report;
  // A camera rig (see RigSolution).
  std::optional<RigSolution> rig;
  // calibrate --prior=R: the stored result this one updates, its path and
  // sha256 (`updated_from`).
  std::optional<std::pair<std::string, std::string>> updated_from;
  // --point_mm / --points (`points`; written, not read back).
  std::vector<WorkingPoint> points;

  // The answer: the refined transforms when present, else the closed form.
  const Rigid3d& RobotSide() const {
    return refined.has_value() ? refined->robot_side : closed_form.robot_side;
  }
  const Rigid3d& WorldSide() const {
    return refined.has_value() ? refined->world_side : closed_form.world_side;
  }
};

// Ready-to-paste forms of the two transforms, keyed
// "ros_static_transform_publisher.<name>" ("x y z qx qy qz qw parent child",
// tf2_ros argument order), "urdf_origin.<name>" (<origin xyz rpy/>, URDF's
// fixed-axis roll-pitch-yaw), "matrix.<name>" (the 4x4 matrix as a
// row-major nested list, metres) and "position_quaternion.<name>"
// ({position: [x, y, z], orientation_xyzw: [...]}), where <name> is the
// frame name of the setup
// and parent/child come from it (flange_from_camera: parent flange, child
// camera).
std::map<std::string, std::string> StandardExports(Setup setup,
                                                   const Rigid3d& robot_side,
                                                   const Rigid3d& world_side);

// The exports above for any list of named transforms (a camera rig's
// unknowns and derived transforms).
std::map<std::string, std::string> TransformExports(
    const std::vector<NamedTransform>& transforms);

// Writes `result` atomically (io/formats/atomic_file.h): false with *error when it
// cannot be written, leaving any existing file untouched.
bool WriteResult(const CalibrationResult& result,
                 const std::string& path,
                 std::string* error);
std::string ResultToYaml(const CalibrationResult& result);

// Reads a result written by WriteResult (or edited by hand). False with a
// file:line message for a syntax error, a missing or wrong `format`, a
// missing required key (setup, dataset, closed_form, residuals), pose
// encodings that disagree, or a covariance whose size does not match its
// labels. Unknown keys are warnings.
bool ReadResult(const std::string& path,
                CalibrationResult* result,
                std::vector<std::string>* warnings,
                std::string* error);
bool ParseResult(const std::string& text,
                 const std::string& path,
                 CalibrationResult* result,
                 std::vector<std::string>* warnings,
                 std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_RESULT_IO_H_
