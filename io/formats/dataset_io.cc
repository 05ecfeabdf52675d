#include "io/formats/dataset_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/limits.h"
#include "core/rig.h"
#include "io/formats/internal/camera_provenance_io.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_reader_rig.h"

namespace handeye {
namespace {

using internal::IndexKey;
using internal::JoinKey;
using internal::YamlInputError;
using internal::YamlReader;

std::string TargetDescription(const TargetSpec& target) {
  if (target.type == TargetType::kPoints) {
    return "a points target of " + std::to_string(target.points.size()) +
           " points";
  }
  if (target.type == TargetType::kMarker) return "a marker (4 corners)";
  return "a " + std::to_string(target.cols) + "x" +
         std::to_string(target.rows) + " " + TargetTypeName(target.type);
}

class DatasetParser {
 public:
  DatasetParser(const std::string& path, std::vector<std::string>* warnings)
      : path_(path), reader_(path, warnings) {}

  void Parse(const YAML::Node& root, Dataset* dataset);

 private:
  void ParseSamples(const YAML::Node& samples, Dataset* dataset);
  Sample ParseSample(const YAML::Node& node,
                     size_t index,
                     const Dataset& dataset);
  // The parts of ParseSample: the id (unique in the file), the robot pose
  // (base_from_flange or joints), a rig sample's views, and a single
  // camera's image, corners and camera_from_target.
  void ParseSampleId(const YAML::Node& node, size_t index, Sample* sample);
  void ParseRobotPose(const YAML::Node& node, const Dataset& dataset,
                      Sample* sample);
  void ParseRigViews(const YAML::Node& node, const Dataset& dataset,
                     Sample* sample);
  void ParseObservations(const YAML::Node& node, const Dataset& dataset,
                         Sample* sample);
  void ParseCorners(const YAML::Node& node,
                    const Dataset& dataset,
                    Sample* sample);
  void ParseCornerList(const YAML::Node& node, const std::string& corners_key,
                       const TargetSpec& target, const CameraModel& camera,
                       std::vector<CornerObservation>* corners);
  GroundTruth ParseGroundTruth(const YAML::Node& node, Setup setup);
  TimeOffset ParseTimeOffset(const YAML::Node& node);

