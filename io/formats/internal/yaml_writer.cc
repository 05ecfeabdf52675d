#include "io/formats/internal/yaml_writer.h"

#include <glog/logging.h>

#include <charconv>
#include <cmath>
#include <cstdio>

namespace handeye {
namespace internal {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (value == 0.0) return "0";  // also -0: its sign carries no meaning here
  char buffer[64];
  // Shortest round-trip representation (C++17 <charconv>): exact, and 0.1
  // stays "0.1" instead of 0.10000000000000001.
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof(buffer), value);
  CHECK(r.ec == std::errc());
  return std::string(buffer, r.ptr);
}

std::string FormatNumbers(const double* values, int size) {
  std::string out = "[";
  for (int i = 0; i < size; ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(values[i]);
  }
  return out + "]";
}

std::string FormatNumbers(const std::vector<double>& values) {
  return FormatNumbers(values.data(), static_cast<int>(values.size()));
}

void YamlWriter::Line(const std::string& content) {
  if (pending_dash_) {
    text_ += std::string(indent_ - 2, ' ') + "- " + content + "\n";
    pending_dash_ = false;
  } else {
    text_ += std::string(indent_, ' ') + content + "\n";
  }
}

void YamlWriter::Comment(const std::string& text) {
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    text_ +=
        std::string(indent_, ' ') + (line.empty() ? "#" : "# " + line) + "\n";
    start = end + 1;
  }
}

void YamlWriter::Field(const std::string& key, const std::string& value) {
  Line(key + ": " + value);
}

void YamlWriter::Open(const std::string& key) {
  Line(key + ":");
  indent_ += 2;
}

void YamlWriter::Close() {
  CHECK_GE(indent_, 2);
  indent_ -= 2;
}

void YamlWriter::Item(const std::string& value) {
  CHECK(!pending_dash_);
  Line("- " + value);
}

void YamlWriter::OpenItem() {
  CHECK(!pending_dash_);
  indent_ += 2;
  pending_dash_ = true;
}

void YamlWriter::CloseItem() {
  if (pending_dash_) Line("{}");  // an empty mapping
  Close();
}

namespace {

// w >= 0, and unit (but not re-normalised when it is unit to rounding:
// writing what was read reproduces the file exactly).
Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q) {
  Eigen::Quaterniond out = q;
  if (std::abs(out.norm() - 1.0) > 1e-15) out.normalize();
  if (out.w() < 0.0) out.coeffs() = -out.coeffs();
  return out;
}

std::string Vector3Flow(const Eigen::Vector3d& v) {
  return FormatNumbers(v.data(), 3);
}

std::string WxyzFlow(const Eigen::Quaterniond& q) {
  const Eigen::Vector4d wxyz = QuaternionToWxyz(Canonical(q));
  return FormatNumbers(wxyz.data(), 4);
}

// Rotation vector straight from the (canonical, w >= 0) quaternion: angle in
// [0, pi], exact near zero.
Eigen::Vector3d RotationVector(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = Canonical(q_in);
  const double vnorm = q.vec().norm();
  if (vnorm == 0.0) return Eigen::Vector3d::Zero();
  return q.vec() * (2.0 * std::atan2(vnorm, q.w()) / vnorm);
}

}  // namespace

std::string PoseFlow(const Rigid3d& pose) {
  return "{t: " + Vector3Flow(pose.translation) +
         ", q_wxyz: " + WxyzFlow(pose.rotation) + "}";
}

void WritePoseAllEncodings(const std::string& key,
                           const Rigid3d& pose,
                           YamlWriter* writer) {
  writer->Open(key);
  Rigid3d canonical = pose;
  canonical.rotation = Canonical(pose.rotation);
  const Eigen::Matrix4d m = canonical.Matrix();
  std::string matrix = "[";
  for (int r = 0; r < 4; ++r) {
    const double row[4] = {m(r, 0), m(r, 1), m(r, 2), m(r, 3)};
    matrix += (r > 0 ? ", " : "") + FormatNumbers(row, 4);
  }
  writer->Field("matrix", matrix + "]");
  writer->Field("t", Vector3Flow(pose.translation));
  writer->Field("q_wxyz", WxyzFlow(pose.rotation));
  writer->Field("rotvec", Vector3Flow(RotationVector(pose.rotation)));
  writer->Close();
}

