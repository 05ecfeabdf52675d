#include "io/formats/internal/yaml_reader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/rotation.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    out += (i > 0 ? ", " : "") + items[i];
  }
  return out;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1,
                         row[j - 1] + 1,
                         diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
    return std::tolower(c);
  });
  return s;
}

std::string NodeText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

YAML::Node LoadYaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    CheckYamlSize(text, file);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const std::string where =
        e.mark.is_null() ? file : file + ":" + std::to_string(e.mark.line + 1);
    // A tab in the indentation is the most common cause, and yaml-cpp's
    // message does not say so.
    std::string hint;
    if (!e.mark.is_null()) {
      std::istringstream lines(text);
      std::string line;
      for (int i = 0; i <= e.mark.line && std::getline(lines, line); ++i) {
        const std::string indent =
            line.substr(0, line.find_first_not_of(" \t"));
        if (indent.find('\t') != std::string::npos) {
          hint = " (line " + std::to_string(i + 1) +
                 " is indented with a tab; YAML allows spaces only)";
        }
      }
    }
    throw YamlInputError{where + ": YAML syntax error: " + e.msg + hint};
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw YamlInputError{file + ": the file is empty"};
  }
  return root;
}

std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string IndexKey(const std::string& key, size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

int YamlReader::Line(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

std::string YamlReader::Message(const YAML::Node& at,
                                const std::string& key,
                                const std::string& what) const {
  const int line = Line(at);
  std::string out = file_;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": " + context_;
  if (!key.empty()) out += "key " + Quoted(key) + ": ";
  return out + what;
}

void YamlReader::Fail(const YAML::Node& at,
                      const std::string& key,
                      const std::string& what) const {
  throw YamlInputError{Message(at, key, what)};
}

void YamlReader::Warn(const YAML::Node& at,
                      const std::string& key,
                      const std::string& what) const {
  if (warnings_ != nullptr) warnings_->push_back(Message(at, key, what));
}

void YamlReader::ExpectMap(const YAML::Node& node,
                           const std::string& path,
                           const std::vector<std::string>& known) const {
  if (!node.IsMap()) {
    Fail(node, path, "expected a mapping (key: value), got " + NodeText(node));
  }
  std::map<std::string, int> seen;
  for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key_node = it->first;
    const std::string key = key_node.IsScalar() ? key_node.Scalar() : "?";
    const auto [previous, inserted] = seen.emplace(key, Line(key_node));
    if (!inserted) {
      Fail(key_node,
           JoinKey(path, key),
           "given twice (first at line " + std::to_string(previous->second) +
               ")");
    }
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string hint;
    int best = 3;
    for (const std::string& candidate : known) {
      const int d = EditDistance(Lower(key), candidate);
      if (d < best) {
        best = d;
        hint = "; did you mean " + Quoted(candidate) + "?";
      }
    }
    Warn(
        key_node,
        "",
        "unknown key " + Quoted(JoinKey(path, key)) + " (ignored" + hint + ")");
  }
}

bool YamlReader::Has(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return false;
  const YAML::Node value = map[key];
  return value.IsDefined() && !value.IsNull();
}

YAML::Node YamlReader::Required(const YAML::Node& map,
                                const std::string& path,
                                const std::string& key,
                                const std::string& hint) const {
  if (!Has(map, key)) {
    Fail(map,
         JoinKey(path, key),
         "missing" + (hint.empty() ? "" : " (" + hint + ")"));
  }
  return map[key];
}

double YamlReader::Number(const YAML::Node& node,
                          const std::string& key) const {
  if (!node.IsScalar()) {
    Fail(node, key, "expected a number, got " + NodeText(node));
  }
  double value = 0.0;
  const std::string text = node.Scalar();
  const std::string lower = Lower(text);
  // nan, inf, infinity (any case, optional sign or YAML's leading dot) that
  // yaml-cpp's conversion does not take: named as non-finite, not as text.
  std::string bare = lower;
  if (!bare.empty() && (bare[0] == '-' || bare[0] == '+')) bare.erase(0, 1);
  if (!bare.empty() && bare[0] == '.') bare.erase(0, 1);
  const bool special = bare == "nan" || bare == "inf" || bare == "infinity";
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    if (!special) Fail(node, key, "expected a number, got '" + text + "'");
    value =
        bare == "nan" ? std::nan("") : (lower[0] == '-' ? -HUGE_VAL : HUGE_VAL);
  }
  if (!std::isfinite(value) && !allow_nonfinite_) {
    Fail(node, key, "not a finite number ('" + text + "')");
  }
  return value;
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) {
    Fail(node, key, "expected an integer, got " + NodeText(node));
  }
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value) || value != std::floor(value) ||
      std::abs(value) > 2e9) {
    Fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
  }
  return static_cast<int>(value);
}

