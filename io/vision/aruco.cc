#include "io/vision/aruco.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>

#include "io/vision/marker_edges.h"

namespace handeye {
namespace {

cv::Ptr<cv::aruco::Dictionary> Dictionary(const std::string& name,
                                          std::string* error) {
  const int index = ArucoDictionaryIndex(name);
  if (index < 0) {
    if (error != nullptr) {
      *error = "unknown ArUco dictionary '" + name +
               "' (an OpenCV predefined name such as DICT_6X6_250 or "
               "DICT_APRILTAG_36h11)";
    }
    return nullptr;
  }
  return cv::aruco::getPredefinedDictionary(index);
}

// True when `p` lies inside the convex quadrilateral `quad` grown by
// `grow` pixels.
bool InsideGrown(const Eigen::Vector2d& p,
                 const std::vector<Eigen::Vector2d>& quad,
                 double grow) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& q : quad) centre += q / quad.size();
  for (size_t i = 0; i < quad.size(); ++i) {
    const Eigen::Vector2d& a = quad[i];
    const Eigen::Vector2d& b = quad[(i + 1) % quad.size()];
    Eigen::Vector2d n(b.y() - a.y(), a.x() - b.x());
    n.normalize();
    if (n.dot(centre - a) < 0.0) n = -n;  // inwards
    if (n.dot(p - a) < -grow) return false;
  }
  return true;
}

// The saddle point of cornerSubPix (every gradient g at p in the window
// asks g . (q - p) = 0), solved with the pixels near a marker left out, so
// that a window wider than the white margin around the markers is not
// pulled by their edges. `work` is CV_32F.
bool MaskedCornerSubPix(const cv::Mat& work,
                        const std::vector<std::vector<Eigen::Vector2d>>& quads,
                        int half,
                        double grow,
                        Eigen::Vector2d* corner) {
  Eigen::Vector2d q = *corner;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const int u0 = static_cast<int>(std::lround(q.x()));
    const int v0 = static_cast<int>(std::lround(q.y()));
    if (u0 - half < 1 || v0 - half < 1 || u0 + half + 1 >= work.cols ||
        v0 + half + 1 >= work.rows) {
      return false;
    }
    Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int v = v0 - half; v <= v0 + half; ++v) {
      for (int u = u0 - half; u <= u0 + half; ++u) {
        const Eigen::Vector2d p(u, v);
        bool masked = false;
        for (const auto& quad : quads) masked = masked || InsideGrown(p, quad, grow);
        if (masked) continue;
        const Eigen::Vector2d g(
            0.5 * (work.at<float>(v, u + 1) - work.at<float>(v, u - 1)),
            0.5 * (work.at<float>(v + 1, u) - work.at<float>(v - 1, u)));
        const double r2 = (p - q).squaredNorm() / (half * half);
        const double w = std::exp(-r2);
        const Eigen::Matrix2d ggt = w * g * g.transpose();
        a += ggt;
        b += ggt * p;
      }
    }
    if (!(std::abs(a.determinant()) > 1e-9 * a.squaredNorm())) return false;
    const Eigen::Vector2d next = a.inverse() * b;
    if (!next.allFinite()) return false;
    const double step = (next - q).norm();
    q = next;
    if (step < 1e-4) break;
  }
  if ((q - *corner).norm() > 0.5 * half) return false;
  *corner = q;
  return true;
}

// Refines each interpolated corner with MaskedCornerSubPix: the markers'
// images come from a homography of the detected markers' corners, the
// pixels within kMarkerGuardPx of them are left out, and the window's half
// size is 40% of the square's image size (3..15 px). Measured on rendered
// boards (markers 3/4 of the square, squares of 20-60 px): 0.01-0.05 px,
// where cv::cornerSubPix with a window kept inside the white margin gets
// 0.03 px on large squares and up to 1.7 px on small ones.
constexpr double kMarkerGuardPx = 2.0;

