#include "io/vision/detect.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "io/vision/image_file.h"

namespace handeye {
namespace {

// Least-squares homography from `from` to `to`; false when degenerate.
bool FitHomography(const std::vector<Eigen::Vector2d>& from,
                   const std::vector<Eigen::Vector2d>& to,
                   Eigen::Matrix3d* h) {
  std::vector<cv::Point2d> a, b;
  for (size_t i = 0; i < from.size(); ++i) {
    a.emplace_back(from[i].x(), from[i].y());
    b.emplace_back(to[i].x(), to[i].y());
  }
  cv::Mat m;
  try {
    m = cv::findHomography(a, b, 0);
  } catch (const cv::Exception&) {
    return false;
  }
  if (m.empty()) return false;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) (*h)(r, c) = m.at<double>(r, c);
  }
  return h->allFinite();
}

// d(u, v)/d(x, y) of a homography at x.
Eigen::Matrix2d HomographyJacobian(const Eigen::Matrix3d& h,
                                   const Eigen::Vector2d& x) {
  const Eigen::Vector3d p = h * x.homogeneous();
  Eigen::Matrix2d jac;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      jac(r, c) = (h(r, c) - p[r] / p[2] * h(2, c)) / p[2];
    }
  }
  return jac;
}

bool DetectChessboard(const cv::Mat& gray,
                      const TargetSpec& target,
                      const DetectOptions& options,
                      std::vector<Eigen::Vector2d>* points,
                      std::string* error) {
  const int longer = std::max(gray.cols, gray.rows);
  const int factor =
      options.detect_max_side > 0
          ? (longer + options.detect_max_side - 1) / options.detect_max_side
          : 1;
  if (factor > 1 && internal::DetectChessboardAtScale(
                        gray, target, options, factor, points, error)) {
    return true;
  }
  return internal::DetectChessboardAtScale(gray, target, options, 1, points,
                                           error);
}

}  // namespace

bool DetectOptions::IsValid(std::string* error) const {
  if (subpix_half_window < 0 || subpix_half_window > 50) {
    if (error != nullptr) *error = "subpix_half_window must be in [0, 50]";
    return false;
  }
  if (detect_max_side < 0) {
    if (error != nullptr) *error = "detect_max_side must be >= 0";
    return false;
  }
  if (!(subpix_pre_blur_sigma >= 0.0 && subpix_pre_blur_sigma <= 10.0)) {
    if (error != nullptr) *error = "subpix_pre_blur_sigma must be in [0, 10]";
    return false;
  }
  if (!(large_dot_min_area_ratio > 1.0)) {
    if (error != nullptr) *error = "large_dot_min_area_ratio must be > 1";
    return false;
  }
  return circles.IsValid(error) && aruco.IsValid(error);
}

namespace internal {

bool OrderIds(const TargetSpec& target,
              const std::vector<Eigen::Vector2d>& points,
              std::vector<int>* ids,
              std::string* error,
              int origin_point) {
  std::vector<Eigen::Vector2d> layout;
  for (const Eigen::Vector3d& p : CornersInTarget(target)) {
    layout.emplace_back(p.x() / target.square, p.y() / target.square);
  }
  const size_t n = layout.size();
  if (points.size() != n || n < 4) {
    if (error != nullptr) {
      *error = "the detector returned " + std::to_string(points.size()) +
               " points for a target of " + std::to_string(n);
    }
    return false;
  }
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : layout) centroid += p / n;

  // The symmetries of the layout among the 8 of the square, as
  // permutations of the ids.
  std::vector<std::vector<int>> symmetries;
  for (int reflect = 0; reflect < 2; ++reflect) {
    for (int quarter = 0; quarter < 4; ++quarter) {
      Eigen::Matrix2d m =
          Eigen::Rotation2Dd(quarter * M_PI / 2).toRotationMatrix();
      if (reflect == 1) m = m * Eigen::Vector2d(1.0, -1.0).asDiagonal();
      std::vector<int> perm(n, -1);
      bool ok = true;
      for (size_t k = 0; k < n && ok; ++k) {
        const Eigen::Vector2d q = centroid + m * (layout[k] - centroid);
        for (size_t j = 0; j < n; ++j) {
          if ((layout[j] - q).norm() < 1e-6) {
            perm[k] = static_cast<int>(j);
            break;
          }
        }
        ok = perm[k] >= 0;
      }
      if (ok) symmetries.push_back(perm);
    }
  }

