#include "io/formats/candidates_io.h"

#include <map>

#include "io/formats/dataset_io.h"
#include "io/formats/internal/yaml_reader.h"

namespace handeye {

namespace {

using internal::YamlReader;

class CandidatesParser {
 public:
  CandidatesParser(const std::string& path, const RobotModel* robot,
                   std::vector<std::string>* warnings)
      : reader_(path, warnings), dataset_robot_(robot) {}

  void Parse(const YAML::Node& root, CandidatePoses* out) {
    if (!root.IsMap()) {
      reader_.Fail(root, "",
                   "not a candidates file: expected a mapping with 'format: " +
                       std::string(kDatasetFormat) + "' at the top level");
    }
    const YAML::Node format = reader_.Required(
        root, "", "format",
        std::string("expected 'format: ") + kDatasetFormat + "'");
    const std::string name = reader_.String(format, "format");
    if (name != kDatasetFormat) {
      reader_.Fail(format, "format",
                   "expected '" + std::string(kDatasetFormat) + "', got '" +
                       name + "'");
    }
    reader_.ExpectMap(root, "",
                      {"format", "setup", "units", "camera", "target",
                       "robot", "samples", "ground_truth"});
    for (const char* key : {"camera", "target", "ground_truth"}) {
      if (YamlReader::Has(root, key)) {
        reader_.Warn(root[key], key,
                     "ignored in a candidates file (the dataset's is used)");
      }
    }
    if (YamlReader::Has(root, "setup")) {
      Setup setup;
      const std::string setup_name = reader_.String(root["setup"], "setup");
      if (!ParseSetup(setup_name, &setup)) {
        reader_.Fail(root["setup"], "setup",
                     "unknown setup '" + setup_name +
                         "' (eye_in_hand or eye_to_hand)");
      }
      out->setup = setup;
    }
    if (YamlReader::Has(root, "units")) {
      reader_.set_units(reader_.ParseUnits(root["units"], "units"));
    }
    if (YamlReader::Has(root, "robot")) {
      out->robot = reader_.Robot(root["robot"], "robot");
    }
    const RobotModel* robot =
        out->robot.has_value() ? &*out->robot : dataset_robot_;
    const YAML::Node samples = reader_.Required(
        root, "", "samples", "the list of candidate robot poses");
    if (!samples.IsSequence() || samples.size() == 0) {
      reader_.Fail(samples, "samples",
                   "expected a non-empty list of candidates (- id: \"c01\" "
                   "...)");
    }
    for (size_t i = 0; i < samples.size(); ++i) {
      out->samples.push_back(ParseSample(samples[i], i, robot));
    }
  }

 private:
  Sample ParseSample(const YAML::Node& node, size_t index,
                     const RobotModel* robot) {
    Sample sample;
    reader_.set_context("sample #" + std::to_string(index + 1) + ": ");
    if (!node.IsMap()) {
      reader_.Fail(node, "",
                   "expected a mapping (id: ..., base_from_flange or joints)");
    }
    const YAML::Node id = reader_.Required(
        node, "", "id", "every candidate needs a unique id, e.g. id: \"c01\"");
    sample.id = reader_.String(id, "id");
    if (sample.id.empty()) reader_.Fail(id, "id", "empty id");
    reader_.set_context("sample \"" + sample.id + "\": ");
    reader_.ExpectMap(node, "",
                      {"id", "image", "base_from_flange", "joints", "corners",
                       "camera_from_target"});
    const auto [first, inserted] =
        ids_.emplace(sample.id, YamlReader::Line(id));
    if (!inserted) {
      reader_.Fail(id, "id",
                   "duplicate id (first used at line " +
                       std::to_string(first->second) + ")");
    }
    for (const char* key : {"image", "corners", "camera_from_target"}) {
      if (YamlReader::Has(node, key)) {
        reader_.Warn(node[key], key,
                     "ignored: a candidate's observations are predicted");
      }
    }
    if (YamlReader::Has(node, "base_from_flange")) {
      sample.base_from_flange =
          reader_.Pose(node["base_from_flange"], "base_from_flange");
    }
    if (YamlReader::Has(node, "joints")) {
      const YAML::Node joints = node["joints"];
      if (robot == nullptr) {
        reader_.Fail(joints, "joints",
                     "joint readings need a 'robot' (in this file or the "
                     "dataset); or give 'base_from_flange'");
      }
      std::vector<double> q = reader_.Numbers(joints, "joints");
      if (static_cast<int>(q.size()) != robot->NumJoints()) {
        reader_.Fail(joints, "joints",
                     "expected " + std::to_string(robot->NumJoints()) +
                         " values (robot has " +
                         std::to_string(robot->NumJoints()) +
                         " joints), got " + std::to_string(q.size()));
      }
      for (double& value : q) value *= reader_.units().angle;
      sample.joints = q;
    }
    if (!sample.base_from_flange.has_value() && !sample.joints.has_value()) {
      reader_.Fail(node, "",
                   "no robot data: give 'base_from_flange' (a pose) or "
                   "'joints'");
    }
    return sample;
  }

  YamlReader reader_;
  const RobotModel* dataset_robot_;
  std::map<std::string, int> ids_;
};

}  // namespace

bool ParseCandidates(const std::string& text, const std::string& path,
                     const RobotModel* robot, CandidatePoses* candidates,
                     std::vector<std::string>* warnings, std::string* error) {
  *candidates = CandidatePoses();
  return internal::CatchInputErrors(path, error, [&] {
    CandidatesParser(path, robot, warnings)
        .Parse(internal::LoadYaml(text, path), candidates);
  });
}

bool ReadCandidates(const std::string& path, const RobotModel* robot,
                    CandidatePoses* candidates,
                    std::vector<std::string>* warnings, std::string* error) {
  std::string text;
  return internal::CatchInputErrors(
             path, error, [&] { text = internal::ReadWholeFile(path); }) &&
         ParseCandidates(text, path, robot, candidates, warnings, error);
}

}  // namespace handeye
