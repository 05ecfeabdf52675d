// The robot, camera and target sections of dataset.yaml (io/formats/FORMATS.md),
// read by YamlReader (io/formats/internal/yaml_reader.h); the pose and number readers they
// build on are in io/formats/internal/yaml_reader.cc.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/limits.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace internal {
namespace {

// "expected 4 values [k1, k2, k3, k4] for model 'kannala_brandt', got 3".
std::string WideDistortionText(CameraModelType model, size_t got) {
  std::string expected, names;
  IsValidDistortionSize(model, 0, &expected);
  for (const std::string& n : DistortionNames(model, 8)) {
    names += (names.empty() ? "" : ", ") + n;
  }
  return "expected " + expected + " values [" + names + "] for model '" +
         CameraModelName(model) + "', got " + std::to_string(got);
}

}  // namespace

RobotModel YamlReader::Robot(const YAML::Node& node,
                             const std::string& key) const {
  RobotModel model;
  if (node.IsScalar()) {
    const std::string name = node.Scalar();
    if (!BuiltinRobot(name, &model)) {
      Fail(node,
           key,
           "unknown built-in robot '" + name +
               "' (known: paper, panda, positioner, scara); or give {convention, "
               "joints}");
    }
    return model;
  }
  if (node.IsMap() && Has(node, "urdf")) return UrdfRobot(node, key);
  ExpectMap(node,
            key,
            {"model",
             "urdf",
             "name",
             "convention",
             "joints",
             "base_from_link0",
             "last_from_flange"});
  if (Has(node, "model")) {
    if (Has(node, "joints") || Has(node, "convention")) {
      Fail(node,
           key,
           "give either 'model' (a built-in robot) or 'convention' and "
           "'joints', not both");
    }
    const std::string name = String(node["model"], JoinKey(key, "model"));
    if (!BuiltinRobot(name, &model)) {
      Fail(node["model"],
           JoinKey(key, "model"),
           "unknown built-in robot '" + name +
               "' (known: paper, panda, positioner, scara)");
    }
  } else {
    const YAML::Node convention =
        Required(node, key, "convention", "modified_dh or standard_dh");
    const std::string name = String(convention, JoinKey(key, "convention"));
    if (name == "modified_dh") {
      model.convention = DhConvention::kModified;
    } else if (name == "standard_dh") {
      model.convention = DhConvention::kStandard;
    } else {
      Fail(convention,
           JoinKey(key, "convention"),
           "unknown convention '" + name + "' (modified_dh or standard_dh)");
    }
    const YAML::Node joints = Required(
        node, key, "joints", "the DH rows {a, alpha, d, theta}, base outwards");
    if (!joints.IsSequence() || joints.size() == 0) {
      Fail(joints,
           JoinKey(key, "joints"),
           "expected a non-empty list of {a, alpha, d, theta}");
    }
    for (size_t i = 0; i < joints.size(); ++i) {
      const std::string path =
          JoinKey(key, "joints") + "[" + std::to_string(i) + "]";
      model.joints.push_back(Joint(joints[i], path));
    }
  }
  if (Has(node, "name"))
    model.name = String(node["name"], JoinKey(key, "name"));
  if (Has(node, "base_from_link0")) {
    model.base_from_link0 =
        Pose(node["base_from_link0"], JoinKey(key, "base_from_link0"));
  }
  if (Has(node, "last_from_flange")) {
    model.last_from_flange =
        Pose(node["last_from_flange"], JoinKey(key, "last_from_flange"));
  }
  return model;
}

DhJoint YamlReader::Joint(const YAML::Node& row,
                          const std::string& path) const {
  ExpectMap(row, path, {"a", "alpha", "d", "theta", "type", "limits"});
  DhJoint joint;
  if (Has(row, "type")) {
    const std::string type = String(row["type"], JoinKey(path, "type"));
    if (type == "prismatic") {
      joint.type = JointType::kPrismatic;
    } else if (type != "revolute") {
      Fail(row["type"], JoinKey(path, "type"),
           "unknown joint type '" + type + "' (revolute or prismatic)");
    }
  }
  // Every DH key must be given: a missing one is not taken as 0.
  for (const char* name : {"a", "alpha", "d", "theta"}) {
    if (!Has(row, name)) {
      Fail(row, JoinKey(path, name),
           "missing DH key (every joint gives a, alpha, d and theta)");
    }
  }
  joint.a = Length(row["a"], JoinKey(path, "a"));
  joint.alpha = Angle(row["alpha"], JoinKey(path, "alpha"));
  joint.d = Length(row["d"], JoinKey(path, "d"));
  joint.theta = Angle(row["theta"], JoinKey(path, "theta"));
  if (Has(row, "limits")) {
    const std::string limits_key = JoinKey(path, "limits");
    const std::vector<double> limits = Numbers(row["limits"], limits_key, 2);
    if (!(limits[0] < limits[1])) {
      Fail(row["limits"], limits_key, "expected [lower, upper], lower < upper");
    }
    const double unit = joint.type == JointType::kPrismatic ? units().length
                                                            : units().angle;
    joint.has_limits = true;
    joint.lower = limits[0] * unit;
    joint.upper = limits[1] * unit;
  }
  return joint;
}

