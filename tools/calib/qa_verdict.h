// The QA verdict of a calibration result: the final reprojection RMS and
// the largest standard deviations of the two unknowns against limits.
#ifndef HANDEYE_TOOLS_CALIB_QA_VERDICT_H_
#define HANDEYE_TOOLS_CALIB_QA_VERDICT_H_

#include "io/formats/report_data.h"
#include "io/formats/result_io.h"

namespace handeye {

// Thresholds of the QA verdict (`--qa_max_*`).
struct QaLimits {
  double max_rms_px = 1.0;
  double max_rotation_std_deg = 0.1;
  double max_translation_std_mm = 1.0;
};

// Checks the final reprojection RMS, and the largest rotation (deg) and
// translation (mm) standard deviation over the components (<frame>.rx ..
// .rz, .tx .. .tz) of both unknowns. A value equal to its limit passes.
// Each uncertainty row is read in its own unit: "deg" or "rad" for a
// rotation, "mm" or "m" for a translation, converted to deg and mm before
// the comparison. Checks that cannot be evaluated fail with a note (shown
// as "not available"): no corners for the RMS; no covariance (refinement
// off, or it could not be computed) or a row in another unit for the stds.
QaVerdict EvaluateQa(const CalibrationResult& result, const QaLimits& limits);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_QA_VERDICT_H_
