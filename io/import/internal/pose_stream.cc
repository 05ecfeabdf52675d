#include "io/import/internal/pose_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/rotation.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace internal {
namespace {

enum Column { kT, kX, kY, kZ, kQx, kQy, kQz, kQw, kNumColumns };
constexpr const char* kColumnNames[kNumColumns] = {"t",  "x",  "y",  "z",
                                                   "qx", "qy", "qz", "qw"};

bool ColumnOf(std::string name, int* column) {
  name = ToLower(Trim(name));
  name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
  if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
    name = name.substr(1, name.size() - 2);
  }
  static const std::map<std::string, int> kNames = {
      {"t", kT},   {"time", kT},  {"timestamp", kT}, {"stamp", kT},
      {"times", kT}, {"x", kX},   {"y", kY},         {"z", kZ},
      {"tx", kX},  {"ty", kY},    {"tz", kZ},        {"px", kX},
      {"py", kY},  {"pz", kZ},    {"qx", kQx},       {"qy", kQy},
      {"qz", kQz}, {"qw", kQw}};
  auto it = kNames.find(name);
  if (it == kNames.end()) return false;
  *column = it->second;
  return true;
}

std::vector<std::string> Fields(const std::string& line) {
  const bool comma = line.find(',') != std::string::npos;
  std::vector<std::string> fields =
      Split(line, comma ? "," : " \t", !comma);
  for (std::string& f : fields) f = Trim(f);
  return fields;
}

std::string FormatSeconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", t);
  return buffer;
}

// Index of the last row with t <= time (time inside [front, back]).
size_t RowBefore(const std::vector<double>& t, double time) {
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  size_t k = size_t(it - t.begin());
  k = k == 0 ? 0 : k - 1;
  return std::min(k, t.size() - 2);
}

}  // namespace

bool ParsePoseStream(const std::string& text, const std::string& file,
                     double metres_per_unit, PoseStream* stream,
                     std::string* error) {
  *stream = PoseStream();
  stream->file = file;
  int index_of[kNumColumns];
  for (int c = 0; c < kNumColumns; ++c) index_of[c] = c;
  size_t expected = kNumColumns;
  bool first = true;
  const std::vector<std::string> lines = SplitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line = int(i) + 1;
    std::string content = lines[i];
    if (i == 0 && content.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      content.erase(0, 3);
    }
    const std::string trimmed = Trim(content);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = Fields(trimmed);
    if (first) {
      first = false;
      double unused = 0.0;
      bool numeric = true;
      for (const std::string& f : fields) numeric &= ParseDouble(f, &unused);
      if (!numeric) {
        stream->header = true;
        for (int c = 0; c < kNumColumns; ++c) index_of[c] = -1;
        for (size_t k = 0; k < fields.size(); ++k) {
          int column = 0;
          if (!ColumnOf(fields[k], &column)) continue;
          if (index_of[column] != -1) {
            *error = Where(file, line) + ": column '" + fields[k] +
                     "' appears twice in the header";
            return false;
          }
          index_of[column] = int(k);
        }
        for (int c = 0; c < kNumColumns; ++c) {
          if (index_of[c] == -1) {
            *error = Where(file, line) + ": header has no '" +
                     kColumnNames[c] + "' column (expected t,x,y,z,qx,qy,qz,qw"
                     " in any order)";
            return false;
          }
        }
        expected = fields.size();
        continue;
      }
    }
    if (fields.size() != expected) {
      *error = Where(file, line) + ": expected " + std::to_string(expected) +
               " fields (" +
               (stream->header ? "as the header" : "t,x,y,z,qx,qy,qz,qw") +
               "), got " + std::to_string(fields.size());
      return false;
    }
    double v[kNumColumns];
    for (int c = 0; c < kNumColumns; ++c) {
      if (!ParseDouble(fields[index_of[c]], &v[c])) {
        *error = Where(file, line) + ": " + kColumnNames[c] + " '" +
                 fields[index_of[c]] + "' is not a number";
        return false;
      }
    }
    if (!stream->t.empty() && !(v[kT] > stream->t.back())) {
      *error = Where(file, line) + ": time stamp " + fields[index_of[kT]] +
               (v[kT] == stream->t.back() ? " repeats" : " goes backwards") +
               " (line " + std::to_string(stream->line.back()) +
               " has " + FormatSeconds(stream->t.back()) +
               "); the stream must be sorted by time, without duplicates";
      return false;
    }
    Eigen::Quaterniond q;
    double norm = 0.0;
    std::string why;
    if (!CheckedQuaternion(v[kQx], v[kQy], v[kQz], v[kQw], &q, &norm, &why)) {
      *error = Where(file, line) + ": " + why;
      return false;
    }
    if (std::abs(norm - 1.0) > 1e-6) ++stream->renormalised;
    stream->t.push_back(v[kT]);
    stream->pose.push_back(
        Rigid3d(q, Eigen::Vector3d(v[kX], v[kY], v[kZ]) * metres_per_unit));
    stream->line.push_back(line);
  }
  if (stream->t.size() < 2) {
    *error = file + ": expected at least 2 pose rows, got " +
             std::to_string(stream->t.size());
    return false;
  }
  return true;
}

