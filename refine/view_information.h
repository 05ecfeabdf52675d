// The Fisher information of one view about the two unknowns of
// A_i X = Y B_i: J^T J / sigma^2 of the view's corner reprojections with
// respect to the 12 tangent coordinates of (robot_side, world_side)
// (formats.md; [rx ry rz tx ty tz] of each, RigidRightManifold), with the
// robot pose, the camera and the target known (the pixel-only model of
// refine/crlb.h). Summed over views and inverted, it is the covariance of
// the refinement to first order: the Cramer-Rao bound when evaluated at the
// truth, the predicted covariance when evaluated at an estimate. Used to
// plan which views to add (tools/calib/plan.h).
#ifndef HANDEYE_REFINE_VIEW_INFORMATION_H_
#define HANDEYE_REFINE_VIEW_INFORMATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/rigid3.h"

namespace handeye {

using InformationMatrix = Eigen::Matrix<double, 12, 12>;

// One view: the robot pose and the target corners it sees (target frame,
// metres).
struct ViewCorners {
  Rigid3d base_from_flange;
  std::vector<Eigen::Vector3d> corners_in_target;
};

// Fills *information with one 12 x 12 matrix per view (same order), each
// J^T J / pixel_sigma^2 of its corners at (robot_side, world_side), using
// the refinement's corner functor (refine/cost_functions.h). Returns false
// with *error naming the view index when a corner lies at or behind the
// camera, or when the camera has no intrinsics or pixel_sigma is not
// positive.
bool ViewInformation(Setup setup, const CameraModel& camera,
                     const Rigid3d& robot_side, const Rigid3d& world_side,
                     const std::vector<ViewCorners>& views,
                     double pixel_sigma,
                     std::vector<InformationMatrix>* information,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_REFINE_VIEW_INFORMATION_H_
