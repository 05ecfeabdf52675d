#include "io/formats/working_point_io.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/limits.h"
#include "io/formats/input_file.h"

namespace handeye {
namespace {

bool ParseVector(const YAML::Node& node, Eigen::Vector3d* mm) {
  if (!node.IsSequence() || node.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    (*mm)[i] = node[i].as<double>();
    if (!std::isfinite((*mm)[i])) return false;
  }
  return true;
}

}  // namespace

bool ParsePointMm(const std::string& text, WorkingPointSpec* spec,
                  std::string* error) {
  std::stringstream in(text);
  std::string part;
  Eigen::Vector3d mm;
  int n = 0;
  while (std::getline(in, part, ',')) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (n >= 3 || part.empty() || end == part.c_str() || *end != '\0' ||
        !std::isfinite(v)) {
      n = -1;
      break;
    }
    mm[n++] = v;
  }
  if (n != 3) {
    *error = "point '" + text + "': expected x,y,z in mm (three numbers)";
    return false;
  }
  spec->in_camera = mm * 1e-3;
  return true;
}

bool ReadPointsFile(const std::string& path,
                    std::vector<WorkingPointSpec>* specs, std::string* error) {
  std::string text;
  if (!ReadInputFile(path, kMaxInputFileBytes, &text, error)) return false;
  size_t index = 0;
  try {
    YAML::Node root = YAML::Load(text);
    const YAML::Node list = root.IsMap() ? root["points"] : root;
    if (!list.IsSequence() || list.size() == 0) {
      *error = path + ": expected a list of points (key 'points')";
      return false;
    }
    for (; index < list.size(); ++index) {
      const YAML::Node entry = list[index];
      WorkingPointSpec spec;
      Eigen::Vector3d mm;
      const YAML::Node xyz = entry.IsMap() ? entry["camera_mm"] : entry;
      if (!ParseVector(xyz, &mm)) {
        *error = path + ": point " + std::to_string(index + 1) +
                 ": expected [x, y, z] in mm (or camera_mm: [x, y, z])";
        return false;
      }
      spec.in_camera = mm * 1e-3;
      if (entry.IsMap() && entry["name"]) {
        spec.name = entry["name"].as<std::string>();
      }
      if (entry.IsMap() && entry["sample"]) {
        spec.sample = entry["sample"].as<std::string>();
      }
      specs->push_back(spec);
    }
  } catch (const YAML::Exception& e) {
    *error = path + ": point " + std::to_string(index + 1) + ": " +
             e.what();
    return false;
  }
  return true;
}

std::vector<std::string> WorkingPointLines(
    const std::vector<WorkingPoint>& points) {
  std::vector<std::string> lines;
  if (points.empty()) return lines;
  lines.push_back("\n  working points (base frame, mm; 3-sigma semi-axes, "
                  "mm: calibration | robot | both)");
  char buffer[400];
  for (const WorkingPoint& p : points) {
    const Eigen::Vector3d b = p.in_base * 1e3;
    const Eigen::Vector3d& c = p.calibration_semi_axes_mm;
    const Eigen::Vector3d& r = p.robot_semi_axes_mm;
    const Eigen::Vector3d& t = p.total_semi_axes_mm;
    std::snprintf(buffer, sizeof(buffer),
                  "  %-8s (%9.3f %9.3f %9.3f)  %.3f %.3f %.3f | %.3f %.3f "
                  "%.3f | %.3f %.3f %.3f  (robot pose of sample %s)",
                  p.name.c_str(), b.x(), b.y(), b.z(), c[0], c[1], c[2], r[0],
                  r[1], r[2], t[0], t[1], t[2], p.sample.c_str());
    lines.push_back(buffer);
    if (p.displacement_mm.has_value()) {
      const Eigen::Vector3d& d = *p.displacement_mm;
      std::snprintf(buffer, sizeof(buffer),
                    "  %-8s moved by (%.4f %.4f %.4f) mm, %.4f +- %.4f mm",
                    "", d.x(), d.y(), d.z(), d.norm(), p.displacement_std_mm);
      lines.push_back(buffer);
    }
  }
  return lines;
}

}  // namespace handeye

#include "io/formats/internal/working_point_writer.h"

namespace handeye {
namespace internal {

void WriteWorkingPoints(const std::vector<WorkingPoint>& points,
                        YamlWriter* w) {
  if (points.empty()) return;
  w->Comment("working points: camera-frame input, base-frame position (mm); "
             "3-sigma semi-axes (mm,\ndescending) of the calibration's "
             "share (the answer's covariance), of the robot's share\n(the "
             "noise model's robot component at that sample's pose) and of "
             "both");
  w->Open("points");
  for (const WorkingPoint& p : points) {
    const auto mm = [](const Eigen::Vector3d& v) {
      return FormatNumbers(v.data(), 3);
    };
    w->OpenItem();
    w->Field("name", QuoteString(p.name));
    w->Field("camera_mm", mm(p.in_camera * 1e3));
    w->Field("sample", QuoteString(p.sample));
    w->Field("base_mm", mm(p.in_base * 1e3));
    w->Field("calibration_semi_axes_3sigma_mm", mm(p.calibration_semi_axes_mm));
    w->Field("robot_semi_axes_3sigma_mm", mm(p.robot_semi_axes_mm));
    w->Field("total_semi_axes_3sigma_mm", mm(p.total_semi_axes_mm));
    std::vector<double> axes;
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) axes.push_back(p.calibration_axes(r, c));
    }
    w->Field("calibration_axes", FormatNumbers(axes));
    if (p.displacement_mm.has_value()) {
      w->Field("displacement_mm", mm(*p.displacement_mm));
      w->Field("displacement_std_mm", FormatNumber(p.displacement_std_mm));
    }
    w->CloseItem();
  }
  w->Close();
}

}  // namespace internal
}  // namespace handeye
