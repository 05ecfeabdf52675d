// Chessboard detection (io/vision/detect.h, DetectOptions): OpenCV's
// detectors, on a shrunk copy of a large image, and cv::cornerSubPix in the
// full image.
#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "io/vision/detect.h"

namespace handeye {
namespace {

// The inner corners of `size` found by the sector-based detector, else
// (when the options allow) the classic one; *classic says which.
bool FindChessboard(const cv::Mat& gray,
                    const cv::Size& size,
                    const DetectOptions& options,
                    std::vector<cv::Point2f>* corners,
                    bool* classic) {
  bool found = false;
  *classic = false;
  if (options.use_sector_based) {
    found = cv::findChessboardCornersSB(
        gray,
        size,
        *corners,
        cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE |
            (options.sector_based_accuracy ? cv::CALIB_CB_ACCURACY : 0));
  }
  if (!found && (options.fallback_to_classic || !options.use_sector_based)) {
    found = cv::findChessboardCorners(gray,
                                      size,
                                      *corners,
                                      cv::CALIB_CB_ADAPTIVE_THRESH |
                                          cv::CALIB_CB_NORMALIZE_IMAGE |
                                          cv::CALIB_CB_FAST_CHECK);
    *classic = true;
  }
  return found && corners->size() == static_cast<size_t>(size.area());
}

// The smallest distance between row or column neighbours of the grid.
double SmallestSpacing(const std::vector<cv::Point2f>& corners,
                       const TargetSpec& target) {
  double spacing = 1e18;
  for (int r = 0; r < target.rows; ++r) {
    for (int c = 0; c < target.cols; ++c) {
      const cv::Point2f& p = corners[r * target.cols + c];
      if (c + 1 < target.cols) {
        spacing = std::min<double>(
            spacing, cv::norm(p - corners[r * target.cols + c + 1]));
      }
      if (r + 1 < target.rows) {
        spacing = std::min<double>(
            spacing, cv::norm(p - corners[(r + 1) * target.cols + c]));
      }
    }
  }
  return spacing;
}

// cv::cornerSubPix on a copy of `gray` blurred by `sigma` (0: none). Only
// the corners' bounding box, widened by the window and the blur's reach,
// is converted and blurred: the refinement sees the same pixels as on a
// blurred full image, at a fraction of the cost on a large one.
void RefineCorners(const cv::Mat& gray,
                   int half,
                   double sigma,
                   std::vector<cv::Point2f>* corners) {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (const cv::Point2f& p : *corners) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const int reach = static_cast<int>(std::ceil(4.0 * sigma)) + 1;
  const int margin = half + 2 + reach;
  const int left = std::clamp(static_cast<int>(std::floor(x0)) - margin, 0,
                              gray.cols - 1);
  const int top = std::clamp(static_cast<int>(std::floor(y0)) - margin, 0,
                             gray.rows - 1);
  const int right = std::clamp(static_cast<int>(std::ceil(x1)) + margin + 1,
                               left + 1, gray.cols);
  const int bottom = std::clamp(static_cast<int>(std::ceil(y1)) + margin + 1,
                                top + 1, gray.rows);
  const cv::Rect roi(left, top, right - left, bottom - top);
  cv::Mat work = gray(roi);
  if (sigma > 0.0) {
    // Blur with the image's own pixels beyond the box where there are
    // any (the reach), replicating only at the image's border.
    const cv::Rect wide =
        (roi + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) &
        cv::Rect(0, 0, gray.cols, gray.rows);
    cv::Mat blurred;
    gray(wide).convertTo(blurred, CV_32F);
    cv::GaussianBlur(blurred,
                     blurred,
                     cv::Size(0, 0),
                     sigma,
                     sigma,
                     cv::BORDER_REPLICATE);
    work = blurred(roi - wide.tl());
  }
  const cv::Point2f offset(static_cast<float>(left), static_cast<float>(top));
  for (cv::Point2f& p : *corners) p -= offset;
  cv::cornerSubPix(
      work,
      *corners,
      cv::Size(half, half),
      cv::Size(-1, -1),
      cv::TermCriteria(
          cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  for (cv::Point2f& p : *corners) p += offset;
}

}  // namespace

namespace internal {

bool DetectChessboardAtScale(const cv::Mat& gray,
                             const TargetSpec& target,
                             const DetectOptions& options,
                             int factor,
                             std::vector<Eigen::Vector2d>* points,
                             std::string* error) {
  const cv::Size size(target.cols, target.rows);
  std::vector<cv::Point2f> corners;
  bool found = false, classic = false;
  try {
    if (factor > 1) {
      cv::Mat small;
      cv::resize(gray, small, cv::Size(), 1.0 / factor, 1.0 / factor,
                 cv::INTER_AREA);
      found = FindChessboard(small, size, options, &corners, &classic);
      // Pixel centres: (u + 0.5) * factor - 0.5 in the full image.
      for (cv::Point2f& p : corners) {
        p = (p + cv::Point2f(0.5f, 0.5f)) * static_cast<float>(factor) -
            cv::Point2f(0.5f, 0.5f);
      }
    } else {
      found = FindChessboard(gray, size, options, &corners, &classic);
    }
    if (found && (options.refine_corners || classic || factor > 1)) {
      int half = options.subpix_half_window;
      if (half == 0) {
        half = std::clamp(
            static_cast<int>(0.4 * SmallestSpacing(corners, target)), 2, 15);
      }
      RefineCorners(gray, half, options.subpix_pre_blur_sigma, &corners);
    }
  } catch (const cv::Exception& e) {
    if (error != nullptr) {
      *error =
          std::string("chessboard detection failed in OpenCV: ") + e.what();
    }
    return false;
  }
  if (!found) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "no chessboard of " << target.cols << " x " << target.rows
          << " inner corners found";
      *error = out.str();
    }
    return false;
  }
  points->clear();
  for (const cv::Point2f& p : corners) points->emplace_back(p.x, p.y);
  return true;
}

}  // namespace internal
}  // namespace handeye
