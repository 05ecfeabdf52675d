// The readers behind `handeye import --from=visp` (io/import/import_visp.cc):
// ViSP's vpPoseVector YAML, its vpXmlParserCamera file and the free-text
// target descriptions of its hand-eye data folders. Conventions are in
// import_visp.cc's header comment. Internal to io/import.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_VISP_READERS_H_
#define HANDEYE_IO_IMPORT_INTERNAL_VISP_READERS_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {
namespace internal {

// vpPoseVector::saveYAML: "rows: 6\ncols: 1\ndata:\n  - [tx]\n  ...". A flat
// `data: [tx, ..., tuz]` or a bare sequence of six numbers is accepted too.
bool ReadVispPose(const std::string& path, Rigid3d* pose, std::string* error);

// The camera file (vpXmlParserCamera) into `camera`.
bool ParseVispCamera(const std::string& path,
                     CameraModel* camera,
                     std::vector<std::string>* notes,
                     std::string* error);

// A target description: chessboard-data.txt ("9 x 6 / square size: 0.0236
// m"), apriltag-data.txt ("36h11 ... size: 0.048 m") or visp-calibrate-
// camera's .cfg. An AprilTag becomes a `marker` target of OpenCV's
// DICT_APRILTAG_<family>; its id is `marker_id` when given, else the id the
// file states ("id: 10"), else 0 (ViSP's files do not record it). Returns
// false with `error` for a file that names a target but cannot be read;
// `found` tells whether the file described a target at all.
// `find_id`, when set, is asked for the id (given the dictionary) when
// neither `marker_id` nor the file gives one: true with the id and where it
// came from, false with `error` set to refuse, false with `error` empty to
// fall back to 0.
using MarkerIdFinder = std::function<bool(
    const std::string& dictionary, int* id, std::string* source,
    std::string* error)>;
bool ParseVispTarget(const std::string& path,
                     std::optional<int> marker_id,
                     const MarkerIdFinder& find_id,
                     TargetSpec* target,
                     std::vector<std::string>* notes,
                     bool* found,
                     std::string* error);

// ViSP's AprilTag frame seen from the `marker` target frame: ViSP's tag frame
// is OpenCV's estimatePoseSingleMarkers frame (y up, z out of the print)
// turned 180 degrees about z, so x points left, y down and z out of the
// print; ours has x right, y down, z into the print. The rotation
// diag(-1, 1, -1): visp_tag_from_marker.
Rigid3d VispTagFromMarker();

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_VISP_READERS_H_
