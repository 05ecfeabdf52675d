// result.yaml in: ParseResult and ReadResult (io/formats/result_io.h).
// Writing is in result_writer.cc.
#include <cctype>
#include <cmath>

#include "io/formats/internal/result_parser.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/report_data_io.h"
#include "io/formats/result_io.h"

namespace handeye {
namespace internal {

ClosedFormDiagnostics ResultParser::Diagnostics(const YAML::Node& node,
                                                const std::string& path) const {
  reader_.ExpectMap(node,
                    path,
                    {"singular_values",
                     "status",
                     "message",
                     "num_poses",
                     "gap",
                     "rho",
                     "phi_rms_deg",
                     "predicted_rotation_error_deg",
                     "mean_rotation_residual_deg",
                     "mean_translation_residual_m",
                     "undetermined_axis"});
  ClosedFormDiagnostics d;
  if (YamlReader::Has(node, "singular_values")) {
    const std::vector<double> s = reader_.Numbers(
        node["singular_values"], JoinKey(path, "singular_values"), 4);
    d.singular_values = Eigen::Vector4d(s[0], s[1], s[2], s[3]);
  }
  d.status = reader_.String(reader_.Required(node, path, "status"),
                            JoinKey(path, "status"));
  d.message = String(node, path, "message");
  if (YamlReader::Has(node, "num_poses")) {
    d.num_poses =
        reader_.Integer(node["num_poses"], JoinKey(path, "num_poses"));
  }
  d.gap = Number(node, path, "gap");
  d.rho = Number(node, path, "rho");
  d.phi_rms_deg = Number(node, path, "phi_rms_deg");
  d.predicted_rotation_error_deg =
      Number(node, path, "predicted_rotation_error_deg");
  d.mean_rotation_residual_deg =
      Number(node, path, "mean_rotation_residual_deg");
  d.mean_translation_residual_m =
      Number(node, path, "mean_translation_residual_m");
  if (YamlReader::Has(node, "undetermined_axis")) {
    const std::vector<double> a = reader_.Numbers(
        node["undetermined_axis"], JoinKey(path, "undetermined_axis"), 3);
    d.undetermined_axis = Eigen::Vector3d(a[0], a[1], a[2]);
  }
  return d;
}

ClosedFormSolution ResultParser::Solution(const YAML::Node& node,
                                          const std::string& path,
                                          Setup setup) const {
  const std::string robot_side = RobotSideName(setup);
  const std::string world_side = WorldSideName(setup);
  reader_.ExpectMap(
      node, path, {"method", robot_side, world_side, "diagnostics"});
  ClosedFormSolution s;
  s.method = reader_.String(reader_.Required(node, path, "method"),
                            JoinKey(path, "method"));
  s.robot_side = reader_.Pose(reader_.Required(node, path, robot_side),
                              JoinKey(path, robot_side),
                              true);
  s.world_side = reader_.Pose(reader_.Required(node, path, world_side),
                              JoinKey(path, world_side),
                              true);
  s.diagnostics = Diagnostics(reader_.Required(node, path, "diagnostics"),
                              JoinKey(path, "diagnostics"));
  return s;
}

Uncertainty ResultParser::ParseUncertainty(const YAML::Node& node) const {
  const std::string path = "uncertainty";
  reader_.ExpectMap(
      node, path, {"sigma_px", "parameters", "covariance", "fixed"});
  Uncertainty u;
  u.sigma_px = Number(node, path, "sigma_px");
  if (YamlReader::Has(node, "parameters")) {
    const YAML::Node list = node["parameters"];
    if (!list.IsSequence()) {
      reader_.Fail(list, "uncertainty.parameters", "expected a list");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = IndexKey("uncertainty.parameters", i);
      reader_.ExpectMap(list[i], key,
                        {"name", "value", "std", "jackknife_std", "unit"});
      ResultParameter p;
      p.name = reader_.String(reader_.Required(list[i], key, "name"),
                              JoinKey(key, "name"));
      p.value = Number(list[i], key, "value");
      p.stddev = Number(list[i], key, "std");
      p.unit = String(list[i], key, "unit");
      if (YamlReader::Has(list[i], "jackknife_std")) {
        p.jackknife_std = Number(list[i], key, "jackknife_std");
      }
      u.parameters.push_back(p);
    }
  }
  if (YamlReader::Has(node, "covariance")) {
    const YAML::Node cov = node["covariance"];
    const std::string key = "uncertainty.covariance";
    reader_.ExpectMap(cov, key, {"labels", "matrix"});
    const YAML::Node labels = reader_.Required(cov, key, "labels");
    if (!labels.IsSequence()) {
      reader_.Fail(labels, JoinKey(key, "labels"), "expected a list of names");
    }
    for (size_t i = 0; i < labels.size(); ++i) {
      u.covariance_labels.push_back(
          reader_.String(labels[i], IndexKey(JoinKey(key, "labels"), i)));
    }
    const int n = static_cast<int>(u.covariance_labels.size());
    const YAML::Node matrix = reader_.Required(cov, key, "matrix");
    if (!matrix.IsSequence() || static_cast<int>(matrix.size()) != n) {
      reader_.Fail(matrix,
                   JoinKey(key, "matrix"),
                   "expected " + std::to_string(n) +
                       " rows (one per label), got " +
                       (matrix.IsSequence() ? std::to_string(matrix.size())
                                            : std::string("no list")));
    }
    u.covariance.resize(n, n);
    for (int r = 0; r < n; ++r) {
      const std::vector<double> row =
          reader_.Numbers(matrix[r], IndexKey(JoinKey(key, "matrix"), r), n);
      for (int c = 0; c < n; ++c) u.covariance(r, c) = row[c];
    }
  }
  if (YamlReader::Has(node, "fixed")) {
    const YAML::Node list = node["fixed"];
    if (!list.IsSequence())
      reader_.Fail(list, "uncertainty.fixed", "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = IndexKey("uncertainty.fixed", i);
      reader_.ExpectMap(list[i], key, {"name", "reason"});
      ResultFixedParameter f;
      f.name = reader_.String(reader_.Required(list[i], key, "name"),
                              JoinKey(key, "name"));
      f.reason = String(list[i], key, "reason");
      u.fixed.push_back(f);
    }
  }
  return u;
}

NoiseModelInfo ResultParser::ParseNoise(const YAML::Node& node) const {
  const std::string path = "noise";
  reader_.ExpectMap(node, path, {"model", "chosen_by", "components"});
  NoiseModelInfo n;
  n.model = reader_.String(reader_.Required(node, path, "model"),
                           JoinKey(path, "model"));
  if (n.model != "none" && n.model != "joints" && n.model != "pose") {
    reader_.Fail(node["model"], JoinKey(path, "model"),
                 "unknown model '" + n.model + "' (none | joints | pose)");
  }
  n.chosen_by = String(node, path, "chosen_by");
  if (YamlReader::Has(node, "components")) {
    const YAML::Node list = node["components"];
    if (!list.IsSequence()) {
      reader_.Fail(list, "noise.components", "expected a list");
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = IndexKey("noise.components", i);
      reader_.ExpectMap(list[i], key,
                        {"name", "sigma", "std", "unit", "estimated"});
      ResultNoiseComponent c;
      c.name = reader_.String(reader_.Required(list[i], key, "name"),
                              JoinKey(key, "name"));
      c.sigma = Number(list[i], key, "sigma");
      c.stddev = Number(list[i], key, "std");
      c.unit = String(list[i], key, "unit");
      if (YamlReader::Has(list[i], "estimated")) {
        c.estimated =
            reader_.Bool(list[i]["estimated"], JoinKey(key, "estimated"));
      }
      n.components.push_back(c);
    }
  }
  return n;
}

void ResultParser::ParseHeld(const YAML::Node& root,
                             CalibrationResult* result) const {
  for (const char* name : {"unobservable", "fixed"}) {
    if (!YamlReader::Has(root, name)) continue;
    const YAML::Node list = root[name];
    if (!list.IsSequence()) reader_.Fail(list, name, "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = IndexKey(name, i);
      if (std::string(name) == "fixed") {
        reader_.ExpectMap(list[i], key, {"name", "value", "source"});
        result->fixed.push_back({String(list[i], key, "name"),
                                 Number(list[i], key, "value"),
                                 String(list[i], key, "source")});
        continue;
      }
      reader_.ExpectMap(list[i], key, {"direction", "parameters", "fixed",
                                       "value", "source"});
      ResultUnobservable u;
      u.direction = String(list[i], key, "direction");
      if (YamlReader::Has(list[i], "parameters")) {
        const YAML::Node p = list[i]["parameters"];
        if (!p.IsSequence()) {
          reader_.Fail(p, JoinKey(key, "parameters"), "expected a list");
        }
        for (size_t k = 0; k < p.size(); ++k) {
          u.parameters.push_back(
              reader_.String(p[k], IndexKey(JoinKey(key, "parameters"), k)));
        }
      }
      u.fixed = String(list[i], key, "fixed");
      u.value = Number(list[i], key, "value");
      u.source = String(list[i], key, "source");
      result->unobservable.push_back(u);
    }
  }
}

Residuals ResultParser::ParseResiduals(const YAML::Node& node) const {
  const std::string path = "residuals";
  reader_.ExpectMap(node, path, {"rms_px", "median_px", "p95_px", "samples"});
  Residuals r;
  r.rms_px = Number(node, path, "rms_px");
  r.median_px = Number(node, path, "median_px");
  r.p95_px = Number(node, path, "p95_px");
  if (YamlReader::Has(node, "samples")) {
    const YAML::Node list = node["samples"];
    if (!list.IsSequence())
      reader_.Fail(list, "residuals.samples", "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = IndexKey("residuals.samples", i);
      reader_.ExpectMap(list[i], key,
                        {"id", "rms_px", "corners", "rot_deg", "trans_mm",
                         "status", "reason"});
      ResultSampleResidual s;
      s.id = reader_.String(reader_.Required(list[i], key, "id"),
                            JoinKey(key, "id"));
      s.rms_px = Number(list[i], key, "rms_px");
      // A pose-only sample gives its residual in deg and mm.
      s.pose = YamlReader::Has(list[i], "rot_deg") ||
               YamlReader::Has(list[i], "trans_mm");
      s.rot_deg = Number(list[i], key, "rot_deg");
      s.trans_mm = Number(list[i], key, "trans_mm");
      if (YamlReader::Has(list[i], "corners")) {
        s.corners =
            reader_.Integer(list[i]["corners"], JoinKey(key, "corners"));
      }
      s.status = String(list[i], key, "status");
      s.reason = String(list[i], key, "reason");
      r.samples.push_back(s);
    }
  }
  return r;
}

void ResultParser::ParseFormatAndSetup(const YAML::Node& root,
                                       CalibrationResult* result) const {
  if (!root.IsMap()) {
    reader_.Fail(root,
                 "",
                 "not a handeye result: expected a mapping with "
                 "'format: handeye-result/1'");
  }
  const YAML::Node format =
      reader_.Required(root,
                       "",
                       "format",
                       std::string("expected 'format: ") + kResultFormat + "'");
  const std::string format_name = reader_.String(format, "format");
  if (format_name != kResultFormat) {
    reader_.Fail(format,
                 "format",
                 "expected '" + std::string(kResultFormat) + "', got '" +
                     format_name + "'");
  }
  reader_.ExpectMap(root,
                    "",
                    {"format",
                     "setup",
                     "dataset",
                     "closed_form",
                     "alternatives",
                     "refined",
                     "uncertainty",
                     "noise",
                     "intrinsics",
                     "unobservable",
                     "fixed",
                     "residuals",
                     "solver",
                     "exports",
                     "report",
                     "derived",
                     "updated_from",
                     "points"});
  const YAML::Node setup = reader_.Required(root, "", "setup");
  const std::string setup_name = reader_.String(setup, "setup");
  if (!ParseSetup(setup_name, &result->setup)) {
    reader_.Fail(
        setup,
        "setup",
        "unknown setup '" + setup_name + "' (eye_in_hand or eye_to_hand)");
  }
}

void ResultParser::ParseDataset(const YAML::Node& root,
                                CalibrationResult* result) const {
  const YAML::Node dataset = reader_.Required(root, "", "dataset");
  reader_.ExpectMap(dataset, "dataset", {"path", "sha256"});
  result->dataset_path = String(dataset, "dataset", "path");
  result->dataset_sha256 = String(dataset, "dataset", "sha256");
  if (!result->dataset_sha256.empty()) {
    bool hex = result->dataset_sha256.size() == 64;
    for (const char c : result->dataset_sha256) {
      hex = hex && std::isxdigit(static_cast<unsigned char>(c));
    }
    if (!hex) {
      reader_.Fail(dataset["sha256"],
                   "dataset.sha256",
                   "expected 64 hexadecimal digits");
    }
  }
}

RefinedSolution ResultParser::ParseRefined(const YAML::Node& node,
                                           Setup setup) const {
  const std::string robot_side = RobotSideName(setup);
  const std::string world_side = WorldSideName(setup);
  reader_.ExpectMap(
      node, "refined", {robot_side, world_side, "robot", "camera"});
  RefinedSolution refined;
  refined.robot_side =
      reader_.Pose(reader_.Required(node, "refined", robot_side),
                   JoinKey("refined", robot_side),
                   true);
  refined.world_side =
      reader_.Pose(reader_.Required(node, "refined", world_side),
                   JoinKey("refined", world_side),
                   true);
  if (YamlReader::Has(node, "robot")) {
    refined.robot = reader_.Robot(node["robot"], "refined.robot");
  }
  if (YamlReader::Has(node, "camera")) {
    refined.camera = reader_.Camera(node["camera"], "refined.camera");
  }
  return refined;
}

IntrinsicsInfo ResultParser::ParseIntrinsics(const YAML::Node& node) const {
  reader_.ExpectMap(node, "intrinsics",
                    {"source", "refined", "covariance_propagated",
                     "reason"});
  IntrinsicsInfo info;
  info.source = String(node, "intrinsics", "source");
  if (info.source != "views" && info.source != "given") {
    reader_.Fail(node["source"], "intrinsics.source",
                 "unknown source '" + info.source + "' (views | given)");
  }
  for (const char* key : {"refined", "covariance_propagated"}) {
    if (YamlReader::Has(node, key)) {
      (std::string(key) == "refined" ? info.refined
                                     : info.covariance_propagated) =
          reader_.Bool(node[key], JoinKey("intrinsics", key));
    }
  }
  info.reason = String(node, "intrinsics", "reason");
  return info;
}

SolverInfo ResultParser::ParseSolver(const YAML::Node& node) const {
  reader_.ExpectMap(node, "solver", {"iterations", "termination", "seconds"});
  SolverInfo solver;
  if (YamlReader::Has(node, "iterations")) {
    solver.iterations =
        reader_.Integer(node["iterations"], "solver.iterations");
  }
  solver.termination = String(node, "solver", "termination");
  solver.seconds = Number(node, "solver", "seconds");
  return solver;
}

void ResultParser::ParseExports(const YAML::Node& node,
                                CalibrationResult* result) const {
  if (!node.IsMap()) {
    reader_.Fail(node, "exports", "expected a mapping of name: text");
  }
  for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
    const std::string key = reader_.String(it->first, "exports");
    result->exports[key] =
        reader_.String(it->second, JoinKey("exports", key));
  }
}

void ResultParser::Parse(const YAML::Node& root, CalibrationResult* result) {
  ParseFormatAndSetup(root, result);
  const Setup s = result->setup;
  if (IsRigResult(root, s)) {
    ParseRig(root, result);
  }
  ParseDataset(root, result);
  if (!result->rig.has_value()) {
    result->closed_form =
        Solution(reader_.Required(root, "", "closed_form"), "closed_form", s);
  }
  if (YamlReader::Has(root, "alternatives")) {
    const YAML::Node list = root["alternatives"];
    if (!list.IsSequence())
      reader_.Fail(list, "alternatives", "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      result->alternatives.push_back(
          Solution(list[i], IndexKey("alternatives", i), s));
    }
  }
  if (YamlReader::Has(root, "refined") && !result->rig.has_value()) {
    result->refined = ParseRefined(root["refined"], s);
  }
  if (YamlReader::Has(root, "uncertainty")) {
    result->uncertainty = ParseUncertainty(root["uncertainty"]);
  }
  if (YamlReader::Has(root, "noise")) {
    result->noise = ParseNoise(root["noise"]);
  }
  if (YamlReader::Has(root, "intrinsics")) {
    result->intrinsics = ParseIntrinsics(root["intrinsics"]);
  }
  ParseHeld(root, result);
  result->residuals = ParseResiduals(reader_.Required(root, "", "residuals"));
  if (YamlReader::Has(root, "solver")) {
    result->solver = ParseSolver(root["solver"]);
  }
  if (YamlReader::Has(root, "exports")) {
    ParseExports(root["exports"], result);
  }
  if (YamlReader::Has(root, "updated_from")) {
    const YAML::Node node = root["updated_from"];
    reader_.ExpectMap(node, "updated_from", {"path", "sha256"});
    result->updated_from = std::make_pair(
        reader_.String(reader_.Required(node, "updated_from", "path"),
                       "updated_from.path"),
        YamlReader::Has(node, "sha256")
            ? reader_.String(node["sha256"], "updated_from.sha256")
            : std::string());
  }
  if (YamlReader::Has(root, "report")) {
    result->report =
        internal::ParseReportData(root["report"], "report", s, reader_);
  }
}

}  // namespace internal

bool ParseResult(const std::string& text,
                 const std::string& path,
                 CalibrationResult* result,
                 std::vector<std::string>* warnings,
                 std::string* error) {
  *result = CalibrationResult();
  return internal::CatchInputErrors(path, error, [&] {
    internal::ResultParser(path, warnings).Parse(internal::LoadYaml(text, path), result);
  });
}

bool ReadResult(const std::string& path,
                CalibrationResult* result,
                std::vector<std::string>* warnings,
                std::string* error) {
  std::string text;
  return internal::CatchInputErrors(
             path, error, [&] { text = internal::ReadWholeFile(path); }) &&
         ParseResult(text, path, result, warnings, error);
}

}  // namespace handeye
