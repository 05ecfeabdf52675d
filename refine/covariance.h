// The covariance of the refined parameters, in the tangent of formats.md.
//
// Pose blocks live on RigidRightManifold, whose tangent is formats.md's
// [rx ry rz tx ty tz] (right perturbation, radians and metres), so the
// matrix ceres::Covariance returns in tangent space is already the reported
// one; Euclidean blocks contribute their free coordinates. The result is
// (J^T J)^-1 of the whitened problem scaled by `variance_scale` (sigma_hat^2
// relative to the whitening sigma).
#ifndef HANDEYE_REFINE_COVARIANCE_H_
#define HANDEYE_REFINE_COVARIANCE_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>

#include "refine/parameter_labels.h"

namespace handeye {

struct ParameterUncertainty {
  std::string name;   // "flange_from_camera.rx", "robot.joint2.theta", ...
  double value = 0.0;  // human units
  double std = 0.0;    // human units
  std::string unit;    // "deg", "mm", "px", ""
};

struct CorrelatedPair {
  std::string first;
  std::string second;
  double correlation = 0.0;
};

struct CovarianceReport {
  // "ok" or "rank_deficient" (the data do not determine every free
  // parameter; `message` says so) or "failed".
  std::string status = "failed";
  std::string message;
  // One label per free coordinate: poses first (rx .. tz, all six: a held
  // coordinate has a zero row and column), then the Euclidean blocks' free
  // coordinates, in the order of the blocks given.
  std::vector<std::string> labels;
  Eigen::MatrixXd covariance;   // SI (rad, m, px), tangent space
  Eigen::MatrixXd correlation;  // same order
  std::vector<ParameterUncertainty> parameters;  // one per label
  std::vector<CorrelatedPair> high_correlations;  // |rho| > threshold
  // 3-sigma semi-axes (mm, descending) of the target origin in the base
  // frame through the calibrated chain, and their directions (columns).
  // Filled by the refinement, which knows the chain.
  Eigen::Vector3d target_origin_semi_axes_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d target_origin_axes = Eigen::Matrix3d::Identity();

  bool ok() const { return status == "ok"; }
};

struct CovarianceOptions {
  double variance_scale = 1.0;  // sigma_hat^2 (relative to the whitening)
  double correlation_threshold = 0.95;
  // Reciprocal condition number of J^T J below which the covariance counts
  // as rank deficient.
  double min_reciprocal_condition_number = 1e-14;
};

// Computes the covariance of the free coordinates of `blocks` (constant
// blocks are skipped). Never aborts on bad data: a rank-deficient problem
// gives status "rank_deficient" and returns false.
bool ComputeCovariance(ceres::Problem* problem,
                       const std::vector<LabeledBlock>& blocks,
                       const CovarianceOptions& options,
                       CovarianceReport* report);

// 3-sigma semi-axes of a 3x3 covariance (SI, metres) in millimetres,
// descending, with the axis directions as columns of `axes` (optional).
Eigen::Vector3d ThreeSigmaSemiAxesMm(const Eigen::Matrix3d& covariance,
                                     Eigen::Matrix3d* axes = nullptr);

}  // namespace handeye

#endif  // HANDEYE_REFINE_COVARIANCE_H_