bool Covers(const PoseStream& stream, double a, double b, double max_gap_s) {
  if (!(a >= stream.Begin() && b <= stream.End() && a <= b)) return false;
  for (size_t k = RowBefore(stream.t, a); k + 1 < stream.t.size(); ++k) {
    if (stream.t[k] > b) break;
    if (stream.t[k + 1] - stream.t[k] > max_gap_s) return false;
  }
  return true;
}

bool Interpolate(const PoseStream& stream, double time, double max_gap_s,
                 Rigid3d* pose) {
  if (!(time >= stream.Begin() && time <= stream.End())) return false;
  const size_t k = RowBefore(stream.t, time);
  const double dt = stream.t[k + 1] - stream.t[k];
  if (dt > max_gap_s) return false;
  const double s = (time - stream.t[k]) / dt;
  const Rigid3d& a = stream.pose[k];
  const Rigid3d& b = stream.pose[k + 1];
  const Eigen::Vector3d step =
      QuaternionLog(Eigen::Quaterniond(a.rotation.conjugate() * b.rotation));
  pose->rotation = (a.rotation * QuaternionExp(s * step)).normalized();
  pose->translation = (1.0 - s) * a.translation + s * b.translation;
  return true;
}

SpeedSamples AngularSpeeds(const PoseStream& stream, double window_s,
                           double max_gap_s) {
  SpeedSamples out;
  size_t end = 0;
  for (size_t k = 0; k + 1 < stream.t.size(); ++k) {
    end = std::max(end, k + 1);
    while (end < stream.t.size() && stream.t[end] - stream.t[k] < window_s) {
      ++end;
    }
    if (end >= stream.t.size()) break;
    // A gap inside (k, end]?
    bool gap = false;
    for (size_t g = k + 1; g <= end && !gap; ++g) {
      gap = stream.t[g] - stream.t[g - 1] > max_gap_s;
    }
    if (gap) continue;
    const double dt = stream.t[end] - stream.t[k];
    const Eigen::Quaterniond step =
        stream.pose[k].rotation.conjugate() * stream.pose[end].rotation;
    out.t.push_back(0.5 * (stream.t[k] + stream.t[end]));
    out.speed.push_back(QuaternionLog(step).norm() / dt);
  }
  return out;
}

bool SpeedAt(const SpeedSamples& samples, double time, double max_gap_s,
             double* speed) {
  if (samples.t.size() < 2 || !(time >= samples.t.front()) ||
      !(time <= samples.t.back())) {
    return false;
  }
  const size_t k = RowBefore(samples.t, time);
  const double dt = samples.t[k + 1] - samples.t[k];
  if (dt > max_gap_s) return false;
  const double s = (time - samples.t[k]) / dt;
  *speed = (1.0 - s) * samples.speed[k] + s * samples.speed[k + 1];
  return true;
}

}  // namespace internal
}  // namespace handeye
