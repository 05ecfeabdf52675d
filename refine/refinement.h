// The refinement: a nonlinear least-squares polish of the closed-form
// robot-world hand-eye estimate (A_i X = Y B_i) on the reprojection error of
// the target corners, optionally with the robot's DH offsets, the camera
// intrinsics, and per-view robot-noise nuisance parameters.
//
// Frames (formats.md): robot_side is flange_from_camera (eye_in_hand) or
// flange_from_target (eye_to_hand); world_side is base_from_target
// (eye_in_hand) or base_from_camera (eye_to_hand). SI units throughout
// except where a name says _px.
//
// Sequence: identifiability check at the start (parameters the data cannot
// separate are fixed and reported) -> solve with the robust loss -> reject
// corners above k * sigma_hat and views whose median residual is an outlier
// among views (median + k * 1.4826 MAD) -> solve again without the loss on
// what is kept, so the covariance is that of plain least squares (with
// joint or pose corrections: re-whitened by sigma_hat until it settles, so
// the priors weigh right) -> the covariance in formats.md's tangent, scaled
// by sigma_hat^2.
//
// The noise model (refine/noise_model.h): with robot_noise kAuto (the
// default) the sequence runs with per-view robot corrections whose sigma is
// estimated with the pixel sigma (iterated variance-component estimation),
// compares it with the pixel-only model by a likelihood-ratio test, and
// keeps the winner; the pixel-only model is then exactly robot_noise kNone.
// Pose-only samples have their own estimated components. With estimated
// components every residual is whitened by its group's estimate, so the
// covariance needs no further scale.
#ifndef HANDEYE_REFINE_REFINEMENT_H_
#define HANDEYE_REFINE_REFINEMENT_H_

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "refine/covariance.h"
#include "refine/fixed_parameters.h"
#include "refine/noise_model.h"
#include "refine/unknowns_prior.h"

namespace handeye {

enum class LossType { kNone, kHuber, kCauchy, kSoftL1, kTukey };

// "none" | "huber" | "cauchy" | "soft_l1" | "tukey".
const char* LossTypeName(LossType loss);
bool ParseLossType(const std::string& name, LossType* loss);

struct RefineOptions {
  // Whitening sigma of a corner coordinate, pixels. The covariance is
  // rescaled by the a-posteriori sigma_hat, so this only sets the relative
  // weight of corners against pose samples. With joint or pose corrections
  // it is only the start: see estimate_pixel_sigma.
  double pixel_sigma = 1.0;
  // Weights of samples that carry only camera_from_target (radians, metres):
  // the start of their variance components ("pose_rotation",
  // "pose_translation"), estimated from the data unless
  // estimate_pose_sigma is false (then fixed at these values).
  double pose_sigma_rotation_rad = 1e-3;
  double pose_sigma_translation_m = 1e-3;
  bool estimate_pose_sigma = true;
  // Robust loss of the first solve on a pose-only sample: its rotation
  // (degrees) and translation (millimetres) residual are divided by these
  // scales and the loss acts at 1 on the combined norm.
  double pose_loss_scale_deg = 1.0;
  double pose_loss_scale_mm = 5.0;
  // Floors of the pose-pair rejection thresholds (see outlier_k).
  double min_rejection_deg = 0.01;
  double min_rejection_mm = 0.1;

  // Refine the DH offsets (da, dalpha, dd, dtheta) of the robot. Needs joint
  // readings in every sample and a robot model (any number of joints, revolute
  // or prismatic; pose-only samples need joints too). The four flags
  // select the kinds; `dh_mask` (4 per joint, same order; a URDF chain 7,
  // core/kinematics.h) overrides them
  // when not empty. Parameters the data cannot separate are fixed anyway.
  bool refine_robot = false;
  bool refine_dh_a = true;
  bool refine_dh_alpha = true;
  bool refine_dh_d = true;
  bool refine_dh_theta = true;
  std::vector<bool> dh_mask;