  double spacing = 1e18;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      spacing = std::min(spacing, (layout[i] - layout[j]).norm());
    }
  }
  // The side of the print that faces the camera: a layout whose z axis
  // points into the print keeps the image's handedness; a modified grid's
  // (z out of the print) reverses it.
  const double front = HasLargeDotOrigin(target) ? -1.0 : 1.0;
  int origin_id = -1;
  if (origin_point >= 0) {
    for (size_t j = 0; j < n; ++j) {
      if (layout[j].norm() < 1e-9) origin_id = static_cast<int>(j);
    }
  }
  int best = -1;
  double best_cos = -2.0;
  for (size_t s = 0; s < symmetries.size(); ++s) {
    std::vector<Eigen::Vector2d> relabelled(n);
    for (size_t k = 0; k < n; ++k) relabelled[k] = layout[symmetries[s][k]];
    Eigen::Matrix3d h;
    if (!FitHomography(relabelled, points, &h)) continue;
    const Eigen::Matrix2d jac = HomographyJacobian(h, centroid);
    if (s == 0) {
      // The identity: check that the detector's order is the layout's (the
      // other symmetries fit equally well).
      double sum2 = 0.0;
      for (size_t k = 0; k < n; ++k) {
        sum2 += (((h * relabelled[k].homogeneous()).hnormalized()) - points[k])
                    .squaredNorm();
      }
      const double rms = std::sqrt(sum2 / n);
      const double image_spacing =
          spacing * std::sqrt(std::abs(jac.determinant()));
      if (!(rms <= 0.5 * image_spacing)) {
        if (error != nullptr) {
          std::ostringstream out;
          out << "the detected points do not follow the target's layout "
                 "(homography residual "
              << rms << " px for a spacing of " << image_spacing << " px)";
          *error = out.str();
        }
        return false;
      }
    }
    if (!(front * jac.determinant() > 0.0)) continue;
    if (origin_point >= 0) {
      if (symmetries[s][origin_point] == origin_id) best = static_cast<int>(s);
      continue;
    }
    const double cos_to_u = jac(0, 0) / jac.col(0).norm();
    if (cos_to_u > best_cos + 1e-9) {
      best_cos = cos_to_u;
      best = static_cast<int>(s);
    }
  }
  if (best < 0) {
    if (error != nullptr) {
      *error = origin_point >= 0
                   ? "the large dot is at a corner of the grid that no "
                     "front view of the layout puts at the origin (are cols "
                     "and rows swapped?)"
                   : "the detected points show the target mirrored (seen "
                     "from the back)";
    }
    return false;
  }
  *ids = symmetries[best];
  return true;
}

int FindLargeDot(const TargetSpec& target,
                 const std::vector<Eigen::Vector2d>& points,
                 const std::vector<double>& areas,
                 double min_ratio,
                 std::string* error) {
  const int cols = target.cols, rows = target.rows;
  if (cols < 2 || rows < 2 || points.size() != areas.size() ||
      points.size() != static_cast<size_t>(cols * rows)) {
    if (error != nullptr) *error = "no grid to find the large dot in";
    return -1;
  }
  // Area relative to the dot's grid cell (the parallelogram of the vectors
  // to its row and column neighbours), so that perspective cancels.
  auto at = [&](int r, int c) { return points[r * cols + c]; };
  std::vector<double> relative(points.size());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int cn = c + 1 < cols ? c + 1 : c - 1;
      const int rn = r + 1 < rows ? r + 1 : r - 1;
      const Eigen::Vector2d du = at(r, cn) - at(r, c);
      const Eigen::Vector2d dv = at(rn, c) - at(r, c);
      const double cell = std::abs(du.x() * dv.y() - du.y() * dv.x());
      relative[r * cols + c] = cell > 0.0 ? areas[r * cols + c] / cell : 0.0;
    }
  }
  std::vector<double> sorted = relative;
  std::nth_element(
      sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const int corner_ids[4] = {
      0, cols - 1, (rows - 1) * cols, rows * cols - 1};
  int best = -1;
  double first = 0.0, second = 0.0;
  for (int k : corner_ids) {
    if (relative[k] > first) {
      second = first;
      first = relative[k];
      best = k;
    } else if (relative[k] > second) {
      second = relative[k];
    }
  }
  if (best < 0 || !(first >= min_ratio * median) ||
      !(second * min_ratio <= first)) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "no corner dot of the modified circle grid is larger than the "
             "others (largest corner dot "
          << (median > 0.0 ? first / median : 0.0)
          << "x the median dot's area, next " << (median > 0.0 ? second / median : 0.0)
          << "x; need " << min_ratio << "x)";
      *error = out.str();
    }
    return -1;
  }
  return best;
}

}  // namespace internal

