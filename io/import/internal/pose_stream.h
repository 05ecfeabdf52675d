// A time-stamped pose stream read from a CSV (`t, x, y, z, qx, qy, qz, qw`,
// seconds, input length units, Hamilton quaternion), with SLERP/linear
// interpolation and angular speeds. Internal to io/import (import_streams.cc).
#ifndef HANDEYE_IO_IMPORT_INTERNAL_POSE_STREAM_H_
#define HANDEYE_IO_IMPORT_INTERNAL_POSE_STREAM_H_

#include <string>
#include <vector>

#include "core/rigid3.h"

namespace handeye {
namespace internal {

struct PoseStream {
  std::string file;
  std::vector<double> t;       // strictly increasing, seconds
  std::vector<Rigid3d> pose;   // as read (the caller fixes the direction)
  std::vector<int> line;       // 1-based line of each row in `file`
  bool header = false;         // columns found by header name
  int renormalised = 0;        // quaternions whose norm was off by > 1e-6

  double Begin() const { return t.front(); }
  double End() const { return t.back(); }
};

// Parses the CSV text of one stream. Fields are separated by commas, or by
// blanks when a line has no comma; '#' lines and blank lines are skipped. A
// first line that is not all numbers is a header: columns by name (t, time,
// timestamp, stamp; x y z or tx ty tz, p_x..; qx qy qz qw or q_x ..; case and
// '_' ignored), else the order t x y z qx qy qz qw. Refuses (error =
// "file:line: ...") a malformed row, a non-finite or zero quaternion, time
// stamps that are not strictly increasing (unsorted or duplicate), and
// fewer than 2 rows. Translations are multiplied by `metres_per_unit`.
bool ParsePoseStream(const std::string& text, const std::string& file,
                     double metres_per_unit, PoseStream* stream,
                     std::string* error);

// True when [a, b] lies inside the stream and no interval between rows that
// overlaps it is longer than `max_gap_s`.
bool Covers(const PoseStream& stream, double a, double b, double max_gap_s);

// The pose at time `time`: SLERP of the rotation (core/rotation.h's
// quaternion exp/log) and linear translation between the two rows around
// it. False outside the stream or inside a gap longer than `max_gap_s`.
bool Interpolate(const PoseStream& stream, double time, double max_gap_s,
                 Rigid3d* pose);

// Angular speed (rad/s) from each row to the first row at least `window_s`
// later (the rotation angle between them over their interval), stamped at
// the middle; pairs spanning a gap longer than `max_gap_s` are skipped. A
// window of several camera periods averages the camera's pose noise out of
// the speed, and the same window on both streams keeps them comparable.
struct SpeedSamples {
  std::vector<double> t;
  std::vector<double> speed;
};
SpeedSamples AngularSpeeds(const PoseStream& stream, double window_s,
                           double max_gap_s);

// Linear interpolation of `samples` at `time`; false outside them or across
// a pair further apart than `max_gap_s`.
bool SpeedAt(const SpeedSamples& samples, double time, double max_gap_s,
             double* speed);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_POSE_STREAM_H_
