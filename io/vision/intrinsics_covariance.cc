#include "io/vision/internal/intrinsics_covariance.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <opencv2/calib3d.hpp>

namespace handeye {
namespace internal {

bool IntrinsicsCovariance(
    const std::vector<std::vector<cv::Point3f>>& object,
    const std::vector<std::vector<cv::Point2f>>& image,
    const std::vector<cv::Mat>& rvecs, const std::vector<cv::Mat>& tvecs,
    const cv::Mat& camera_matrix, const cv::Mat& distortion,
    int num_intrinsics, Eigen::MatrixXd* covariance) {
  const int k = num_intrinsics;
  Eigen::MatrixXd schur = Eigen::MatrixXd::Zero(k, k);
  double squared = 0.0;
  int rows = 0;
  for (size_t v = 0; v < object.size(); ++v) {
    std::vector<cv::Point2f> projected;
    cv::Mat jacobian;
    cv::projectPoints(object[v], rvecs[v], tvecs[v], camera_matrix,
                      distortion, projected, jacobian);
    // Columns of projectPoints' Jacobian: rvec (3), tvec (3), fx fy (2),
    // cx cy (2), then one per distortion coefficient passed.
    const int n = static_cast<int>(projected.size());
    Eigen::MatrixXd j_int(2 * n, k), j_pose(2 * n, 6);
    for (int r = 0; r < 2 * n; ++r) {
      for (int c = 0; c < 6; ++c) j_pose(r, c) = jacobian.at<double>(r, c);
      for (int c = 0; c < k; ++c) j_int(r, c) = jacobian.at<double>(r, 6 + c);
    }
    for (int i = 0; i < n; ++i) {
      const double du = projected[i].x - image[v][i].x;
      const double dv = projected[i].y - image[v][i].y;
      squared += du * du + dv * dv;
    }
    rows += 2 * n;
    const Eigen::MatrixXd n_pp = j_pose.transpose() * j_pose;
    const Eigen::MatrixXd n_ip = j_int.transpose() * j_pose;
    Eigen::LDLT<Eigen::MatrixXd> pose(n_pp);
    if (pose.info() != Eigen::Success) return false;
    schur += j_int.transpose() * j_int - n_ip * pose.solve(n_ip.transpose());
  }
  const int dof = rows - k - 6 * static_cast<int>(object.size());
  if (dof <= 0) return false;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(schur);
  if (!lu.isInvertible()) return false;
  *covariance = lu.inverse() * (squared / dof);
  *covariance = 0.5 * (*covariance + covariance->transpose()).eval();
  for (int i = 0; i < k; ++i) {
    if (!std::isfinite((*covariance)(i, i)) || (*covariance)(i, i) < 0.0) {
      return false;
    }
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
