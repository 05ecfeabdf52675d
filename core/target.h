// Calibration targets and their corner ids (io/FORMATS.md):
//
// | type               | id of corner (r, c) | point in the target frame  |
// | chessboard         | r*cols + c          | (c*s, r*s, 0)              |
// | charuco            | r*(cols-1) + c      | ((c+1)*s, (r+1)*s, 0)      |
// | circles            | r*cols + c          | (c*s, r*s, 0)              |
// | asymmetric_circles | r*cols + c          | ((2c + r mod 2)*s, r*s, 0) |
// | points             | index in `points`   | as given                   |
//
// For chessboard, cols x rows are inner corners; for charuco, squares (so
// (cols-1) x (rows-1) inner corners); for circle grids, dots.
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
  kPoints
};

struct TargetSpec {
  TargetType type = TargetType::kChessboard;
  int cols = 0;
  int rows = 0;
  double square = 0.0;  // metres
  double marker = 0.0;  // charuco only, metres
  std::string dictionary = "DICT_6X6_250";  // charuco only
  std::vector<Eigen::Vector3d> points;      // points only
};

// Name <-> type ("chessboard", "charuco", "circles", "asymmetric_circles",
// "points"). Parse returns false for an unknown name.
const char* TargetTypeName(TargetType type);
bool ParseTargetType(const std::string& name, TargetType* type);

// Number of corner ids of the target (ids run from 0 to NumCorners - 1).
int NumCorners(const TargetSpec& target);

// corner_in_target for every id, indexed by id (io/FORMATS.md's table).
std::vector<Eigen::Vector3d> CornersInTarget(const TargetSpec& target);

}  // namespace handeye

#endif  // HANDEYE_CORE_TARGET_H_
