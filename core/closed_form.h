// Closed-form robot-world / hand-eye calibration, A_i X = Y B_i.
//
// Five solvers (seed paper: Liu, Wang & Song 2025, "Robot Kinematics
// Hand-Eye Calibration Based on Dual Quaternion"; core/closed_form*.cc cite
// its equations):
//   kDqTwoStep   the dual-quaternion two-step method: rotation from the top
//                singular pair of C_r = sum Q_R(q_Bi)^T Q_L(q_Ai), the dual
//                parts from the 5x4 least-squares systems built with
//                C_d (mu = sigma_1^2 by default, n^2 as an option).
//   kQuatTwoStep Dornaika & Horaud 1998: the same rotation, translation from
//                the 3n x 6 linear least squares.
//   kDqOneStep   the one-step dual-quaternion null space (8n x 16).
//   kLi          Li, Wang & Wu 2010 Kronecker one-step (12n x 24).
//   kShah        Shah 2013 Kronecker rotation, then the 3n x 6 LS.
// Quaternion signs are aligned before any sum (mandatory).
//
// Frames: for eye_in_hand A_i = base_from_flange, X = flange_from_camera,
// Y = base_from_target, B_i = target_from_camera. Any consistent mapping
// works; the caller (see io/formats/FORMATS.md) does it.
//
// Units: translations may be in any length unit (residuals come back in the
// same unit). dq_two_step, quat_two_step and shah are unit-invariant; li and
// dq_one_step are not, because they weight rotation and translation rows
// implicitly.
#ifndef HANDEYE_CORE_CLOSED_FORM_H_
#define HANDEYE_CORE_CLOSED_FORM_H_

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace handeye {

enum class ClosedFormMethod {
  kDqTwoStep,
  kQuatTwoStep,
  kDqOneStep,
  kLi,
  kShah
};

// "dq_two_step", "quat_two_step", "dq_one_step", "li", "shah".
const char* ClosedFormMethodName(ClosedFormMethod method);
bool ParseClosedFormMethod(const std::string& name, ClosedFormMethod* method);
// All five, in the order above.
std::vector<ClosedFormMethod> AllClosedFormMethods();

// kUnderdetermined: every relative rotation is about one axis (a SCARA, a
// palletiser) but the translations vary across it: X and Y are solved
// except one translation, the shift of both along the axis
// (`undetermined_translation`), held at a stated value (see
// ClosedFormOptions::one_axis_hold_y).
enum class ClosedFormStatus {
  kOk,
  kWeak,
  kDegenerate,
  kInconsistent,
  kUnderdetermined
};
// "ok", "weak", "degenerate", "inconsistent", "underdetermined".
const char* ClosedFormStatusName(ClosedFormStatus status);

struct ClosedFormOptions {
  ClosedFormMethod method = ClosedFormMethod::kDqTwoStep;
  // Dual-part shift of the DQ two-step: sigma_1^2 (exact first-order dual
  // SVD) or the paper's n^2.
  enum class DualShift { kSigma1Squared, kNSquared };
  DualShift dual_shift = DualShift::kSigma1Squared;

  // Expected rotation noise per pose (rad); 0 when unknown. The data are
  // "inconsistent" when phi_rms exceeds max(5 * expected, the absolute
  // limit below). An inverted A or B gives phi_rms ~ 25 deg; real cells
  // with a low-resolution camera and nominal intrinsics reach 2-3 deg (the
  // ROS-Industrial 10x10 circle-grid set: 2.2-2.7 deg), hence 5 deg.
  double expected_rotation_noise = 0.0;
  double inconsistent_rotation_rms = 5.0 * M_PI / 180.0;
  // Translation consistency (after the solve): the mean translation
  // residual |R_Ai t_X + t_Ai - R_Y t_Bi - t_Y| is "inconsistent" above
  //   max(5 * hypot(expected_translation_noise, phi * lever),
  //       inconsistent_translation_fraction * L),
  // phi = max(phi_rms, expected_rotation_noise), lever =
  // sqrt(|t_X|^2 + mean |t_Bi|^2) (the arms the rotation noise acts on),
  // L = the RMS spread of the A and B translations about their means (the
  // data's own length scale, so the test is unit-free). Rotations that
  // agree with lengths that do not (mm for m, an inverted robot pose with
  // little rotation spread) fail here. expected_translation_noise is in the
  // input's length unit; 0 when unknown.
  bool check_translation = true;
  double expected_translation_noise = 0.0;
  double inconsistent_translation_fraction = 0.05;
  // Degeneracy thresholds on the gap g = (s1 - s2) / n and the
  // noise-relative gap rho = (s1 - s2) / (n - s1).
  double exact_degenerate_gap = 1e-9;
  double degenerate_rho = 10.0;
  double weak_rho = 1000.0;
  double weak_gap = 5e-3;
  // Rotations about one axis (kUnderdetermined): the undetermined
  // translation is held by setting X's component along it to zero, or Y's
  // when set (the caller holds the robot-side unknown: Y for eye_to_hand).
  bool one_axis_hold_y = false;

  bool IsValid(std::string* error) const;
};

struct ClosedFormSummary {
  ClosedFormMethod method = ClosedFormMethod::kDqTwoStep;
  ClosedFormStatus status = ClosedFormStatus::kOk;
  // Why the solver could not answer, or what to be careful about; empty when
  // status is kOk.
  std::string message;

  int num_poses = 0;
  // Singular values of C_r (descending) and the diagnostics built on them.
  Eigen::Vector4d singular_values = Eigen::Vector4d::Zero();
  double gap = 0.0;                       // (s1 - s2) / n
  double rho = 0.0;                       // (s1 - s2) / (n - s1)
  double rotation_noise_rms = 0.0;        // phi_rms = sqrt(8 (n - s1) / n)
  double predicted_rotation_error = 0.0;  // 0.6 phi_rms / sqrt(s1 - s2)
  // For degenerate motion: the rotation axis common to all relative motions,
  // in the frame of B's source (the camera for eye_in_hand); zero otherwise.
  Eigen::Vector3d undetermined_axis = Eigen::Vector3d::Zero();
  // kUnderdetermined: the unit direction [d_X; d_Y] (X's translation in its
  // target frame, Y's in its) along which the data do not determine the
  // translations; zero otherwise.
  Eigen::Matrix<double, 6, 1> undetermined_translation =
      Eigen::Matrix<double, 6, 1>::Zero();

  // The paper's per-pose residuals at the solution (means over poses):
  // angle((R_Y R_Bi)^T R_Ai R_X) [rad] and |R_Ai t_X + t_Ai - R_Y t_Bi - t_Y|
  // [input length unit].
  double mean_rotation_residual = 0.0;
  double mean_translation_residual = 0.0;

  bool Usable() const {
    return status == ClosedFormStatus::kOk ||
           status == ClosedFormStatus::kWeak ||
           status == ClosedFormStatus::kUnderdetermined;
  }
};

// Solves A_i X = Y B_i with options.method. Returns true and fills x, y when
// the status is ok, weak or underdetermined (every method then gives the
// one-axis solution of core/closed_form_one_axis.cc); returns false with summary->status degenerate
// (fewer than 3 poses, parallel relative rotation axes, pure translation) or
// inconsistent (rotation or translation residual far above the noise: an
// inverted pose, lengths in another unit, a mismatched ordering, outliers),
// with a message that names the problem and
// the motion that would fix it. a.size() must equal b.size().
bool SolveAxyb(const std::vector<Rigid3d>& a,
               const std::vector<Rigid3d>& b,
               const ClosedFormOptions& options,
               Rigid3d* x,
               Rigid3d* y,
               ClosedFormSummary* summary);

}  // namespace handeye

#endif  // HANDEYE_CORE_CLOSED_FORM_H_
