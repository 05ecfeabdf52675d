#include "io/vision/cv_pose.h"

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace handeye {

void PoseToCv(const Rigid3d& pose, cv::Mat* rotation, cv::Mat* translation) {
  cv::eigen2cv(Eigen::Matrix3d(pose.RotationMatrix()), *rotation);
  cv::eigen2cv(Eigen::Vector3d(pose.translation), *translation);
}

bool PoseFromCv(const cv::Mat& rotation,
                const cv::Mat& translation,
                Rigid3d* pose) {
  if (translation.total() != 3 || translation.channels() != 1) return false;
  cv::Mat r64, t64;
  if (rotation.total() == 3 && rotation.channels() == 1) {
    cv::Mat rvec;
    rotation.reshape(1, 3).convertTo(rvec, CV_64F);
    cv::Rodrigues(rvec, r64);
  } else if (rotation.rows == 3 && rotation.cols == 3 &&
             rotation.channels() == 1) {
    rotation.convertTo(r64, CV_64F);
  } else {
    return false;
  }
  translation.reshape(1, 3).convertTo(t64, CV_64F);
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(r64, r);
  cv::cv2eigen(t64, t);
  if (!r.allFinite() || !t.allFinite()) return false;
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      r.determinant() < 0.0) {
    return false;
  }
  *pose = Rigid3d::FromRotationTranslation(r, t);
  return true;
}

}  // namespace handeye
