// `handeye import --from=opencv_pairs`: pose pairs in OpenCV FileStorage
// YAML (what cv::FileStorage writes, e.g. handeye_calib_camodocal's
// TransformPairsInput.yml):
//
//   %YAML:1.0
//   ---
//   frameCount: 2
//   T1_0: !!opencv-matrix            # the hand pose of pair 0
//      rows: 4
//      cols: 4
//      dt: d
//      data: [ ... 16 numbers, row-major ... ]
//   T2_0: !!opencv-matrix            # the camera pose of pair 0
//      ...
//
// The matrices (4x4, or 3x4 without the last row) form two series: keys
// `<name>_<i>` or `<name><i>` (one pair per index i), or a key whose value
// is a list of matrices (index = position). The hand series is the one
// named T1, hand, robot, gripper2base, base2gripper, gripper or
// base_from_flange; the camera series T2, camera, cam, target2cam,
// cam2target, target or camera_from_target; unknown names: the first series
// in the file is the hand. Directions: ImportOptions::opencv_hand
// (gripper2base = base_from_flange, base2gripper) and opencv_camera
// (target2cam = camera_from_target, cam2target). Translations in metres
// unless ImportOptions::metres_per_unit says otherwise.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <set>

#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"
#include "io/import/internal/opencv_yaml.h"

namespace handeye {
namespace {

using internal::LineOf;
using internal::Where;

struct Series {
  std::string name;
  int first_line = 0;
  // index -> (matrix node, key)
  std::map<long, std::pair<YAML::Node, std::string>> matrices;
};

enum class Role { kUnknown, kHand, kCamera };

Role RoleOf(const std::string& name) {
  static const std::set<std::string> kHand = {
      "t1", "hand", "robot", "gripper2base", "base2gripper", "gripper",
      "base_from_flange", "flange_from_base", "a"};
  static const std::set<std::string> kCamera = {
      "t2", "camera", "cam", "target2cam", "cam2target", "target",
      "camera_from_target", "target_from_camera", "eye", "b"};
  const std::string lower = internal::ToLower(name);
  if (kHand.count(lower)) return Role::kHand;
  if (kCamera.count(lower)) return Role::kCamera;
  return Role::kUnknown;
}

// "T1_12" -> ("T1", 12); false when the key does not end in digits.
bool SplitIndexedKey(const std::string& key, std::string* name, long* index) {
  size_t end = key.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(key[end - 1]))) {
    --end;
  }
  if (end == key.size() || key.size() - end > 9) return false;
  // "T1" alone is a name, not T with index 1: an underscore must separate
  // the index unless the name has no digit at its end.
  size_t name_end = end;
  if (name_end > 0 && key[name_end - 1] == '_') --name_end;
  if (name_end == 0) return false;
  *name = key.substr(0, name_end);
  *index = std::stol(key.substr(end));
  return true;
}

