// Residual overlays: one view's image with its detected corners, the corners
// reprojected through the calibrated chain, and the residual vectors
// magnified so that sub-pixel errors are visible (`handeye calibrate
// --overlays`, DIR/overlays/<id>.png).
#ifndef HANDEYE_IO_VISION_OVERLAY_H_
#define HANDEYE_IO_VISION_OVERLAY_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/formats/report_data.h"

namespace handeye {

struct OverlayOptions {
  // Residual vectors are drawn `magnification` times their length; <= 0
  // picks a factor from 1-2-5 steps so that the 95th-percentile residual is
  // drawn about 2.5% of the image diagonal long (AutoMagnification).
  double magnification = 0.0;
};

// The 1-2-5 factor (1, 2, 5, 10, 20, ...; at least 1, at most 1000) that
// draws a residual of `p95_px` closest to `target_px` long. 1 for p95 <= 0.
double AutoMagnification(double p95_px, double target_px);

// Draws on a BGR copy of `image` (grey or BGR, 8 bit): a green circle at
// each detected corner (u, v), a red cross at the reprojection
// (u - du, v - dv), and a yellow line from the reprojection along the
// magnified residual (magenta for corners rejected as outliers); a caption
// states the magnification, the view and its RMS. `corners` are the view's
// rows of ReportData::corners.
cv::Mat DrawResidualOverlay(const cv::Mat& image,
                            const std::string& sample_id,
                            const std::vector<CornerResidual>& corners,
                            double magnification);

// Reads `image_path`, draws the overlay and writes it as PNG to `out_path`
// atomically. False with *error naming the path when the image cannot be
// read or the PNG cannot be written (an existing file is left untouched).
// *magnification_used receives the factor drawn (may be null).
bool WriteResidualOverlay(const std::string& image_path,
                          const std::string& sample_id,
                          const std::vector<CornerResidual>& corners,
                          const OverlayOptions& options,
                          const std::string& out_path,
                          double* magnification_used,
                          std::string* error);

// As above with the image already decoded (grey or BGR, 8 bit).
bool WriteResidualOverlay(const cv::Mat& image,
                          const std::string& sample_id,
                          const std::vector<CornerResidual>& corners,
                          const OverlayOptions& options,
                          const std::string& out_path,
                          double* magnification_used,
                          std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_OVERLAY_H_