std::string YamlReader::String(const YAML::Node& node,
                               const std::string& key) const {
  if (!node.IsScalar()) {
    Fail(node, key, "expected a string, got " + NodeText(node));
  }
  CheckUtf8(node, key, node.Scalar());
  return node.Scalar();
}

bool YamlReader::Bool(const YAML::Node& node, const std::string& key) const {
  bool value = false;
  if (!node.IsScalar())
    Fail(node, key, "expected true or false, got " + NodeText(node));
  try {
    value = node.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(node, key, "expected true or false, got '" + node.Scalar() + "'");
  }
  return value;
}

std::vector<double> YamlReader::Numbers(const YAML::Node& node,
                                        const std::string& key,
                                        int size) const {
  if (!node.IsSequence()) {
    Fail(node,
         key,
         (size > 0 ? "expected a list of " + std::to_string(size) + " numbers"
                   : std::string("expected a list of numbers")) +
             ", got " +
             (node.IsScalar() ? "'" + node.Scalar() + "'" : NodeText(node)));
  }
  if (size >= 0 && static_cast<int>(node.size()) != size) {
    Fail(node,
         key,
         "expected " + std::to_string(size) + " values, got " +
             std::to_string(node.size()));
  }
  std::vector<double> values;
  values.reserve(node.size());
  for (size_t i = 0; i < node.size(); ++i) {
    values.push_back(Number(node[i], key + "[" + std::to_string(i) + "]"));
  }
  return values;
}

double YamlReader::Length(const YAML::Node& node,
                          const std::string& key) const {
  return Number(node, key) * units_.length;
}

double YamlReader::Angle(const YAML::Node& node, const std::string& key) const {
  return Number(node, key) * units_.angle;
}

Units YamlReader::ParseUnits(const YAML::Node& node,
                             const std::string& key) const {
  ExpectMap(node, key, {"length", "angle"});
  Units units;
  if (Has(node, "length")) {
    const std::string name = String(node["length"], JoinKey(key, "length"));
    if (name == "m") {
      units.length = 1.0;
    } else if (name == "mm") {
      units.length = 1e-3;
    } else {
      Fail(node["length"],
           JoinKey(key, "length"),
           "unknown length unit '" + name + "' (m or mm)");
    }
  }
  if (Has(node, "angle")) {
    const std::string name = String(node["angle"], JoinKey(key, "angle"));
    if (name == "rad") {
      units.angle = 1.0;
    } else if (name == "deg") {
      units.angle = kPi / 180.0;
    } else {
      Fail(node["angle"],
           JoinKey(key, "angle"),
           "unknown angle unit '" + name + "' (rad or deg)");
    }
  }
  return units;
}

Eigen::Quaterniond YamlReader::Quaternion(const YAML::Node& node,
                                          const std::string& key,
                                          bool xyzw) const {
  const std::vector<double> v = Numbers(node, key, 4);
  Eigen::Quaterniond q = xyzw ? Eigen::Quaterniond(v[3], v[0], v[1], v[2])
                              : Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
  if (!q.coeffs().allFinite()) Fail(node, key, "not a finite quaternion");
  const double norm = q.norm();
  if (!(norm > 1e-9)) {
    Fail(node,
         key,
         "zero quaternion: no rotation (a unit quaternion has norm 1)");
  }
  if (std::abs(norm - 1.0) > 1e-3) {
    Warn(node,
         key,
         "quaternion of norm " + FormatNumber(norm) +
             " normalised (check the component order: " +
             (xyzw ? "[x, y, z, w]" : "[w, x, y, z]") + ")");
  }
  // Leave a quaternion that is unit to rounding untouched, so that reading
  // what the writer wrote and writing it again reproduces the file exactly.
  if (std::abs(norm - 1.0) > 1e-15) q.coeffs() /= norm;
  return q;
}