bool PoseOf(const YAML::Node& node, const std::string& file,
            const std::string& key, double metres_per_unit, Rigid3d* pose,
            internal::RotationTolerance* tolerance, std::string* error) {
  Eigen::MatrixXd m;
  if (!internal::ReadMatrix(node, file, key, &m, error)) return false;
  const std::string where = Where(file, LineOf(node)) + ": '" + key + "'";
  if (!((m.rows() == 4 || m.rows() == 3) && m.cols() == 4) &&
      !(m.rows() == 1 && (m.cols() == 16 || m.cols() == 12))) {
    *error = where + ": expected a 4x4 (or 3x4) transform, got " +
             std::to_string(m.rows()) + "x" + std::to_string(m.cols());
    return false;
  }
  if (m.rows() == 1) {
    const Eigen::MatrixXd flat = m;
    m.resize(flat.cols() / 4, 4);
    for (int i = 0; i < flat.cols(); ++i) m(i / 4, i % 4) = flat(0, i);
  }
  if (m.rows() == 4) {
    const Eigen::Vector4d last = m.row(3).transpose();
    if ((last - Eigen::Vector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
      *error = where + ": the last row must be [0, 0, 0, 1]";
      return false;
    }
  }
  Eigen::Matrix3d rotation;
  double deviation = 0.0;
  std::string why;
  if (!internal::CheckedRotation(m.block<3, 3>(0, 0), &rotation, &deviation,
                                 &why)) {
    *error = where + ": " + why;
    return false;
  }
  tolerance->AddMatrix(deviation);
  *pose = Rigid3d::FromRotationTranslation(
      rotation, Eigen::Vector3d(m.block<3, 1>(0, 3)) * metres_per_unit);
  return true;
}

// The file's matrices grouped into series by name: a sequence of
// matrices under one key, or keys "name_i" / "namei"; other keys into
// *ignored. False on an index given twice.
bool CollectSeries(const YAML::Node& root, const std::string& file,
                   std::vector<Series>* series,
                   std::vector<std::string>* ignored, std::string* error) {
  auto series_named = [series](const std::string& name, int line) -> Series& {
    for (Series& s : *series) {
      if (s.name == name) return s;
    }
    series->push_back(Series{name, line, {}});
    return series->back();
  };
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    const YAML::Node& value = entry.second;
    const int line = LineOf(entry.first);
    if (value.IsSequence() && value.size() > 0 &&
        internal::IsOpenCvMatrix(value[0])) {
      Series& s = series_named(key, line);
      for (size_t i = 0; i < value.size(); ++i) {
        s.matrices[long(i)] = {value[i], key + "[" + std::to_string(i) + "]"};
      }
      continue;
    }
    std::string name;
    long index = 0;
    if ((internal::IsOpenCvMatrix(value) || value.IsSequence()) &&
        SplitIndexedKey(key, &name, &index)) {
      Series& s = series_named(name, line);
      if (!s.matrices.emplace(index, std::make_pair(value, key)).second) {
        *error = Where(file, line) + ": '" + key +
                 "': index " + std::to_string(index) + " of '" + name +
                 "' appears twice";
        return false;
      }
      continue;
    }
    ignored->push_back(key);
  }
  return true;
}

// Which of the two series is the hand's (by name, else the first in the
// file); *hand is its index in `series`.
bool ChooseHandSeries(const std::vector<Series>& series,
                      const std::string& file, int* hand,
                      std::vector<std::string>* notes, std::string* error) {
  *hand = 0;
  const Role r0 = RoleOf(series[0].name), r1 = RoleOf(series[1].name);
  if (r0 == Role::kCamera || r1 == Role::kHand) *hand = 1;
  if (r0 == r1 && r0 != Role::kUnknown) {
    *error = file + ": both series '" + series[0].name + "' and '" +
             series[1].name + "' name the same side";
    return false;
  }
  notes->push_back("pairs: hand series '" + series[*hand].name +
                   "', camera series '" + series[1 - *hand].name + "'" +
                   (r0 == Role::kUnknown && r1 == Role::kUnknown
                        ? " (names not recognised: the first in the file is "
                          "the hand)"
                        : ""));
  return true;
}

// Every hand matrix has the camera matrix of its index and back, and a
// pair count the file states is the pairs it holds.
bool CheckPairs(const YAML::Node& root, const std::string& file,
                const Series& hands, const Series& cameras,
                std::string* error) {
  for (const auto& [index, entry] : hands.matrices) {
    if (!cameras.matrices.count(index)) {
      *error = Where(file, LineOf(entry.first)) + ": '" + entry.second +
               "' has no camera matrix of index " + std::to_string(index) +
               " in '" + cameras.name + "'";
      return false;
    }
  }
  for (const auto& [index, entry] : cameras.matrices) {
    if (!hands.matrices.count(index)) {
      *error = Where(file, LineOf(entry.first)) + ": '" + entry.second +
               "' has no hand matrix of index " + std::to_string(index) +
               " in '" + hands.name + "'";
      return false;
    }
  }
  for (const char* count_key : {"frameCount", "frame_count", "count"}) {
    if (!root[count_key] || !root[count_key].IsScalar()) continue;
    const std::string stated = root[count_key].Scalar();
    if (stated != std::to_string(hands.matrices.size())) {
      *error = Where(file, LineOf(root[count_key])) + ": '" + count_key +
               ": " + stated + "' but the file holds " +
               std::to_string(hands.matrices.size()) + " pairs";
      return false;
    }
  }
  return true;
}