bool DetectTarget(const cv::Mat& image,
                  const TargetSpec& target,
                  const DetectOptions& options,
                  std::vector<CornerObservation>* corners,
                  std::string* error) {
  if (!options.IsValid(error)) return false;
  if (image.empty() || image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 &&
       image.channels() != 4)) {
    if (error != nullptr) {
      *error = "detection needs a non-empty 8-bit grey or colour image";
    }
    return false;
  }
  const bool aruco = target.type == TargetType::kCharuco ||
                     target.type == TargetType::kMarker;
  if (target.type == TargetType::kMarker && !(target.marker > 0.0)) {
    if (error != nullptr) *error = "cannot detect a marker of side 0";
    return false;
  }
  if (target.type != TargetType::kMarker &&
      (target.cols < 3 || target.rows < 3 || !(target.square > 0.0))) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "cannot detect a " << target.cols << " x " << target.rows
          << " target with square " << target.square
          << " (at least 3 x 3 and a positive square)";
      *error = out.str();
    }
    return false;
  }
  cv::Mat gray = image;
  try {
    if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    if (image.channels() == 4) cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } catch (const cv::Exception& e) {
    if (error != nullptr)
      *error = std::string("colour conversion: ") + e.what();
    return false;
  }

  if (aruco) {
    const bool ok =
        target.type == TargetType::kCharuco
            ? DetectCharuco(gray,
                            target,
                            options.aruco,
                            options.subpix_pre_blur_sigma,
                            corners,
                            error)
            : DetectMarker(gray, target, options.aruco, corners, error);
    if (!ok && error != nullptr && target.type == TargetType::kCharuco) {
      std::ostringstream out;
      out << "charuco " << target.cols << "x" << target.rows << " ("
          << target.dictionary << "): " << *error;
      *error = out.str();
    }
    return ok;
  }
  std::vector<Eigen::Vector2d> points;
  std::vector<double> areas;
  switch (target.type) {
    case TargetType::kChessboard:
      if (!DetectChessboard(gray, target, options, &points, error)) {
        return false;
      }
      break;
    case TargetType::kCircles:
    case TargetType::kAsymmetricCircles:
      try {
        if (!FindCircleGrid(
                gray, target, options.circles, &points, error, &areas)) {
          return false;
        }
      } catch (const cv::Exception& e) {
        if (error != nullptr) {
          *error = std::string("circle grid detection failed in OpenCV: ") +
                   e.what();
        }
        return false;
      }
      break;
    default:
      if (error != nullptr) {
        *error = std::string("no detector for targets of type '") +
                 TargetTypeName(target.type) + "' yet";
      }
      return false;
  }

  int origin_point = -1;
  if (HasLargeDotOrigin(target)) {
    origin_point = internal::FindLargeDot(
        target, points, areas, options.large_dot_min_area_ratio, error);
    if (origin_point < 0) return false;
  }
  std::vector<int> ids;
  if (!internal::OrderIds(target, points, &ids, error, origin_point)) {
    return false;
  }
  corners->assign(points.size(), CornerObservation());
  for (size_t k = 0; k < points.size(); ++k) {
    (*corners)[ids[k]].id = ids[k];
    (*corners)[ids[k]].uv = points[k];
  }
  return true;
}

bool LoadImageGray(const std::string& path, cv::Mat* gray, std::string* error) {
  std::string message;
  if (!ReadImageFile(path, ImageChannels::kGray, gray, &message)) {
    if (error != nullptr) *error = message;
    return false;
  }
  return true;
}

}  // namespace handeye
