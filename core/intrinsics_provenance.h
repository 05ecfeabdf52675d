// Where a dataset's camera intrinsics came from and how well they are known
// (dataset.yaml: `camera.calibrated_from`, `camera.covariance`).
//
// Intrinsics calibrated from the dataset's own views (by `handeye detect`,
// or by `calibrate` itself when the file gives none) carry an error that
// the same corners can see: the calibration then refines them jointly with
// the two unknowns by default. Intrinsics given from elsewhere are held
// fixed; when their covariance is known it enters the answer's covariance.
#ifndef HANDEYE_CORE_INTRINSICS_PROVENANCE_H_
#define HANDEYE_CORE_INTRINSICS_PROVENANCE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace handeye {

// `calibrated_from` in the file.
inline constexpr const char* kCalibratedFromViews = "views";

struct IntrinsicsProvenance {
  // kCalibratedFromViews: calibrated from this dataset's own views; empty:
  // given (from elsewhere, or unknown).
  std::string calibrated_from;
  // Covariance of the intrinsics in pixels (fx fy cx cy) and unitless
  // (distortion terms), rows labelled camera.fx, camera.fy, camera.cx,
  // camera.cy, camera.k1, ...; empty when unknown.
  std::vector<std::string> labels;
  Eigen::MatrixXd covariance;

  bool FromViews() const { return calibrated_from == kCalibratedFromViews; }
  bool HasCovariance() const {
    return !labels.empty() &&
           covariance.rows() == static_cast<int>(labels.size()) &&
           covariance.cols() == covariance.rows();
  }
};

}  // namespace handeye

#endif  // HANDEYE_CORE_INTRINSICS_PROVENANCE_H_
