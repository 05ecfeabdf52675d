// The checking side of dataset.yaml and result.yaml: typed access to a
// yaml-cpp node tree that turns every problem into one actionable line,
//   <file>:<line>: [<context>]key '<path>': <what is wrong>
// (lines 1-based), warns about unknown keys instead of ignoring them, applies
// the file's `units`, and parses the shapes shared by both files (pose,
// robot, camera, target; io/formats/FORMATS.md). Internal to io/ (not installed: it
// exposes yaml-cpp, a private dependency).
//
// Failures are thrown as YamlInputError and caught at the io/ entry points
// (ReadDataset, ReadResult), which return them as bool + message: deep
// schema code stays readable and no exception leaves io/.
#ifndef HANDEYE_IO_FORMATS_INTERNAL_YAML_READER_H_
#define HANDEYE_IO_FORMATS_INTERNAL_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {
namespace internal {

struct YamlInputError {
  std::string message;
};

// Scale factors from the file's units to SI.
struct Units {
  double length = 1.0;  // m: 1, mm: 1e-3
  double angle = 1.0;   // rad: 1, deg: pi / 180
};

// Rotation-matrix tolerances of io/formats/FORMATS.md: ||R^T R - I||_max above
// kWarnDeviation is re-orthonormalised with a warning, above
// kRefuseDeviation refused.
inline constexpr double kRotationWarnDeviation = 1e-9;
inline constexpr double kRotationRefuseDeviation = 1e-3;

// Loads `text` (YAML or JSON). Throws YamlInputError naming `file` and the
// line of a syntax error, or an empty document.
YAML::Node LoadYaml(const std::string& text, const std::string& file);
// Reads a whole file (io/formats/internal/read_input.cc). Throws
// YamlInputError when it cannot, when `path` is not a regular file (a
// directory, a FIFO, a device: refused without reading) or when it holds more
// than kMaxInputFileBytes (core/limits.h).
std::string ReadWholeFile(const std::string& path);
// Throws YamlInputError naming `file` (and the line) when `text` holds more
// than kMaxYamlNodes nodes or a syntax error: an event pass that builds no
// node tree, run by LoadYaml before it builds one.
void CheckYamlSize(const std::string& text, const std::string& file);

// The io/ entry points' exception boundary: runs body(); false with *error
// (may be null) set to the one-line message when it throws, so that no
// reader or parser exception leaves io/.
template <typename Body>
bool CatchInputErrors(const std::string& path, std::string* error,
                      Body body) {
  try {
    body();
  } catch (const YamlInputError& e) {
    if (error != nullptr) *error = e.message;
    return false;
  } catch (const YAML::Exception& e) {
    // Not expected (the readers check node types first).
    if (error != nullptr) *error = path + ": " + e.what();
    return false;
  }
  return true;
}

// "a.b" (or "b" when `path` is empty).
std::string JoinKey(const std::string& path, const std::string& key);
// "key[i]": an element of a sequence, as the messages name it.
std::string IndexKey(const std::string& key, size_t i);

class YamlReader {
 public:
  // `warnings` may be null (warnings are then dropped).
  YamlReader(std::string file, std::vector<std::string>* warnings)
      : file_(std::move(file)), warnings_(warnings) {}

  const std::string& file() const { return file_; }
  void set_units(const Units& units) { units_ = units; }
  const Units& units() const { return units_; }
  // Result files may hold .nan / .inf (e.g. an undetermined std); datasets
  // may not.
  void set_allow_nonfinite(bool allow) { allow_nonfinite_ = allow; }
  // Prefix of every message, e.g. `sample "003": `; "" for none.
  void set_context(std::string context) { context_ = std::move(context); }

  // 1-based line of `node`, or 0 when unknown.
  static int Line(const YAML::Node& node);
  std::string Message(const YAML::Node& at,
                      const std::string& key,
                      const std::string& what) const;
  [[noreturn]] void Fail(const YAML::Node& at,
                         const std::string& key,
                         const std::string& what) const;
  void Warn(const YAML::Node& at,
            const std::string& key,
            const std::string& what) const;

  // Fails unless `node` is a mapping or has a duplicate key; warns (with the
  // key's line and a did-you-mean) for every key not in `known`.
  void ExpectMap(const YAML::Node& node,
                 const std::string& path,
                 const std::vector<std::string>& known) const;
  // `map` (a mapping) has `key` with a non-null value.
  static bool Has(const YAML::Node& map, const std::string& key);
  // map[key]; fails with "missing" (and `hint`) when absent.
  YAML::Node Required(const YAML::Node& map,
                      const std::string& path,
                      const std::string& key,
                      const std::string& hint = "") const;

