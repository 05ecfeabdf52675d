#include "io/vision/intrinsics.h"

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "io/vision/internal/intrinsics_covariance.h"
#include "io/vision/internal/intrinsics_wide.h"

namespace handeye {

bool IntrinsicsOptions::IsValid(std::string* error) const {
  if (min_corners_per_view < 4) {
    if (error != nullptr) *error = "min_corners_per_view must be at least 4";
    return false;
  }
  if (min_views < 2) {
    if (error != nullptr) *error = "min_views must be at least 2";
    return false;
  }
  return true;
}

namespace {

// The object and image points of every view with at least
// options.min_corners_per_view corners of the target (its index into
// summary->views, the corners into summary->corners_used).
void CollectViews(const std::vector<Eigen::Vector3d>& points,
                  const std::vector<std::vector<CornerObservation>>& views,
                  const IntrinsicsOptions& options,
                  std::vector<std::vector<cv::Point3f>>* object,
                  std::vector<std::vector<cv::Point2f>>* image,
                  IntrinsicsSummary* summary) {
  for (size_t i = 0; i < views.size(); ++i) {
    if (static_cast<int>(views[i].size()) < options.min_corners_per_view) {
      continue;
    }
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> u;
    for (const CornerObservation& c : views[i]) {
      if (c.id < 0 || c.id >= static_cast<int>(points.size())) continue;
      const Eigen::Vector3d& p = points[c.id];
      o.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f);
      u.emplace_back(static_cast<float>(c.uv.x()), static_cast<float>(c.uv.y()));
    }
    if (static_cast<int>(o.size()) < options.min_corners_per_view) continue;
    object->push_back(o);
    image->push_back(u);
    summary->views.push_back(static_cast<int>(i));
    summary->corners_used += static_cast<int>(o.size());
  }
}

// cv::calibrateCamera's flags for the camera's model and the number of
// distortion coefficients it estimates: none (pinhole), 4, 8 (rational)
// or 5.
int CalibrationFlags(const CameraModel& camera, int* num_distortion) {
  *num_distortion = 0;
  if (camera.model == CameraModelType::kPinhole) {
    return cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 |
           cv::CALIB_FIX_K3;
  }
  if (camera.distortion.size() == 4) {
    *num_distortion = 4;
    return cv::CALIB_FIX_K3;
  }
  if (camera.distortion.size() == 8) {
    *num_distortion = 8;
    return cv::CALIB_RATIONAL_MODEL;
  }
  *num_distortion = 5;
  return 0;
}

// The calibrated camera matrix `k` and distortion `d` into *camera, and
// the RMS, per-view RMS and per-parameter standard deviations into
// *summary.
void StoreCalibration(const cv::Mat& k, const cv::Mat& d, double rms,
                      const cv::Mat& per_view, const cv::Mat& std_intrinsics,
                      int num_views, int num_distortion, CameraModel* camera,
                      IntrinsicsSummary* summary) {
  camera->fx = k.at<double>(0, 0);
  camera->fy = k.at<double>(1, 1);
  camera->cx = k.at<double>(0, 2);
  camera->cy = k.at<double>(1, 2);
  camera->distortion.clear();
  for (int i = 0; i < num_distortion; ++i) {
    camera->distortion.push_back(d.at<double>(i));
  }
  // calibrateCamera returns sqrt(sum |error|^2 / corners): per corner.
  summary->rms_px = rms;
  summary->views_used = num_views;
  for (int i = 0; i < per_view.rows; ++i) {
    summary->per_view_rms_px.push_back(per_view.at<double>(i));
  }
  static const char* const kNames[] = {"fx", "fy", "cx", "cy", "k1", "k2",
                                       "p1", "p2", "k3", "k4", "k5", "k6"};
  const double values[4] = {camera->fx, camera->fy, camera->cx, camera->cy};
  for (int i = 0; i < 4 + num_distortion; ++i) {
    IntrinsicUncertainty p;
    p.name = kNames[i];
    p.value = i < 4 ? values[i] : camera->distortion[i - 4];
    p.stddev = std_intrinsics.at<double>(i);
    summary->parameters.push_back(p);
  }
}

}  // namespace

bool CalibrateIntrinsics(const TargetSpec& target,
                         const std::vector<std::vector<CornerObservation>>& views,
                         const IntrinsicsOptions& options,
                         CameraModel* camera,
                         IntrinsicsSummary* summary,
                         std::string* error) {
  if (!options.IsValid(error)) return false;
  if (camera->width <= 0 || camera->height <= 0) {
    *error = "intrinsics calibration needs the image size (camera.width, "
             "camera.height)";
    return false;
  }
  const std::vector<Eigen::Vector3d> points = CornersInTarget(target);
  for (const Eigen::Vector3d& p : points) {
    if (std::abs(p.z()) > 1e-12) {
      *error = "intrinsics calibration needs a planar target (all points at "
               "z = 0); this one is not";
      return false;
    }
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  *summary = IntrinsicsSummary();
  CollectViews(points, views, options, &object, &image, summary);
  if (static_cast<int>(object.size()) < options.min_views) {
    std::ostringstream out;
    out << "intrinsics undetermined: " << object.size() << " of "
        << views.size() << " views have at least "
        << options.min_corners_per_view << " corners; calibrating fx, fy, "
        << "cx, cy and the distortion needs at least " << options.min_views
        << " views of the target at different tilts (or give "
        << "camera.intrinsics)";
    *error = out.str();
    return false;
  }

  if (IsWideAngle(camera->model)) {
    // OpenCV has no such model: internal/intrinsics_wide.h.
    std::vector<std::vector<CornerObservation>> used;
    for (int i : summary->views) used.push_back(views[i]);
    summary->views_used = static_cast<int>(used.size());
    return internal::CalibrateWideAngle(points, used, camera, summary, error);
  }
  int num_distortion = 0;
  const int flags = CalibrationFlags(*camera, &num_distortion);
  cv::Mat k, d, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0.0;
  try {
    rms = cv::calibrateCamera(
        object, image, cv::Size(camera->width, camera->height), k, d, rvecs,
        tvecs, std_intrinsics, std_extrinsics, per_view, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100,
                         1e-12));
  } catch (const cv::Exception& e) {
    *error = std::string("intrinsics calibration failed in OpenCV: ") + e.what();
    return false;
  }
  if (!std::isfinite(rms) || !cv::checkRange(k) || !cv::checkRange(d) ||
      !(k.at<double>(0, 0) > 0.0) || !(k.at<double>(1, 1) > 0.0)) {
    *error = "intrinsics calibration did not converge (non-finite or "
             "non-positive focal length)";
    return false;
  }
  StoreCalibration(k, d, rms, per_view, std_intrinsics,
                   static_cast<int>(object.size()), num_distortion, camera,
                   summary);
  if (!internal::IntrinsicsCovariance(object, image, rvecs, tvecs, k, d,
                                      4 + num_distortion,
                                      &summary->covariance)) {
    summary->covariance.resize(0, 0);
  }
  return true;
}

}  // namespace handeye
