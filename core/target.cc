#include "core/target.h"

namespace handeye {

const char* TargetTypeName(TargetType type) {
  switch (type) {
    case TargetType::kChessboard:
      return "chessboard";
    case TargetType::kCharuco:
      return "charuco";
    case TargetType::kCircles:
      return "circles";
    case TargetType::kAsymmetricCircles:
      return "asymmetric_circles";
    case TargetType::kPoints:
      return "points";
  }
  return "unknown";
}

bool ParseTargetType(const std::string& name, TargetType* type) {
  for (TargetType t :
       {TargetType::kChessboard, TargetType::kCharuco, TargetType::kCircles,
        TargetType::kAsymmetricCircles, TargetType::kPoints}) {
    if (name == TargetTypeName(t)) {
      *type = t;
      return true;
    }
  }
  return false;
}

int NumCorners(const TargetSpec& target) {
  switch (target.type) {
    case TargetType::kCharuco:
      return target.cols > 1 && target.rows > 1
                 ? (target.cols - 1) * (target.rows - 1)
                 : 0;
    case TargetType::kPoints:
      return static_cast<int>(target.points.size());
    default:
      return target.cols > 0 && target.rows > 0 ? target.cols * target.rows
                                                : 0;
  }
}

std::vector<Eigen::Vector3d> CornersInTarget(const TargetSpec& target) {
  if (target.type == TargetType::kPoints) return target.points;
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(NumCorners(target));
  const double s = target.square;
  const int cols =
      target.type == TargetType::kCharuco ? target.cols - 1 : target.cols;
  const int rows =
      target.type == TargetType::kCharuco ? target.rows - 1 : target.rows;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      switch (target.type) {
        case TargetType::kCharuco:
          corners.emplace_back((c + 1) * s, (r + 1) * s, 0.0);
          break;
        case TargetType::kAsymmetricCircles:
          corners.emplace_back((2 * c + r % 2) * s, r * s, 0.0);
          break;
        default:
          corners.emplace_back(c * s, r * s, 0.0);
      }
    }
  }
  return corners;
}

}  // namespace handeye
