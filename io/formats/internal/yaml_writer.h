// The text side of dataset.yaml and result.yaml: a small block-style YAML
// writer, number formatting that round-trips exactly, and the shapes shared
// by both files (pose, robot, camera, target). SI units throughout (metres,
// radians), as core/ holds them. Internal to io/.
#ifndef HANDEYE_IO_FORMATS_INTERNAL_YAML_WRITER_H_
#define HANDEYE_IO_FORMATS_INTERNAL_YAML_WRITER_H_

#include <string>
#include <vector>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/rigid3.h"
#include "core/target.h"
#include "io/formats/json_writer.h"

namespace handeye {
namespace internal {

// The shortest decimal text that reads back as exactly `value` (at most 17
// significant digits; std::to_chars), or .nan / .inf / -.inf.
std::string FormatNumber(double value);
// "[a, b, c]" with FormatNumber.
std::string FormatNumbers(const std::vector<double>& values);
std::string FormatNumbers(const double* values, int size);
// A double-quoted YAML string: JsonQuote (io/formats/json_writer.h), since a
// JSON string is a valid YAML double-quoted scalar.
inline std::string QuoteString(const std::string& text) {
  return JsonQuote(text);
}

// Writes block-style YAML line by line, two spaces per level.
class YamlWriter {
 public:
  // "# text" at the current indent; one comment line per '\n'-separated line.
  void Comment(const std::string& text);
  // "key: value"; `value` is already YAML (a number, a quoted string or a
  // flow collection).
  void Field(const std::string& key, const std::string& value);
  // "key:" and indent the following lines as its value.
  void Open(const std::string& key);
  void Close();
  // A sequence item: "- value" (a scalar or flow collection).
  void Item(const std::string& value);
  // A sequence item that is a block mapping: the next Field/Open goes on the
  // dash's line. Close with CloseItem().
  void OpenItem();
  void CloseItem();
  void BlankLine() { text_ += "\n"; }

  const std::string& Text() const { return text_; }

 private:
  void Line(const std::string& content);

  std::string text_;
  int indent_ = 0;
  bool pending_dash_ = false;
};

// {t: [x, y, z], q_wxyz: [w, x, y, z]} on one line (w >= 0).
std::string PoseFlow(const Rigid3d& pose);
// key: {matrix, t, q_wxyz, rotvec} as a block (result files).
void WritePoseAllEncodings(const std::string& key,
                           const Rigid3d& pose,
                           YamlWriter* writer);
// The dataset shapes of `robot`, `camera` and `target` (io/formats/FORMATS.md), SI.
void WriteRobot(const std::string& key,
                const RobotModel& robot,
                YamlWriter* writer);
void WriteCamera(const std::string& key,
                 const CameraModel& camera,
                 YamlWriter* writer);
// The fields of WriteCamera at the writer's current level (no key).
void WriteCameraFields(const CameraModel& camera, YamlWriter* writer);
void WriteTarget(const std::string& key,
                 const TargetSpec& target,
                 YamlWriter* writer);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_YAML_WRITER_H_
