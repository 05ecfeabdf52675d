// ArUco-based targets in one grey image, through OpenCV 4.6's contrib
// `aruco` module: ChArUco boards (partial views, every corner by its id)
// and single ArUco / AprilTag markers (four corners). Ids and positions are
// io/formats/FORMATS.md's (core/target.h).
//
// ChArUco. OpenCV 4.6's cv::aruco::CharucoBoard::create(cols, rows, s, m)
// puts the board's origin at the outer corner of the top-left square (a
// black one), x along the first row of squares, y down the printed board;
// marker k sits in the k-th white square in row-major order, and inner
// corner k = r*(cols-1) + c lies at ((c+1)s, (r+1)s, 0): exactly
// CornersInTarget. (OpenCV before 4.6 put the origin at the bottom-left,
// y up: a board frame taken from an older tool differs by that flip.)
// Markers are found with cv::aruco::detectMarkers and
// refineDetectedMarkers; the corners between them come from
// cv::aruco::interpolateCornersCharuco (a local homography of two
// adjacent markers) and are then refined as cv::cornerSubPix does (the
// saddle point where every gradient in the window is orthogonal to its
// offset), on a copy blurred by DetectOptions' pre-blur, with the pixels
// within 2 px of a marker left out: the markers' edges would pull the
// estimate, and a window kept inside the white margin around them is too
// small on small or steeply tilted squares.
//
// Single marker. detectMarkers finds it; each of the four sides of its
// black border is then measured to sub-pixel precision (io/vision/marker_edges.h):
// the mid-level
// crossing of the grey profile across the edge, sampled along the middle
// 60% of the side, is fitted by a quadratic (a straight edge under
// perspective, slightly curved by lens distortion), and the corners are the
// intersections of adjacent fits. An L-shaped corner has no saddle for
// cornerSubPix, whose estimate is pulled inwards by the blur.
#ifndef HANDEYE_IO_VISION_ARUCO_H_
#define HANDEYE_IO_VISION_ARUCO_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/dataset.h"
#include "core/target.h"

namespace handeye {

struct ArucoOptions {
  // A ChArUco view needs at least this many corners (PnP needs 4, not all
  // in one line).
  int min_charuco_corners = 4;
  // Minimum number of markers next to a ChArUco corner for it to be
  // interpolated (interpolateCornersCharuco's minMarkers: 1 or 2).
  int min_adjacent_markers = 2;
  // Refine the interpolated ChArUco corners with cornerSubPix (below).
  bool refine_charuco_corners = true;
  // Measure the single marker's sides (above); off: OpenCV's sub-pixel
  // corners.
  bool refine_marker_edges = true;

  bool IsValid(std::string* error) const;
};

// Detects a charuco target in an 8-bit grey image. *corners holds the
// corners seen (a partial view is fine), sorted by id. Fails for an unknown
// dictionary, a board with more markers than its dictionary has, no
// markers found, fewer than options.min_charuco_corners corners or corners
// all in one line. `subpix_pre_blur_sigma` is DetectOptions' blur.
bool DetectCharuco(const cv::Mat& gray,
                   const TargetSpec& target,
                   const ArucoOptions& options,
                   double subpix_pre_blur_sigma,
                   std::vector<CornerObservation>* corners,
                   std::string* error);

// Detects a marker target (target.marker_id of target.dictionary):
// *corners holds its four corners, ids 0..3. Fails when that marker is not
// in the image (the message lists the ids that are) or appears twice.
bool DetectMarker(const cv::Mat& gray,
                  const TargetSpec& target,
                  const ArucoOptions& options,
                  std::vector<CornerObservation>* corners,
                  std::string* error);

// The ids of the markers of `dictionary` (an OpenCV name) in an 8-bit grey
// image, as detectMarkers finds them (a marker seen twice is listed twice).
// Fails for an unknown dictionary or an OpenCV error.
bool MarkerIdsInImage(const cv::Mat& gray, const std::string& dictionary,
                      std::vector<int>* ids, std::string* error);

// The bits of marker `id` of dictionary `dictionary` with its one-bit black
// border: an (n+2) x (n+2) CV_8UC1 of 0 (black) and 1 (white), row 0 at the
// top of the printed marker. Fails for an unknown name or an id outside the
// dictionary.
bool ArucoMarkerBits(const std::string& dictionary,
                     int id,
                     cv::Mat* bits,
                     std::string* error);


}  // namespace handeye

#endif  // HANDEYE_IO_VISION_ARUCO_H_