void RefineCharucoCorners(
    const cv::Mat& gray,
    const cv::aruco::CharucoBoard& board,
    const std::vector<std::vector<cv::Point2f>>& marker_corners,
    const std::vector<int>& marker_ids,
    const std::vector<int>& charuco_ids,
    double pre_blur_sigma,
    std::vector<cv::Point2f>* charuco_corners) {
  std::vector<cv::Point2f> from, to;
  for (size_t i = 0; i < marker_ids.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const cv::Point3f& p = board.objPoints[marker_ids[i]][k];
      from.emplace_back(p.x, p.y);
      to.push_back(marker_corners[i][k]);
    }
  }
  cv::Mat h = cv::findHomography(from, to, 0);
  if (h.empty()) return;
  auto image_of = [&](const cv::Point3f& p) {
    const double x = h.at<double>(0, 0) * p.x + h.at<double>(0, 1) * p.y +
                     h.at<double>(0, 2);
    const double y = h.at<double>(1, 0) * p.x + h.at<double>(1, 1) * p.y +
                     h.at<double>(1, 2);
    const double w = h.at<double>(2, 0) * p.x + h.at<double>(2, 1) * p.y +
                     h.at<double>(2, 2);
    return Eigen::Vector2d(x / w, y / w);
  };
  cv::Mat work;
  gray.convertTo(work, CV_32F);
  if (pre_blur_sigma > 0.0) {
    cv::GaussianBlur(work, work, cv::Size(0, 0), pre_blur_sigma,
                     pre_blur_sigma, cv::BORDER_REPLICATE);
  }
  const float s = board.getSquareLength();
  for (size_t i = 0; i < charuco_ids.size(); ++i) {
    const cv::Point3f& corner = board.chessboardCorners[charuco_ids[i]];
    const Eigen::Vector2d c((*charuco_corners)[i].x, (*charuco_corners)[i].y);
    std::vector<std::vector<Eigen::Vector2d>> quads;
    for (int m : board.nearestMarkerIdx[charuco_ids[i]]) {
      std::vector<Eigen::Vector2d> quad;
      for (const cv::Point3f& p : board.objPoints[m]) {
        quad.push_back(image_of(p));
      }
      quads.push_back(quad);
    }
    const Eigen::Vector2d at = image_of(corner);
    const double side =
        std::min((image_of(corner + cv::Point3f(s, 0, 0)) - at).norm(),
                 (image_of(corner + cv::Point3f(0, s, 0)) - at).norm());
    const int half = std::clamp(static_cast<int>(0.4 * side), 3, 15);
    Eigen::Vector2d q = c;
    if (MaskedCornerSubPix(work, quads, half, kMarkerGuardPx, &q)) {
      (*charuco_corners)[i] = cv::Point2f(static_cast<float>(q.x()),
                                          static_cast<float>(q.y()));
    }
  }
}

// The board's markers (ids below `markers`), with the board's missing
// markers searched for again (cv::aruco::refineDetectedMarkers), using one
// adaptive threshold (a 23 px window) first: a third of the cost of
// OpenCV's default three (3, 13 and 23 px), and the same markers when all
// of the board's are then found. When that pass misses any of them,
// OpenCV's default is run and kept if it finds at least as many: a view
// with markers out of the image or hard to see then costs 1.3x, and gets
// what it got before.
void DetectBoardMarkers(const cv::Mat& gray,
                        const cv::Ptr<cv::aruco::Dictionary>& dict,
                        const cv::Ptr<cv::aruco::CharucoBoard>& board,
                        int markers,
                        std::vector<std::vector<cv::Point2f>>* corners,
                        std::vector<int>* ids) {
  auto on_board = [markers](const std::vector<int>& found) {
    return static_cast<int>(
        std::count_if(found.begin(), found.end(),
                      [markers](int id) { return id < markers; }));
  };
  auto detect = [&](const cv::Ptr<cv::aruco::DetectorParameters>& params,
                    std::vector<std::vector<cv::Point2f>>* c,
                    std::vector<int>* i) {
    std::vector<std::vector<cv::Point2f>> rejected;
    cv::aruco::detectMarkers(gray, dict, *c, *i, params, rejected);
    if (!i->empty()) {
      cv::aruco::refineDetectedMarkers(gray, board, *c, *i, rejected);
    }
  };
  const cv::Ptr<cv::aruco::DetectorParameters> one =
      cv::aruco::DetectorParameters::create();
  one->adaptiveThreshWinSizeMin = 23;
  one->adaptiveThreshWinSizeMax = 23;
  detect(one, corners, ids);
  const int first = on_board(*ids);
  if (first >= markers) return;
  std::vector<std::vector<cv::Point2f>> all_corners;
  std::vector<int> all_ids;
  detect(cv::aruco::DetectorParameters::create(), &all_corners, &all_ids);
  if (on_board(all_ids) >= first) {
    *corners = std::move(all_corners);
    *ids = std::move(all_ids);
  }
}

}  // namespace

