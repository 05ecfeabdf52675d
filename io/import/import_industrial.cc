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

// Setup: given, else cal_data's static_camera (true: eye_to_hand), else
// eye_in_hand.
bool ReadIndustrialSetup(const YAML::Node& config, const std::string& file,
                         const ImportOptions& options, Setup* setup,
                         std::vector<std::string>* notes, std::string* error) {
  if (options.setup.has_value()) {
    *setup = *options.setup;
    notes->push_back(std::string("setup: ") + SetupName(*setup) + " (given)");
  } else if (const YAML::Node s = config["static_camera"]) {
    bool static_camera = false;
    try {
      static_camera = s.as<bool>();
    } catch (const YAML::Exception&) {
      *error = Where(file, LineOf(s)) + ": static_camera is not a boolean";
      return false;
    }
    *setup = static_camera ? Setup::kEyeToHand : Setup::kEyeInHand;
    notes->push_back(std::string("setup: ") + SetupName(*setup) +
                     " (static_camera: " + (static_camera ? "true" : "false") +
                     ")");
  } else {
    *setup = Setup::kEyeInHand;
    notes->push_back("setup: eye_in_hand (no static_camera key; assumed)");
  }
  return true;
}

// Data entry `i` of `file` as a sample: its pose file (base_from_flange)
// and image, relative to `dir`; the id is the image's (else the pose
// file's) stem. The first image's size into *image_w / *image_h.
bool ReadIndustrialSample(const YAML::Node& entry, size_t i,
                          const std::string& file, const std::string& dir,
                          internal::RotationTolerance* tolerance,
                          int* image_w, int* image_h, Sample* sample,
                          std::string* error) {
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
  if (!ReadRctPose(pose_file, pose_node, &base_from_flange, tolerance,
                   error)) {
    return false;
  }
  sample->base_from_flange = base_from_flange;
  if (const YAML::Node image = entry["image"]) {
    sample->image = JoinPath(dir, image.Scalar());
    if (!internal::IsRegularFile(sample->image)) {
      *error = Where(file, LineOf(image)) + ": image " + sample->image +
               " does not exist";
      return false;
    }
    if (*image_w == 0) {
      internal::ReadImageSize(sample->image, image_w, image_h);
    }
  }
  sample->id = internal::Stem(sample->image.empty() ? pose_file
                                                    : sample->image);
  return true;
}

// cal_data's `data:` list as samples, numbered by position when their
// file names repeat.
bool ReadIndustrialSamples(const YAML::Node& config, const std::string& file,
                           const std::string& dir, Dataset* d, int* image_w,
                           int* image_h, std::vector<std::string>* notes,
                           std::string* error) {
  const YAML::Node data = config["data"];
  if (!data || !data.IsSequence() || data.size() == 0) {
    *error = file + ": no 'data:' list of {pose, image} entries";
    return false;
  }
  internal::RotationTolerance tolerance;
  for (size_t i = 0; i < data.size(); ++i) {
    Sample sample;
    if (!ReadIndustrialSample(data[i], i, file, dir, &tolerance, image_w,
                              image_h, &sample, error)) {
      return false;
    }
    d->samples.push_back(sample);
  }
  if (internal::NumberSamplesIfIdsRepeat(d)) {
    notes->push_back(
        "ids: file names repeat, samples numbered by position "
        "in data:");
  } else {
    notes->push_back("ids: image file names without extension");
  }
  notes->push_back(
      "robot poses: " + std::to_string(d->samples.size()) +
      " pose files {x, y, z, qx, qy, qz, qw} = the wrist (tool0) in the robot "
      "base (RCT's to_*_mount): base_from_flange, taken as is; metres, "
      "Hamilton quaternion with named components (w given as qw)");
  tolerance.Report("the robot poses", notes);
  return true;
}

// cal_data's section `key`, else the first of `side_files` next to it (in
// `dir`) that exists: that file's `key` when it is a map holding one, else
// the whole file. *node is left undefined when none is found; *node_file
// names where it came from. (`config` by value: yaml-cpp rebinds only
// nodes taken from a non-const map.)
bool FindSection(YAML::Node config, const char* key, const std::string& file,
                 const std::string& dir,
                 std::initializer_list<const char*> side_files,
                 YAML::Node* node, std::string* node_file,
                 std::string* error) {
  YAML::Node section = config[key];
  std::string section_file = file;
  if (!section) {
    for (const char* name : side_files) {
      const std::string side = JoinPath(dir, name);
      if (!internal::IsRegularFile(side)) continue;
      YAML::Node side_root;
      if (!LoadYamlFile(side, &side_root, error)) return false;
      section = side_root.IsMap() && side_root[key] ? side_root[key]
                                                    : side_root;
      section_file = side;
      break;
    }
  }
  node->reset(section);
  *node_file = section_file;
  return true;
}

// The camera: `intrinsics` {fx, fy, cx, cy} of `intrinsics_file` as a
// pinhole, else only the images' size (to be calibrated).
bool ReadIndustrialCamera(const YAML::Node& intrinsics,
                          const std::string& intrinsics_file, int image_w,
                          int image_h, Dataset* d,
                          std::vector<std::string>* notes,
                          std::string* error) {
  if (!intrinsics) {
    notes->push_back(
        "camera: no intrinsics found; to be calibrated from the "
        "images");
    if (image_w > 0) {
      d->camera = CameraModel();
      d->camera->model = CameraModelType::kOpenCv;
      d->camera->width = image_w;
      d->camera->height = image_h;
    }
    return true;
  }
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
  d->camera = camera;
  return true;
}

// Notes on what a Dataset has no place for: the initial guesses (with
// their meaning under `setup`), the solver settings and the intrinsic
// example's guess.
bool NoteUnmappedKeys(const YAML::Node& config, const std::string& file,
                      Setup setup, std::vector<std::string>* notes,
                      std::string* error) {
  const bool static_camera = setup == Setup::kEyeToHand;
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
  if (!ReadIndustrialSetup(config, file, options, &d.setup, notes, error)) {
    return false;
  }
  int image_w = 0, image_h = 0;
  if (!ReadIndustrialSamples(config, file, dir, &d, &image_w, &image_h, notes,
                             error)) {
    return false;
  }
  // Intrinsics: cal_data.yaml, else a camera_intr.yaml next to it.
  YAML::Node intrinsics;
  std::string intrinsics_file;
  if (!FindSection(config, "intrinsics", file, dir, {"camera_intr.yaml"},
                   &intrinsics, &intrinsics_file, error) ||
      !ReadIndustrialCamera(intrinsics, intrinsics_file, image_w, image_h, &d,
                            notes, error)) {
    return false;
  }
  // Target: cal_data.yaml's target_finder, else target_finder.yaml or
  // target.yaml next to it (older layouts).
  YAML::Node finder;
  std::string finder_file;
  if (!FindSection(config, "target_finder", file, dir,
                   {"target_finder.yaml", "target.yaml"}, &finder,
                   &finder_file, error)) {
    return false;
  }
  if (finder) {
    if (!MapTargetFinder(finder_file, finder, &d.target, notes, error)) {
      return false;
    }
  } else {
    notes->push_back("target: no target_finder found; set `target` by hand");
  }
  if (!NoteUnmappedKeys(config, file, d.setup, notes, error)) return false;
  notes->push_back("units: metres (ROS REP-103), radians");
  return true;
}

}  // namespace handeye
