#include "io/import/import_streams.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/limits.h"
#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "io/import/importers.h"
#include "io/import/internal/clock_offset.h"
#include "io/import/internal/import_util.h"
#include "io/import/internal/pose_stream.h"

namespace handeye {
namespace {

using internal::PoseStream;

// Farthest-point sampling uses rotation angle + translation / this.
constexpr double kMetresPerRadian = 0.1;

std::string Seconds(double t) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.3f s", t);
  return buffer;
}

std::string Ms(double t) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.2f ms", t * 1e3);
  return buffer;
}

// The robot stream is interpolated between its rows: a median step above
// --max_gap_s leaves nothing to interpolate. Steps of 1 to 1000 "seconds"
// (100 Hz in ms is 10) are stamps in milliseconds, and so on.
bool CheckRobotStep(const PoseStream& robot, double max_gap_s,
                    std::string* error) {
  if (robot.t.size() < 2) return true;
  std::vector<double> steps;
  for (size_t i = 1; i < robot.t.size(); ++i) {
    steps.push_back(robot.t[i] - robot.t[i - 1]);
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2,
                   steps.end());
  const double median = steps[steps.size() / 2];
  if (median <= max_gap_s) return true;
  const char* unit = median >= 1e6   ? "nanoseconds (divide by 1e9)"
                     : median >= 1e3 ? "microseconds (divide by 1e6)"
                     : median >= 1.0 ? "milliseconds (divide by 1e3)"
                                     : nullptr;
  *error = "robot stream " + robot.file + ": the median step between stamps "
           "is " + Seconds(median) + ", more than --max_gap_s " +
           Seconds(max_gap_s) +
           (unit != nullptr
                ? std::string("; the stamps look like ") + unit +
                      ", the column t is seconds"
                : std::string(": the robot stream is too sparse to "
                              "interpolate"));
  return false;
}

bool ReadStream(const std::string& path, double metres_per_unit,
                PoseStream* stream, std::string* error) {
  const std::string file = internal::AbsolutePath(path);
  std::string text;
  if (!internal::ReadTextFile(file, &text, error)) return false;
  return internal::ParsePoseStream(text, file, metres_per_unit, stream,
                                   error);
}

double PoseDistance(const Rigid3d& a, const Rigid3d& b) {
  return RotationAngle(Eigen::Quaterniond(a.rotation.conjugate() *
                                          b.rotation)) +
         (a.translation - b.translation).norm() / kMetresPerRadian;
}

