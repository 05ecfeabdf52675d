#include "refine/unknowns_prior.h"

#include <Eigen/Cholesky>

namespace handeye {

bool MakeUnknownsPrior(const Rigid3d& robot_side, const Rigid3d& world_side,
                       const Eigen::MatrixXd& covariance, UnknownsPrior* prior,
                       std::string* error) {
  if (covariance.rows() != kUnknownsTangentSize ||
      covariance.cols() != kUnknownsTangentSize) {
    *error = "the prior's covariance must be 12 x 12 (the two unknowns)";
    return false;
  }
  const Matrix12d p = 0.5 * (covariance + covariance.transpose());
  if (!p.allFinite() ||
      (covariance - covariance.transpose()).norm() > 1e-9 * p.norm()) {
    *error = "the prior's covariance is not symmetric";
    return false;
  }
  const Eigen::LLT<Matrix12d> llt(p);
  if (llt.info() != Eigen::Success) {
    *error = "the prior's covariance is not positive definite";
    return false;
  }
  // P = C C^T (C lower) => P^-1 = C^-T C^-1 = L^T L with L = C^-1, lower;
  // use the upper factor of the information instead: U^T U = P^-1.
  const Matrix12d information = llt.solve(Matrix12d::Identity());
  const Eigen::LLT<Matrix12d> info_llt(0.5 *
                                       (information + information.transpose()));
  if (info_llt.info() != Eigen::Success) {
    *error = "the prior's covariance is too ill-conditioned to invert";
    return false;
  }
  prior->robot_side = robot_side;
  prior->world_side = world_side;
  prior->sqrt_information = info_llt.matrixU();
  return true;
}

Vector12d UnknownsDisplacement(const Rigid3d& robot_side_from,
                               const Rigid3d& world_side_from,
                               const Rigid3d& robot_side_to,
                               const Rigid3d& world_side_to) {
  Vector12d d;
  const auto tangent = [](const Rigid3d& from, const Rigid3d& to,
                          double* out) {
    const Eigen::Vector3d w =
        QuaternionLog<double>(from.rotation.conjugate() * to.rotation);
    for (int i = 0; i < 3; ++i) {
      out[i] = w[i];
      out[3 + i] = to.translation[i] - from.translation[i];
    }
  };
  tangent(robot_side_from, robot_side_to, d.data());
  tangent(world_side_from, world_side_to, d.data() + 6);
  return d;
}

}  // namespace handeye
