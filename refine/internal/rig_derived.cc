#include "refine/internal/rig_derived.h"

#include "core/rig.h"
#include "core/rotation.h"

namespace handeye {

Eigen::Matrix<double, 6, 12> CameraFromCameraJacobian(
    const Rigid3d& parent_from_a, const Rigid3d& parent_from_b) {
  // D = A^-1 B. Right-perturbing B: R_D Exp(dr_b), t_D + R_A^T dt_b.
  // Right-perturbing A: R_D Exp(-R_D^T dr_a),
  // t_D + [t_D]x dr_a - R_A^T dt_a (first order).
  const Rigid3d d = CameraFromCamera(parent_from_a, parent_from_b);
  const Eigen::Matrix3d ra_t = parent_from_a.RotationMatrix().transpose();
  const Eigen::Matrix3d rd_t = d.RotationMatrix().transpose();
  Eigen::Matrix<double, 6, 12> j = Eigen::Matrix<double, 6, 12>::Zero();
  j.block<3, 3>(0, 0) = -rd_t;
  j.block<3, 3>(3, 0) = Hat(d.translation);
  j.block<3, 3>(3, 3) = -ra_t;
  j.block<3, 3>(0, 6).setIdentity();
  j.block<3, 3>(3, 9) = ra_t;
  return j;
}

namespace internal {

void PropagateDerived(const std::vector<RigDerived>& derived,
                      const std::vector<Rigid3d>& cameras,
                      CovarianceReport* report) {
  const int n = static_cast<int>(report->covariance.rows());
  const int m = n + 6 * static_cast<int>(derived.size());
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(m, n);
  l.topLeftCorner(n, n).setIdentity();
  for (size_t k = 0; k < derived.size(); ++k) {
    const RigDerived& d = derived[k];
    const Eigen::Matrix<double, 6, 12> j =
        CameraFromCameraJacobian(cameras[d.a], cameras[d.b]);
    l.block<6, 6>(n + 6 * k, 6 * d.a) = j.leftCols<6>();
    l.block<6, 6>(n + 6 * k, 6 * d.b) = j.rightCols<6>();
  }
  report->covariance = l * report->covariance * l.transpose();
  const Eigen::VectorXd sd = report->covariance.diagonal().cwiseMax(0.0)
                                 .cwiseSqrt();
  report->correlation.resize(m, m);
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) {
      const double s = sd[r] * sd[c];
      report->correlation(r, c) = s > 0.0 ? report->covariance(r, c) / s
                                          : (r == c ? 1.0 : 0.0);
    }
  }
  const char* const tangent[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (size_t k = 0; k < derived.size(); ++k) {
    const Eigen::Vector3d rotvec = LogSO3(derived[k].pose.RotationMatrix());
    for (int i = 0; i < 6; ++i) {
      const int row = n + 6 * static_cast<int>(k) + i;
      const double to_human = i < 3 ? kRadToDeg : 1e3;
      ParameterUncertainty p;
      p.name = derived[k].name + "." + tangent[i];
      p.value = (i < 3 ? rotvec[i] : derived[k].pose.translation[i - 3]) *
                to_human;
      p.std = sd[row] * to_human;
      p.unit = i < 3 ? "deg" : "mm";
      report->labels.push_back(p.name);
      report->parameters.push_back(p);
    }
  }
}

}  // namespace internal
}  // namespace handeye
