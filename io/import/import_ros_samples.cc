// `handeye import --from=moveit` and `--from=easy_handeye`: the pose samples
// the two ROS hand-eye tools save. Both take each sample from tf, whose
// lookupTransform(target_frame, source_frame) is the pose of source in
// target: our target_from_source. Lengths are metres (ROS's).
//
// MoveIt Calibration (moveit_calibration_gui's handeye plugin, "Save
// samples"): a YAML list of
//   - effector_wrt_world: [16 numbers]   # 4x4, row-major
//     object_wrt_sensor: [16 numbers]
// effector_wrt_world = lookupTransform(base, eef) = base_from_flange (the
// plugin's "base" -> "eef" frames, e.g. base_link -> tool0), taken as is;
// object_wrt_sensor = lookupTransform(sensor, object) = camera_from_target
// (the camera's frame -> the board's), taken as is. The file does not say
// whether the camera was on the hand or fixed: eye_in_hand is assumed
// (--setup).
//
// easy_handeye2 (ROS 2; "Save samples" writes ~/.ros2/easy_handeye2/
// samples/NAME.samples, a SampleList message as YAML):
//   parameters: {name, calibration_type: eye_in_hand | eye_on_base,
//                robot_base_frame, robot_effector_frame,
//                tracking_base_frame, tracking_marker_frame, ...}
//   samples:
//     - robot:    {translation: {x, y, z}, rotation: {x, y, z, w}}
//       tracking: {translation: {...}, rotation: {...}}
// `tracking` = lookupTransform(tracking_base_frame, tracking_marker_frame)
// = camera_from_target. `robot` depends on the calibration type (its
// sampler swaps the frames): eye_in_hand looks up (robot_base_frame,
// robot_effector_frame) = base_from_flange, taken as is; eye_on_base looks
// up (robot_effector_frame, robot_base_frame) = flange_from_base, inverted
// here; eye_on_base is our eye_to_hand. easy_handeye (ROS 1) keeps its
// samples in memory only and saves the calibration (as easy_handeye2's
// .calib does): such a file holds a result, not samples, and is refused.
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {

namespace {

using internal::Where;

// `in_path`, or the one file with extension `ext` in the folder it names.
bool InputFile(const std::string& in_path, const std::string& kind,
               const std::vector<std::string>& exts, std::string* file,
               std::string* error) {
  if (!internal::IsDirectory(in_path)) {
    *file = internal::AbsolutePath(in_path);
    return true;
  }
  std::vector<std::string> found;
  for (const std::string& name : internal::ListFiles(in_path)) {
    for (const std::string& ext : exts) {
      if (internal::Extension(name) == ext) found.push_back(name);
    }
  }
  if (found.size() != 1) {
    std::string list;
    for (const std::string& f : found) list += " " + f;
    *error = in_path + ": " + std::to_string(found.size()) + " ." +
             exts.front() + " files in this folder" +
             (found.empty() ? "" : " (" + list.substr(1) + ")") +
             "; pass the " + kind + " file with --in=FILE";
    return false;
  }
  *file = internal::AbsolutePath(internal::JoinPath(in_path, found.front()));
  return true;
}

bool LoadYaml(const std::string& file, YAML::Node* root, std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(file, &text, error)) return false;
  try {
    *root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    *error = Where(file, e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  return true;
}

bool Number(const YAML::Node& node, const std::string& file,
            const std::string& what, double* v, std::string* error) {
  if (!node || !node.IsScalar() || !internal::ParseDouble(node.Scalar(), v)) {
    *error = Where(file, node ? node.Mark().line + 1 : 0) + ": " + what +
             " is not a number";
    return false;
  }
  return true;
}

bool MatrixPose(const YAML::Node& node, const std::string& file,
                const std::string& what,
                internal::RotationTolerance* tolerance, Rigid3d* pose,
                std::string* error) {
  if (!node || !node.IsSequence() || node.size() != 16) {
    *error = Where(file, node ? node.Mark().line + 1 : 0) + ": " + what +
             " is not a list of 16 numbers (a row-major 4x4 matrix)";
    return false;
  }
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) {
    if (!Number(node[k], file, what + "[" + std::to_string(k) + "]",
                &m(k / 4, k % 4), error)) {
      return false;
    }
  }
  Eigen::Matrix3d r;
  double deviation = 0.0;
  std::string why;
  if (!internal::CheckedRotation(m.topLeftCorner<3, 3>(), &r, &deviation,
                                 &why) ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() >
          1e-6) {
    *error = Where(file, node.Mark().line + 1) + ": " + what +
             " is not a rigid transform" + (why.empty() ? "" : " (" + why + ")");
    return false;
  }
  tolerance->AddMatrix(deviation);
  *pose = Rigid3d::FromRotationTranslation(r, m.block<3, 1>(0, 3));
  return true;
}

// A geometry_msgs/Transform {translation: {x, y, z}, rotation: {x, y, z, w}}.
bool TransformPose(const YAML::Node& node, const std::string& file,
                   const std::string& what,
                   internal::RotationTolerance* tolerance, Rigid3d* pose,
                   std::string* error) {
  if (!node || !node.IsMap() || !node["translation"] || !node["rotation"]) {
    *error = Where(file, node ? node.Mark().line + 1 : 0) + ": " + what +
             " has no translation and rotation";
    return false;
  }
  double t[3], q[4];
  const char* const tk[3] = {"x", "y", "z"};
  const char* const qk[4] = {"x", "y", "z", "w"};
  for (int k = 0; k < 3; ++k) {
    if (!Number(node["translation"][tk[k]], file,
                what + ".translation." + tk[k], &t[k], error)) {
      return false;
    }
  }
  for (int k = 0; k < 4; ++k) {
    if (!Number(node["rotation"][qk[k]], file, what + ".rotation." + qk[k],
                &q[k], error)) {
      return false;
    }
  }
  Eigen::Quaterniond quaternion;
  double norm = 0.0;
  std::string why;
  if (!internal::CheckedQuaternion(q[0], q[1], q[2], q[3], &quaternion, &norm,
                                   &why)) {
    *error = Where(file, node.Mark().line + 1) + ": " + what + ": " + why;
    return false;
  }
  tolerance->AddQuaternion(norm);
  *pose = Rigid3d(quaternion, Eigen::Vector3d(t[0], t[1], t[2]));
  return true;
}

// Applies --robot_pose (which says what the file's robot poses are) and
// --metres_per_unit to the samples read.
void ApplyOverrides(const ImportOptions& options, bool inverted_by_default,
                    Dataset* d, std::vector<std::string>* notes) {
  const bool invert =
      options.robot_pose.empty()
          ? false
          : (options.robot_pose == "flange_from_base") != inverted_by_default;
  for (Sample& s : d->samples) {
    if (invert) s.base_from_flange = s.base_from_flange->Inverse();
    if (options.metres_per_unit) {
      s.base_from_flange->translation *= *options.metres_per_unit;
      s.camera_from_target->translation *= *options.metres_per_unit;
    }
  }
  if (!options.robot_pose.empty()) {
    notes->push_back("robot poses: read as " + options.robot_pose +
                     " (given with --robot_pose)");
  }
  if (options.metres_per_unit) {
    notes->push_back("units: lengths scaled by " +
                     std::to_string(*options.metres_per_unit) +
                     " m per unit (given)");
  } else {
    notes->push_back("units: metres (ROS's); override with --metres_per_unit");
  }
}

}  // namespace

bool ImportMoveit(const std::string& in_path, const ImportOptions& options,
                  Dataset* dataset, std::vector<std::string>* notes,
                  std::string* error) {
  std::string file;
  YAML::Node root;
  if (!InputFile(in_path, "MoveIt samples", {"yaml", "yml"}, &file, error) ||
      !LoadYaml(file, &root, error)) {
    return false;
  }
  if (!root.IsSequence()) {
    *error = file + ": not a list of samples ({effector_wrt_world, "
                    "object_wrt_sensor}, MoveIt Calibration's saved samples)";
    return false;
  }
  internal::RotationTolerance tolerance;
  Dataset& d = *dataset;
  for (size_t i = 0; i < root.size(); ++i) {
    const YAML::Node item = root[i];
    Sample sample;
    sample.id = std::to_string(i);
    Rigid3d robot, camera;
    if (!item.IsMap()) {
      *error = Where(file, item.Mark().line + 1) + ": sample " + sample.id +
               " is not a map";
      return false;
    }
    if (!MatrixPose(item["effector_wrt_world"], file, "effector_wrt_world",
                    &tolerance, &robot, error) ||
        !MatrixPose(item["object_wrt_sensor"], file, "object_wrt_sensor",
                    &tolerance, &camera, error)) {
      return false;
    }
    sample.base_from_flange = robot;
    sample.camera_from_target = camera;
    d.samples.push_back(sample);
  }
  notes->push_back(
      "robot poses: " + std::to_string(d.samples.size()) +
      " effector_wrt_world = tf's base -> eef (e.g. base_link -> tool0) = "
      "base_from_flange, taken as is");
  notes->push_back("target poses: object_wrt_sensor = tf's sensor -> object "
                   "(camera -> board) = camera_from_target, taken as is");
  tolerance.Report(file, notes);
  ApplyOverrides(options, false, &d, notes);
  d.setup = internal::SetupOrEyeInHand(
      options,
      "MoveIt's samples file does not record the sensor mount; assumed, "
      "override with --setup=eye_to_hand; `handeye diagnose` checks it",
      notes);
  return true;
}

bool ImportEasyHandeye(const std::string& in_path,
                       const ImportOptions& options, Dataset* dataset,
                       std::vector<std::string>* notes, std::string* error) {
  std::string file;
  YAML::Node root;
  if (!InputFile(in_path, "easy_handeye2 samples", {"samples"}, &file,
                 error) ||
      !LoadYaml(file, &root, error)) {
    return false;
  }
  if (root.IsMap() && root["transformation"] && !root["samples"]) {
    *error = file + ": an easy_handeye calibration (its result, "
                    "`transformation`), not samples; import the .samples "
                    "file easy_handeye2 saves (easy_handeye for ROS 1 keeps "
                    "no samples on disk)";
    return false;
  }
  if (!root.IsMap() || !root["samples"] || !root["samples"].IsSequence()) {
    *error = file + ": no `samples:` list (easy_handeye2's .samples file)";
    return false;
  }
  const YAML::Node params = root["parameters"];
  auto param = [&](const char* key) {
    return params && params[key] && params[key].IsScalar()
               ? params[key].Scalar()
               : std::string();
  };
  const std::string type = param("calibration_type");
  if (!type.empty() && type != "eye_in_hand" && type != "eye_on_base") {
    *error = Where(file, params["calibration_type"].Mark().line + 1) +
             ": calibration_type '" + type +
             "' (easy_handeye2 writes eye_in_hand or eye_on_base)";
    return false;
  }
  const bool on_base = type == "eye_on_base";
  internal::RotationTolerance tolerance;
  Dataset& d = *dataset;
  const YAML::Node samples = root["samples"];
  for (size_t i = 0; i < samples.size(); ++i) {
    Sample sample;
    sample.id = std::to_string(i);
    Rigid3d robot, camera;
    if (!TransformPose(samples[i]["robot"], file, "robot", &tolerance, &robot,
                       error) ||
        !TransformPose(samples[i]["tracking"], file, "tracking", &tolerance,
                       &camera, error)) {
      return false;
    }
    sample.base_from_flange = on_base ? robot.Inverse() : robot;
    sample.camera_from_target = camera;
    d.samples.push_back(sample);
  }
  const std::string base = param("robot_base_frame"),
                    effector = param("robot_effector_frame"),
                    camera_frame = param("tracking_base_frame"),
                    marker = param("tracking_marker_frame");
  notes->push_back(
      "robot poses: " + std::to_string(d.samples.size()) + " `robot` = tf's " +
      (on_base ? effector + " -> " + base +
                     " (easy_handeye2 swaps the frames for eye_on_base) = "
                     "flange_from_base, inverted here"
               : base + " -> " + effector + " = base_from_flange, taken as is"));
  notes->push_back("target poses: `tracking` = tf's " + camera_frame + " -> " +
                   marker + " = camera_from_target, taken as is");
  tolerance.Report(file, notes);
  ApplyOverrides(options, on_base, &d, notes);
  if (options.setup) {
    d.setup = *options.setup;
    notes->push_back(std::string("setup: ") + SetupName(d.setup) + " (given)");
  } else {
    d.setup = on_base ? Setup::kEyeToHand : Setup::kEyeInHand;
    notes->push_back(
        std::string("setup: ") + SetupName(d.setup) +
        (type.empty() ? " (no calibration_type in the file; assumed)"
                      : " (calibration_type " + type + ")"));
  }
  return true;
}

}  // namespace handeye
