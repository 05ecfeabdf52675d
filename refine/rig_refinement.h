// The joint refinement of a camera rig (core/rig.h): every camera's
// unknown (flange_from_<id> or base_from_<id>) and the shared one
// (base_from_target or flange_from_target) against every corner of every
// camera and every pose-only view, in one problem.
//
// It is the refinement of refine/refinement.h on a rig dataset: the same
// problem (refine/internal/refinement_problem.h: per-camera blocks, one
// robot pose per sample shared by all its cameras' views), the same
// sequence (identifiability, robust solve, rejection, variance components,
// covariance) and the same robot_noise choice, with every option a single
// camera has (refine_robot, refine_intrinsics, the correction priors, the
// held values). A view is one camera in one sample, named
// "<sample id>/<camera id>" in the rejections; a robot correction (pose or
// joints) is the sample's, shared by its cameras' views, and the clusters
// of the score test, the sandwich and the held-out comparison are the
// samples. Read out per camera, with each camera pair's <a>_from_<b> and
// its covariance propagated through the analytic Jacobian of the
// composition (CameraFromCameraJacobian). Intrinsics are labelled
// "<camera id>.fx" .., after the transforms' rows.
#ifndef HANDEYE_REFINE_RIG_REFINEMENT_H_
#define HANDEYE_REFINE_RIG_REFINEMENT_H_

#include <map>
#include <optional>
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
  // Parameters fixed as the data cannot separate them, or by the options.
  std::vector<FixedParameter> fixed;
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
  // robot_noise auto: the answer is the pixel-only fit with the sandwich
  // covariance (RefineSummary::pixel_answer).
  bool pixel_answer = false;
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
  // With refine_robot: the refined robot and its offsets.
  std::optional<RobotModel> robot;
  std::vector<double> dh_offsets;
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