  // Refine the intrinsics [fx fy cx cy] (mask) and the distortion
  // coefficients the camera model has (k1 k2 p1 p2 k3 k4 k5 k6; mask).
  bool refine_intrinsics = false;
  std::array<bool, 4> intrinsics_mask = {true, true, true, true};
  std::array<bool, 8> distortion_mask = {true, true, true, true,
                                         true, true, true, true};

  // Robust loss of the first solve, on the corner residual norm in pixels.
  LossType loss = LossType::kHuber;
  double loss_scale_px = 1.0;

  // Outlier rejection between the two solves: k (0 = no rejection), and a
  // floor under the corner threshold (pixels) so that noise-free data lose
  // no corner to round-off. Views left with fewer than
  // `min_corners_per_view` corners are dropped. Pose-only samples whose
  // rotation or translation residual norm is above k sqrt(3) sigma (sigma
  // per axis from the median norm over pose-only samples, floored by
  // min_rejection_deg / _mm) are rejected as outlier pairs.
  double outlier_k = 3.0;
  double min_rejection_px = 0.05;
  int min_corners_per_view = 4;

  // Robot-noise nuisance (0 = off). joint_correction_sigma_rad: a per-view
  // joint correction with this prior (needs joints). pose_correction_sigma_*:
  // a per-view correction of a measured base_from_flange with this prior
  // (when the robot poses are used as measured). Not both. Set, they fix
  // the robot component (robot_noise is then ignored).
  double joint_correction_sigma_rad = 0.0;
  double pose_correction_sigma_rad = 0.0;
  double pose_correction_sigma_m = 0.0;

  // The robot component when no sigma above is set (refine/noise_model.h):
  // kAuto chooses between kNone and the robot model the data support
  // (kJoints when every sample has joints, a 6-joint robot and corners;
  // else kPose when there are corners) by the likelihood-ratio test;
  // kJoints / kPose estimate that component; kNone takes the robot poses
  // as exact. Pose-only data get no robot component: their pose_rotation /
  // pose_translation components absorb the robot's error.
  RobotNoise robot_noise = RobotNoise::kAuto;
  // kAuto: screen with the score test of the robot component at zero on
  // the pixel-only fit, and fit the robot model only when the screen does
  // not rule it out (refine/noise_model.h); false fits it always and lets
  // the likelihood-ratio test alone decide (same decisions, dearer).
  bool robot_noise_screen = true;
  // Starting sigmas of an estimated robot component.
  double robot_joint_sigma_start_rad = 0.05 * M_PI / 180.0;
  double robot_rotation_sigma_start_rad = 0.1 * M_PI / 180.0;
  double robot_translation_sigma_start_m = 1e-3;
  // Solves of the variance-component iteration (each re-whitens and
  // solves again).
  int max_variance_iterations = 10;

  int max_iterations = 100;
  double function_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  double gradient_tolerance = 1e-14;

  bool check_identifiability = true;
  double identifiability_tolerance = 1e-6;
  // Parameters held at a value (in the console's units; names as in the
  // covariance labels; a pose's translation, a camera or a robot
  // parameter), e.g. a measured height of the camera on the flange.
  std::vector<HeldValue> held_values;
  // A direction of the poses that the data do not determine (every
  // rotation about one axis: X's and Y's translations along it) is held:
  // at the user's value when one of its parameters is in held_values, else
  // one translation at the starting value (RefineSummary::unobservable).
  // False: such data are refused as degenerate.
  bool hold_undetermined = true;

  bool compute_covariance = true;
  // > 0: scale the covariance by this known per-axis pixel sigma instead of
  // the a-posteriori sigma_hat (e.g. the Cramer-Rao bound at the truth).
  double known_pixel_sigma = 0.0;

  // With joint or pose corrections, the priors weigh right against the
  // corners only when the corners are whitened by their actual noise: the
  // final solve then re-whitens them by the estimated sigma_hat until it
  // settles (variance-component estimation; known_pixel_sigma, when set, is
  // used instead), and the covariance needs no rescaling. `min_pixel_sigma`
  // (px) floors the estimate so that noise-free data stay well posed.
  bool estimate_pixel_sigma = true;
  double min_pixel_sigma = 0.01;