std::vector<double> YamlReader::JointReadings(const YAML::Node& node,
                                              const std::string& key,
                                              const RobotModel& robot) const {
  std::vector<double> q;
  const int expected = robot.NumJoints();
  if (node.IsMap()) {
    if (!robot.IsUrdf()) {
      Fail(node, key,
           "joint readings by name need a URDF robot; give a list in chain "
           "order");
    }
    q.assign(expected, 0.0);
    std::vector<bool> seen(expected, false);
    for (const auto& entry : node) {
      const std::string name = entry.first.as<std::string>();
      int index = -1;
      for (int i = 0; i < expected; ++i) {
        if (robot.urdf[i].name == name) index = i;
      }
      if (index < 0) {
        Fail(node, JoinKey(key, name),
             "unknown joint '" + name + "' (not a movable joint of the "
             "chain)");
      }
      q[index] = Number(entry.second, JoinKey(key, name));
      seen[index] = true;
    }
    for (int i = 0; i < expected; ++i) {
      if (!seen[i]) {
        Fail(node, key, "missing joint '" + robot.urdf[i].name + "'");
      }
    }
  } else {
    q = Numbers(node, key);
  }
  if (static_cast<int>(q.size()) != expected) {
    Fail(node, key,
         "expected " + std::to_string(expected) + " values (robot has " +
             std::to_string(expected) + " joints), got " +
             std::to_string(q.size()));
  }
  for (int i = 0; i < expected; ++i) {
    const DhJoint& joint = robot.joints[i];
    const bool prismatic = joint.type == JointType::kPrismatic;
    const double unit = prismatic ? units().length : units().angle;
    const double value = q[i] * unit;
    if (!JointReadingInRange(joint, value)) {
      const std::string which = robot.IsUrdf()
                                    ? "'" + robot.urdf[i].name + "'"
                                    : std::to_string(i + 1);
      char what[256];
      if (joint.has_limits) {
        std::snprintf(what, sizeof(what),
                      "joint %s reading %g is outside its limits [%g, %g]",
                      which.c_str(), q[i], joint.lower / unit,
                      joint.upper / unit);
      } else {
        std::snprintf(what, sizeof(what),
                      "joint %s reading %g is outside |q| <= 4 pi (%g) for a "
                      "revolute joint without limits",
                      which.c_str(), q[i], kMaxRevoluteReading / unit);
      }
      Fail(node, key, what);
    }
    q[i] = value;
  }
  return q;
}

