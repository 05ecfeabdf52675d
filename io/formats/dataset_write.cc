// Writing dataset.yaml (DatasetToYaml, WriteDataset) and the one-line text
// of a stream dataset's clock offset; reading is in dataset_io.cc.
#include <cstdio>
#include <string>

#include "core/rig.h"
#include "io/formats/atomic_file.h"
#include "io/formats/dataset_io.h"
#include "io/formats/internal/camera_provenance_io.h"
#include "io/formats/internal/yaml_reader_rig.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {

std::string DatasetToYaml(const Dataset& dataset) {
  using internal::FormatNumber;
  using internal::FormatNumbers;
  using internal::PoseFlow;
  using internal::QuoteString;
  internal::YamlWriter w;
  w.Field("format", kDatasetFormat);
  w.Field("setup", SetupName(dataset.setup));
  w.Field("units", "{length: m, angle: rad}");
  if (dataset.time_offset.has_value()) {
    const TimeOffset& offset = *dataset.time_offset;
    w.Field("time_offset", "{value_s: " + FormatNumber(offset.value_s) +
                               ", std_s: " + FormatNumber(offset.std_s) +
                               ", method: " + QuoteString(offset.method) + "}");
  }
  if (dataset.camera.has_value()) {
    w.Open("camera");
    internal::WriteCameraFields(*dataset.camera, &w);
    if (dataset.camera_provenance.has_value()) {
      internal::WriteCameraProvenance(*dataset.camera_provenance, &w);
    }
    w.Close();
  }
  if (IsRig(dataset)) internal::WriteRigCameras(dataset, &w);
  if (dataset.target.has_value())
    internal::WriteTarget("target", *dataset.target, &w);
  if (dataset.robot.has_value())
    internal::WriteRobot("robot", *dataset.robot, &w);
  w.Open("samples");
  for (const Sample& sample : dataset.samples) {
    w.OpenItem();
    w.Field("id", QuoteString(sample.id));
    if (!sample.image.empty()) w.Field("image", QuoteString(sample.image));
    if (sample.base_from_flange.has_value()) {
      w.Field("base_from_flange", PoseFlow(*sample.base_from_flange));
    }
    if (sample.joints.has_value())
      w.Field("joints", FormatNumbers(*sample.joints));
    if (!sample.corners.empty()) {
      w.Open("corners");
      for (const CornerObservation& c : sample.corners) {
        w.Item("[" + std::to_string(c.id) + ", " + FormatNumber(c.uv.x()) +
               ", " + FormatNumber(c.uv.y()) + "]");
      }
      w.Close();
    }
    if (sample.camera_from_target.has_value()) {
      w.Field("camera_from_target", PoseFlow(*sample.camera_from_target));
    }
    if (!sample.views.empty()) internal::WriteRigViews(sample, &w);
    w.CloseItem();
  }
  w.Close();
  if (dataset.ground_truth.has_value() && IsRig(dataset)) {
    internal::WriteRigGroundTruth(dataset, &w);
  } else if (dataset.ground_truth.has_value()) {
    const GroundTruth& truth = *dataset.ground_truth;
    w.Open("ground_truth");
    w.Field(RobotSideName(dataset.setup), PoseFlow(truth.robot_side));
    w.Field(WorldSideName(dataset.setup), PoseFlow(truth.world_side));
    if (truth.robot.has_value())
      internal::WriteRobot("robot", *truth.robot, &w);
    if (truth.camera.has_value())
      internal::WriteCamera("camera", *truth.camera, &w);
    if (truth.pixel_noise.has_value()) {
      w.Field("pixel_noise", FormatNumber(*truth.pixel_noise));
    }
    w.Close();
  }
  return w.Text();
}

std::string TimeOffsetText(const TimeOffset& offset) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.2f ms +- %.2f ms", offset.value_s * 1e3,
                offset.std_s * 1e3);
  return std::string(buffer) +
         (offset.method.empty() ? "" : " (" + offset.method + ")");
}

bool WriteDataset(const Dataset& dataset,
                  const std::string& path,
                  std::string* error) {
  return WriteFileAtomically(path, DatasetToYaml(dataset), error);
}

}  // namespace handeye
