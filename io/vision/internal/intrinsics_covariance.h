// Internal to io/vision/intrinsics.cc: the full covariance of the
// intrinsics estimated by cv::calibrateCamera (OpenCV returns only their
// standard deviations).
#ifndef HANDEYE_IO_VISION_INTERNAL_INTRINSICS_COVARIANCE_H_
#define HANDEYE_IO_VISION_INTERNAL_INTRINSICS_COVARIANCE_H_

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace handeye {
namespace internal {

// Gauss-Newton covariance of the first `num_intrinsics` parameters fx fy cx
// cy k1 k2 p1 p2 k3 ... (4 + the distortion terms calibrateCamera
// estimated, in that order) with each view's pose profiled out: the
// Jacobians of cv::projectPoints at the solution, the normal matrix
// N = sum_v J_v^T J_v over [intrinsics, pose_v], the Schur complement of
// the poses, inverted and scaled by the residual variance per degree of
// freedom, sum |e|^2 / (2 corners - parameters) (as OpenCV scales its
// standard deviations). False when the normal matrix is singular.
bool IntrinsicsCovariance(
    const std::vector<std::vector<cv::Point3f>>& object,
    const std::vector<std::vector<cv::Point2f>>& image,
    const std::vector<cv::Mat>& rvecs, const std::vector<cv::Mat>& tvecs,
    const cv::Mat& camera_matrix, const cv::Mat& distortion,
    int num_intrinsics, Eigen::MatrixXd* covariance);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_VISION_INTERNAL_INTRINSICS_COVARIANCE_H_