  // Also form the one-step leave-one-view-out estimates
  // (RefineResult::leave_one_out) from the final solve.
  bool leave_one_out_steps = false;

  // A Gaussian prior on the two unknowns (refine/unknowns_prior.h): a
  // stored estimate and its covariance, so that new views update it. The
  // corners are then whitened by their actual noise (as with the robot
  // correction priors). One camera only (not a rig).
  std::optional<UnknownsPrior> prior;

  bool IsValid(std::string* error) const;
};

// The starting point: the closed-form estimate.
struct RefineInput {
  Rigid3d robot_side;  // flange_from_camera | flange_from_target
  Rigid3d world_side;  // base_from_target | base_from_camera
  // A camera rig (core/rig.h): each camera's unknown (flange_from_<id> |
  // base_from_<id>) in dataset.cameras' order; the shared unknown is then
  // world_side (eye_in_hand) or robot_side (eye_to_hand), the other one
  // unused. Empty for one camera.
  std::vector<Rigid3d> cameras;
};

enum class RefineStatus {
  kOk,
  kInvalidInput,   // unusable input or options (exit code 2)
  kDegenerate,     // the data cannot determine the answer (exit code 3)
  kNoConvergence,  // the iteration limit was reached; the result is usable
  kFailed,         // the solver failed
};
const char* RefineStatusName(RefineStatus status);

struct RejectedCorner {
  std::string sample_id;
  int corner_id = 0;
  double residual_px = 0.0;
  std::string reason;
};

struct RejectedView {
  std::string sample_id;
  std::string reason;
};

struct SampleResidual {
  std::string sample_id;
  std::string camera;   // a rig's view: its camera id (else empty)
  bool pose = false;    // a pose-only sample (rot_deg, trans_mm apply)
  double rms_px = 0.0;  // per-corner Euclidean RMS at the final estimate
  int corners = 0;      // corners used
  // Pose-only samples: the norm of the rotation (degrees) and translation
  // (millimetres) residual of camera_from_target at the final estimate.
  double rot_deg = 0.0;
  double trans_mm = 0.0;
  bool used = true;
  std::string reason;  // why not used
};

struct FixedParameter {
  std::string name;
  std::string reason;
};

struct RefineSummary {
  RefineStatus status = RefineStatus::kFailed;
  std::string message;
  std::string termination;  // Ceres' termination of the final solve
  int iterations = 0;       // both solves
  double seconds = 0.0;     // wall time of Refine
  double initial_rms_px = 0.0;  // all corners, at the start
  double final_rms_px = 0.0;    // kept corners, at the end
  double median_px = 0.0;
  double p95_px = 0.0;
  // sqrt(2 cost / (m - n)) * pixel_sigma: the a-posteriori per-axis sigma
  // (with priors: sum |r|^2 / (m - n - the priors' share of the cost)).
  double sigma_px = 0.0;
  int num_residuals = 0;
  int num_parameters = 0;
  std::vector<RejectedCorner> rejected_corners;
  std::vector<RejectedView> rejected_views;
  std::vector<SampleResidual> samples;
  std::vector<FixedParameter> fixed;
  // The directions the data do not determine and the value each was held
  // at (RefineOptions::hold_undetermined), and the check of the user's
  // held values that the data do determine.
  std::vector<UnobservableDirection> unobservable;
  std::optional<HeldValueCheck> held_check;
  // Every parameter held at a value: the user's, then those chosen for an
  // undetermined direction.
  std::vector<HeldRecord> held;