// Indices into `poses` of at most `limit` poses spread over them: greedy
// farthest-point sampling from the first, returned in time order.
std::vector<size_t> SpreadSubset(const std::vector<Rigid3d>& poses,
                                 size_t limit) {
  std::vector<size_t> chosen;
  if (poses.size() <= limit) {
    for (size_t i = 0; i < poses.size(); ++i) chosen.push_back(i);
    return chosen;
  }
  std::vector<double> nearest(poses.size(),
                              std::numeric_limits<double>::infinity());
  size_t next = 0;
  while (chosen.size() < limit) {
    chosen.push_back(next);
    nearest[next] = -1.0;
    size_t far = next;
    double far_distance = -1.0;
    for (size_t i = 0; i < poses.size(); ++i) {
      if (nearest[i] < 0.0) continue;
      nearest[i] = std::min(nearest[i], PoseDistance(poses[i], poses[next]));
      if (nearest[i] > far_distance) far_distance = nearest[i], far = i;
    }
    if (far_distance < 0.0) break;
    next = far;
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

std::string SampleId(size_t camera_row, size_t num_rows) {
  const std::string digits = std::to_string(camera_row);
  const size_t width = std::to_string(num_rows).size();
  return std::string(width > digits.size() ? width - digits.size() : 0, '0') +
         digits;
}

}  // namespace

bool StreamImportOptions::IsValid(std::string* error) const {
  if (time_offset_s.has_value() &&
      !(std::abs(*time_offset_s) <= kMaxTimeOffsetS)) {
    *error = "import: --time_offset_s must be a number of seconds of at "
             "most " + Seconds(kMaxTimeOffsetS) + " in size";
    return false;
  }
  if (!(std::isfinite(max_time_offset_s) && max_time_offset_s > 0.0 &&
        max_time_offset_s <= 600.0)) {
    *error = "import: --max_time_offset_s must be in (0, 600] seconds";
    return false;
  }
  if (!(std::isfinite(max_gap_s) && max_gap_s > 0.0)) {
    *error = "import: --max_gap_s must be a positive number of seconds";
    return false;
  }
  if (max_samples < 3 || max_samples > kMaxViews) {
    *error = "import: --max_samples must be in [3, " +
             std::to_string(kMaxViews) + "]";
    return false;
  }
  if (!(std::isfinite(metres_per_unit) && metres_per_unit > 0.0)) {
    *error = "import: metres_per_unit must be a positive number";
    return false;
  }
  return true;
}

bool ParseCameraPose(const std::string& name,
                     StreamImportOptions::CameraPose* pose) {
  if (name == "camera_from_target") {
    *pose = StreamImportOptions::CameraPose::kCameraFromTarget;
  } else if (name == "target_from_camera") {
    *pose = StreamImportOptions::CameraPose::kTargetFromCamera;
  } else {
    return false;
  }
  return true;
}

bool ParseRobotPose(const std::string& name,
                    StreamImportOptions::RobotPose* pose) {
  if (name == "base_from_flange") {
    *pose = StreamImportOptions::RobotPose::kBaseFromFlange;
  } else if (name == "flange_from_base") {
    *pose = StreamImportOptions::RobotPose::kFlangeFromBase;
  } else {
    return false;
  }
  return true;
}

namespace {

// Both streams as base_from_flange and camera_from_target (inverted when
// options say they hold the other direction), with a note on each.
void OrientStreams(const StreamImportOptions& options, PoseStream* robot,
                   PoseStream* camera, std::vector<std::string>* notes) {
  const bool flange_from_base =
      options.robot_pose == StreamImportOptions::RobotPose::kFlangeFromBase;
  const bool target_from_camera =
      options.camera_pose ==
      StreamImportOptions::CameraPose::kTargetFromCamera;
  for (Rigid3d& pose : robot->pose) {
    if (flange_from_base) pose = pose.Inverse();
  }
  for (Rigid3d& pose : camera->pose) {
    if (target_from_camera) pose = pose.Inverse();
  }
  for (const PoseStream* s : {robot, camera}) {
    notes->push_back(
        (s == robot ? "robot stream: " : "camera stream: ") + s->file + ", " +
        std::to_string(s->t.size()) + " rows from " + Seconds(s->Begin()) +
        " to " + Seconds(s->End()) +
        (s->header ? " (columns by header name)"
                   : " (no header: t,x,y,z,qx,qy,qz,qw)") +
        (s == robot ? (flange_from_base ? ", flange_from_base, inverted"
                                        : ", base_from_flange as is")
                    : (target_from_camera ? ", target_from_camera, inverted"
                                          : ", camera_from_target as is")));
    if (s->renormalised > 0) {
      notes->push_back(s->file + ": " + std::to_string(s->renormalised) +
                       " quaternions normalised (norm off by more than 1e-6)");
    }
  }
}

// The streams must overlap for some offset the search allows (the given
// offset exactly).
bool CheckOverlap(const PoseStream& robot, const PoseStream& camera,
                  const StreamImportOptions& options, std::string* error) {
  const double slack =
      options.time_offset_s.has_value() ? 0.0 : options.max_time_offset_s;
  const double shift = options.time_offset_s.value_or(0.0);
  if (camera.End() + shift + slack < robot.Begin() ||
      camera.Begin() + shift - slack > robot.End()) {
    *error = "the streams do not overlap: robot " + robot.file + " covers " +
             Seconds(robot.Begin()) + " .. " + Seconds(robot.End()) +
             ", camera " + camera.file + " " + Seconds(camera.Begin()) +
             " .. " + Seconds(camera.End()) +
             (options.time_offset_s.has_value()
                  ? " (with --time_offset_s " + Ms(shift) + ")"
                  : " (offsets searched up to +-" + Seconds(slack) +
                        ", --max_time_offset_s)");
    return false;
  }
  return true;
}

// The clock offset: given, else estimated (internal::EstimateClockOffset),
// into *offset and the summary.
bool FindTimeOffset(const PoseStream& robot, const PoseStream& camera,
                    const StreamImportOptions& options, TimeOffset* offset,
                    StreamImportSummary* summary,
                    std::vector<std::string>* notes, std::string* error) {
  if (options.time_offset_s.has_value()) {
    offset->value_s = *options.time_offset_s;
    offset->std_s = 0.0;
    offset->method = "given (--time_offset_s)";
  } else {
    internal::ClockOffsetOptions clock;
    clock.setup = options.setup;
    clock.max_gap_s = options.max_gap_s;
    clock.max_offset_s = options.max_time_offset_s;
    internal::ClockOffsetEstimate estimate;
    if (!internal::EstimateClockOffset(robot, camera, clock, &estimate,
                                       &summary->undetermined, error)) {
      *error = "clock offset between " + robot.file + " and " + camera.file +
               ": " + *error;
      return false;
    }
    summary->coarse_offset_s = estimate.coarse_s;
    summary->correlation = estimate.correlation;
    offset->value_s = estimate.value_s;
    offset->std_s = estimate.std_s;
    offset->method =
        "angular-speed correlation, then the closed-form AX=YB residual "
        "minimised over the offset; std from its curvature";
    char line[160];
    std::snprintf(line, sizeof(line),
                  "clock offset: angular-speed correlation %.3f at %.1f ms; "
                  "refined on %d camera samples",
                  estimate.correlation, estimate.coarse_s * 1e3,
                  estimate.poses_used);
    notes->push_back(line);
  }
  summary->time_offset = *offset;
  notes->push_back("time offset: camera stamp t = robot time t + " +
                   TimeOffsetText(*offset));
  return true;
}

// Every camera sample inside the robot stream at `offset`, paired with the
// robot pose interpolated at its time: its camera row into *rows, the pose
// into *base_from_flange. At least 3 pairs are needed.
bool PairCameraSamples(const PoseStream& robot, const PoseStream& camera,
                       const TimeOffset& offset,
                       const StreamImportOptions& options,
                       std::vector<size_t>* rows,
                       std::vector<Rigid3d>* base_from_flange,
                       StreamImportSummary* summary,
                       std::vector<std::string>* notes, std::string* error) {
  for (size_t j = 0; j < camera.t.size(); ++j) {
    const double time = camera.t[j] + offset.value_s;
    if (time < robot.Begin() || time > robot.End()) continue;
    Rigid3d pose;
    if (!internal::Interpolate(robot, time, options.max_gap_s, &pose)) {
      ++summary->in_gaps;
      continue;
    }
    rows->push_back(j);
    base_from_flange->push_back(pose);
  }
  summary->paired = int(rows->size());
  if (rows->size() < 3) {
    *error = "only " + std::to_string(rows->size()) + " camera samples of " +
             camera.file + " fall inside the robot stream " + robot.file +
             " at the offset " + Ms(offset.value_s) +
             " (need 3; check the time stamps' units and epoch)";
    return false;
  }
  if (summary->in_gaps > 0) {
    notes->push_back(std::to_string(summary->in_gaps) +
                     " camera samples dropped: in robot gaps longer than " +
                     Ms(options.max_gap_s) + " (--max_gap_s)");
  }
  return true;
}

}  // namespace

bool ImportStreams(const std::string& robot_csv,
                   const std::string& camera_csv,
                   const StreamImportOptions& options, Dataset* dataset,
                   StreamImportSummary* summary,
                   std::vector<std::string>* notes, std::string* error) {
  *summary = StreamImportSummary();
  *dataset = Dataset();
  notes->clear();
  if (!options.IsValid(error)) return false;
  PoseStream robot, camera;
  if (!ReadStream(robot_csv, options.metres_per_unit, &robot, error) ||
      !ReadStream(camera_csv, options.metres_per_unit, &camera, error) ||
      !CheckRobotStep(robot, options.max_gap_s, error)) {
    return false;
  }
  summary->robot_rows = int(robot.t.size());
  summary->camera_rows = int(camera.t.size());
  OrientStreams(options, &robot, &camera, notes);
  TimeOffset offset;
  std::vector<size_t> rows;
  std::vector<Rigid3d> base_from_flange;
  if (!CheckOverlap(robot, camera, options, error) ||
      !FindTimeOffset(robot, camera, options, &offset, summary, notes,
                      error) ||
      !PairCameraSamples(robot, camera, offset, options, &rows,
                         &base_from_flange, summary, notes, error)) {
    return false;
  }
  const std::vector<size_t> chosen =
      SpreadSubset(base_from_flange, size_t(options.max_samples));
  summary->selected = int(chosen.size());
  notes->push_back("samples: " + std::to_string(chosen.size()) + " of " +
                   std::to_string(rows.size()) +
                   " paired camera samples, spread over the robot poses "
                   "(--max_samples " + std::to_string(options.max_samples) +
                   "); ids are camera row indices");

  Dataset& d = *dataset;
  d.setup = options.setup;
  d.time_offset = offset;
  for (size_t k : chosen) {
    Sample sample;
    sample.id = SampleId(rows[k], camera.t.size());
    sample.base_from_flange = base_from_flange[k];
    sample.camera_from_target = camera.pose[rows[k]];
    d.samples.push_back(sample);
  }
  notes->push_back(std::string("setup: ") + SetupName(d.setup));
  return true;
}

bool ImportStreamsAndWrite(const std::string& robot_csv,
                           const std::string& camera_csv,
                           const StreamImportOptions& options,
                           const std::string& out_dir,
                           StreamImportSummary* summary,
                           std::vector<std::string>* notes,
                           std::string* error) {
  Dataset dataset;
  if (!ImportStreams(robot_csv, camera_csv, options, &dataset, summary, notes,
                     error)) {
    return false;
  }
  return WriteImportedDataset(dataset, "streams", camera_csv, out_dir, notes,
                              error);
}

}  // namespace handeye
