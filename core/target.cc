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
    case TargetType::kMarker:
      return "marker";
  }
  return "unknown";
}

namespace {
// cv::aruco::PREDEFINED_DICTIONARY_NAME's order, with each dictionary's
// number of markers (OpenCV 4.6's predefined tables).
struct ArucoDictionaryEntry {
  const char* name;
  int size;
};
constexpr ArucoDictionaryEntry kArucoDictionaries[] = {
    {"DICT_4X4_50", 50},          {"DICT_4X4_100", 100},
    {"DICT_4X4_250", 250},        {"DICT_4X4_1000", 1000},
    {"DICT_5X5_50", 50},          {"DICT_5X5_100", 100},
    {"DICT_5X5_250", 250},        {"DICT_5X5_1000", 1000},
    {"DICT_6X6_50", 50},          {"DICT_6X6_100", 100},
    {"DICT_6X6_250", 250},        {"DICT_6X6_1000", 1000},
    {"DICT_7X7_50", 50},          {"DICT_7X7_100", 100},
    {"DICT_7X7_250", 250},        {"DICT_7X7_1000", 1000},
    {"DICT_ARUCO_ORIGINAL", 1024}, {"DICT_APRILTAG_16h5", 30},
    {"DICT_APRILTAG_25h9", 35},   {"DICT_APRILTAG_36h10", 2320},
    {"DICT_APRILTAG_36h11", 587}};
constexpr int kNumArucoDictionaries =
    static_cast<int>(sizeof(kArucoDictionaries) /
                     sizeof(kArucoDictionaries[0]));
}  // namespace

int ArucoDictionaryIndex(const std::string& name) {
  for (int i = 0; i < kNumArucoDictionaries; ++i) {
    if (name == kArucoDictionaries[i].name) return i;
  }
  return -1;
}

std::string ArucoDictionaryName(int index) {
  return index >= 0 && index < kNumArucoDictionaries
             ? kArucoDictionaries[index].name
             : "";
}

int ArucoDictionarySize(const std::string& name) {
  const int index = ArucoDictionaryIndex(name);
  return index < 0 ? 0 : kArucoDictionaries[index].size;
}

const char* OriginMarkerName(OriginMarker marker) {
  return marker == OriginMarker::kLargeDot ? "large_dot" : "none";
}

bool ParseOriginMarker(const std::string& name, OriginMarker* marker) {
  if (name == "none") {
    *marker = OriginMarker::kNone;
  } else if (name == "large_dot") {
    *marker = OriginMarker::kLargeDot;
  } else {
    return false;
  }
  return true;
}

bool ParseTargetType(const std::string& name, TargetType* type) {
  for (TargetType t :
       {TargetType::kChessboard, TargetType::kCharuco, TargetType::kCircles,
        TargetType::kAsymmetricCircles, TargetType::kPoints,
        TargetType::kMarker}) {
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
    case TargetType::kMarker:
      return 4;
    default:
      return target.cols > 0 && target.rows > 0 ? target.cols * target.rows
                                                : 0;
  }
}

std::vector<Eigen::Vector3d> CornersInTarget(const TargetSpec& target) {
  if (target.type == TargetType::kPoints) return target.points;
  std::vector<Eigen::Vector3d> corners;
  if (target.type == TargetType::kMarker) {
    const double h = 0.5 * target.marker;
    return {Eigen::Vector3d(-h, -h, 0.0), Eigen::Vector3d(h, -h, 0.0),
            Eigen::Vector3d(h, h, 0.0), Eigen::Vector3d(-h, h, 0.0)};
  }
  const bool large_dot = HasLargeDotOrigin(target);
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
          corners.emplace_back(c * s, (large_dot ? rows - 1 - r : r) * s,
                               0.0);
      }
    }
  }
  return corners;
}

}  // namespace handeye