CameraModel YamlReader::Camera(const YAML::Node& node,
                               const std::string& key) const {
  ExpectMap(
      node, key, {"width", "height", "model", "intrinsics", "distortion",
                  "calibrated_from", "covariance"});
  CameraModel camera;
  for (const char* name : {"width", "height"}) {
    const YAML::Node value = Required(node, key, name, "image size in pixels");
    const int pixels = Integer(value, JoinKey(key, name));
    if (pixels <= 0 || pixels > kMaxImageSidePx) {
      Fail(value,
           JoinKey(key, name),
           (pixels <= 0 ? std::string("must be positive, got ")
                        : "must be at most " + std::to_string(kMaxImageSidePx) +
                              " pixels, got ") +
               std::to_string(pixels));
    }
    (std::string(name) == "width" ? camera.width : camera.height) = pixels;
  }
  const bool has_distortion = Has(node, "distortion");
  camera.model =
      has_distortion ? CameraModelType::kOpenCv : CameraModelType::kPinhole;
  if (Has(node, "model")) {
    const std::string name = String(node["model"], JoinKey(key, "model"));
    if (!ParseCameraModelName(name, &camera.model)) {
      Fail(node["model"],
           JoinKey(key, "model"),
           "unknown camera model '" + name +
               "' (pinhole, opencv, kannala_brandt, double_sphere, eucm or "
               "mei)");
    }
  }
  if (Has(node, "intrinsics")) {
    const std::string path = JoinKey(key, "intrinsics");
    const std::vector<double> k = Numbers(node["intrinsics"], path, 4);
    if (!(k[0] > 0.0 && k[1] > 0.0)) {
      Fail(node["intrinsics"],
           path,
           "[fx, fy, cx, cy]: fx and fy must be positive, got " +
               FormatNumber(k[0]) + " and " + FormatNumber(k[1]));
    }
    camera.fx = k[0];
    camera.fy = k[1];
    camera.cx = k[2];
    camera.cy = k[3];
    CheckPrincipalPoint(node["intrinsics"], path, camera);
  }
  if (has_distortion) {
    const std::string path = JoinKey(key, "distortion");
    camera.distortion = Numbers(node["distortion"], path);
    const size_t n = camera.distortion.size();
    if (camera.model == CameraModelType::kPinhole && n > 0) {
      Fail(node["distortion"],
           path,
           "model 'pinhole' has no distortion; use model 'opencv' for "
           "k1 k2 p1 p2 [k3 [k4 k5 k6]]");
    }
    if (camera.model == CameraModelType::kOpenCv && n != 0 && n != 4 &&
        n != 5 && n != 8) {
      Fail(node["distortion"],
           path,
           "expected 4, 5 or 8 values (k1 k2 p1 p2 [k3 [k4 k5 k6]]), got " +
               std::to_string(n));
    }
    std::string expected;
    if (IsWideAngle(camera.model) &&
        !IsValidDistortionSize(camera.model, n, &expected)) {
      Fail(node["distortion"], path, WideDistortionText(camera.model, n));
    }
  } else if (IsWideAngle(camera.model) && camera.HasIntrinsics()) {
    Fail(node, key,
         std::string("model '") + CameraModelName(camera.model) +
             "' with intrinsics needs distortion: " +
             WideDistortionText(camera.model, 0));
  }
  return camera;
}

double YamlReader::PositiveLength(const YAML::Node& node,
                                  const std::string& key,
                                  const char* name) const {
  const YAML::Node value = node[name];
  const double length = Length(value, JoinKey(key, name));
  if (!(length > 0.0)) {
    Fail(value,
         JoinKey(key, name),
         "must be positive, got " + FormatNumber(Number(value, name)));
  }
  return length;
}

void YamlReader::ReadDictionary(const YAML::Node& node,
                                const std::string& key,
                                TargetSpec* target) const {
  if (!Has(node, "dictionary")) return;
  target->dictionary = String(node["dictionary"], JoinKey(key, "dictionary"));
  if (ArucoDictionaryIndex(target->dictionary) < 0) {
    Fail(node["dictionary"],
         JoinKey(key, "dictionary"),
         "expected an OpenCV predefined dictionary name such as "
         "DICT_6X6_250, got '" +
             target->dictionary + "'");
  }
}

void YamlReader::WarnUnused(const YAML::Node& node, const std::string& key,
                            std::initializer_list<const char*> names,
                            const std::string& why) const {
  for (const char* unused : names) {
    if (Has(node, unused)) Warn(node[unused], JoinKey(key, unused), why);
  }
}

void YamlReader::MarkerTarget(const YAML::Node& node, const std::string& key,
                              TargetSpec* target) const {
  // One ArUco / AprilTag marker: its side, dictionary and id.
  Required(node, key, "marker", "the marker side");
  target->marker = PositiveLength(node, key, "marker");
  ReadDictionary(node, key, target);
  if (Has(node, "marker_id")) {
    target->marker_id =
        Integer(node["marker_id"], JoinKey(key, "marker_id"));
    const int count = ArucoDictionarySize(target->dictionary);
    if (target->marker_id < 0 || target->marker_id >= count) {
      Fail(node["marker_id"],
           JoinKey(key, "marker_id"),
           "marker id " + std::to_string(target->marker_id) + " is not in " +
               target->dictionary + " (ids 0.." + std::to_string(count - 1) +
               ")");
    }
  }
  WarnUnused(node, key, {"cols", "rows", "square", "points"},
             "not used by a marker target (ignored)");
}