  // The noise model used: the robot component, why (one sentence), the
  // likelihood-ratio statistic -2 log(L_none / L_robot) when kAuto compared
  // the two (0 otherwise), and every component with its sigma in its own
  // unit (estimated or fixed by the options).
  RobotNoise noise_model = RobotNoise::kNone;
  std::string noise_reason;
  // robot_noise auto only: true when the answer is the pixel-only fit with
  // its covariance widened by the robot component (the sandwich), false
  // when it is the robot model's weighted fit.
  bool pixel_answer = false;
  double robot_noise_lr = 0.0;
  // kAuto: the score statistic of the robot component at zero, from the
  // pixel-only fit (refine/noise_model.h); when it is at most
  // kRobotNoiseScoreThreshold the robot model is not fitted and
  // robot_noise_lr stays 0.
  double robot_noise_score = 0.0;
  int variance_iterations = 0;
  std::vector<NoiseComponent> noise;
};

// One kept view's leave-one-view-out estimate by one Gauss-Newton step from
// the full solution with the view's block removed from the normal
// equations: with H = J^T J over the free shared parameters (whitened, at
// the solution) and H_v, g_v = J_v^T r_v the view's share,
//   delta_v = (H - H_v)^-1 g_v,
// applied on the parameters' manifolds. Exact to second order in delta_v
// for a view that is not influential. The step marks a view influential,
// to be refitted in full, when either
//   * its leverage, the largest eigenvalue of H^-1 H_v, exceeds
//     kLeaveOneOutMaxLeverage (the view carries most of the information
//     in some direction, so the rest's quadratic model is poorly
//     determined there), or
//   * its Cook's distance, delta_v^T H delta_v / (n sigma_hat^2) with n the
//     free parameters, exceeds both kLeaveOneOutMaxCook / (kept views) (the
//     view moves the answer by several times what a typical view does) and
//     kLeaveOneOutMinCook (a move of a fixed fraction of the answer's own
//     standard deviation: below it the one-step error, of second order in
//     delta_v, is negligible however many views there are).
// Only without per-view nuisance blocks (robot corrections): otherwise
// `ok` is false for every view and each fold is refitted.
constexpr double kLeaveOneOutMaxLeverage = 0.5;
constexpr double kLeaveOneOutMaxCook = 4.0;
constexpr double kLeaveOneOutMinCook = 0.02;

struct LeaveOneOutStep {
  std::string sample_id;
  bool ok = false;           // false: not formed (refit in full)
  bool influential = false;  // the criterion above: refit in full
  double leverage = 0.0;
  double cook = 0.0;
  // The estimate without the view (when ok).
  Rigid3d robot_side;
  Rigid3d world_side;
  std::optional<RobotModel> robot;
  std::vector<double> dh_offsets;
  std::optional<CameraModel> camera;
};

struct RefineResult {
  Rigid3d robot_side;
  Rigid3d world_side;
  // When the robot was refined: the full refined model and the offsets
  // (4 per joint: da, dalpha, dd, dtheta).
  std::optional<RobotModel> robot;
  std::vector<double> dh_offsets;
  // When the intrinsics were refined.
  std::optional<CameraModel> camera;
  // A camera rig: each camera's unknown and model (its intrinsics refined
  // when asked), in dataset.cameras' order; robot_side / world_side hold
  // the shared unknown and camera 0's.
  std::vector<Rigid3d> cameras;
  std::vector<CameraModel> camera_models;
  // Robot-noise nuisance, by sample id.
  std::map<std::string, std::vector<double>> joint_corrections;
  std::map<std::string, Rigid3d> corrected_base_from_flange;
  CovarianceReport covariance;
  // With options.leave_one_out_steps: one entry per kept view, dataset
  // order (see LeaveOneOutStep).
  std::vector<LeaveOneOutStep> leave_one_out;
};

// Refines `initial` on `dataset`. Samples with corners give reprojection
// residuals (needs dataset.camera with intrinsics and dataset.target);
// samples with only camera_from_target give 6-DoF pose residuals. Returns
// false with summary->status and a message naming the sample or parameter
// when the input is unusable (e.g. refine_robot on samples that give
// base_from_flange instead of joints), the data are degenerate, or the
// solver fails; `result` is then unspecified.
bool Refine(const Dataset& dataset, const RefineInput& initial,
            const RefineOptions& options, RefineResult* result,
            RefineSummary* summary);

}  // namespace handeye

#endif  // HANDEYE_REFINE_REFINEMENT_H_