bool ArucoOptions::IsValid(std::string* error) const {
  if (min_charuco_corners < 4) {
    if (error != nullptr) *error = "min_charuco_corners must be at least 4";
    return false;
  }
  if (min_adjacent_markers < 1 || min_adjacent_markers > 2) {
    if (error != nullptr) *error = "min_adjacent_markers must be 1 or 2";
    return false;
  }
  return true;
}

bool ArucoMarkerBits(const std::string& dictionary,
                     int id,
                     cv::Mat* bits,
                     std::string* error) {
  const cv::Ptr<cv::aruco::Dictionary> dict = Dictionary(dictionary, error);
  if (!dict) return false;
  if (id < 0 || id >= dict->bytesList.rows) {
    if (error != nullptr) {
      *error = "marker id " + std::to_string(id) + " is not in " + dictionary +
               " (ids 0.." + std::to_string(dict->bytesList.rows - 1) + ")";
    }
    return false;
  }
  cv::Mat image;
  dict->drawMarker(id, dict->markerSize + 2, image, 1);
  *bits = image / 255;
  return true;
}

bool DetectCharuco(const cv::Mat& gray,
                   const TargetSpec& target,
                   const ArucoOptions& options,
                   double subpix_pre_blur_sigma,
                   std::vector<CornerObservation>* corners,
                   std::string* error) {
  if (!options.IsValid(error)) return false;
  const cv::Ptr<cv::aruco::Dictionary> dict =
      Dictionary(target.dictionary, error);
  if (!dict) return false;
  const int markers = target.cols * target.rows / 2;
  if (markers > dict->bytesList.rows) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "a " << target.cols << "x" << target.rows << " ChArUco board needs "
          << markers << " markers; " << target.dictionary << " has "
          << dict->bytesList.rows;
      *error = out.str();
    }
    return false;
  }
  if (!(target.marker > 0.0 && target.marker < target.square)) {
    if (error != nullptr) {
      *error = "a ChArUco board needs 0 < marker < square";
    }
    return false;
  }
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  std::vector<cv::Point2f> charuco_corners;
  std::vector<int> charuco_ids;
  try {
    const cv::Ptr<cv::aruco::CharucoBoard> board =
        cv::aruco::CharucoBoard::create(target.cols,
                                        target.rows,
                                        static_cast<float>(target.square),
                                        static_cast<float>(target.marker),
                                        dict);
    DetectBoardMarkers(gray, dict, board, markers, &marker_corners,
                       &marker_ids);
    // Markers of the dictionary that are not on this board.
    for (size_t i = marker_ids.size(); i-- > 0;) {
      if (marker_ids[i] >= markers) {
        marker_ids.erase(marker_ids.begin() + i);
        marker_corners.erase(marker_corners.begin() + i);
      }
    }
    if (marker_ids.empty()) {
      if (error != nullptr) {
        *error = "no ArUco markers of " + target.dictionary +
                 " (ids 0.." + std::to_string(markers - 1) +
                 ") found in the image";
      }
      return false;
    }
    cv::aruco::interpolateCornersCharuco(marker_corners,
                                         marker_ids,
                                         gray,
                                         board,
                                         charuco_corners,
                                         charuco_ids,
                                         cv::noArray(),
                                         cv::noArray(),
                                         options.min_adjacent_markers);
    if (static_cast<int>(charuco_ids.size()) < options.min_charuco_corners) {
      if (error != nullptr) {
        std::ostringstream out;
        out << marker_ids.size() << " markers but only " << charuco_ids.size()
            << " ChArUco corners found (at least "
            << options.min_charuco_corners << " needed)";
        *error = out.str();
      }
      return false;
    }
    if (cv::aruco::testCharucoCornersCollinear(board, charuco_ids)) {
      if (error != nullptr) {
        *error = "the " + std::to_string(charuco_ids.size()) +
                 " ChArUco corners found lie in one line (no pose from them)";
      }
      return false;
    }
    if (options.refine_charuco_corners) {
      RefineCharucoCorners(gray, *board, marker_corners, marker_ids,
                           charuco_ids, subpix_pre_blur_sigma,
                           &charuco_corners);
    }
  } catch (const cv::Exception& e) {
    if (error != nullptr) {
      *error = std::string("ChArUco detection failed in OpenCV: ") + e.what();
    }
    return false;
  }
  corners->clear();
  for (size_t i = 0; i < charuco_ids.size(); ++i) {
    CornerObservation c;
    c.id = charuco_ids[i];
    c.uv = Eigen::Vector2d(charuco_corners[i].x, charuco_corners[i].y);
    corners->push_back(c);
  }
  std::sort(corners->begin(),
            corners->end(),
            [](const CornerObservation& a, const CornerObservation& b) {
              return a.id < b.id;
            });
  return true;
}

