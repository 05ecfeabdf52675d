#include "io/formats/internal/yaml_reader_rig.h"

#include <filesystem>
#include <map>
#include <set>

#include "core/rig.h"
#include "io/formats/dataset_io.h"

namespace handeye {
namespace internal {
namespace {

// The names a rig's ground truth may hold.
std::vector<std::string> RigUnknownNames(const Dataset& dataset) {
  std::vector<std::string> names;
  for (const RigCamera& camera : dataset.cameras) {
    names.push_back(RigCameraUnknownName(dataset.setup, camera.id));
  }
  names.push_back(RigSharedUnknownName(dataset.setup));
  return names;
}

}  // namespace

std::vector<RigCamera> ReadRigCameras(const YamlReader& reader,
                                      const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) {
    reader.Fail(node, "cameras",
                "expected a non-empty list of cameras ({id: left, width: "
                "..., height: ..., intrinsics: [...]})");
  }
  // Camera() warns about keys it does not know, `id` among them: the keys
  // are checked here with `id`, and Camera() reads through a silent reader.
  YamlReader silent(reader.file(), nullptr);
  silent.set_units(reader.units());
  std::vector<RigCamera> cameras;
  std::map<std::string, int> lines;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node& entry = node[i];
    const std::string key = IndexKey("cameras", i);
    reader.ExpectMap(entry, key,
                     {"id", "width", "height", "model", "intrinsics",
                      "distortion"});
    const YAML::Node id = reader.Required(entry, key, "id",
                                          "every camera needs an id, e.g. "
                                          "id: left");
    RigCamera camera;
    camera.id = reader.String(id, JoinKey(key, "id"));
    if (camera.id.empty() ||
        camera.id.find_first_of(" \t/") != std::string::npos) {
      reader.Fail(id, JoinKey(key, "id"),
                  "'" + camera.id +
                      "' cannot name a frame (non-empty, no spaces or '/')");
    }
    if (camera.id == "target" || camera.id == "base" ||
        camera.id == "flange") {
      reader.Fail(id, JoinKey(key, "id"),
                  "'" + camera.id + "' is the name of another frame");
    }
    const auto [first, inserted] =
        lines.emplace(camera.id, YamlReader::Line(id));
    if (!inserted) {
      reader.Fail(id, JoinKey(key, "id"),
                  "camera id '" + camera.id + "' used twice (first at line " +
                      std::to_string(first->second) + ")");
    }
    camera.model = silent.Camera(entry, key);
    cameras.push_back(camera);
  }
  return cameras;
}

void ReadRigViews(const YamlReader& reader, const YAML::Node& node,
                  const Dataset& dataset, const std::string& dataset_path,
                  const CornerListParser& parse_corners, Sample* sample) {
  if (!node.IsSequence() || node.size() == 0) {
    reader.Fail(node, "views",
                "expected a non-empty list of views ({camera: ID, corners | "
                "image | camera_from_target})");
  }
  std::set<std::string> seen;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node& entry = node[i];
    const std::string key = IndexKey("views", i);
    reader.ExpectMap(entry, key,
                     {"camera", "image", "corners", "camera_from_target"});
    const YAML::Node camera_node = reader.Required(
        entry, key, "camera", "the id of one of the 'cameras'");
    CameraView view;
    view.camera = reader.String(camera_node, JoinKey(key, "camera"));
    const int index = RigCameraIndex(dataset, view.camera);
    if (index < 0) {
      std::string known;
      for (const RigCamera& c : dataset.cameras) {
        known += (known.empty() ? "" : ", ") + c.id;
      }
      reader.Fail(camera_node, JoinKey(key, "camera"),
                  "unknown camera '" + view.camera + "' (cameras: " + known +
                      ")");
    }
    if (!seen.insert(view.camera).second) {
      reader.Fail(camera_node, JoinKey(key, "camera"),
                  "two views of camera '" + view.camera +
                      "' in one sample (one view per camera and sample)");
    }
    const CameraModel& camera = dataset.cameras[index].model;
    if (YamlReader::Has(entry, "corners")) {
      if (!dataset.target.has_value()) {
        reader.Fail(entry["corners"], JoinKey(key, "corners"),
                    "corners need a 'target' at the top level of the file");
      }
      parse_corners(entry["corners"], JoinKey(key, "corners"), camera,
                    &view.corners);
    }
    if (YamlReader::Has(entry, "camera_from_target")) {
      view.camera_from_target = reader.Pose(
          entry["camera_from_target"], JoinKey(key, "camera_from_target"));
    }
    const bool other = YamlReader::Has(entry, "corners") ||
                       view.camera_from_target.has_value();
    if (YamlReader::Has(entry, "image")) {
      const YAML::Node image = entry["image"];
      view.image = reader.String(image, JoinKey(key, "image"));
      if (!dataset.target.has_value()) {
        reader.Fail(image, JoinKey(key, "image"),
                    "an image needs a 'target' at the top level of the file");
      }
      const std::string resolved =
          ResolveDatasetPath(dataset_path, view.image);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(resolved, ec)) {
        const std::string what = "file '" + view.image + "' of view \"" +
                                 sample->id + "/" + view.camera +
                                 "\" " +
                                 (std::filesystem::is_directory(resolved, ec)
                                      ? "is a directory"
                                      : "not found") +
                                 " (looked for '" + resolved +
                                 "'; image paths are relative to the "
                                 "dataset file)";
        if (other) {
          reader.Warn(image, JoinKey(key, "image"), what);
        } else {
          reader.Fail(image, JoinKey(key, "image"), what);
        }
      }
    } else if (!other) {
      reader.Fail(entry, key,
                  "no observation of the target: give 'image', 'corners' or "
                  "'camera_from_target'");
    }
    sample->views.push_back(view);
  }
}

