#include "io/vision/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "core/statistics.h"
#include "io/vision/detect.h"
#include "io/vision/image_file.h"

namespace handeye {
namespace {

const cv::Scalar kDetected(0, 200, 0);      // green (BGR)
const cv::Scalar kReprojected(0, 0, 255);   // red
const cv::Scalar kResidual(0, 230, 255);    // yellow
const cv::Scalar kRejected(255, 0, 255);    // magenta

// Sub-pixel drawing: OpenCV takes fixed-point coordinates with `kShift`
// fractional bits.
constexpr int kShift = 4;
cv::Point Fixed(double u, double v) {
  // A wild residual (a rejected view) stays drawable: OpenCV clips the line.
  constexpr double kFar = 1e6;
  if (!std::isfinite(u) || !std::isfinite(v)) u = v = -kFar;
  u = std::clamp(u, -kFar, kFar);
  v = std::clamp(v, -kFar, kFar);
  return cv::Point(static_cast<int>(std::lround(u * (1 << kShift))),
                   static_cast<int>(std::lround(v * (1 << kShift))));
}

void Caption(cv::Mat* image, const std::string& text, int line) {
  const double scale = std::max(0.4, image->cols / 1600.0);
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * scale)));
  const int height = static_cast<int>(std::lround(28 * scale));
  const cv::Point at(8, (line + 1) * height);
  // A dark outline keeps the text legible on white paper and black squares.
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(0, 0, 0), thickness + 2, cv::LINE_AA);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
}

}  // namespace

double AutoMagnification(double p95_px, double target_px) {
  if (!(p95_px > 0.0) || !(target_px > 0.0)) return 1.0;
  double best = 1.0;
  double best_error = std::abs(std::log(p95_px * best / target_px));
  for (double decade = 1.0; decade <= 1000.0; decade *= 10.0) {
    for (const double step : {1.0, 2.0, 5.0}) {
      const double factor = step * decade;
      if (factor > 1000.0) break;
      const double error = std::abs(std::log(p95_px * factor / target_px));
      if (error < best_error) {
        best = factor;
        best_error = error;
      }
    }
  }
  return best;
}

cv::Mat DrawResidualOverlay(const cv::Mat& image,
                            const std::string& sample_id,
                            const std::vector<CornerResidual>& corners,
                            double magnification) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
  } else {
    out = image.clone();
  }
  const double size = std::max(3.0, out.cols / 250.0);
  const int thickness = std::max(1, out.cols / 800);
  double sum = 0.0;
  int kept = 0;
  for (const CornerResidual& c : corners) {
    const double pu = c.u - c.du, pv = c.v - c.dv;
    cv::circle(out, Fixed(c.u, c.v), static_cast<int>(size * (1 << kShift)),
               kDetected, thickness, cv::LINE_AA, kShift);
    cv::line(out, Fixed(pu - size, pv), Fixed(pu + size, pv), kReprojected,
             thickness, cv::LINE_AA, kShift);
    cv::line(out, Fixed(pu, pv - size), Fixed(pu, pv + size), kReprojected,
             thickness, cv::LINE_AA, kShift);
    cv::line(out, Fixed(pu, pv),
             Fixed(pu + magnification * c.du, pv + magnification * c.dv),
             c.kept ? kResidual : kRejected, thickness + 1, cv::LINE_AA,
             kShift);
    if (c.kept) {
      sum += c.du * c.du + c.dv * c.dv;
      ++kept;
    }
  }
  char text[160];
  std::snprintf(text, sizeof(text),
                "view \"%s\": %d corners, RMS %.3f px (kept corners)",
                sample_id.c_str(), kept, kept > 0 ? std::sqrt(sum / kept) : 0.0);
  Caption(&out, text, 0);
  std::snprintf(text, sizeof(text),
                "residual vectors magnified x%g; green: detected, red: "
                "reprojected, magenta: rejected",
                magnification);
  Caption(&out, text, 1);
  return out;
}

bool WriteResidualOverlay(const std::string& image_path,
                          const std::string& sample_id,
                          const std::vector<CornerResidual>& corners,
                          const OverlayOptions& options,
                          const std::string& out_path,
                          double* magnification_used,
                          std::string* error) {
  cv::Mat gray;
  if (!LoadImageGray(image_path, &gray, error)) return false;
  return WriteResidualOverlay(gray, sample_id, corners, options, out_path,
                              magnification_used, error);
}

bool WriteResidualOverlay(const cv::Mat& gray,
                          const std::string& sample_id,
                          const std::vector<CornerResidual>& corners,
                          const OverlayOptions& options,
                          const std::string& out_path,
                          double* magnification_used,
                          std::string* error) {
  double magnification = options.magnification;
  if (!(magnification > 0.0)) {
    std::vector<double> norms;
    for (const CornerResidual& c : corners) {
      if (c.kept) norms.push_back(std::hypot(c.du, c.dv));
    }
    const double diagonal = std::hypot(gray.cols, gray.rows);
    magnification = AutoMagnification(Quantile(norms, 0.95), 0.025 * diagonal);
  }
  if (magnification_used != nullptr) *magnification_used = magnification;
  const cv::Mat overlay =
      DrawResidualOverlay(gray, sample_id, corners, magnification);
  std::string message;
  if (!WritePngFile(out_path, overlay, &message)) {
    if (error != nullptr) *error = message;
    return false;
  }
  return true;
}

}  // namespace handeye
