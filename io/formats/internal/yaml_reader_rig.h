// dataset.yaml's camera rig (formats.md "Several cameras"): the `cameras:`
// list, each sample's `views:`, the rig's ground truth, and their writing.
// Internal to io/formats (exposes yaml-cpp).
#ifndef HANDEYE_IO_FORMATS_INTERNAL_YAML_READER_RIG_H_
#define HANDEYE_IO_FORMATS_INTERNAL_YAML_READER_RIG_H_

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace internal {

// Reads a `corners:` list at `key` for `camera` into *corners (the dataset
// reader's checks: ids on the board, no repeats, pixels in the image).
using CornerListParser =
    std::function<void(const YAML::Node& node, const std::string& key,
                       const CameraModel& camera,
                       std::vector<CornerObservation>* corners)>;

// `cameras:`: a non-empty list of {id, <the fields of `camera`>} with
// unique ids.
std::vector<RigCamera> ReadRigCameras(const YamlReader& reader,
                                      const YAML::Node& node);

// A sample's `views:` into sample->views: each {camera: ID, image |
// corners | camera_from_target}; refuses an unknown camera id and two views
// of one camera. `dataset_path` anchors image paths.
void ReadRigViews(const YamlReader& reader, const YAML::Node& node,
                  const Dataset& dataset, const std::string& dataset_path,
                  const CornerListParser& parse_corners, Sample* sample);

// After every sample: each camera seen in at least kMinRigSamplesPerCamera
// samples (fails at `samples` naming the camera).
void CheckRigCoverage(const YamlReader& reader, const YAML::Node& samples,
                      const Dataset& dataset);

// `ground_truth` of a rig: the per-camera unknowns by their frame names and
// the shared one, with the optional robot and pixel_noise.
GroundTruth ReadRigGroundTruth(const YamlReader& reader,
                               const YAML::Node& node,
                               const Dataset& dataset);

void WriteRigCameras(const Dataset& dataset, YamlWriter* writer);
void WriteRigViews(const Sample& sample, YamlWriter* writer);
void WriteRigGroundTruth(const Dataset& dataset, YamlWriter* writer);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_YAML_READER_RIG_H_