  // Scalars. Numbers must be finite (unless allowed); integers integral.
  double Number(const YAML::Node& node, const std::string& key) const;
  int Integer(const YAML::Node& node, const std::string& key) const;
  std::string String(const YAML::Node& node, const std::string& key) const;
  bool Bool(const YAML::Node& node, const std::string& key) const;
  // A flow or block list of numbers; `size` -1 for any length.
  std::vector<double> Numbers(const YAML::Node& node,
                              const std::string& key,
                              int size = -1) const;
  // Number() times the length / angle unit of the file.
  double Length(const YAML::Node& node, const std::string& key) const;
  double Angle(const YAML::Node& node, const std::string& key) const;

  // `units: {length: m|mm, angle: rad|deg}`.
  Units ParseUnits(const YAML::Node& node, const std::string& key) const;
  // A <pose> of io/formats/FORMATS.md. Dataset poses carry exactly one encoding; with
  // `all_encodings` (result files) every encoding present is read and they
  // must agree.
  Rigid3d Pose(const YAML::Node& node,
               const std::string& key,
               bool all_encodings = false) const;
  // `robot`: a built-in name ("paper"), {model: paper}, or the DH table.
  // One DH row {a, alpha, d, theta, type?, limits?}; every DH key required.
  DhJoint Joint(const YAML::Node& row, const std::string& path) const;
  // A sample's joint readings in SI (radians, metres for prismatic joints),
  // refused when the count differs from the robot's or a reading is outside
  // its joint's range (JointReadingInRange). A list in chain order, or for
  // a URDF chain a mapping {joint_name: value} naming every joint.
  std::vector<double> JointReadings(const YAML::Node& node,
                                    const std::string& key,
                                    const RobotModel& robot) const;
  RobotModel Robot(const YAML::Node& node, const std::string& key) const;
  // `robot: {urdf: FILE, base_link, tip_link, joints?}` (the path relative
  // to this file's directory; `joints`, as written in refined.robot, gives
  // each joint's {name, offset, origin} over the URDF's).
  RobotModel UrdfRobot(const YAML::Node& node, const std::string& key) const;
  CameraModel Camera(const YAML::Node& node, const std::string& key) const;
  TargetSpec Target(const YAML::Node& node, const std::string& key) const;

  // Plausibility (yaml_reader_checks.cc, the bounds of core/limits.h):
  // fails naming the key when the principal point lies more than
  // kMaxPrincipalPointOffset image sizes from the image's centre, when a
  // translation exceeds kMaxTranslationM, or when a string is not UTF-8.
  void CheckPrincipalPoint(const YAML::Node& node, const std::string& key,
                           const CameraModel& camera) const;
  const Rigid3d& CheckTranslation(const YAML::Node& node,
                                  const std::string& key,
                                  const Rigid3d& pose) const;
  void CheckUtf8(const YAML::Node& node, const std::string& key,
                 const std::string& text) const;

 private:
  // The parts of Target (yaml_reader_models.cc): a positive length under
  // `name`, the ArUco dictionary, the warning for keys a target type does
  // not use, and the fields of a marker, a points and a grid target.
  double PositiveLength(const YAML::Node& node, const std::string& key,
                        const char* name) const;
  void ReadDictionary(const YAML::Node& node, const std::string& key,
                      TargetSpec* target) const;
  void WarnUnused(const YAML::Node& node, const std::string& key,
                  std::initializer_list<const char*> names,
                  const std::string& why) const;
  void MarkerTarget(const YAML::Node& node, const std::string& key,
                    TargetSpec* target) const;
  void PointsTarget(const YAML::Node& node, const std::string& key,
                    TargetSpec* target) const;
  void GridTarget(const YAML::Node& node, const std::string& key,
                  TargetSpec* target) const;
  Eigen::Quaterniond Quaternion(const YAML::Node& node,
                                const std::string& key,
                                bool xyzw) const;
  Rigid3d MatrixPose(const YAML::Node& node, const std::string& key) const;

  std::string file_;
  std::vector<std::string>* warnings_;
  Units units_;
  bool allow_nonfinite_ = false;
  std::string context_;
};

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_YAML_READER_H_
