// Rigid transforms to and from OpenCV's pose containers: the one
// Eigen <-> cv::Mat pose conversion of the project (PnP here, the OpenCV
// hand-eye comparators of tools/bench and benchmarks/).
#ifndef HANDEYE_IO_VISION_CV_POSE_H_
#define HANDEYE_IO_VISION_CV_POSE_H_

#include <opencv2/core.hpp>

#include "core/rigid3.h"

namespace handeye {

// The rotation matrix (3x3) and translation (3x1) of `pose`, CV_64F.
void PoseToCv(const Rigid3d& pose, cv::Mat* rotation, cv::Mat* translation);

// A pose from OpenCV: `rotation` a 3x3 matrix or a 3-element rotation vector
// (Rodrigues), `translation` 3 elements, any float depth. False when a shape
// is wrong, a value is not finite, or the matrix is not a rotation
// (||R^T R - I||_F > 1e-6 or det R < 0).
bool PoseFromCv(const cv::Mat& rotation,
                const cv::Mat& translation,
                Rigid3d* pose);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_CV_POSE_H_
