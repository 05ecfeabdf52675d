// The result.yaml parser shared by result_reader.cc (the single-camera
// result) and result_reader_rig.cc (a camera rig's transforms).
#ifndef HANDEYE_IO_FORMATS_INTERNAL_RESULT_PARSER_H_
#define HANDEYE_IO_FORMATS_INTERNAL_RESULT_PARSER_H_

#include <string>
#include <vector>

#include "io/formats/internal/yaml_reader.h"
#include "io/formats/result_io.h"

namespace handeye {
namespace internal {

class ResultParser {
 public:
  ResultParser(const std::string& path, std::vector<std::string>* warnings)
      : reader_(path, warnings) {
    reader_.set_allow_nonfinite(true);
  }
  void Parse(const YAML::Node& root, CalibrationResult* result);

 private:
  double Number(const YAML::Node& map,
                const std::string& path,
                const std::string& key,
                double fallback = 0.0) const {
    return YamlReader::Has(map, key)
               ? reader_.Number(map[key], JoinKey(path, key))
               : fallback;
  }
  std::string String(const YAML::Node& map,
                     const std::string& path,
                     const std::string& key) const {
    return YamlReader::Has(map, key)
               ? reader_.String(map[key], JoinKey(path, key))
               : std::string();
  }
  ClosedFormDiagnostics Diagnostics(const YAML::Node& node,
                                    const std::string& path) const;
  ClosedFormSolution Solution(const YAML::Node& node,
                              const std::string& path,
                              Setup setup) const;
  // A camera rig's closed_form, refined and derived (RigSolution).
  bool IsRigResult(const YAML::Node& root, Setup setup) const;
  std::vector<NamedTransform> NamedPoses(const YAML::Node& node,
                                         const std::string& path) const;
  void ParseRig(const YAML::Node& root, CalibrationResult* result) const;
  // `format:` (the one this reader knows), the top-level keys and `setup:`.
  void ParseFormatAndSetup(const YAML::Node& root,
                           CalibrationResult* result) const;
  // `dataset:` {path, sha256} (sha256 64 hexadecimal digits or empty).
  void ParseDataset(const YAML::Node& root, CalibrationResult* result) const;
  // A single camera's `refined:` (the two unknowns, robot and camera).
  RefinedSolution ParseRefined(const YAML::Node& node, Setup setup) const;
  IntrinsicsInfo ParseIntrinsics(const YAML::Node& node) const;
  SolverInfo ParseSolver(const YAML::Node& node) const;
  void ParseExports(const YAML::Node& node, CalibrationResult* result) const;
  Uncertainty ParseUncertainty(const YAML::Node& node) const;
  Residuals ParseResiduals(const YAML::Node& node) const;
  // `unobservable:` and `fixed:`.
  void ParseHeld(const YAML::Node& root, CalibrationResult* result) const;
  NoiseModelInfo ParseNoise(const YAML::Node& node) const;

  YamlReader reader_;
};

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_RESULT_PARSER_H_
