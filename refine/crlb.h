// The Cramer-Rao bound of the two unknowns of A_i X = Y B_i on simulated
// data: the inverse Fisher information of the reprojection model at the
// truth, marginalised to the 12 tangent coordinates of (robot_side,
// world_side) (formats.md; [rx ry rz tx ty tz] of each, RigidRightManifold).
//
// The model (Gaussian noise, the camera and target known):
//   * every corner coordinate carries N(0, pixel_sigma^2);
//   * with joint_sigma_rad > 0, every reported joint carries
//     N(0, joint_sigma_rad^2): the true joints enter as nuisance parameters
//     with that Gaussian prior (one correction per joint per view), which is
//     exactly the information of the reported reading; they are
//     marginalised out with the rest;
//   * with dh_free, the DH offsets it selects are nuisance parameters too
//     (no prior): the bound of an estimator that refines those offsets, at
//     the arm given in `truth.robot`. Without it the arm is known.
// The bound is evaluated at the true poses, arm and joints of `truth`; the
// corners' observed values do not enter (only their ids and the Jacobian).
// It is the covariance of any unbiased estimator of that model to first
// order, e.g. Refine with RefineOptions::joint_correction_sigma_rad =
// joint_sigma_rad and the same DH offsets free.
#ifndef HANDEYE_REFINE_CRLB_H_
#define HANDEYE_REFINE_CRLB_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/sim/synthetic_scene.h"

namespace handeye {

struct CrlbOptions {
  // Per-axis standard deviation of a corner coordinate, pixels (> 0).
  double pixel_sigma = 1.0;
  // Standard deviation of every reported joint, radians (0: exact joints).
  // Needs joint readings in every sample.
  double joint_sigma_rad = 0.0;
  // DH offsets estimated alongside X and Y, kDhParametersPerJoint per joint
  // (da, dalpha, dd, dtheta; core/kinematics.h). Empty or all false: the
  // arm is known. Needs joint readings.
  std::vector<bool> dh_free;

  bool IsValid(std::string* error) const;
};

// Fills *bound with the 12 x 12 bound of [robot_side; world_side] (SI:
// radians and metres) for the views of `dataset` (its camera, target and
// corner ids), evaluated at `truth`: its robot_side, world_side and, per
// view (matched by sample id), the true joints through truth.robot when the
// samples carry joints, else the true base_from_flange. Returns false with
// *error when the options are invalid, a sample has no matching truth view,
// a corner lies behind the camera, or the information is rank deficient
// (the parameters cannot be separated by these views).
bool CramerRaoBound(const Dataset& dataset,
                    const SceneTruth& truth,
                    const CrlbOptions& options,
                    Eigen::Matrix<double, 12, 12>* bound,
                    std::string* error);

}  // namespace handeye

#endif  // HANDEYE_REFINE_CRLB_H_