Rigid3d YamlReader::MatrixPose(const YAML::Node& node,
                               const std::string& key) const {
  if (!node.IsSequence() || (node.size() != 3 && node.size() != 4)) {
    Fail(node,
         key,
         "expected 4 rows [[r00, r01, r02, tx], [r10, r11, r12, ty], "
         "[r20, r21, r22, tz], [0, 0, 0, 1]]");
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (size_t r = 0; r < node.size(); ++r) {
    const std::vector<double> row =
        Numbers(node[r], key + "[" + std::to_string(r) + "]", 4);
    for (int c = 0; c < 4; ++c) m(static_cast<int>(r), c) = row[c];
  }
  if (!m.allFinite()) Fail(node, key, "not a finite matrix");
  if (node.size() == 4 &&
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() >
          1e-9) {
    Fail(node[3],
         key + "[3]",
         "the last row of a rigid transform must be [0, 0, 0, 1]");
  }
  double deviation = 0.0;
  bool reflection = false;
  const Eigen::Matrix3d rotation =
      Orthonormalize(m.block<3, 3>(0, 0), &deviation, &reflection);
  if (reflection) {
    Fail(node,
         key,
         "the rotation block is a reflection (determinant " +
             FormatNumber(m.block<3, 3>(0, 0).determinant()) +
             "): a left-handed frame or a flipped axis, not a rotation");
  }
  if (deviation > kRotationRefuseDeviation) {
    Fail(node,
         key,
         "the rotation block is not a rotation matrix (|R^T R - I| = " +
             FormatNumber(deviation) + " > 1e-3)");
  }
  if (deviation > kRotationWarnDeviation) {
    Warn(node,
         key,
         "rotation re-orthonormalised (|R^T R - I| = " +
             FormatNumber(deviation) + "); give more digits to avoid this");
  }
  return Rigid3d(QuaternionFromMatrix(rotation),
                 m.block<3, 1>(0, 3) * units_.length);
}

Rigid3d YamlReader::Pose(const YAML::Node& node,
                         const std::string& key,
                         bool all_encodings) const {
  static const char kShapes[] =
      "{matrix: [[...], [...], [...], [0, 0, 0, 1]]} or {t: [x, y, z], "
      "q_wxyz: [w, x, y, z] | q_xyzw: [x, y, z, w] | rotvec: [rx, ry, rz]}";
  if (!node.IsMap()) {
    Fail(node,
         key,
         std::string("expected a pose ") + kShapes + ", got " + NodeText(node));
  }
  ExpectMap(node, key, {"matrix", "t", "q_wxyz", "q_xyzw", "rotvec"});
  const bool has_matrix = Has(node, "matrix");
  const bool has_t = Has(node, "t");
  std::vector<std::string> rotations;
  for (const char* name : {"q_wxyz", "q_xyzw", "rotvec"}) {
    if (Has(node, name)) rotations.push_back(name);
  }
  if (!all_encodings) {
    if (has_matrix && (has_t || !rotations.empty())) {
      Fail(node,
           key,
           "give either 'matrix' or 't' with a rotation, not both encodings");
    }
    if (rotations.size() > 1) {
      Fail(
          node,
          key,
          "more than one rotation (" + Join(rotations) + "): give exactly one");
    }
  }
  if (!has_matrix && !has_t && rotations.empty()) {
    Fail(node, key, std::string("no pose encoding: expected ") + kShapes);
  }
  if (!has_matrix && !has_t) {
    Fail(node,
         key,
         "missing 't' (the translation) next to '" + rotations[0] + "'");
  }
  if (!has_matrix && rotations.empty()) {
    Fail(node,
         key,
         "missing the rotation next to 't': 'q_wxyz', 'q_xyzw' or 'rotvec'");
  }

  std::vector<std::pair<std::string, Rigid3d>> poses;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (has_t) {
    const std::vector<double> v = Numbers(node["t"], JoinKey(key, "t"), 3);
    t = Eigen::Vector3d(v[0], v[1], v[2]) * units_.length;
    // Result files allow non-finite numbers (an undetermined std), never in
    // a pose.
    if (!t.allFinite())
      Fail(node["t"], JoinKey(key, "t"), "not a finite translation");
  }
  for (const std::string& name : rotations) {
    const std::string path = JoinKey(key, name);
    if (name == "rotvec") {
      const std::vector<double> v = Numbers(node[name], path, 3);
      const Eigen::Vector3d w =
          Eigen::Vector3d(v[0], v[1], v[2]) * units_.angle;
      if (!w.allFinite())
        Fail(node[name], path, "not a finite rotation vector");
      const double angle = w.norm();
      const Eigen::Quaterniond q =
          angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                      : Eigen::Quaterniond::Identity();
      poses.emplace_back(name, Rigid3d(q, t));
    } else {
      poses.emplace_back(
          name, Rigid3d(Quaternion(node[name], path, name == "q_xyzw"), t));
    }
  }
  if (has_matrix) {
    poses.emplace_back("matrix",
                       MatrixPose(node["matrix"], JoinKey(key, "matrix")));
    if (has_t && rotations.empty()) {
      poses.emplace_back("t", Rigid3d(poses.back().second.rotation, t));
    }
  }
  // Result files: every encoding must describe the same transform (a hand
  // edit of one of them would otherwise go unnoticed).
  for (size_t i = 1; i < poses.size(); ++i) {
    const double rotation =
        poses[0].second.rotation.angularDistance(poses[i].second.rotation);
    const double translation =
        (poses[0].second.translation - poses[i].second.translation).norm();
    if (rotation > 1e-8 ||
        translation >
            1e-8 * std::max(1.0, poses[0].second.translation.norm())) {
      Fail(node,
           key,
           "its encodings disagree: '" + poses[0].first + "' and '" +
               poses[i].first + "' differ by " + FormatNumber(rotation) +
               " rad, " + FormatNumber(translation) + " m");
    }
  }
  return CheckTranslation(node, key, poses[0].second);
}

}  // namespace internal
}  // namespace handeye
