#include "io/vision/pnp.h"

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "io/vision/cv_pose.h"
#include "io/vision/internal/pnp_rays.h"

namespace handeye {
namespace {

bool Fail(const std::string& message, std::string* error) {
  if (error != nullptr) *error = message;
  return false;
}

// OpenCV's IPPE or SQPnP, then solvePnPRefineLM, through the pinhole and
// OpenCV distortion model.
bool SolvePinholePnP(const CameraModel& camera,
                     const std::vector<cv::Point3d>& object,
                     const std::vector<cv::Point2d>& image, bool planar,
                     Rigid3d* pose, std::string* error) {
  const cv::Matx33d k(
      camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0);
  const cv::Mat dist(camera.distortion, /*copyData=*/true);
  cv::Mat rvec, tvec;
  try {
    const bool ok =
        cv::solvePnP(object,
                     image,
                     k,
                     dist,
                     rvec,
                     tvec,
                     false,
                     planar ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_SQPNP);
    if (!ok) return Fail("PnP found no pose for the corners", error);
    cv::solvePnPRefineLM(
        object,
        image,
        k,
        dist,
        rvec,
        tvec,
        cv::TermCriteria(
            cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-12));
  } catch (const cv::Exception& e) {
    return Fail(std::string("PnP failed in OpenCV: ") + e.what(), error);
  }
  if (!PoseFromCv(rvec, tvec, pose)) {
    return Fail("PnP returned a non-finite pose", error);
  }
  return true;
}

}  // namespace

bool EstimateCameraFromTarget(const CameraModel& camera,
                              const TargetSpec& target,
                              const std::vector<CornerObservation>& corners,
                              Rigid3d* camera_from_target,
                              double* rms_px,
                              std::string* error) {
  if (!camera.HasIntrinsics()) {
    return Fail("pose estimation needs the camera intrinsics", error);
  }
  std::string expected;
  if (!IsValidDistortionSize(camera.model, camera.distortion.size(),
                             &expected) &&
      !(camera.model == CameraModelType::kPinhole &&
        IsValidDistortionSize(CameraModelType::kOpenCv,
                              camera.distortion.size(), nullptr))) {
    return Fail(std::string("camera distortion of model '") +
                    CameraModelName(camera.model) + "' must have " +
                    expected + " coefficients",
                error);
  }
  if (corners.size() < 4) {
    return Fail("pose estimation needs at least 4 corners, got " +
                    std::to_string(corners.size()),
                error);
  }
  const std::vector<Eigen::Vector3d> points = CornersInTarget(target);
  std::vector<bool> seen(points.size(), false);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  bool planar = true;
  for (const CornerObservation& c : corners) {
    if (c.id < 0 || c.id >= static_cast<int>(points.size())) {
      std::ostringstream out;
      out << "corner id " << c.id << " is not on the target (ids 0.."
          << static_cast<int>(points.size()) - 1 << ")";
      return Fail(out.str(), error);
    }
    if (seen[c.id]) {
      return Fail("corner id " + std::to_string(c.id) + " appears twice",
                  error);
    }
    if (!c.uv.allFinite()) {
      return Fail(
          "corner id " + std::to_string(c.id) + " has a non-finite position",
          error);
    }
    seen[c.id] = true;
    const Eigen::Vector3d& p = points[c.id];
    planar = planar && std::abs(p.z()) <= 1e-12;
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(c.uv.x(), c.uv.y());
  }

  Rigid3d pose;
  if (IsWideAngle(camera.model)) {
    // Through the corners' rays (the pinhole path below is unchanged).
    std::vector<Eigen::Vector3d> in_target;
    std::vector<Eigen::Vector2d> uv;
    std::vector<int> ids;
    for (const CornerObservation& c : corners) {
      in_target.push_back(points[c.id]);
      uv.push_back(c.uv);
      ids.push_back(c.id);
    }
    std::string message;
    if (!internal::EstimatePoseFromRays(camera, in_target, uv, ids, &pose,
                                        &message)) {
      return Fail(message, error);
    }
  } else if (!SolvePinholePnP(camera, object, image, planar, &pose, error)) {
    return false;
  }
  double sum2 = 0.0;
  for (const CornerObservation& c : corners) {
    Eigen::Vector2d uv;
    if (!Project(camera, pose * points[c.id], &uv)) {
      return Fail("the PnP pose puts corner " + std::to_string(c.id) +
                      " behind the camera",
                  error);
    }
    sum2 += (uv - c.uv).squaredNorm();
  }
  *camera_from_target = pose;
  if (rms_px != nullptr) *rms_px = std::sqrt(sum2 / corners.size());
  return true;
}

}  // namespace handeye
