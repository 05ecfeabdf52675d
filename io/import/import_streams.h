// `handeye import --from=streams`: two unsynchronised, time-stamped pose
// streams (a robot's flange pose at 50-200 Hz, a camera's or tracker's target
// pose at ~30 Hz), each a CSV `t, x, y, z, qx, qy, qz, qw` (seconds, metres,
// Hamilton quaternion; columns by header name when there is a header, `qw`
// first works too; ETH's hand_eye_calibration layout) -> a pose-only
// dataset carrying `time_offset` (io/formats/FORMATS.md).
//
// The importer estimates the clock offset (io/import/internal/clock_offset.h:
// angular-speed correlation, then the closed-form hand-eye residual minimised
// over the offset; std from its curvature) unless it is given, interpolates
// the robot stream at each camera time + offset (SLERP, linear translation),
// keeps the camera samples that fall inside the robot stream and not in a gap
// longer than max_gap_s, and keeps at most max_samples of them, chosen to
// spread the robot poses (farthest-point sampling), not every frame.
#ifndef HANDEYE_IO_IMPORT_IMPORT_STREAMS_H_
#define HANDEYE_IO_IMPORT_IMPORT_STREAMS_H_

#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"

namespace handeye {

struct StreamImportOptions {
  Setup setup = Setup::kEyeInHand;
  // Which way the camera stream's poses point (ETH's "eye in world" files
  // hold target_from_camera) and the robot stream's.
  enum class CameraPose { kCameraFromTarget, kTargetFromCamera };
  enum class RobotPose { kBaseFromFlange, kFlangeFromBase };
  CameraPose camera_pose = CameraPose::kCameraFromTarget;
  RobotPose robot_pose = RobotPose::kBaseFromFlange;
  // Fixes the offset instead of estimating it (seconds).
  std::optional<double> time_offset_s;
  // The estimate is searched in [-max_time_offset_s, max_time_offset_s].
  double max_time_offset_s = 1.0;
  // A robot interval longer than this is a gap: no camera sample is paired
  // inside it.
  double max_gap_s = 0.1;
  int max_samples = 300;
  double metres_per_unit = 1.0;

  bool IsValid(std::string* error) const;
};

// "camera_from_target" | "target_from_camera", "base_from_flange" |
// "flange_from_base".
bool ParseCameraPose(const std::string& name,
                     StreamImportOptions::CameraPose* pose);
bool ParseRobotPose(const std::string& name,
                    StreamImportOptions::RobotPose* pose);

struct StreamImportSummary {
  int robot_rows = 0;
  int camera_rows = 0;
  int paired = 0;          // camera samples inside the robot stream
  int in_gaps = 0;         // camera samples dropped in a robot gap
  int selected = 0;        // written
  double coarse_offset_s = 0.0;
  double correlation = 0.0;
  TimeOffset time_offset;
  // The data cannot determine the offset (too little motion): exit code 3
  // rather than 2.
  bool undetermined = false;
};

// Reads both files and builds the dataset. Returns false with `error` (one
// line naming the file and line, or what is wrong with the pair) for a
// malformed or unsorted stream, streams whose time ranges do not overlap,
// or an offset the data cannot determine.
bool ImportStreams(const std::string& robot_csv,
                   const std::string& camera_csv,
                   const StreamImportOptions& options, Dataset* dataset,
                   StreamImportSummary* summary,
                   std::vector<std::string>* notes, std::string* error);

// ImportStreams, then `out_dir`/dataset.yaml as ImportAndWrite writes it
// (validated first, atomically; nothing written on failure).
bool ImportStreamsAndWrite(const std::string& robot_csv,
                           const std::string& camera_csv,
                           const StreamImportOptions& options,
                           const std::string& out_dir,
                           StreamImportSummary* summary,
                           std::vector<std::string>* notes,
                           std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_IMPORT_STREAMS_H_
