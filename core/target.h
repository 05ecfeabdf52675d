// Calibration targets and their corner ids (io/formats/FORMATS.md):
//
// | type               | id of corner (r, c) | point in the target frame  |
// | chessboard         | r*cols + c          | (c*s, r*s, 0)              |
// | charuco            | r*(cols-1) + c      | ((c+1)*s, (r+1)*s, 0)      |
// | circles            | r*cols + c          | (c*s, r*s, 0)              |
// | asymmetric_circles | r*cols + c          | ((2c + r mod 2)*s, r*s, 0) |
// | points             | index in `points`   | as given                   |
// | marker             | ArUco corner order  | (-m/2,-m/2) (m/2,-m/2) (m/2,m/2) (-m/2,m/2) |
// | circles, large_dot | r*cols + c          | (c*s, (rows-1-r)*s, 0)     |
//
// For chessboard, cols x rows are inner corners; for charuco, squares (so
// (cols-1) x (rows-1) inner corners); for circle grids, dots. A marker is
// one ArUco / AprilTag marker of side m (the outer edge of its black
// border), its four corners in OpenCV's order (clockwise from the top-left
// of the printed marker), the origin at its centre, x to the right and y
// down the printed marker. A circles grid with origin_marker kLargeDot is
// ROS-Industrial's "modified circle grid": one larger dot marks the origin,
// x runs along the row of the large dot and y up the page away from it, so
// z comes out of the printed side (ROS-I's target frame; every other type
// has z into the print).
#ifndef HANDEYE_CORE_TARGET_H_
#define HANDEYE_CORE_TARGET_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace handeye {

enum class TargetType {
  kChessboard,
  kCharuco,
  kCircles,
  kAsymmetricCircles,
  kPoints,
  kMarker
};

// What marks the origin of a circles grid: nothing (the detector picks
// one of the grid's symmetric labellings), or ROS-Industrial's large dot.
enum class OriginMarker { kNone, kLargeDot };

struct TargetSpec {
  TargetType type = TargetType::kChessboard;
  int cols = 0;
  int rows = 0;
  double square = 0.0;  // metres
  double marker = 0.0;  // charuco and marker: marker side, metres
  std::string dictionary = "DICT_6X6_250";  // charuco and marker
  int marker_id = 0;                        // marker only
  OriginMarker origin_marker = OriginMarker::kNone;  // circles only
  std::vector<Eigen::Vector3d> points;      // points only
};

// Name <-> type ("chessboard", "charuco", "circles", "asymmetric_circles",
// "points", "marker"). Parse returns false for an unknown name.
const char* TargetTypeName(TargetType type);
bool ParseTargetType(const std::string& name, TargetType* type);

// OpenCV's predefined ArUco / AprilTag dictionary names, in the order of
// cv::aruco::PREDEFINED_DICTIONARY_NAME (DICT_4X4_50 = 0 ...
// DICT_APRILTAG_36h11 = 20). Returns the index, or -1 for another name.
int ArucoDictionaryIndex(const std::string& name);
// The name of dictionary `index` of that order, or "" when out of range.
std::string ArucoDictionaryName(int index);
// Number of markers of a predefined dictionary (ids 0..size-1); 0 for an
// unknown name. Checked against OpenCV's tables in tests/io/vision.
int ArucoDictionarySize(const std::string& name);

// "origin_marker" names: "none" | "large_dot".
const char* OriginMarkerName(OriginMarker marker);
bool ParseOriginMarker(const std::string& name, OriginMarker* marker);

// True for ROS-Industrial's modified circle grid (z out of the print).
inline bool HasLargeDotOrigin(const TargetSpec& target) {
  return target.type == TargetType::kCircles &&
         target.origin_marker == OriginMarker::kLargeDot;
}

// Number of corner ids of the target (ids run from 0 to NumCorners - 1).
int NumCorners(const TargetSpec& target);

// corner_in_target for every id, indexed by id (io/formats/FORMATS.md's table).
std::vector<Eigen::Vector3d> CornersInTarget(const TargetSpec& target);

}  // namespace handeye

#endif  // HANDEYE_CORE_TARGET_H_
