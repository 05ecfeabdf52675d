// `handeye import --from=industrial_calibration`: ROS-Industrial's
// industrial_calibration (and its predecessor robot_cal_tools, RCT) extrinsic
// hand-eye examples.
//
// Conventions (RCT names a transform "a_to_b" for the pose of b in a, i.e.
// our a_from_b):
//  * cal_data.yaml `data:` lists {pose: poses/N.yaml, image: images/N.png}
//    relative to the file. Each pose file is {x, y, z, qx, qy, qz, qw}
//    (metres; Hamilton quaternion, keys name the components, so order is not
//    an issue; normalised here) of the robot's tool0/wrist in its base:
//    base_from_flange, taken as is. industrial_calibration's example uses it
//    as `to_target_mount` (static camera) or `to_camera_mount` (moving
//    camera), i.e. the mount in the robot base.
//  * static_camera: true -> eye_to_hand (target on the wrist), false ->
//    eye_in_hand.
//  * intrinsics {fx, fy, cx, cy}: pinhole, no distortion (RCT's camera model
//    has none; its docs ask for rectified images).
//  * target_finder: CharucoGridTargetFinder {rows, cols, chessboard_dim,
//    aruco_marker_dim, dictionary} -> charuco with cols x rows squares as
//    cv::aruco::CharucoBoard(squaresX = cols, squaresY = rows);
//    ModifiedCircleGridTargetFinder {rows, cols, spacing} -> circles
//    cols x rows dots, spacing between centres. The modified grid's one large
//    dot marks the origin corner; resolving it is left to detection.
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <sstream>

#include "core/target.h"
#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace {

using internal::JoinPath;
using internal::Where;

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

