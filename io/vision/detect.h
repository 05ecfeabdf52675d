// Target detection in one grey image: chessboard corners and circle-grid
// dot centres, returned as CornerObservations with io/formats/FORMATS.md's ids.
//
// Corner ids and the 180-degree ambiguity. The detectors return the points
// row by row, but a symmetric board looks the same after a half turn (and a
// square one after a quarter turn), so which physical corner is id 0 is a
// choice. DetectTarget makes it the same way in every image:
//  * among the relabellings that map the target's layout (core/target.h)
//    onto itself, it keeps those that see the board from the front, the
//    printed side facing the camera: the target's +x, +y keep the
//    handedness of the image's +u, +v (det d(u,v)/d(x,y) > 0), and
//  * of those, the one whose target +x axis points closest to the image's
//    +u (to the right).
// So id 0 is the corner the rendered pose puts at target (0, 0) whenever
// the board's x axis is rolled by less than 90 degrees (45 for a square
// board) from the image's u axis. A camera rolled further between views
// gets the rotated labelling; resolving that from the robot motion is the
// job of a later stage, not of detection.
//
// Targets that carry their own labelling are not relabelled that way:
// ChArUco corners and marker corners come with their ids (io/vision/aruco.h), and
// ROS-Industrial's modified circle grid (circles with origin_marker
// large_dot) is labelled by its large dot: the dot with the largest area
// (relative to its grid cell's, so that perspective does not decide) among
// the four corners of the grid gets the origin's id (rows-1)*cols, and of
// the relabellings that put it there the one that sees the print from the
// front (its z axis, out of the print, towards the camera).
#ifndef HANDEYE_IO_VISION_DETECT_H_
#define HANDEYE_IO_VISION_DETECT_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/dataset.h"
#include "core/target.h"
#include "io/vision/aruco.h"
#include "io/vision/circle_grid.h"

namespace handeye {

struct DetectOptions {
  // Chessboard: OpenCV's sector-based detector (cv::findChessboardCornersSB
  // with CALIB_CB_NORMALIZE_IMAGE | CALIB_CB_EXHAUSTIVE, and
  // CALIB_CB_ACCURACY when `sector_based_accuracy`); when it fails and
  // `fallback_to_classic` is set, the classic cv::findChessboardCorners
  // (adaptive threshold, image normalisation, and the fast check that
  // gives up on an image without a board: 5 s otherwise on a noisy one).
  bool use_sector_based = true;
  // CALIB_CB_ACCURACY upsamples the image: 4x slower, and on rendered
  // boards still 0.04-0.2 px off on tilted views, where cv::cornerSubPix
  // below gets 0.02 px. Off by default since the corners are refined.
  bool sector_based_accuracy = false;
  bool fallback_to_classic = true;
  // A chessboard in an image whose longer side exceeds detect_max_side px
  // is searched in a copy shrunk by the smallest integer factor that
  // brings it within (cv::INTER_AREA), and its corners are then refined
  // by cv::cornerSubPix in the full image (the window below, in full-size
  // pixels): a 1600 x 1200 image is searched at 800 x 600, about 4x
  // faster, with the accuracy of the full image. When the shrunk copy
  // shows no board, the full image is searched. 0: always the full image.
  int detect_max_side = 1000;
  // Refine the chessboard corners with cv::cornerSubPix (always done after
  // the classic detector). Half window in pixels; 0 picks 40% of the
  // smallest corner spacing, clamped to [2, 15]. The refinement runs on a
  // copy blurred by subpix_pre_blur_sigma px (0: none): on sharp,
  // aliased edges cornerSubPix's gradients are biased by ~0.05 px, a
  // symmetric blur removes that and does not move an X-corner.
  bool refine_corners = true;
  int subpix_half_window = 0;
  double subpix_pre_blur_sigma = 1.0;
  // Circle grids.
  CircleGridOptions circles;
  // A modified circle grid's origin dot must have at least this many times
  // the median dot's area (relative to its grid cell), and the next largest
  // corner dot at most 1 / this of it.
  double large_dot_min_area_ratio = 1.3;
  // ChArUco and single markers.
  ArucoOptions aruco;

  bool IsValid(std::string* error) const;
};

// Detects `target` (chessboard, circles, asymmetric_circles, charuco or
// marker) in an 8-bit image (grey, or BGR / BGRA, converted). On success
// *corners holds one observation per target corner seen, sorted by id, in
// pixels (OpenCV convention: origin at the centre of the top-left pixel):
// every corner for the grids and the marker, the corners seen for a
// ChArUco board. Fails (false, *error = one line naming the target and the
// reason) when the board is not found (completely, for the grids), when the
// target type has no detector (points), or for an empty or unsupported
// image. Never throws.
bool DetectTarget(const cv::Mat& gray,
                  const TargetSpec& target,
                  const DetectOptions& options,
                  std::vector<CornerObservation>* corners,
                  std::string* error);

// Reads an image file (PNG, JPEG, TIFF, WebP, BMP, PNM) as 8-bit grey
// (io/vision/image_file.h; for PNG and JPEG the pixels cv::imread's
// IMREAD_GRAYSCALE gives). Fails with a message naming
// `path` when the file is missing, not a regular file, unreadable, in
// another format, or cannot be decoded (corrupt or truncated).
bool LoadImageGray(const std::string& path, cv::Mat* gray, std::string* error);

namespace internal {

// The relabelling rule of the header, exposed for tests. points[k] is the
// image position of the detector's k-th point, labelled id k in the
// detector's (layout-consistent) order. On success (*ids)[k] is the id
// assigned to points[k]. Fails when no symmetry of the layout fits the
// points (a detector order that is not the layout's). With `origin_point`
// >= 0 (the index in `points` of a modified grid's large dot) the
// relabelling is the one that gives that point the id of the layout's
// origin (the header's rule for large_dot grids).
bool OrderIds(const TargetSpec& target,
              const std::vector<Eigen::Vector2d>& points,
              std::vector<int>* ids,
              std::string* error,
              int origin_point = -1);

// The chessboard's inner corners in the detector's row-by-row order,
// searched in `gray` shrunk by the integer `factor` (1: as it is) and
// refined by cv::cornerSubPix in `gray` itself (DetectOptions'
// detect_max_side; exposed so that tests can take the shrunk path alone).
// False with *error when the board is not found in the shrunk image.
bool DetectChessboardAtScale(const cv::Mat& gray,
                             const TargetSpec& target,
                             const DetectOptions& options,
                             int factor,
                             std::vector<Eigen::Vector2d>* points,
                             std::string* error);

// The index in `points` (a cols x rows grid in the detector's order) of the
// large origin dot among the four corner dots, from the dots' image areas
// (io/vision/circle_grid.h); -1 with *error when no corner dot stands out by
// `min_ratio`.
int FindLargeDot(const TargetSpec& target,
                 const std::vector<Eigen::Vector2d>& points,
                 const std::vector<double>& areas,
                 double min_ratio,
                 std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_VISION_DETECT_H_
