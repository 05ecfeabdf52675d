// ViSP's target descriptions for `handeye import --from=visp`.
#include <regex>
#include <sstream>

#include "io/import/internal/import_util.h"
#include "io/import/internal/visp_readers.h"

namespace handeye {
namespace internal {
namespace {

// Converts a number with an optional unit ("0.0236 m", "23.6mm") to metres.
bool LengthInMetres(const std::string& number,
                    const std::string& unit,
                    double* metres) {
  double v = 0.0;
  if (!ParseDouble(number, &v) || v <= 0.0) return false;
  const std::string u = ToLower(unit);
  double scale = 1.0;
  if (u == "mm")
    scale = 1e-3;
  else if (u == "cm")
    scale = 1e-2;
  else if (u.empty() || u == "m")
    scale = 1.0;
  else
    return false;
  *metres = v * scale;
  return true;
}

// A visp-calibrate-camera .cfg (`lower`, the file's text in lower case;
// `width`, its BoardSize_Width): a chessboard or circle grid.
bool ParseCalibrateCameraCfg(const std::string& path, const std::string& lower,
                             const std::string& width, TargetSpec* target,
                             std::vector<std::string>* notes,
                             std::string* error) {
  std::smatch h, s, p;
  if (!std::regex_search(
          lower, h, std::regex(R"(boardsize_height\s*:\s*([0-9]+))")) ||
      !std::regex_search(
          lower, s, std::regex(R"(square_size\s*:\s*([0-9.eE+-]+))"))) {
    *error = path + ": BoardSize_Width without BoardSize_Height/Square_Size";
    return false;
  }
  target->type = TargetType::kChessboard;
  if (std::regex_search(
          lower, p, std::regex(R"(calibrate_pattern\s*:\s*(\w+))")) &&
      p[1].str() == "circles_grid") {
    target->type = TargetType::kCircles;
  }
  target->cols = std::stoi(width);
  target->rows = std::stoi(h[1].str());
  if (!LengthInMetres(s[1].str(), "m", &target->square)) {
    *error = path + ": Square_Size '" + s[1].str() + "' is not a length";
    return false;
  }
  notes->push_back("target: " + path + " (visp-calibrate-camera .cfg): " +
                   std::string(TargetTypeName(target->type)) + " " + width +
                   " x " + h[1].str() +
                   " inner corners / dots, Square_Size in metres");
  return true;
}

// The tag id of an AprilTag description: `marker_id`, else the file's
// "id: N", else what `find_id` reads from the images, else 0 (noted as
// assumed). *id_source says which.
bool ResolveTagId(const std::string& path, const std::string& lower,
                  const std::string& dictionary, std::optional<int> marker_id,
                  const MarkerIdFinder& find_id, int* id,
                  std::string* id_source, std::string* error) {
  *id_source = "given";
  *id = 0;
  if (marker_id.has_value()) {
    *id = *marker_id;
  } else if (std::smatch m_id; std::regex_search(
                 lower, m_id, std::regex(R"(\bid\s*[:=]?\s*([0-9]+)\b)"))) {
    *id = std::stoi(m_id[1].str());
    *id_source = "from the file";
  } else {
    std::string find_error;
    if (find_id && find_id(dictionary, id, id_source, &find_error)) {
      // id and id_source set by the images.
    } else if (!find_error.empty()) {
      *error = path + ": " + find_error;
      return false;
    } else {
      *id = 0;
      *id_source =
          "not recorded in ViSP's files (its apps take the first tag they "
          "detect)" +
          std::string(find_id ? " and no tag of the family seen in the images"
                              : "") +
          ": 0 assumed, give the real one with --marker_id";
    }
  }
  const int count = ArucoDictionarySize(dictionary);
  if (*id < 0 || *id >= count) {
    *error = path + ": tag id " + std::to_string(*id) + " is not in " +
             dictionary + " (ids 0.." + std::to_string(count - 1) + ")";
    return false;
  }
  return true;
}

// An AprilTag description ("36h11 Apriltag\nsize: 0.048 m", `family` the
// "36h11"): a `marker` target of OpenCV's DICT_APRILTAG_<family>.
bool ParseAprilTagTarget(const std::string& path, const std::string& lower,
                         const std::string& family,
                         std::optional<int> marker_id,
                         const MarkerIdFinder& find_id, TargetSpec* target,
                         std::vector<std::string>* notes,
                         std::string* error) {
  std::smatch size;
  if (!std::regex_search(
          lower,
          size,
          std::regex(
              R"(size\s*[:=]?\s*([0-9]*\.?[0-9]+(?:e[-+]?[0-9]+)?)\s*(mm|cm|m)?\b)"))) {
    *error = path + ": AprilTag description without 'size: <length> m'";
    return false;
  }
  double side = 0.0;
  if (!LengthInMetres(size[1].str(), size[2].str(), &side)) {
    *error = path + ": tag size '" + size[0].str() + "' is not a length";
    return false;
  }
  const std::string dictionary = "DICT_APRILTAG_" + family;
  if (ArucoDictionaryIndex(dictionary) < 0) {
    *error = path + ": AprilTag family " + family +
             " has no OpenCV dictionary (16h5, 25h9, 36h10 or 36h11)";
    return false;
  }
  std::string id_source;
  int id = 0;
  if (!ResolveTagId(path, lower, dictionary, marker_id, find_id, &id,
                    &id_source, error)) {
    return false;
  }
  *target = TargetSpec();
  target->type = TargetType::kMarker;
  target->dictionary = dictionary;
  target->marker = side;
  target->marker_id = id;
  std::ostringstream s;
  s << "target: " << path << ": AprilTag " << family << " -> marker of "
    << dictionary << ", side " << side
    << " m (ViSP's size, the black square's edge), id " << id << " ("
    << id_source
    << "); the marker frame (x right, y down, z into the print) is "
       "ViSP's tag frame turned 180 deg about y: pose_cPo files are "
       "converted, and ViSP's eMo = flange_from_target * diag(-1, 1, -1)";
  notes->push_back(s.str());
  return true;
}

// A chessboard description ("Chessboard\n9 x 6\nsquare size: 0.0236 m",
// `grid` the match of "9 x 6"): OpenCV's patternSize, a circle grid when
// the text says "circle".
bool ParseChessboardTarget(const std::string& path, const std::string& lower,
                           const std::smatch& grid, TargetSpec* target,
                           std::vector<std::string>* notes,
                           std::string* error) {
  std::smatch sq;
  if (!std::regex_search(
          lower,
          sq,
          std::regex(
              R"(square[ _-]?size\s*[:=]?\s*([0-9]*\.?[0-9]+(?:e[-+]?[0-9]+)?)\s*(mm|cm|m)?\b)"))) {
    *error = path + ": chessboard description '" + grid[0].str() +
             "' without 'square size: <length> m'";
    return false;
  }
  target->type = lower.find("circle") != std::string::npos
                     ? TargetType::kCircles
                     : TargetType::kChessboard;
  target->cols = std::stoi(grid[1].str());
  target->rows = std::stoi(grid[2].str());
  if (!LengthInMetres(sq[1].str(), sq[2].str(), &target->square)) {
    *error = path + ": square size '" + sq[0].str() + "' is not a length";
    return false;
  }
  std::ostringstream s;
  s << "target: " << path << ": " << TargetTypeName(target->type) << " "
    << target->cols << " x " << target->rows
    << " read as OpenCV patternSize (cols x rows inner corners, as "
       "visp-compute-chessboard-poses uses it), square "
    << target->square << " m"
    << (sq[2].str().empty() ? " (no unit given: metres assumed)" : "");
  notes->push_back(s.str());
  return true;
}

}  // namespace

Rigid3d VispTagFromMarker() {
  return Rigid3d::FromRotationTranslation(
      Eigen::Vector3d(-1.0, 1.0, -1.0).asDiagonal().toDenseMatrix(),
      Eigen::Vector3d::Zero());
}

bool ParseVispTarget(const std::string& path,
                     std::optional<int> marker_id,
                     const MarkerIdFinder& find_id,
                     TargetSpec* target,
                     std::vector<std::string>* notes,
                     bool* found,
                     std::string* error) {
  *found = false;
  std::string text;
  if (!ReadTextFile(path, &text, error)) return false;
  const std::string lower = ToLower(text);

  // visp-calibrate-camera .cfg.
  std::smatch m;
  if (std::regex_search(
          lower, m, std::regex(R"(boardsize_width\s*:\s*([0-9]+))"))) {
    *found = ParseCalibrateCameraCfg(path, lower, m[1].str(), target, notes,
                                     error);
    return *found;
  }
  // AprilTag: "36h11 Apriltag\nsize: 0.048 m".
  std::smatch family;
  if (lower.find("tag") != std::string::npos &&
      std::regex_search(lower, family, std::regex(R"(\b(\d+h\d+)\b)"))) {
    *found = ParseAprilTagTarget(path, lower, family[1].str(), marker_id,
                                 find_id, target, notes, error);
    return *found;
  }
  // Chessboard: "Chessboard\n9 x 6\nsquare size: 0.0236 m".
  std::smatch grid;
  if (std::regex_search(
          lower, grid, std::regex(R"(\b(\d+)\s*[x*]\s*(\d+)\b)"))) {
    *found = ParseChessboardTarget(path, lower, grid, target, notes, error);
    return *found;
  }
  return true;  // not a target description
}

}  // namespace internal
}  // namespace handeye
