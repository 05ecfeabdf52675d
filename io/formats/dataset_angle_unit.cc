#include "io/formats/dataset_angle_unit.h"

#include <yaml-cpp/yaml.h>

#include <vector>

#include "io/formats/dataset_io.h"
#include "io/formats/internal/yaml_reader.h"

namespace handeye {
namespace {

// True when a key `rotvec` or `joints` occurs anywhere below `node`.
bool HasAngleKeys(const YAML::Node& node) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key =
          entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      if (key == "rotvec" || key == "joints") return true;
      if (HasAngleKeys(entry.second)) return true;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (HasAngleKeys(item)) return true;
    }
  }
  return false;
}

}  // namespace

bool ReadDatasetWithOtherAngleUnit(const std::string& path,
                                   OtherAngleUnitReading* out,
                                   std::string* error) {
  *out = OtherAngleUnitReading();
  std::string text;
  YAML::Node root;
  if (!internal::CatchInputErrors(
          path, error, [&] { text = internal::ReadWholeFile(path); })) {
    return false;
  }
  // Neither word in the text: no key either (and no YAML to parse again).
  if (text.find("rotvec") == std::string::npos &&
      text.find("joints") == std::string::npos) {
    return true;
  }
  if (!internal::CatchInputErrors(
          path, error, [&] { root = internal::LoadYaml(text, path); })) {
    return false;
  }
  if (!root.IsMap() || !root["samples"] || !HasAngleKeys(root["samples"])) {
    return true;
  }
  out->applies = true;
  YAML::Node units = root["units"];
  if (units && units.IsMap() && units["angle"] && units["angle"].IsScalar()) {
    out->file_in_degrees = units["angle"].Scalar() == "deg";
  }
  std::string swapped;
  std::string message;
  if (!internal::CatchInputErrors(path, &message, [&] {
        if (!units || !units.IsMap()) {
          root["units"] = YAML::Node(YAML::NodeType::Map);
        }
        root["units"]["angle"] = out->file_in_degrees ? "rad" : "deg";
        YAML::Emitter emitter;
        emitter << root;
        swapped = emitter.c_str();
      })) {
    out->note = message;
    return true;
  }
  std::vector<std::string> warnings;
  out->read =
      ParseDataset(swapped, path, &out->dataset, &warnings, &message);
  if (!out->read) out->note = message;
  return true;
}

}  // namespace handeye
