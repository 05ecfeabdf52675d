#include "tools/bench/bench_opencv.h"

#include <cmath>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>

#include "io/vision/cv_pose.h"

namespace handeye {

const char* OpenCvMethodName(OpenCvMethod method) {
  switch (method) {
    case OpenCvMethod::kShah: return "shah";
    case OpenCvMethod::kLi: return "li";
    case OpenCvMethod::kPark: return "park";
    case OpenCvMethod::kTsai: return "tsai";
    case OpenCvMethod::kHoraud: return "horaud";
    case OpenCvMethod::kAndreff: return "andreff";
    case OpenCvMethod::kDaniilidis: return "daniilidis";
  }
  return "unknown";
}

std::vector<OpenCvMethod> AllOpenCvMethods() {
  return {OpenCvMethod::kShah,   OpenCvMethod::kLi,      OpenCvMethod::kPark,
          OpenCvMethod::kTsai,   OpenCvMethod::kHoraud,  OpenCvMethod::kAndreff,
          OpenCvMethod::kDaniilidis};
}

namespace {

void Push(const Rigid3d& pose, std::vector<cv::Mat>* r,
          std::vector<cv::Mat>* t) {
  r->emplace_back();
  t->emplace_back();
  PoseToCv(pose, &r->back(), &t->back());
}

}  // namespace

OpenCvAxybInput ToOpenCv(const std::vector<Rigid3d>& a,
                         const std::vector<Rigid3d>& b) {
  OpenCvAxybInput in;
  for (size_t i = 0; i < a.size(); ++i) {
    Push(a[i], &in.r_a, &in.t_a);
    Push(b[i].Inverse(), &in.r_b_inv, &in.t_b_inv);
    Push(b[i], &in.r_b, &in.t_b);
  }
  in.a = a;
  in.b = b;
  return in;
}

Rigid3d MeanRigid(const std::vector<Rigid3d>& poses) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Rigid3d& p : poses) {
    sum += p.RotationMatrix();
    t += p.translation;
  }
  if (!poses.empty()) t /= static_cast<double>(poses.size());
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0
                ? -1.0
                : 1.0;
  return Rigid3d::FromRotationTranslation(
      svd.matrixU() * d * svd.matrixV().transpose(), t);
}

bool SolveAxybOpenCv(const OpenCvAxybInput& in, OpenCvMethod method,
                     Rigid3d* x, Rigid3d* y, std::string* error) {
  cv::Mat r1, t1, r2, t2;
  try {
    if (method == OpenCvMethod::kShah || method == OpenCvMethod::kLi) {
      cv::calibrateRobotWorldHandEye(
          in.r_a, in.t_a, in.r_b, in.t_b, r1, t1, r2, t2,
          method == OpenCvMethod::kShah ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                        : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI);
      // base2world is X, gripper2cam is Y (the header).
      if (!PoseFromCv(r1, t1, x) || !PoseFromCv(r2, t2, y)) {
        *error = "OpenCV returned no rotation";
        return false;
      }
      return true;
    }
    cv::HandEyeCalibrationMethod m = cv::CALIB_HAND_EYE_PARK;
    switch (method) {
      case OpenCvMethod::kTsai: m = cv::CALIB_HAND_EYE_TSAI; break;
      case OpenCvMethod::kHoraud: m = cv::CALIB_HAND_EYE_HORAUD; break;
      case OpenCvMethod::kAndreff: m = cv::CALIB_HAND_EYE_ANDREFF; break;
      case OpenCvMethod::kDaniilidis: m = cv::CALIB_HAND_EYE_DANIILIDIS; break;
      default: break;
    }
    cv::calibrateHandEye(in.r_a, in.t_a, in.r_b_inv, in.t_b_inv, r1, t1, m);
  } catch (const cv::Exception& e) {
    *error = std::string("OpenCV: ") + e.what();
    return false;
  }
  if (!PoseFromCv(r1, t1, x)) {
    *error = "OpenCV returned no rotation";
    return false;
  }
  std::vector<Rigid3d> ys;
  ys.reserve(in.a.size());
  for (size_t i = 0; i < in.a.size(); ++i) {
    ys.push_back(in.a[i] * *x * in.b[i].Inverse());
  }
  *y = MeanRigid(ys);
  return true;
}

bool OpenCvCameraFromTarget(const CameraModel& camera,
                            const TargetSpec& target,
                            const std::vector<CornerObservation>& corners,
                            Rigid3d* camera_from_target) {
  if (corners.size() < 4 || !camera.HasIntrinsics()) return false;
  const std::vector<Eigen::Vector3d> points = CornersInTarget(target);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const CornerObservation& c : corners) {
    if (c.id < 0 || c.id >= static_cast<int>(points.size())) return false;
    const Eigen::Vector3d& p = points[c.id];
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(c.uv.x(), c.uv.y());
  }
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0,
                      1);
  std::vector<double> distortion = camera.distortion;
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, k, distortion, rvec, tvec)) return false;
    return PoseFromCv(rvec, tvec, camera_from_target);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace handeye
