// Camera intrinsics from the dataset's own views of the target, for a
// dataset that gives none (io/formats/FORMATS.md: `camera.intrinsics` omitted):
// Zhang's planar calibration through cv::calibrateCamera (the overload
// Python calls calibrateCameraExtended), with the
// standard deviation of every estimated parameter.
#ifndef HANDEYE_IO_VISION_INTRINSICS_H_
#define HANDEYE_IO_VISION_INTRINSICS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/target.h"
#include "io/formats/report_data.h"

namespace handeye {

struct IntrinsicsOptions {
  // Views with fewer corners are left out; fewer usable views than
  // min_views is a failure (the parameters are not determined).
  int min_corners_per_view = 6;
  int min_views = 4;

  bool IsValid(std::string* error) const;
};

struct IntrinsicsSummary {
  double rms_px = 0.0;  // per-corner Euclidean reprojection RMS
  int views_used = 0;
  int corners_used = 0;
  std::vector<double> per_view_rms_px;  // of the views used, in input order
  std::vector<int> views;               // indices of the views used
  // fx fy cx cy (px), then the distortion coefficients the model estimates
  // (unitless), each with its standard deviation: OpenCV's, from the
  // Jacobian at the solution scaled by the residual variance per degree of
  // freedom (so they assume independent corner errors).
  std::vector<IntrinsicUncertainty> parameters;
  // The full covariance of `parameters` (same order, px and unitless; the
  // poses profiled out; io/vision/internal/intrinsics_covariance.h), scaled
  // by the residual rows' degrees of freedom (OpenCV's stds above divide by
  // corners - parameters instead, about sqrt(2) larger); empty when it
  // could not be formed.
  Eigen::MatrixXd covariance;
};

// Calibrates *camera from views[i] (the corners of view i; ids on
// `target`). camera->width, height and model must be set; the model
// decides the distortion estimated: pinhole none, opencv k1 k2 p1 p2 k3 (or
// k1 k2 p1 p2 when camera->distortion has 4 entries, all eight with 8),
// the wide-angle models all their coefficients (internal/intrinsics_wide.h:
// a bundle adjustment of our own, as OpenCV has none of them).
// On success *camera holds fx, fy, cx, cy and the distortion. Fails (false,
// *error naming the cause) for a target that is not planar, too few views
// with enough corners, or a calibration that does not converge to finite
// values.
bool CalibrateIntrinsics(const TargetSpec& target,
                         const std::vector<std::vector<CornerObservation>>& views,
                         const IntrinsicsOptions& options,
                         CameraModel* camera,
                         IntrinsicsSummary* summary,
                         std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_INTRINSICS_H_
