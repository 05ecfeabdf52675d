// dataset.yaml's `camera.calibrated_from` and `camera.covariance`
// (core/intrinsics_provenance.h): read beside the camera model, written
// inside the `camera` block. Internal to io/formats.
#ifndef HANDEYE_IO_FORMATS_INTERNAL_CAMERA_PROVENANCE_IO_H_
#define HANDEYE_IO_FORMATS_INTERNAL_CAMERA_PROVENANCE_IO_H_

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/intrinsics_provenance.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace internal {

// The two keys of the camera mapping `node` (at `key`); nullopt when it has
// neither. `calibrated_from` must be "views"; the covariance's labels must
// be distinct "camera.<name>" rows, its matrix square, symmetric to 1e-9
// relative, with a non-negative diagonal (fails naming the key).
std::optional<IntrinsicsProvenance> ReadCameraProvenance(
    const YamlReader& reader, const YAML::Node& node, const std::string& key);

// The fields of `provenance` at the writer's current level (inside the
// camera block).
void WriteCameraProvenance(const IntrinsicsProvenance& provenance,
                           YamlWriter* writer);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_CAMERA_PROVENANCE_IO_H_
