// The joint refinement of a camera rig (core/rig.h): every camera's
// unknown (flange_from_<id> or base_from_<id>) and the shared one
// (base_from_target or flange_from_target) against every corner of every
// camera and every pose-only view, in one problem.
//
// Costs, manifold and covariance are the single-camera refinement's
// (refine/analytic_corner_cost.h, refine/pose_costs.h,
// refine/pose_manifold.h, refine/covariance.h): a corner of camera c in
// sample i is the single-camera residual with robot_side = camera c's
// unknown and world_side = the shared one (eye_in_hand), or robot_side =
// the shared one and world_side = camera c's (eye_to_hand).
//
// Sequence: solve with the robust loss -> reject, with the single-camera
// refinement's thresholds (refine/internal/outlier_thresholds.h), the views
// whose median residual is an outlier among all views of all cameras and
// the corners above k sqrt(2) sigma; a view is one camera in one sample,
// named "<sample id>/<camera id>" -> solve again without the loss on what
// is kept -> the covariance of all unknowns in formats.md's tangent scaled
// by sigma_hat^2
// -> each camera pair's <a>_from_<b> with its covariance propagated through
// the analytic Jacobian of the composition (CameraFromCameraJacobian).
//
// refine_intrinsics refines each camera's [fx fy cx cy] and the distortion
// coefficients its model has (intrinsics_mask, distortion_mask), labelled
// "<camera id>.fx" .. "<camera id>.k1" .., after the transforms' rows.
//
// The noise model: robot_noise kPose (or the pose correction priors fixed
// by pose_correction_sigma_*) frees each sample's base_from_flange with a
// prior, one correction shared by every camera's view of the sample (the
// robot's error is the sample's, not the camera's); robot_noise kJoints
// (or joint_correction_sigma_rad; needs dataset.robot and its joints in
// every sample) frees each sample's joint correction dq instead, with
// base_from_flange = FK(q + dq) and one sigma shared by every joint (the
// single-camera joint model, refine/kinematic_corner_cost.h). The pixel
// and robot sigmas are estimated by the single camera's iterated variance
// components (refine/internal/noise_estimation.h: its groups, floors and
// iteration count) and the covariance is that of the whitened problem.
// Pose-only views are refused under corrections.
//
// robot_noise kAuto chooses with the single-camera refinement's code
// (refine/internal/model_choice.h): the candidate is kJoints when every
// sample has the robot's joints, else kPose; the score statistic of its
// component(s) at zero from the pixel-only solution, each sample's views
// sharing one correction; above kRobotNoiseScoreThreshold the candidate is
// fitted and kept when -2 log(L_none / L_model) > kRobotNoiseLrThreshold
// (the two statistics of a rig: refine/internal/rig_noise.h). A rig with
// a pose-only view has no robot candidate (kNone). summary.noise_reason
// says what decided.
//
// Left out against the single-camera path (refused with kInvalidInput when
// asked for): refine_robot. Pose-only views are weighed by the options'
// fixed pose sigmas.
#ifndef HANDEYE_REFINE_RIG_REFINEMENT_H_
#define HANDEYE_REFINE_RIG_REFINEMENT_H_

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/dataset.h"
#include "core/rigid3.h"
#include "refine/covariance.h"
#include "refine/refinement.h"

namespace handeye {

struct RigRefineInput {
  // One per dataset.cameras, in its order: flange_from_<id> | base_from_<id>.
  std::vector<Rigid3d> cameras;
  Rigid3d shared;  // base_from_target | flange_from_target
};

// a_from_b of two cameras of the rig (a < b in dataset.cameras).
struct RigDerived {
  std::string name;  // "<id_a>_from_<id_b>"
  int a = 0;
  int b = 0;
  Rigid3d pose;
};

struct RigViewResidual {
  std::string sample_id;
  std::string camera;
  bool pose = false;    // a pose-only view (rot_deg, trans_mm apply)
  double rms_px = 0.0;  // per-corner Euclidean RMS of its kept corners
  int corners = 0;      // corners kept
  double rot_deg = 0.0;
  double trans_mm = 0.0;
  bool used = true;
  std::string reason;
};

struct RigRefineSummary {
  RefineStatus status = RefineStatus::kFailed;
  std::string message;
  std::string termination;
  int iterations = 0;
  double seconds = 0.0;
  double initial_rms_px = 0.0;
  double final_rms_px = 0.0;
  double median_px = 0.0;
  double p95_px = 0.0;
  double sigma_px = 0.0;  // a-posteriori per-axis sigma
  int num_residuals = 0;
  int num_parameters = 0;
  // sample_id is "<sample id>/<camera id>".
  std::vector<RejectedCorner> rejected_corners;
  std::vector<RejectedView> rejected_views;
  std::vector<RigViewResidual> views;
  // The noise model: kNone (pixels only), kPose with the components
  // (pixel, robot_rotation, robot_translation; refine/noise_model.h) or
  // kJoints (pixel, robot_joint).
  RobotNoise noise_model = RobotNoise::kNone;
  int variance_iterations = 0;
  std::vector<NoiseComponent> noise;
  // Why this model: the options, or robot_noise auto's test and its value.
  std::string noise_reason;
  double robot_noise_score = 0.0;  // the score statistic (auto), else 0
  double robot_noise_lr = 0.0;     // -2 log(L_none / L_model) when fitted
};

struct RigRefineResult {
  std::vector<Rigid3d> cameras;
  Rigid3d shared;
  std::vector<RigDerived> derived;
  // Each camera's model (intrinsics and distortion refined when
  // refine_intrinsics), in dataset.cameras' order.
  std::vector<CameraModel> camera_models;
  // With robot corrections (robot_noise pose or joints): each sample's
  // corrected base_from_flange by sample id, shared by its cameras.
  std::map<std::string, Rigid3d> corrected_base_from_flange;
  // Labels: each camera's unknown, the shared one, then each derived
  // transform (its rows propagated, so its correlations with the unknowns
  // are in `correlation`).
  CovarianceReport covariance;
};

// d(a_from_b) / d(parent_from_a, parent_from_b) for a_from_b =
// parent_from_a^-1 parent_from_b, all in formats.md's right tangent
// [rx ry rz tx ty tz]: 6 x 12, the columns of parent_from_a first.
Eigen::Matrix<double, 6, 12> CameraFromCameraJacobian(
    const Rigid3d& parent_from_a, const Rigid3d& parent_from_b);

// Refines `initial` on the rig `dataset` (needs dataset.cameras with
// intrinsics, and dataset.target for views with corners). False with
// summary->status and a message naming the option, camera or sample when it
// cannot.
bool RefineRig(const Dataset& dataset, const RigRefineInput& initial,
               const RefineOptions& options, RigRefineResult* result,
               RigRefineSummary* summary);

}  // namespace handeye

#endif  // HANDEYE_REFINE_RIG_REFINEMENT_H_
