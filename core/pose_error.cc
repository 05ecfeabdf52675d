#include "core/pose_error.h"

#include "core/rotation.h"

namespace handeye {

Eigen::Matrix<double, 6, 1> PoseTangentError(const Rigid3d& estimate,
                                             const Rigid3d& reference) {
  const Eigen::Quaterniond q_estimate = estimate.rotation.normalized();
  const Eigen::Quaterniond q_reference = reference.rotation.normalized();
  Eigen::Matrix<double, 6, 1> d;
  d.head<3>() = QuaternionLog(q_reference.conjugate() * q_estimate);
  d.tail<3>() = estimate.translation - reference.translation;
  return d;
}

}  // namespace handeye