  std::string path_;
  YamlReader reader_;
  // id -> line of its first use.
  std::map<std::string, int> ids_;
};

void DatasetParser::Parse(const YAML::Node& root, Dataset* dataset) {
  if (!root.IsMap()) {
    reader_.Fail(root,
                 "",
                 "not a handeye dataset: expected a mapping with 'format: " +
                     std::string(kDatasetFormat) + "' at the top level");
  }
  const YAML::Node format = reader_.Required(
      root,
      "",
      "format",
      std::string("expected 'format: ") + kDatasetFormat + "'");
  const std::string format_name = reader_.String(format, "format");
  if (format_name != kDatasetFormat) {
    reader_.Fail(format,
                 "format",
                 "expected '" + std::string(kDatasetFormat) + "', got '" +
                     format_name + "'");
  }
  reader_.ExpectMap(root,
                    "",
                    {"format",
                     "setup",
                     "units",
                     "camera",
                     "cameras",
                     "target",
                     "robot",
                     "samples",
                     "ground_truth",
                     "time_offset"});
  const YAML::Node setup =
      reader_.Required(root, "", "setup", "eye_in_hand or eye_to_hand");
  const std::string setup_name = reader_.String(setup, "setup");
  if (!ParseSetup(setup_name, &dataset->setup)) {
    reader_.Fail(setup,
                 "setup",
                 "unknown setup '" + setup_name +
                     "' (eye_in_hand: camera on the flange, or eye_to_hand: "
                     "camera fixed)");
  }
  if (YamlReader::Has(root, "units")) {
    reader_.set_units(reader_.ParseUnits(root["units"], "units"));
  }
  if (YamlReader::Has(root, "camera")) {
    dataset->camera = reader_.Camera(root["camera"], "camera");
    dataset->camera_provenance =
        internal::ReadCameraProvenance(reader_, root["camera"], "camera");
  }
  if (YamlReader::Has(root, "cameras")) {
    if (dataset->camera.has_value()) {
      reader_.Fail(root["cameras"], "cameras",
                   "give either 'camera' (one camera) or 'cameras' (a rig), "
                   "not both");
    }
    dataset->cameras = internal::ReadRigCameras(reader_, root["cameras"]);
  }
  if (YamlReader::Has(root, "target")) {
    dataset->target = reader_.Target(root["target"], "target");
  }
  if (YamlReader::Has(root, "robot")) {
    dataset->robot = reader_.Robot(root["robot"], "robot");
  }
  ParseSamples(reader_.Required(root, "", "samples", "the list of views"),
               dataset);
  if (YamlReader::Has(root, "ground_truth")) {
    dataset->ground_truth =
        IsRig(*dataset)
            ? internal::ReadRigGroundTruth(reader_, root["ground_truth"],
                                           *dataset)
            : ParseGroundTruth(root["ground_truth"], dataset->setup);
  }
  if (YamlReader::Has(root, "time_offset")) {
    dataset->time_offset = ParseTimeOffset(root["time_offset"]);
  }
}

// Seconds whatever the file's `units` (the keys say so).
TimeOffset DatasetParser::ParseTimeOffset(const YAML::Node& node) {
  if (!node.IsMap()) {
    reader_.Fail(node, "time_offset",
                 "expected {value_s: ..., std_s: ..., method: \"...\"}");
  }
  reader_.ExpectMap(node, "time_offset", {"value_s", "std_s", "method"});
  TimeOffset offset;
  offset.value_s = reader_.Number(
      reader_.Required(node, "time_offset", "value_s", "seconds"),
      "time_offset.value_s");
  const std::string bound = "at most " +
                            internal::FormatNumber(kMaxTimeOffsetS) +
                            " s in size (a clock offset), got ";
  if (std::abs(offset.value_s) > kMaxTimeOffsetS) {
    reader_.Fail(node["value_s"], "time_offset.value_s",
                 "must be " + bound + internal::FormatNumber(offset.value_s));
  }
  if (YamlReader::Has(node, "std_s")) {
    offset.std_s = reader_.Number(node["std_s"], "time_offset.std_s");
    if (offset.std_s < 0.0) {
      reader_.Fail(node["std_s"], "time_offset.std_s", "must not be negative");
    }
    if (offset.std_s > kMaxTimeOffsetS) {
      reader_.Fail(node["std_s"], "time_offset.std_s",
                   "must be " + bound + internal::FormatNumber(offset.std_s));
    }
  }
  if (YamlReader::Has(node, "method")) {
    offset.method = reader_.String(node["method"], "time_offset.method");
  }
  return offset;
}

void DatasetParser::ParseSamples(const YAML::Node& samples, Dataset* dataset) {
  if (!samples.IsSequence() || samples.size() == 0) {
    reader_.Fail(samples,
                 "samples",
                 "expected a non-empty list of samples (- id: \"001\" ...)");
  }
  dataset->samples.clear();
  for (size_t i = 0; i < samples.size(); ++i) {
    dataset->samples.push_back(ParseSample(samples[i], i, *dataset));
  }
  reader_.set_context("");
  if (IsRig(*dataset)) internal::CheckRigCoverage(reader_, samples, *dataset);
}

void DatasetParser::ParseSampleId(const YAML::Node& node, size_t index,
                                  Sample* sample) {
  reader_.set_context("sample #" + std::to_string(index + 1) + ": ");
  if (!node.IsMap()) {
    reader_.Fail(node,
                 "",
                 "expected a mapping (id: ..., base_from_flange or joints, "
                 "...)");
  }
  const YAML::Node id = reader_.Required(
      node, "", "id", "every sample needs a unique id, e.g. id: \"001\"");
  sample->id = reader_.String(id, "id");
  if (sample->id.empty()) reader_.Fail(id, "id", "empty id");
  reader_.set_context("sample \"" + sample->id + "\": ");
  reader_.ExpectMap(node,
                    "",
                    {"id",
                     "image",
                     "base_from_flange",
                     "joints",
                     "corners",
                     "camera_from_target",
                     "views"});
  const auto [first, inserted] = ids_.emplace(sample->id, YamlReader::Line(id));
  if (!inserted) {
    reader_.Fail(id,
                 "id",
                 "duplicate id (first used at line " +
                     std::to_string(first->second) + ")");
  }
}

void DatasetParser::ParseRobotPose(const YAML::Node& node,
                                   const Dataset& dataset, Sample* sample) {
  if (YamlReader::Has(node, "base_from_flange") &&
      YamlReader::Has(node, "joints")) {
    reader_.Fail(node["joints"], "joints",
                 "give either 'base_from_flange' (a pose) or 'joints', not "
                 "both (the pose would be used and the joints ignored)");
  }
  if (YamlReader::Has(node, "base_from_flange")) {
    sample->base_from_flange =
        reader_.Pose(node["base_from_flange"], "base_from_flange");
  }
  if (YamlReader::Has(node, "joints")) {
    const YAML::Node joints = node["joints"];
    if (!dataset.robot.has_value()) {
      reader_.Fail(joints,
                   "joints",
                   "joint readings need a 'robot' (the kinematic model) at "
                   "the top level of the file; or give 'base_from_flange'");
    }
    std::vector<double> q =
        reader_.JointReadings(joints, "joints", *dataset.robot);
    sample->joints = q;
  }
  if (!sample->base_from_flange.has_value() && !sample->joints.has_value()) {
    reader_.Fail(node,
                 "",
                 "no robot pose: give 'base_from_flange' (a pose) or "
                 "'joints' (with a 'robot')");
  }
}

void DatasetParser::ParseRigViews(const YAML::Node& node,
                                  const Dataset& dataset, Sample* sample) {
  for (const char* single : {"image", "corners", "camera_from_target"}) {
    if (YamlReader::Has(node, single)) {
      reader_.Fail(node[single], single,
                   "a dataset with 'cameras' gives each camera's "
                   "observation in 'views' ({camera: ID, " +
                       std::string(single) + ": ...})");
    }
  }
  internal::ReadRigViews(
      reader_, reader_.Required(node, "", "views",
                                "one entry per camera that saw the target"),
      dataset, path_,
      [&](const YAML::Node& corners, const std::string& key,
          const CameraModel& camera,
          std::vector<CornerObservation>* out) {
        ParseCornerList(corners, key, *dataset.target, camera, out);
      },
      sample);
}

void DatasetParser::ParseObservations(const YAML::Node& node,
                                      const Dataset& dataset, Sample* sample) {
  if (YamlReader::Has(node, "views")) {
    reader_.Fail(node["views"], "views",
                 "views need 'cameras' (the rig) at the top level of the "
                 "file");
  }
  bool image_found = false;
  const char* image_kind = "not found";
  YAML::Node image_node;
  if (YamlReader::Has(node, "image")) {
    image_node = node["image"];
    sample->image = reader_.String(image_node, "image");
    if (!dataset.camera.has_value() || !dataset.target.has_value()) {
      reader_.Fail(image_node,
                   "image",
                   "an image needs a 'camera' and a 'target' at the top "
                   "level of the file");
    }
    std::error_code ec;
    const auto status =
        std::filesystem::status(ResolveDatasetPath(path_, sample->image), ec);
    image_found = std::filesystem::is_regular_file(status);
    image_kind = std::filesystem::is_directory(status) ? "is a directory"
                 : std::filesystem::exists(status)
                     ? "is not a regular file (a FIFO, socket or device)"
                     : "not found";
  }
  if (YamlReader::Has(node, "corners")) {
    ParseCorners(node["corners"], dataset, sample);
  }
  if (YamlReader::Has(node, "camera_from_target")) {
    sample->camera_from_target =
        reader_.Pose(node["camera_from_target"], "camera_from_target");
  }
  const bool has_other_observation =
      YamlReader::Has(node, "corners") ||
      sample->camera_from_target.has_value();
  if (!sample->image.empty() && !image_found) {
    const std::string what = "file '" + sample->image + "' " + image_kind +
                             " (looked for '" +
                             ResolveDatasetPath(path_, sample->image) +
                             "'; image paths are relative to the dataset file)";
    if (has_other_observation) {
      reader_.Warn(image_node, "image", what);
    } else {
      reader_.Fail(image_node, "image", what);
    }
  }
  if (sample->image.empty() && !has_other_observation) {
    reader_.Fail(node,
                 "",
                 "no observation of the target: give 'image', 'corners' or "
                 "'camera_from_target'");
  }
}

Sample DatasetParser::ParseSample(const YAML::Node& node,
                                  size_t index,
                                  const Dataset& dataset) {
  Sample sample;
  ParseSampleId(node, index, &sample);
  ParseRobotPose(node, dataset, &sample);
  if (IsRig(dataset)) {
    ParseRigViews(node, dataset, &sample);
  } else {
    ParseObservations(node, dataset, &sample);
  }
  return sample;
}

void DatasetParser::ParseCorners(const YAML::Node& node,
                                 const Dataset& dataset,
                                 Sample* sample) {
  if (!dataset.camera.has_value() || !dataset.target.has_value()) {
    reader_.Fail(node,
                 "corners",
                 std::string("corners need a ") +
                     (dataset.camera.has_value() ? "'target'" : "'camera'") +
                     " at the top level of the file (the ids and pixels "
                     "refer to them)");
  }
  ParseCornerList(node, "corners", *dataset.target, *dataset.camera,
                  &sample->corners);
}

void DatasetParser::ParseCornerList(const YAML::Node& node,
                                    const std::string& corners_key,
                                    const TargetSpec& target,
                                    const CameraModel& camera,
                                    std::vector<CornerObservation>* corners) {
  if (!node.IsSequence()) {
    reader_.Fail(node, corners_key, "expected a list of [id, u, v]");
  }
  const int num_corners = NumCorners(target);
  std::set<int> seen;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node& entry = node[i];
    const std::string key = IndexKey(corners_key, i);
    if (!entry.IsSequence() || entry.size() != 3) {
      reader_.Fail(
          entry,
          key,
          "expected [id, u, v], got " +
              (entry.IsSequence() ? std::to_string(entry.size()) + " values"
                                  : std::string("no list")));
    }
    CornerObservation corner;
    corner.id = reader_.Integer(entry[0], key + "[0]");
    if (corner.id < 0 || corner.id >= num_corners) {
      reader_.Fail(entry,
                   key,
                   "corner id " + std::to_string(corner.id) +
                       " is outside the board (ids 0.." +
                       std::to_string(num_corners - 1) + " for " +
                       TargetDescription(target) + ")");
    }
    if (!seen.insert(corner.id).second) {
      reader_.Fail(entry,
                   key,
                   "corner id " + std::to_string(corner.id) +
                       " appears twice in this sample");
    }
    corner.uv = Eigen::Vector2d(reader_.Number(entry[1], key + "[1]"),
                                reader_.Number(entry[2], key + "[2]"));
    // The image spans [-0.5, size - 0.5] in pixel-centre coordinates; a
    // corner up to kCornerMarginPx beyond it (noise at the border) is a
    // warning, anything further cannot be an observation of this camera.
    const double beyond = std::max(
        std::max(-0.5 - corner.uv.x(), corner.uv.x() - (camera.width - 0.5)),
        std::max(-0.5 - corner.uv.y(), corner.uv.y() - (camera.height - 0.5)));
    if (beyond > 0.0) {
      const std::string where =
          "corner " + std::to_string(corner.id) + " at (" +
          internal::FormatNumber(corner.uv.x()) + ", " +
          internal::FormatNumber(corner.uv.y()) + ") lies outside the " +
          std::to_string(camera.width) + "x" + std::to_string(camera.height) +
          " image";
      if (beyond > kCornerMarginPx) {
        reader_.Fail(entry, key,
                     where + " by more than the " +
                         internal::FormatNumber(kCornerMarginPx) +
                         " px margin");
      }
      reader_.Warn(entry, key, where);
    }
    corners->push_back(corner);
  }
}

GroundTruth DatasetParser::ParseGroundTruth(const YAML::Node& node,
                                            Setup setup) {
  const std::string robot_side = RobotSideName(setup);
  const std::string world_side = WorldSideName(setup);
  const Setup other =
      setup == Setup::kEyeInHand ? Setup::kEyeToHand : Setup::kEyeInHand;
  for (const char* wrong : {RobotSideName(other), WorldSideName(other)}) {
    if (YamlReader::Has(node, wrong)) {
      reader_.Fail(node[wrong],
                   JoinKey("ground_truth", wrong),
                   std::string("is the ") + SetupName(other) +
                       " name of an unknown; for setup " + SetupName(setup) +
                       " give '" + robot_side + "' and '" + world_side + "'");
    }
  }
  reader_.ExpectMap(node,
                    "ground_truth",
                    {robot_side, world_side, "robot", "camera", "pixel_noise"});
  GroundTruth truth;
  truth.robot_side =
      reader_.Pose(reader_.Required(node, "ground_truth", robot_side),
                   JoinKey("ground_truth", robot_side));
  truth.world_side =
      reader_.Pose(reader_.Required(node, "ground_truth", world_side),
                   JoinKey("ground_truth", world_side));
  if (YamlReader::Has(node, "robot")) {
    truth.robot = reader_.Robot(node["robot"], "ground_truth.robot");
  }
  if (YamlReader::Has(node, "camera")) {
    truth.camera = reader_.Camera(node["camera"], "ground_truth.camera");
  }
  if (YamlReader::Has(node, "pixel_noise")) {
    const double noise =
        reader_.Number(node["pixel_noise"], "ground_truth.pixel_noise");
    if (noise < 0.0) {
      reader_.Fail(node["pixel_noise"],
                   "ground_truth.pixel_noise",
                   "must not be negative");
    }
    truth.pixel_noise = noise;
  }
  return truth;
}

}  // namespace

std::string ResolveDatasetPath(const std::string& dataset_path,
                               const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  const std::filesystem::path dir =
      std::filesystem::path(dataset_path).parent_path();
  return (dir / p).lexically_normal().string();
}

bool ParseDataset(const std::string& text,
                  const std::string& path,
                  Dataset* dataset,
                  std::vector<std::string>* warnings,
                  std::string* error) {
  *dataset = Dataset();
  return internal::CatchInputErrors(path, error, [&] {
    DatasetParser(path, warnings).Parse(internal::LoadYaml(text, path), dataset);
  });
}

bool ReadDataset(const std::string& path,
                 Dataset* dataset,
                 std::vector<std::string>* warnings,
                 std::string* error) {
  std::string text;
  return internal::CatchInputErrors(
             path, error, [&] { text = internal::ReadWholeFile(path); }) &&
         ParseDataset(text, path, dataset, warnings, error);
}

}  // namespace handeye