void YamlReader::PointsTarget(const YAML::Node& node, const std::string& key,
                              TargetSpec* target) const {
  const YAML::Node list = Required(node, key, "points", "[[x, y, z], ...]");
  if (!list.IsSequence() || list.size() == 0) {
    Fail(list,
         JoinKey(key, "points"),
         "expected a non-empty list of [x, y, z]");
  }
  if (list.size() > static_cast<size_t>(kMaxTargetPoints)) {
    Fail(list, JoinKey(key, "points"),
         "expected at most " + std::to_string(kMaxTargetPoints) +
             " points, got " + std::to_string(list.size()));
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const std::vector<double> p = Numbers(
        list[i], JoinKey(key, "points") + "[" + std::to_string(i) + "]", 3);
    target->points.push_back(Eigen::Vector3d(p[0], p[1], p[2]) *
                             units_.length);
  }
  if (Has(node, "square")) target->square = PositiveLength(node, key, "square");
  WarnUnused(node, key, {"cols", "rows", "marker", "dictionary"},
             "not used by a points target (ignored)");
}

void YamlReader::GridTarget(const YAML::Node& node, const std::string& key,
                            TargetSpec* target) const {
  const bool charuco = target->type == TargetType::kCharuco;
  const char* what =
      charuco ? "squares"
              : (target->type == TargetType::kChessboard ? "inner corners"
                                                         : "dots");
  for (const char* name : {"cols", "rows"}) {
    const YAML::Node value =
        Required(node, key, name, std::string("number of ") + what);
    const int count = Integer(value, JoinKey(key, name));
    if (count < 2 || count > kMaxTargetSide) {
      Fail(value,
           JoinKey(key, name),
           std::string(count < 2 ? "expected at least 2 " : "expected at most ") +
               (count < 2 ? "" : std::to_string(kMaxTargetSide) + " ") + what +
               ", got " + std::to_string(count));
    }
    (std::string(name) == "cols" ? target->cols : target->rows) = count;
  }
  Required(node, key, "square", "the corner spacing");
  target->square = PositiveLength(node, key, "square");
  if (charuco) {
    Required(node, key, "marker", "the ArUco marker side");
    target->marker = PositiveLength(node, key, "marker");
    if (!(target->marker < target->square)) {
      Fail(node["marker"],
           JoinKey(key, "marker"),
           "the marker must be smaller than the square");
    }
    ReadDictionary(node, key, target);
  } else {
    WarnUnused(node, key, {"marker", "dictionary"},
               "used only by a charuco target (ignored)");
  }
  if (target->type == TargetType::kCircles && Has(node, "origin_marker")) {
    const std::string name =
        String(node["origin_marker"], JoinKey(key, "origin_marker"));
    if (!ParseOriginMarker(name, &target->origin_marker)) {
      Fail(node["origin_marker"],
           JoinKey(key, "origin_marker"),
           "unknown origin marker '" + name +
               "' (none, or large_dot: ROS-Industrial's modified circle "
               "grid)");
    }
  }
}

TargetSpec YamlReader::Target(const YAML::Node& node,
                              const std::string& key) const {
  ExpectMap(
      node,
      key,
      {"type", "cols", "rows", "square", "marker", "dictionary", "points",
       "marker_id", "origin_marker"});
  TargetSpec target;
  const YAML::Node type =
      Required(node,
               key,
               "type",
               "chessboard, charuco, circles, asymmetric_circles, points or "
               "marker");
  const std::string type_name = String(type, JoinKey(key, "type"));
  if (!ParseTargetType(type_name, &target.type)) {
    Fail(type,
         JoinKey(key, "type"),
         "unknown target type '" + type_name +
             "' (chessboard, charuco, circles, asymmetric_circles, points or "
             "marker)");
  }
  const bool marker = target.type == TargetType::kMarker;
  for (const char* only : {"marker_id", "origin_marker"}) {
    const bool used = std::string(only) == "marker_id"
                          ? marker
                          : target.type == TargetType::kCircles;
    if (Has(node, only) && !used) {
      Warn(node[only],
           JoinKey(key, only),
           std::string("used only by a ") +
               (std::string(only) == "marker_id" ? "marker" : "circles") +
               " target (ignored)");
    }
  }
  if (marker) {
    MarkerTarget(node, key, &target);
  } else if (target.type == TargetType::kPoints) {
    PointsTarget(node, key, &target);
  } else {
    WarnUnused(node, key, {"points"}, "used only by a points target (ignored)");
    GridTarget(node, key, &target);
  }
  return target;
}

}  // namespace internal
}  // namespace handeye