// The hand matrices are base2gripper (flange_from_base), the camera
// matrices cam2target (target_from_camera): inverted on reading.
bool InvertsHand(const ImportOptions& options) {
  return options.opencv_hand == "base2gripper";
}
bool InvertsCamera(const ImportOptions& options) {
  return options.opencv_camera == "cam2target";
}

// One sample per index: base_from_flange and camera_from_target, inverted
// when options say the matrices are base2gripper / cam2target.
bool ReadPairs(const Series& hands, const Series& cameras,
               const std::string& file, const ImportOptions& options,
               internal::RotationTolerance* tolerance, Dataset* d,
               std::string* error) {
  const double metres_per_unit = options.metres_per_unit.value_or(1.0);
  const bool invert_hand = InvertsHand(options);
  const bool invert_camera = InvertsCamera(options);
  for (const auto& [index, entry] : hands.matrices) {
    const auto& camera_entry = cameras.matrices.at(index);
    Rigid3d hand_pose, camera_pose;
    if (!PoseOf(entry.first, file, entry.second, metres_per_unit,
                &hand_pose, tolerance, error) ||
        !PoseOf(camera_entry.first, file, camera_entry.second,
                metres_per_unit, &camera_pose, tolerance, error)) {
      return false;
    }
    Sample sample;
    sample.id = std::to_string(index);
    sample.base_from_flange = invert_hand ? hand_pose.Inverse() : hand_pose;
    sample.camera_from_target =
        invert_camera ? camera_pose.Inverse() : camera_pose;
    d->samples.push_back(sample);
  }
  return true;
}

}  // namespace

bool ImportOpenCvPairs(const std::string& in_path,
                       const ImportOptions& options,
                       Dataset* dataset,
                       std::vector<std::string>* notes,
                       std::string* error) {
  const std::string file = internal::AbsolutePath(in_path);
  std::string text;
  if (!internal::ReadTextFile(file, &text, error)) return false;
  YAML::Node root;
  if (!internal::LoadOpenCvYaml(text, file, &root, error)) return false;
  try {
    if (!root.IsMap()) {
      *error = file + ": expected a FileStorage map of matrices (T1_0, "
                      "T2_0, ...)";
      return false;
    }
    std::vector<Series> series;
    std::vector<std::string> ignored;
    if (!CollectSeries(root, file, &series, &ignored, error)) return false;
    if (series.size() != 2) {
      std::string names;
      for (const Series& s : series) names += " " + s.name;
      *error = file + ": expected two series of matrices (hand and camera, "
                      "e.g. T1_i and T2_i), found " +
               std::to_string(series.size()) +
               (names.empty() ? "" : ":" + names);
      return false;
    }
    int hand = 0;
    if (!ChooseHandSeries(series, file, &hand, notes, error)) return false;
    const Series& hands = series[hand];
    const Series& cameras = series[1 - hand];
    internal::RotationTolerance tolerance;
    Dataset& d = *dataset;
    if (!CheckPairs(root, file, hands, cameras, error) ||
        !ReadPairs(hands, cameras, file, options, &tolerance, &d, error)) {
      return false;
    }
    const bool invert_hand = InvertsHand(options);
    const bool invert_camera = InvertsCamera(options);
    notes->push_back(
        "hand matrices: " + options.opencv_hand +
        (invert_hand ? " = flange_from_base, inverted"
                     : " = base_from_flange, taken as is") +
        "; camera matrices: " + options.opencv_camera +
        (invert_camera ? " = target_from_camera, inverted"
                       : " = camera_from_target, taken as is") +
        "; translations " +
        (options.metres_per_unit ? "scaled by the given metres per unit"
                                 : "in metres (assumed)"));
    if (!ignored.empty()) {
      std::string list;
      for (const std::string& k : ignored) list += " " + k;
      notes->push_back("not mapped:" + list);
    }
    tolerance.Report(file, notes);
    d.setup = internal::SetupOrEyeInHand(
        options, "the file does not say; assumed, override with --setup",
        notes);
  } catch (const YAML::Exception& e) {
    *error = Where(file, e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  return true;
}

}  // namespace handeye
