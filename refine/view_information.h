// The Fisher information of one view about the two unknowns of
// A_i X = Y B_i with respect to the 12 tangent coordinates of (robot_side,
// world_side) (formats.md; [rx ry rz tx ty tz] of each, RigidRightManifold),
// with the camera and the target known, under a noise model of the
// refinement (refine/noise_model.h):
//   * pixel only (robot poses exact): J^T J / sigma^2 of the view's corner
//     reprojections (the model of refine/crlb.h);
//   * with a robot component: the view also carries its own robot error, a
//     correction d of its base_from_flange (pose model: the right-
//     perturbation tangent, rotation sigma per axis, translation sigma per
//     axis) or of its joint readings (joints model: one sigma per joint),
//     N(0, Sigma_d) and independent of the corners. The correction is
//     marginalised (Schur complement of its block):
//       I = J^T J - J^T J_d (J_d^T J_d + Sigma_d^-1)^-1 J_d^T J,
//     J, J_d the whitened corner Jacobians in the unknowns and in d, the
//     information the refinement's per-view correction block leaves about X
//     and Y.
// Summed over views and inverted, it is the covariance of the refinement to
// first order: the Cramer-Rao bound when evaluated at the truth, the
// predicted covariance when evaluated at an estimate. Used to plan which
// views to add (tools/calib/plan.h).
#ifndef HANDEYE_REFINE_VIEW_INFORMATION_H_
#define HANDEYE_REFINE_VIEW_INFORMATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "refine/noise_model.h"

namespace handeye {

using InformationMatrix = Eigen::Matrix<double, 12, 12>;

// One view: the robot pose, the joint readings behind it (for the joints
// model; empty otherwise) and the target corners it sees (target frame,
// metres).
struct ViewCorners {
  Rigid3d base_from_flange;
  std::vector<double> joints;
  std::vector<Eigen::Vector3d> corners_in_target;
};

// The noise a view carries (SI: px, rad, m). robot: kNone (pixel only),
// kPose (rotation_sigma_rad, translation_sigma_m > 0) or kJoints
// (joint_sigma_rad > 0; every view needs its joints and the robot model).
struct ViewNoise {
  double pixel_sigma = 1.0;
  RobotNoise robot = RobotNoise::kNone;
  double joint_sigma_rad = 0.0;
  double rotation_sigma_rad = 0.0;
  double translation_sigma_m = 0.0;

  // False with one line when unusable (kAuto, a sigma not positive).
  bool IsValid(std::string* error) const;
};

// Fills *information with one 12 x 12 matrix per view (same order) at
// (robot_side, world_side) under `noise`, using the refinement's corner
// functor (refine/internal/cost_functions.h). `robot`: the kinematic model of the
// joints model (may be null otherwise). Returns false with *error naming the
// view index when a corner lies at or behind the camera or a view lacks the
// joints the model needs, or when the camera has no intrinsics or the noise
// is unusable.
bool ViewInformation(Setup setup, const CameraModel& camera,
                     const Rigid3d& robot_side, const Rigid3d& world_side,
                     const std::vector<ViewCorners>& views,
                     const ViewNoise& noise, const RobotModel* robot,
                     std::vector<InformationMatrix>* information,
                     std::string* error);

// The pixel-only model: ViewInformation with ViewNoise{pixel_sigma}.
bool ViewInformation(Setup setup, const CameraModel& camera,
                     const Rigid3d& robot_side, const Rigid3d& world_side,
                     const std::vector<ViewCorners>& views,
                     double pixel_sigma,
                     std::vector<InformationMatrix>* information,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_REFINE_VIEW_INFORMATION_H_
