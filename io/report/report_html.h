// The QA report of a calibration: one self-contained HTML page (inline CSS
// and inline SVG; no script, no font, image or style sheet from anywhere
// else) that a QA engineer reads and signs. It shows, top to bottom: the
// verdict (ReportData::qa), the setup, the data, the camera and the target,
// the answer in the setup's frame names (mm, deg, with its standard
// deviations) and ready-to-paste exports, the closed forms against the
// refinement, the uncertainty (standard deviations, a correlation heat map,
// the propagated target-origin ellipsoid, what was held fixed), the
// residuals (per view, over the image, their histogram against the expected
// Rayleigh distribution), the motion diversity, leave-one-view-out and the
// per-view robot corrections.
//
// Everything comes from `result` alone (so `handeye report` can rebuild the
// page from result.yaml); a part that `result` does not carry (no
// refinement, no uncertainty, no `report` section, no ground truth) is one
// "not available: <why>" line. All text from the result is HTML-escaped.
#ifndef HANDEYE_IO_REPORT_REPORT_HTML_H_
#define HANDEYE_IO_REPORT_REPORT_HTML_H_

#include <string>

#include "io/formats/result_io.h"

namespace handeye {

// The page as a string (UTF-8). Never fails: missing data is stated on the
// page.
std::string RenderReportHtml(const CalibrationResult& result);

// One plain sentence when the fit's noise model has an estimated robot
// component (result.noise: kept by the likelihood-ratio test or asked for),
// e.g. "the robot's poses scatter by about 0.3° / 3 mm: that, not the
// camera, limits this calibration"; empty otherwise. The console and the
// report say the same.
// When CameraModelSuspect(result) the sentence is softened: the scatter is
// stated as what it looks like, and an unmodelled lens distortion named as
// the likelier cause.
std::string RobotErrorSentence(const CalibrationResult& result);

// True when the camera-model check (report.camera.distortion_suspect, see
// tools/calib/calibrate_noise.h CheckCameraDistortion) found that the
// estimated robot error at least halves once the intrinsics and a lens
// distortion are refined: the per-view robot corrections then absorbed the
// lens's systematic error, which scatters the answer beyond its sigma.
bool CameraModelSuspect(const CalibrationResult& result);

// Writes RenderReportHtml(result) to `path` atomically (io/formats/atomic_file.h).
// False with *error (one line naming the path and the system's reason) when
// it cannot be written; any existing file at `path` is then left untouched.
bool WriteReportHtml(const CalibrationResult& result,
                     const std::string& path,
                     std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_REPORT_REPORT_HTML_H_
