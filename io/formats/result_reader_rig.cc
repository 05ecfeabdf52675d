// result.yaml in, a camera rig's part: its closed_form, refined and derived
// transforms (ResultParser, io/formats/internal/result_parser.h).
#include <string>
#include <vector>

#include "io/formats/internal/result_parser.h"

namespace handeye {
namespace internal {

// A rig's closed_form holds a transform other than the setup's two.
bool ResultParser::IsRigResult(const YAML::Node& root, Setup setup) const {
  if (YamlReader::Has(root, "derived")) return true;
  if (!YamlReader::Has(root, "closed_form") || !root["closed_form"].IsMap()) {
    return false;
  }
  for (auto it = root["closed_form"].begin(); it != root["closed_form"].end();
       ++it) {
    const std::string key = it->first.as<std::string>();
    if (key.find("_from_") != std::string::npos &&
        key != RobotSideName(setup) && key != WorldSideName(setup)) {
      return true;
    }
  }
  return false;
}

std::vector<NamedTransform> ResultParser::NamedPoses(
    const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) reader_.Fail(node, path, "expected a mapping");
  std::vector<NamedTransform> out;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = reader_.String(it->first, path);
    if (key.find("_from_") == std::string::npos) continue;
    out.push_back({key, reader_.Pose(it->second, JoinKey(path, key), true)});
  }
  return out;
}

void ResultParser::ParseRig(const YAML::Node& root,
                            CalibrationResult* result) const {
  const Setup setup = result->setup;
  const std::string shared = setup == Setup::kEyeInHand
                                 ? WorldSideName(setup)
                                 : RobotSideName(setup);
  RigSolution rig;
  const YAML::Node cf = reader_.Required(root, "", "closed_form");
  rig.closed_form = NamedPoses(cf, "closed_form");
  // The shared unknown last, a camera's first (as the writer orders them).
  auto split = [&](const std::vector<NamedTransform>& all,
                   const std::string& path, Rigid3d* camera, Rigid3d* world) {
    const NamedTransform* first = nullptr;
    const NamedTransform* found = nullptr;
    for (const NamedTransform& t : all) {
      if (t.name == shared) {
        found = &t;
      } else if (first == nullptr) {
        first = &t;
      }
    }
    if (found == nullptr || first == nullptr) {
      reader_.Fail(root[path], path,
                   "a camera rig's result needs '" + shared +
                       "' and one transform per camera");
    }
    *camera = first->pose;
    *world = found->pose;
  };
  ClosedFormSolution& s = result->closed_form;
  s.method = reader_.String(reader_.Required(cf, "closed_form", "method"),
                            "closed_form.method");
  Rigid3d camera, other;
  split(rig.closed_form, "closed_form", &camera, &other);
  s.robot_side = setup == Setup::kEyeInHand ? camera : other;
  s.world_side = setup == Setup::kEyeInHand ? other : camera;
  if (YamlReader::Has(cf, "diagnostics")) {
    s.diagnostics = Diagnostics(cf["diagnostics"], "closed_form.diagnostics");
  }
  if (YamlReader::Has(root, "refined")) {
    rig.refined = NamedPoses(root["refined"], "refined");
    split(rig.refined, "refined", &camera, &other);
    RefinedSolution refined;
    refined.robot_side = setup == Setup::kEyeInHand ? camera : other;
    refined.world_side = setup == Setup::kEyeInHand ? other : camera;
    result->refined = refined;
  }
  if (YamlReader::Has(root, "derived")) {
    rig.derived = NamedPoses(root["derived"], "derived");
  }
  result->rig = rig;
}

}  // namespace internal
}  // namespace handeye