void CheckRigCoverage(const YamlReader& reader, const YAML::Node& samples,
                      const Dataset& dataset) {
  for (const RigCamera& camera : dataset.cameras) {
    std::vector<std::string> ids;
    for (const Sample& sample : dataset.samples) {
      for (const CameraView& view : sample.views) {
        if (view.camera == camera.id) ids.push_back(sample.id);
      }
    }
    if (static_cast<int>(ids.size()) >= kMinRigSamplesPerCamera) continue;
    std::string list;
    for (const std::string& id : ids) {
      list += (list.empty() ? "" : ", ") + ("\"" + id + "\"");
    }
    reader.Fail(samples, "samples",
                "camera '" + camera.id + "' sees the target in " +
                    std::to_string(ids.size()) + " sample" +
                    (ids.size() == 1 ? "" : "s") +
                    (list.empty() ? "" : " (" + list + ")") +
                    "; each camera needs at least " +
                    std::to_string(kMinRigSamplesPerCamera));
  }
}

GroundTruth ReadRigGroundTruth(const YamlReader& reader,
                               const YAML::Node& node,
                               const Dataset& dataset) {
  std::vector<std::string> known = RigUnknownNames(dataset);
  known.push_back("robot");
  known.push_back("pixel_noise");
  reader.ExpectMap(node, "ground_truth", known);
  GroundTruth truth;
  for (const RigCamera& camera : dataset.cameras) {
    const std::string name = RigCameraUnknownName(dataset.setup, camera.id);
    truth.cameras.emplace_back(
        camera.id, reader.Pose(reader.Required(node, "ground_truth", name),
                               JoinKey("ground_truth", name)));
  }
  const std::string shared = RigSharedUnknownName(dataset.setup);
  const Rigid3d pose =
      reader.Pose(reader.Required(node, "ground_truth", shared),
                  JoinKey("ground_truth", shared));
  if (dataset.setup == Setup::kEyeInHand) {
    truth.world_side = pose;
    truth.robot_side = truth.cameras.front().second;
  } else {
    truth.robot_side = pose;
    truth.world_side = truth.cameras.front().second;
  }
  if (YamlReader::Has(node, "robot")) {
    truth.robot = reader.Robot(node["robot"], "ground_truth.robot");
  }
  if (YamlReader::Has(node, "pixel_noise")) {
    const double noise =
        reader.Number(node["pixel_noise"], "ground_truth.pixel_noise");
    if (noise < 0.0) {
      reader.Fail(node["pixel_noise"], "ground_truth.pixel_noise",
                  "must not be negative");
    }
    truth.pixel_noise = noise;
  }
  return truth;
}

void WriteRigCameras(const Dataset& dataset, YamlWriter* w) {
  w->Open("cameras");
  for (const RigCamera& camera : dataset.cameras) {
    w->OpenItem();
    w->Field("id", QuoteString(camera.id));
    WriteCameraFields(camera.model, w);
    w->CloseItem();
  }
  w->Close();
}

void WriteRigViews(const Sample& sample, YamlWriter* w) {
  w->Open("views");
  for (const CameraView& view : sample.views) {
    w->OpenItem();
    w->Field("camera", QuoteString(view.camera));
    if (!view.image.empty()) w->Field("image", QuoteString(view.image));
    if (!view.corners.empty()) {
      w->Open("corners");
      for (const CornerObservation& c : view.corners) {
        w->Item("[" + std::to_string(c.id) + ", " + FormatNumber(c.uv.x()) +
                ", " + FormatNumber(c.uv.y()) + "]");
      }
      w->Close();
    }
    if (view.camera_from_target.has_value()) {
      w->Field("camera_from_target", PoseFlow(*view.camera_from_target));
    }
    w->CloseItem();
  }
  w->Close();
}

void WriteRigGroundTruth(const Dataset& dataset, YamlWriter* w) {
  const GroundTruth& truth = *dataset.ground_truth;
  w->Open("ground_truth");
  for (const auto& [id, pose] : truth.cameras) {
    w->Field(RigCameraUnknownName(dataset.setup, id), PoseFlow(pose));
  }
  w->Field(RigSharedUnknownName(dataset.setup),
           PoseFlow(dataset.setup == Setup::kEyeInHand ? truth.world_side
                                                       : truth.robot_side));
  if (truth.robot.has_value()) WriteRobot("robot", *truth.robot, w);
  if (truth.pixel_noise.has_value()) {
    w->Field("pixel_noise", FormatNumber(*truth.pixel_noise));
  }
  w->Close();
}

}  // namespace internal
}  // namespace handeye
