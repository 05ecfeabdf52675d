// `robot: {urdf: FILE, base_link: NAME, tip_link: NAME}` of dataset.yaml and
// result.yaml (io/formats/FORMATS.md "Robot models"), read by YamlReader.
#include <filesystem>
#include <string>

#include "io/formats/internal/yaml_reader.h"
#include "io/formats/urdf_chain.h"

namespace handeye {
namespace internal {

RobotModel YamlReader::UrdfRobot(const YAML::Node& node,
                                 const std::string& key) const {
  ExpectMap(node, key,
            {"name", "urdf", "base_link", "tip_link", "joints",
             "base_from_link0"});
  const std::string urdf_key = JoinKey(key, "urdf");
  const std::string given =
      String(Required(node, key, "urdf", "the URDF file"), urdf_key);
  const std::string base =
      String(Required(node, key, "base_link", "the chain's first link"),
             JoinKey(key, "base_link"));
  const std::string tip =
      String(Required(node, key, "tip_link", "the chain's last link"),
             JoinKey(key, "tip_link"));
  std::filesystem::path path(given);
  if (path.is_relative()) {
    path = std::filesystem::path(file()).parent_path() / path;
  }
  path = std::filesystem::absolute(path).lexically_normal();
  RobotModel model;
  std::string error;
  if (!LoadUrdfChain(path.string(), base, tip, &model, &error)) {
    Fail(node["urdf"], urdf_key, error);
  }
  if (Has(node, "name")) {
    model.name = String(node["name"], JoinKey(key, "name"));
  }
  if (Has(node, "base_from_link0")) {
    model.base_from_link0 =
        Pose(node["base_from_link0"], JoinKey(key, "base_from_link0"));
  }
  if (!Has(node, "joints")) return model;
  // The joints as refined: {name, offset, origin} in chain order.
  const YAML::Node joints = node["joints"];
  const std::string joints_key = JoinKey(key, "joints");
  if (!joints.IsSequence() ||
      static_cast<int>(joints.size()) != model.NumJoints()) {
    Fail(joints, joints_key,
         "expected a list of " + std::to_string(model.NumJoints()) +
             " {name, offset, origin}, one per movable joint of the chain");
  }
  for (int i = 0; i < model.NumJoints(); ++i) {
    const YAML::Node row = joints[i];
    const std::string row_key = joints_key + "[" + std::to_string(i) + "]";
    ExpectMap(row, row_key, {"name", "offset", "origin"});
    const std::string name =
        String(Required(row, row_key, "name"), JoinKey(row_key, "name"));
    if (name != model.urdf[i].name) {
      Fail(row, JoinKey(row_key, "name"),
           "joint '" + name + "' is not joint " + std::to_string(i + 1) +
               " of the chain (that is '" + model.urdf[i].name + "')");
    }
    if (Has(row, "offset")) {
      const std::string offset_key = JoinKey(row_key, "offset");
      model.joints[i].theta =
          model.joints[i].type == JointType::kPrismatic
              ? Length(row["offset"], offset_key)
              : Angle(row["offset"], offset_key);
    }
    if (Has(row, "origin")) {
      model.urdf[i].origin = Pose(row["origin"], JoinKey(row_key, "origin"));
    }
  }
  return model;
}

}  // namespace internal
}  // namespace handeye