bool MarkerIdsInImage(const cv::Mat& gray, const std::string& dictionary,
                      std::vector<int>* ids, std::string* error) {
  const cv::Ptr<cv::aruco::Dictionary> dict = Dictionary(dictionary, error);
  if (!dict) return false;
  std::vector<std::vector<cv::Point2f>> marker_corners;
  ids->clear();
  try {
    cv::aruco::detectMarkers(gray, dict, marker_corners, *ids,
                             cv::aruco::DetectorParameters::create());
  } catch (const cv::Exception& e) {
    if (error != nullptr) {
      *error = std::string("marker detection failed in OpenCV: ") + e.what();
    }
    return false;
  }
  return true;
}

bool DetectMarker(const cv::Mat& gray,
                  const TargetSpec& target,
                  const ArucoOptions& options,
                  std::vector<CornerObservation>* corners,
                  std::string* error) {
  if (!options.IsValid(error)) return false;
  const cv::Ptr<cv::aruco::Dictionary> dict =
      Dictionary(target.dictionary, error);
  if (!dict) return false;
  if (target.marker_id < 0 || target.marker_id >= dict->bytesList.rows) {
    if (error != nullptr) {
      *error = "marker id " + std::to_string(target.marker_id) +
               " is not in " + target.dictionary;
    }
    return false;
  }
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> ids;
  try {
    const cv::Ptr<cv::aruco::DetectorParameters> params =
        cv::aruco::DetectorParameters::create();
    params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    cv::aruco::detectMarkers(gray, dict, marker_corners, ids, params);
  } catch (const cv::Exception& e) {
    if (error != nullptr) {
      *error = std::string("marker detection failed in OpenCV: ") + e.what();
    }
    return false;
  }
  int found = -1;
  std::ostringstream seen;
  for (size_t i = 0; i < ids.size(); ++i) {
    seen << (i == 0 ? "" : ", ") << ids[i];
    if (ids[i] != target.marker_id) continue;
    if (found >= 0) {
      if (error != nullptr) {
        *error = "marker " + std::to_string(target.marker_id) + " of " +
                 target.dictionary + " appears twice in the image";
      }
      return false;
    }
    found = static_cast<int>(i);
  }
  if (found < 0) {
    if (error != nullptr) {
      *error = "marker " + std::to_string(target.marker_id) + " of " +
               target.dictionary + " not found" +
               (ids.empty() ? std::string(" (no markers of that dictionary)")
                            : " (markers seen: " + seen.str() + ")");
    }
    return false;
  }
  std::vector<Eigen::Vector2d> quad;
  for (const cv::Point2f& p : marker_corners[found]) quad.emplace_back(p.x, p.y);
  if (options.refine_marker_edges) {
    // Falls back to OpenCV's corners when an edge cannot be measured (a
    // marker at the image border, no white margin around it).
    RefineMarkerEdges(gray, dict->markerSize + 2, &quad);
  }
  corners->assign(4, CornerObservation());
  for (int k = 0; k < 4; ++k) {
    (*corners)[k].id = k;
    (*corners)[k].uv = quad[k];
  }
  return true;
}

}  // namespace handeye