void WriteRobot(const std::string& key,
                const RobotModel& robot,
                YamlWriter* writer) {
  writer->Open(key);
  if (!robot.name.empty()) writer->Field("name", QuoteString(robot.name));
  if (robot.IsUrdf()) {
    // The chain's source and, per joint, its zero offset and origin (SI).
    writer->Field("urdf", QuoteString(robot.urdf_source.file));
    writer->Field("base_link", QuoteString(robot.urdf_source.base_link));
    writer->Field("tip_link", QuoteString(robot.urdf_source.tip_link));
    writer->Open("joints");
    for (int i = 0; i < robot.NumJoints(); ++i) {
      writer->Item("{name: " + QuoteString(robot.urdf[i].name) +
                   ", offset: " + FormatNumber(robot.joints[i].theta) +
                   ", origin: " + PoseFlow(robot.urdf[i].origin) + "}");
    }
    writer->Close();
    writer->Field("base_from_link0", PoseFlow(robot.base_from_link0));
    writer->Close();
    return;
  }
  writer->Field("convention",
                robot.convention == DhConvention::kModified ? "modified_dh"
                                                            : "standard_dh");
  writer->Open("joints");
  for (const DhJoint& joint : robot.joints) {
    std::string row = "{a: " + FormatNumber(joint.a) + ", alpha: " +
                      FormatNumber(joint.alpha) + ", d: " +
                      FormatNumber(joint.d) + ", theta: " +
                      FormatNumber(joint.theta);
    if (joint.type == JointType::kPrismatic) row += ", type: prismatic";
    if (joint.has_limits) {
      const double limits[2] = {joint.lower, joint.upper};
      row += ", limits: " + FormatNumbers(limits, 2);
    }
    writer->Item(row + "}");
  }
  writer->Close();
  writer->Field("base_from_link0", PoseFlow(robot.base_from_link0));
  writer->Field("last_from_flange", PoseFlow(robot.last_from_flange));
  writer->Close();
}

void WriteCamera(const std::string& key,
                 const CameraModel& camera,
                 YamlWriter* writer) {
  writer->Open(key);
  WriteCameraFields(camera, writer);
  writer->Close();
}

void WriteCameraFields(const CameraModel& camera, YamlWriter* writer) {
  writer->Field("width", std::to_string(camera.width));
  writer->Field("height", std::to_string(camera.height));
  writer->Field(
      "model", CameraModelName(camera.model));
  if (camera.HasIntrinsics()) {
    const double k[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
    writer->Field("intrinsics", FormatNumbers(k, 4));
  }
  if (!camera.distortion.empty()) {
    writer->Field("distortion", FormatNumbers(camera.distortion));
  }
}

void WriteTarget(const std::string& key,
                 const TargetSpec& target,
                 YamlWriter* writer) {
  writer->Open(key);
  writer->Field("type", TargetTypeName(target.type));
  if (target.type == TargetType::kMarker) {
    writer->Field("marker", FormatNumber(target.marker));
    writer->Field("dictionary", QuoteString(target.dictionary));
    writer->Field("marker_id", std::to_string(target.marker_id));
  } else if (target.type == TargetType::kPoints) {
    if (target.square > 0.0)
      writer->Field("square", FormatNumber(target.square));
    writer->Open("points");
    for (const Eigen::Vector3d& p : target.points) writer->Item(Vector3Flow(p));
    writer->Close();
  } else {
    writer->Field("cols", std::to_string(target.cols));
    writer->Field("rows", std::to_string(target.rows));
    writer->Field("square", FormatNumber(target.square));
    if (target.type == TargetType::kCharuco) {
      writer->Field("marker", FormatNumber(target.marker));
      writer->Field("dictionary", QuoteString(target.dictionary));
    }
    if (HasLargeDotOrigin(target)) {
      writer->Field("origin_marker", OriginMarkerName(target.origin_marker));
    }
  }
  writer->Close();
}

}  // namespace internal
}  // namespace handeye