bool LoadYamlFile(const std::string& path,
                  YAML::Node* root,
                  std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(path, &text, error)) return false;
  try {
    *root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    *error = Where(path, e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  return true;
}

// A finite number under `key` of the map `node`.
bool GetNumber(const std::string& file,
               const YAML::Node& node,
               const std::string& key,
               double* value,
               std::string* error) {
  if (!node.IsMap()) {
    *error = Where(file, LineOf(node)) + ": expected a map with '" + key + "'";
    return false;
  }
  const YAML::Node v = node[key];
  if (!v) {
    *error = Where(file, LineOf(node)) + ": missing key '" + key + "'";
    return false;
  }
  if (!v.IsScalar() || !internal::ParseDouble(v.Scalar(), value)) {
    *error = Where(file, LineOf(v)) + ": '" + key + "' is not a number";
    return false;
  }
  return true;
}

bool GetInt(const std::string& file,
            const YAML::Node& node,
            const std::string& key,
            int* value,
            std::string* error) {
  double v = 0.0;
  if (!GetNumber(file, node, key, &v, error)) return false;
  if (v != double(int(v)) || v <= 0) {
    *error = Where(file, LineOf(node[key])) + ": '" + key +
             "' must be a positive integer";
    return false;
  }
  *value = int(v);
  return true;
}

// RCT's Eigen::Isometry3d YAML: {x, y, z, qw, qx, qy, qz}.
bool ReadRctPose(const std::string& file,
                 const YAML::Node& node,
                 Rigid3d* pose,
                 internal::RotationTolerance* tolerance,
                 std::string* error) {
  double v[7];
  const char* const keys[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int i = 0; i < 7; ++i) {
    if (!GetNumber(file, node, keys[i], &v[i], error)) return false;
  }
  Eigen::Quaterniond q;
  double norm = 0.0;
  std::string why;
  if (!internal::CheckedQuaternion(v[3], v[4], v[5], v[6], &q, &norm, &why)) {
    *error = Where(file, LineOf(node)) + ": " + why;
    return false;
  }
  if (tolerance != nullptr) tolerance->AddQuaternion(norm);
  *pose = Rigid3d(q, Eigen::Vector3d(v[0], v[1], v[2]));
  return true;
}

std::string DescribePose(const Rigid3d& pose) {
  std::ostringstream s;
  s << "t = (" << pose.translation.x() << ", " << pose.translation.y() << ", "
    << pose.translation.z() << ") m, q_xyzw = (" << pose.rotation.x() << ", "
    << pose.rotation.y() << ", " << pose.rotation.z() << ", "
    << pose.rotation.w() << ")";
  return s.str();
}

// "industrial_calibration::CharucoGridTargetFinderPlugin" ->
// "CharucoGridTargetFinder".
std::string FinderKind(std::string type) {
  const size_t colon = type.rfind("::");
  if (colon != std::string::npos) type = type.substr(colon + 2);
  const std::string plugin = "Plugin";
  if (type.size() > plugin.size() &&
      type.compare(type.size() - plugin.size(), plugin.size(), plugin) == 0) {
    type.erase(type.size() - plugin.size());
  }
  return type;
}

// Maps a target_finder block. `target` stays empty (with a note) for a
// finder io/formats/FORMATS.md has no type for.
bool MapTargetFinder(const std::string& file,
                     const YAML::Node& finder,
                     std::optional<TargetSpec>* target,
                     std::vector<std::string>* notes,
                     std::string* error) {
  if (!finder.IsMap() || !finder["type"] || !finder["type"].IsScalar()) {
    *error = Where(file, LineOf(finder)) + ": target_finder has no 'type'";
    return false;
  }
  const std::string type = finder["type"].Scalar();
  const std::string kind = FinderKind(type);
  TargetSpec t;
  std::ostringstream s;
  if (kind == "CharucoGridTargetFinder") {
    int dictionary = 0;
    if (!GetInt(file, finder, "rows", &t.rows, error) ||
        !GetInt(file, finder, "cols", &t.cols, error) ||
        !GetNumber(file, finder, "chessboard_dim", &t.square, error) ||
        !GetNumber(file, finder, "aruco_marker_dim", &t.marker, error)) {
      return false;
    }
    double dict = 0.0;
    if (!GetNumber(file, finder, "dictionary", &dict, error)) return false;
    dictionary = int(dict);
    t.type = TargetType::kCharuco;
    t.dictionary = ArucoDictionaryName(dictionary);
    if (t.dictionary.empty() || dict != double(dictionary)) {
      *error = Where(file, LineOf(finder["dictionary"])) + ": dictionary " +
               finder["dictionary"].Scalar() +
               " is not an OpenCV predefined ArUco dictionary (0..20)";
      return false;
    }
    if (!(t.square > 0.0 && t.marker > 0.0 && t.marker < t.square)) {
      *error = Where(file, LineOf(finder)) +
               ": need 0 < aruco_marker_dim < chessboard_dim";
      return false;
    }
    s << "target: " << type << " rows " << t.rows << ", cols " << t.cols
      << " -> charuco " << t.cols << " x " << t.rows
      << " squares (cv::aruco::CharucoBoard squaresX = cols, squaresY = "
         "rows; "
      << (t.cols - 1) * (t.rows - 1) << " inner corners), square " << t.square
      << " m, marker " << t.marker << " m, dictionary " << dictionary << " = "
      << t.dictionary
      << "; RCT's own board frame (used by its guesses) may differ from "
         "io/formats/FORMATS.md's charuco frame";
  } else if (kind == "ModifiedCircleGridTargetFinder") {
    if (!GetInt(file, finder, "rows", &t.rows, error) ||
        !GetInt(file, finder, "cols", &t.cols, error) ||
        !GetNumber(file, finder, "spacing", &t.square, error)) {
      return false;
    }
    if (!(t.square > 0.0)) {
      *error =
          Where(file, LineOf(finder["spacing"])) + ": spacing must be positive";
      return false;
    }
    t.type = TargetType::kCircles;
    t.origin_marker = OriginMarker::kLargeDot;
    s << "target: " << type << " rows " << t.rows << ", cols " << t.cols
      << " -> circles " << t.cols << " x " << t.rows << " dots, spacing "
      << t.square
      << " m between centres, origin_marker: large_dot (the large origin "
         "dot fixes the labelling; x along its row, z out of the print: "
         "RCT's target frame); circle_detector_params not mapped";
  } else {
    notes->push_back("target: could not map target finder '" + type + "' of " +
                     file +
                     " to a io/formats/FORMATS.md target type; set `target` by hand");
    return true;
  }
  notes->push_back(s.str());
  *target = t;
  return true;
}

}  // namespace

