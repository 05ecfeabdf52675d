// `handeye verify`: has the camera (or the target) moved since a stored
// calibration? New views are tested against the stored answer, its
// covariance and its noise model (pixel sigma, robot component).
//
// The test (the verdict). The new views are fitted on their own, starting
// from the stored answer, under the stored noise model held fixed (pixel
// sigma known, robot component at its sigma; the stored camera and robot):
// the displacement of the two unknowns d = new [-] stored (12-vector, the
// covariance tangent) has, when nothing moved, covariance P_stored + P_new
// (independent data), so
//   chi2 = d^T (P_stored + P_new)^-1 d ~ chi2(12)
// and the verdict is "moved" when P(chi2(12) >= chi2) < threshold. This is
// the part of the predictive chi2 of all new residuals at the stored
// answer (below) that a move of the unknowns changes: the residuals' own
// scatter, ~2 n_corners degrees of freedom that a move does not touch and
// that a 2 % error in the stored pixel sigma shifts by several standard
// deviations, is left out of the decision.
//
// Per view (and summed): the residuals r at the stored answer, whitened by
// the stored pixel sigma, with the stored uncertainty and the robot
// component propagated, C = I + J P_stored J^T + J_robot S J_robot^T:
// chi2_view = r^T C^-1 r ~ chi2(rows) when the view is consistent.
// `residual_test` is the same over all views at once (the shared P_stored
// by Woodbury's identity).
#ifndef HANDEYE_TOOLS_CALIB_VERIFY_H_
#define HANDEYE_TOOLS_CALIB_VERIFY_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/result_io.h"
#include "io/formats/verify_io.h"
#include "io/formats/working_point_io.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/stored_calibration.h"

namespace handeye {

inline constexpr double kVerifyDefaultThreshold = 1e-3;

struct VerifyOptions {
  // The files (for the verify.yaml's paths and sha256, and to anchor the
  // dataset's image paths); may be empty for data made in memory.
  std::string result_path;
  std::string dataset_path;
  double threshold = kVerifyDefaultThreshold;  // moved when p < threshold
  bool show_detection_progress = false;
  std::vector<WorkingPointSpec> points;

  bool IsValid(std::string* error) const;
};

struct VerifyOutput {
  CalibrateStatus status = CalibrateStatus::kFailed;
  VerifyFile file;
  // The new fit and the displacement's covariance (SI, 12 x 12).
  Rigid3d new_robot_side, new_world_side;
  Matrix12d displacement_covariance = Matrix12d::Zero();
  Vector12d displacement = Vector12d::Zero();
  std::vector<std::string> lines;  // the console's
};

// Tests `dataset`'s views against `stored`. False with one line and
// out->status: kBadInput for a result of the other setup, without
// covariance, a different camera, unusable views; kUndetermined for fewer
// than 3 usable views or views that determine neither unknown.
bool Verify(const VerifyOptions& options, const CalibrationResult& stored,
            const Dataset& dataset, VerifyOutput* out, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_VERIFY_H_