bool ImportIndustrialCalibration(const std::string& in_path,
                                 const ImportOptions& options,
                                 Dataset* dataset,
                                 std::vector<std::string>* notes,
                                 std::string* error) {
  std::string file = in_path;
  if (internal::IsDirectory(in_path)) {
    file = JoinPath(in_path, "cal_data.yaml");
    const std::string kinematic = JoinPath(in_path, "measurements.yaml");
    if (!internal::IsRegularFile(file) && internal::IsRegularFile(kinematic)) {
      return internal::ImportIndustrialKinematic(
          internal::AbsolutePath(kinematic), options, dataset, notes, error);
    }
    if (!internal::IsRegularFile(file)) {
      *error = in_path +
               ": no cal_data.yaml (extrinsic hand-eye) nor measurements.yaml "
               "(kinematic calibration) in this folder";
      return false;
    }
  } else if (internal::Stem(in_path) == "measurements") {
    return internal::ImportIndustrialKinematic(internal::AbsolutePath(in_path),
                                               options, dataset, notes, error);
  }
  file = internal::AbsolutePath(file);
  const std::string dir = internal::ParentPath(file);
  YAML::Node config;
  if (!LoadYamlFile(file, &config, error)) return false;
  if (!config.IsMap()) {
    *error = file + ": expected a YAML map (industrial_calibration cal_data)";
    return false;
  }
  Dataset& d = *dataset;

  // Setup.
  if (options.setup.has_value()) {
    d.setup = *options.setup;
    notes->push_back(std::string("setup: ") + SetupName(d.setup) + " (given)");
  } else if (const YAML::Node s = config["static_camera"]) {
    bool static_camera = false;
    try {
      static_camera = s.as<bool>();
    } catch (const YAML::Exception&) {
      *error = Where(file, LineOf(s)) + ": static_camera is not a boolean";
      return false;
    }
    d.setup = static_camera ? Setup::kEyeToHand : Setup::kEyeInHand;
    notes->push_back(std::string("setup: ") + SetupName(d.setup) +
                     " (static_camera: " + (static_camera ? "true" : "false") +
                     ")");
  } else {
    d.setup = Setup::kEyeInHand;
    notes->push_back("setup: eye_in_hand (no static_camera key; assumed)");
  }

  // Samples.
  const YAML::Node data = config["data"];
  if (!data || !data.IsSequence() || data.size() == 0) {
    *error = file + ": no 'data:' list of {pose, image} entries";
    return false;
  }
  internal::RotationTolerance tolerance;
  std::set<std::string> stems;
  bool stems_unique = true;
  int image_w = 0, image_h = 0;
  for (size_t i = 0; i < data.size(); ++i) {
    const YAML::Node entry = data[i];
    const int line = LineOf(entry);
    if (!entry.IsMap()) {
      *error = Where(file, line) + ": data entry " + std::to_string(i) +
               " is not a {pose, image} map";
      return false;
    }
    const YAML::Node pose = entry["pose"];
    if (!pose || !pose.IsScalar()) {
      *error = Where(file, line) + ": data entry " + std::to_string(i) +
               " has no 'pose' file (a hand-eye sample needs the robot pose)";
      return false;
    }
    Sample sample;
    const std::string pose_file = JoinPath(dir, pose.Scalar());
    YAML::Node pose_node;
    if (!LoadYamlFile(pose_file, &pose_node, error)) {
      if (!internal::IsRegularFile(pose_file)) {
        *error = Where(file, LineOf(pose)) + ": pose file " + pose_file +
                 " does not exist";
      }
      return false;
    }
    Rigid3d base_from_flange;
    if (!ReadRctPose(
            pose_file, pose_node, &base_from_flange, &tolerance, error)) {
      return false;
    }
    sample.base_from_flange = base_from_flange;
    if (const YAML::Node image = entry["image"]) {
      sample.image = JoinPath(dir, image.Scalar());
      if (!internal::IsRegularFile(sample.image)) {
        *error = Where(file, LineOf(image)) + ": image " + sample.image +
                 " does not exist";
        return false;
      }
      if (image_w == 0) {
        internal::ReadImageSize(sample.image, &image_w, &image_h);
      }
    }
    sample.id = internal::Stem(sample.image.empty() ? pose_file : sample.image);
    if (!stems.insert(sample.id).second) stems_unique = false;
    d.samples.push_back(sample);
  }
  if (!stems_unique) {
    for (size_t i = 0; i < d.samples.size(); ++i) {
      d.samples[i].id = std::to_string(i);
    }
    notes->push_back(
        "ids: file names repeat, samples numbered by position "
        "in data:");
  } else {
    notes->push_back("ids: image file names without extension");
  }
  notes->push_back(
      "robot poses: " + std::to_string(d.samples.size()) +
      " pose files {x, y, z, qx, qy, qz, qw} = the wrist (tool0) in the robot "
      "base (RCT's to_*_mount): base_from_flange, taken as is; metres, "
      "Hamilton quaternion with named components (w given as qw)");
  tolerance.Report("the robot poses", notes);

  // Intrinsics: cal_data.yaml, else a camera_intr.yaml next to it.
  YAML::Node intrinsics = config["intrinsics"];
  std::string intrinsics_file = file;
  if (!intrinsics) {
    const std::string side = JoinPath(dir, "camera_intr.yaml");
    YAML::Node side_root;
    if (internal::IsRegularFile(side)) {
      if (!LoadYamlFile(side, &side_root, error)) return false;
      intrinsics = side_root.IsMap() && side_root["intrinsics"]
                       ? side_root["intrinsics"]
                       : side_root;
      intrinsics_file = side;
    }
  }
  if (intrinsics) {
    CameraModel camera;
    if (!GetNumber(intrinsics_file, intrinsics, "fx", &camera.fx, error) ||
        !GetNumber(intrinsics_file, intrinsics, "fy", &camera.fy, error) ||
        !GetNumber(intrinsics_file, intrinsics, "cx", &camera.cx, error) ||
        !GetNumber(intrinsics_file, intrinsics, "cy", &camera.cy, error)) {
      return false;
    }
    if (!(camera.fx > 0.0 && camera.fy > 0.0)) {
      *error = Where(intrinsics_file, LineOf(intrinsics)) +
               ": fx and fy must be positive";
      return false;
    }
    camera.model = CameraModelType::kPinhole;
    camera.width = image_w;
    camera.height = image_h;
    std::ostringstream s;
    s << "camera: intrinsics from " << intrinsics_file << ": pinhole fx "
      << camera.fx << " fy " << camera.fy << " cx " << camera.cx << " cy "
      << camera.cy
      << ", no distortion (RCT's model has none); whether they are nominal "
         "or calibrated is not recorded in the file";
    notes->push_back(s.str());
    d.camera = camera;
  } else {
    notes->push_back(
        "camera: no intrinsics found; to be calibrated from the "
        "images");
    if (image_w > 0) {
      d.camera = CameraModel();
      d.camera->model = CameraModelType::kOpenCv;
      d.camera->width = image_w;
      d.camera->height = image_h;
    }
  }

  // Target: cal_data.yaml's target_finder, else target_finder.yaml or
  // target.yaml next to it (older layouts).
  YAML::Node finder = config["target_finder"];
  std::string finder_file = file;
  if (!finder) {
    for (const char* name : {"target_finder.yaml", "target.yaml"}) {
      const std::string side = JoinPath(dir, name);
      if (!internal::IsRegularFile(side)) continue;
      YAML::Node side_root;
      if (!LoadYamlFile(side, &side_root, error)) return false;
      finder = side_root.IsMap() && side_root["target_finder"]
                   ? side_root["target_finder"]
                   : side_root;
      finder_file = side;
      break;
    }
  }
  if (finder) {
    if (!MapTargetFinder(finder_file, finder, &d.target, notes, error)) {
      return false;
    }
  } else {
    notes->push_back("target: no target_finder found; set `target` by hand");
  }

  // What a Dataset has no place for.
  const bool static_camera = d.setup == Setup::kEyeToHand;
  for (const char* key :
       {"camera_mount_to_camera_guess", "target_mount_to_target_guess"}) {
    const YAML::Node guess = config[key];
    if (!guess) continue;
    Rigid3d pose;
    if (!ReadRctPose(file, guess, &pose, nullptr, error)) return false;
    const bool camera_side = std::string(key).find("camera") == 0;
    const char* meaning =
        camera_side
            ? (static_camera ? "base_from_camera" : "flange_from_camera")
            : (static_camera ? "flange_from_target" : "base_from_target");
    notes->push_back(std::string("could not map (a dataset has no initial "
                                 "guesses): ") +
                     key + " = " + meaning + ": " + DescribePose(pose));
  }
  for (const char* key :
       {"homography_threshold", "use_extrinsic_guesses", "use_opencv"}) {
    if (config[key]) {
      notes->push_back(std::string("not mapped: ") + key +
                       " (an industrial_calibration solver setting)");
    }
  }
  if (config["x"] && config["qw"]) {
    notes->push_back(
        "not mapped: the top-level x y z qx qy qz qw (the "
        "intrinsic calibration example's camera-to-target "
        "guess)");
  }
  notes->push_back("units: metres (ROS REP-103), radians");
  return true;
}

}  // namespace handeye
