// result.yaml out: ResultToYaml, WriteResult and the ready-to-paste exports
// (io/formats/result_io.h). Reading is in result_reader.cc.
#include <cmath>

#include "io/formats/atomic_file.h"
#include "io/formats/internal/working_point_writer.h"
#include "io/formats/internal/yaml_writer.h"
#include "io/formats/report_data_io.h"
#include "io/formats/result_io.h"

namespace handeye {
namespace {

using internal::FormatNumber;
using internal::FormatNumbers;
using internal::QuoteString;
using internal::YamlWriter;

constexpr char kHeader[] =
    "handeye-result/1: a hand-eye calibration result (io/formats/FORMATS.md).\n"
    "Frames: b_from_a maps a point in frame a into frame b, p_b = b_from_a * "
    "p_a.\n"
    "Units: SI (metres, radians) unless the key says otherwise: _px pixels, "
    "_deg degrees,\n"
    "and the `unit` of each uncertainty.parameters row.\n"
    "Poses: matrix (4x4 homogeneous), t, q_wxyz (Hamilton, [w x y z], w >= "
    "0) and rotvec\n"
    "(axis * angle, rad) are the same transform written four ways.\n"
    "Covariance tangent: for each transform [rx ry rz tx ty tz] with\n"
    "  R <- R * Exp([rx ry rz])   (rotation vector applied on the right, "
    "radians)\n"
    "  t <- t + [tx ty tz]        (metres)\n"
    "then robot and camera parameters in SI; scaled by sigma_px^2.";


void WriteDiagnostics(const ClosedFormDiagnostics& d, YamlWriter* w) {
  w->Open("diagnostics");
  w->Field("singular_values", FormatNumbers(d.singular_values.data(), 4));
  w->Field("status", QuoteString(d.status));
  w->Field("message", QuoteString(d.message));
  w->Field("num_poses", std::to_string(d.num_poses));
  w->Field("gap", FormatNumber(d.gap));
  w->Field("rho", FormatNumber(d.rho));
  w->Field("phi_rms_deg", FormatNumber(d.phi_rms_deg));
  w->Field("predicted_rotation_error_deg",
           FormatNumber(d.predicted_rotation_error_deg));
  w->Field("mean_rotation_residual_deg",
           FormatNumber(d.mean_rotation_residual_deg));
  w->Field("mean_translation_residual_m",
           FormatNumber(d.mean_translation_residual_m));
  w->Field("undetermined_axis", FormatNumbers(d.undetermined_axis.data(), 3));
  w->Close();
}

// The body of a closed-form solution (method, both transforms,
// diagnostics), at the writer's current level.
void WriteSolutionBody(Setup setup,
                       const ClosedFormSolution& s,
                       YamlWriter* w) {
  w->Field("method", QuoteString(s.method));
  internal::WritePoseAllEncodings(RobotSideName(setup), s.robot_side, w);
  internal::WritePoseAllEncodings(WorldSideName(setup), s.world_side, w);
  WriteDiagnostics(s.diagnostics, w);
}

std::string TransformParent(const std::string& name) {
  return name.substr(0, name.find("_from_"));
}
std::string TransformChild(const std::string& name) {
  const size_t at = name.find("_from_");
  return at == std::string::npos ? name : name.substr(at + 6);
}

void AddExports(const std::string& name,
                const Rigid3d& pose,
                std::map<std::string, std::string>* out) {
  const Eigen::Vector3d& t = pose.translation;
  const Eigen::Quaterniond q = pose.rotation.normalized();
  (*out)["ros_static_transform_publisher." + name] =
      FormatNumber(t.x()) + " " + FormatNumber(t.y()) + " " +
      FormatNumber(t.z()) + " " + FormatNumber(q.x()) + " " +
      FormatNumber(q.y()) + " " + FormatNumber(q.z()) + " " +
      FormatNumber(q.w()) + " " + TransformParent(name) + " " +
      TransformChild(name);
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  double roll = std::atan2(r(2, 1), r(2, 2));
  double yaw = std::atan2(r(1, 0), r(0, 0));
  if (cos_pitch < 1e-9) {
    // Pitch at +-90 deg: only yaw -+ roll is determined, and the entries
    // above are rounding noise. Put it all in yaw (roll = 0), from
    // R = Rz(yaw) Ry(+-90): r01 = -sin(yaw), r11 = cos(yaw).
    roll = 0.0;
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  (*out)["urdf_origin." + name] =
      "<origin xyz=\"" + FormatNumber(t.x()) + " " + FormatNumber(t.y()) + " " +
      FormatNumber(t.z()) + "\" rpy=\"" + FormatNumber(roll) + " " +
      FormatNumber(pitch) + " " + FormatNumber(yaw) + "\"/>";
  // The 4x4 homogeneous matrix, row-major, as nested lists (numpy, YAML and
  // JSON read it as is).
  const Eigen::Matrix4d m = pose.Matrix();
  std::string matrix = "[";
  for (int row = 0; row < 4; ++row) {
    const double values[4] = {m(row, 0), m(row, 1), m(row, 2), m(row, 3)};
    matrix += (row > 0 ? ", " : "") + FormatNumbers(values, 4);
  }
  (*out)["matrix." + name] = matrix + "]";
  // Position and orientation as geometry_msgs/Pose lists them (metres,
  // quaternion x y z w).
  (*out)["position_quaternion." + name] =
      "{position: " + FormatNumbers(t.data(), 3) + ", orientation_xyzw: " +
      FormatNumbers(std::vector<double>{q.x(), q.y(), q.z(), q.w()}) + "}";
}

}  // namespace

std::map<std::string, std::string> StandardExports(Setup setup,
                                                   const Rigid3d& robot_side,
                                                   const Rigid3d& world_side) {
  std::map<std::string, std::string> out;
  AddExports(RobotSideName(setup), robot_side, &out);
  AddExports(WorldSideName(setup), world_side, &out);
  return out;
}

std::map<std::string, std::string> TransformExports(
    const std::vector<NamedTransform>& transforms) {
  std::map<std::string, std::string> out;
  for (const NamedTransform& t : transforms) AddExports(t.name, t.pose, &out);
  return out;
}

namespace {

void WriteNamed(const std::vector<NamedTransform>& transforms, YamlWriter* w) {
  for (const NamedTransform& t : transforms) {
    internal::WritePoseAllEncodings(t.name, t.pose, w);
  }
}

}  // namespace

namespace {

// closed_form (a rig's named transforms, else the two unknowns) and the
// other closed forms under `alternatives`.
void WriteClosedForms(const CalibrationResult& result, YamlWriter* w) {
  const Setup setup = result.setup;
  w->Open("closed_form");
  if (result.rig.has_value()) {
    w->Field("method", QuoteString(result.closed_form.method));
    WriteNamed(result.rig->closed_form, w);
    WriteDiagnostics(result.closed_form.diagnostics, w);
  } else {
    WriteSolutionBody(setup, result.closed_form, w);
  }
  w->Close();
  if (!result.alternatives.empty()) {
    w->Open("alternatives");
    for (const ClosedFormSolution& s : result.alternatives) {
      w->OpenItem();
      WriteSolutionBody(setup, s, w);
      w->CloseItem();
    }
    w->Close();
  }
}

// refined (a rig's named transforms and `derived`, else the two unknowns
// with the refined robot and camera).
void WriteRefined(const CalibrationResult& result, YamlWriter* w) {
  const Setup setup = result.setup;
  if (result.rig.has_value() && !result.rig->refined.empty()) {
    w->Open("refined");
    WriteNamed(result.rig->refined, w);
    w->Close();
    if (!result.rig->derived.empty()) {
      w->Open("derived");
      WriteNamed(result.rig->derived, w);
      w->Close();
    }
  } else if (result.refined.has_value()) {
    const RefinedSolution& r = *result.refined;
    w->Open("refined");
    internal::WritePoseAllEncodings(RobotSideName(setup), r.robot_side, w);
    internal::WritePoseAllEncodings(WorldSideName(setup), r.world_side, w);
    if (r.robot.has_value()) internal::WriteRobot("robot", *r.robot, w);
    if (r.camera.has_value()) internal::WriteCamera("camera", *r.camera, w);
    w->Close();
  }
}

// uncertainty: sigma_px, the parameters, the labelled covariance and the
// fixed parameters.
void WriteUncertainty(const Uncertainty& u, YamlWriter* w) {
  w->Open("uncertainty");
  w->Field("sigma_px", FormatNumber(u.sigma_px));
  w->Open("parameters");
  for (const ResultParameter& p : u.parameters) {
    w->Item("{name: " + QuoteString(p.name) + ", value: " +
            FormatNumber(p.value) + ", std: " + FormatNumber(p.stddev) +
            (p.jackknife_std.has_value()
                 ? ", jackknife_std: " + FormatNumber(*p.jackknife_std)
                 : std::string()) +
            ", unit: " + QuoteString(p.unit) + "}");
  }
  w->Close();
  w->Open("covariance");
  std::string labels = "[";
  for (size_t i = 0; i < u.covariance_labels.size(); ++i) {
    labels += (i > 0 ? ", " : "") + QuoteString(u.covariance_labels[i]);
  }
  w->Field("labels", labels + "]");
  w->Open("matrix");
  for (int r = 0; r < u.covariance.rows(); ++r) {
    std::vector<double> row(u.covariance.cols());
    for (int c = 0; c < u.covariance.cols(); ++c) row[c] = u.covariance(r, c);
    w->Item(FormatNumbers(row));
  }
  w->Close();
  w->Close();
  w->Open("fixed");
  for (const ResultFixedParameter& f : u.fixed) {
    w->Item("{name: " + QuoteString(f.name) +
            ", reason: " + QuoteString(f.reason) + "}");
  }
  w->Close();
  w->Close();
}

// The refinement's unobservable directions and held values (`[]` when
// there are none).
void WriteUnobservableAndFixed(const CalibrationResult& result,
                               YamlWriter* w) {
  auto list = [](const std::vector<std::string>& names) {
    std::string out = "[";
    for (size_t i = 0; i < names.size(); ++i) {
      out += (i > 0 ? ", " : "") + QuoteString(names[i]);
    }
    return out + "]";
  };
  if (result.unobservable.empty()) w->Field("unobservable", "[]");
  if (!result.unobservable.empty()) w->Open("unobservable");
  for (const ResultUnobservable& u : result.unobservable) {
    w->Item("{direction: " + QuoteString(u.direction) +
            ", parameters: " + list(u.parameters) +
            ", fixed: " + QuoteString(u.fixed) +
            ", value: " + FormatNumber(u.value) +
            ", source: " + QuoteString(u.source) + "}");
  }
  if (!result.unobservable.empty()) w->Close();
  if (result.fixed.empty()) w->Field("fixed", "[]");
  if (!result.fixed.empty()) w->Open("fixed");
  for (const ResultHeldValue& f : result.fixed) {
    w->Item("{name: " + QuoteString(f.name) +
            ", value: " + FormatNumber(f.value) +
            ", source: " + QuoteString(f.source) + "}");
  }
  if (!result.fixed.empty()) w->Close();
}

// noise: the model, how it was chosen and its components.
void WriteNoise(const NoiseModelInfo& n, YamlWriter* w) {
  w->Open("noise");
  w->Field("model", QuoteString(n.model));
  w->Field("chosen_by", QuoteString(n.chosen_by));
  w->Open("components");
  for (const ResultNoiseComponent& c : n.components) {
    w->Item("{name: " + QuoteString(c.name) + ", sigma: " +
            FormatNumber(c.sigma) + ", std: " + FormatNumber(c.stddev) +
            ", unit: " + QuoteString(c.unit) +
            ", estimated: " + (c.estimated ? "true" : "false") + "}");
  }
  w->Close();
  w->Close();
}

// residuals: the summary figures and one line per sample.
void WriteResiduals(const Residuals& residuals, YamlWriter* w) {
  w->Open("residuals");
  w->Field("rms_px", FormatNumber(residuals.rms_px));
  w->Field("median_px", FormatNumber(residuals.median_px));
  w->Field("p95_px", FormatNumber(residuals.p95_px));
  w->Open("samples");
  for (const ResultSampleResidual& s : residuals.samples) {
    const std::string residual =
        s.pose ? "rot_deg: " + FormatNumber(s.rot_deg) +
                     ", trans_mm: " + FormatNumber(s.trans_mm)
               : "rms_px: " + FormatNumber(s.rms_px) +
                     ", corners: " + std::to_string(s.corners);
    w->Item("{id: " + QuoteString(s.id) + ", " + residual + ", status: " +
            QuoteString(s.status) + ", reason: " + QuoteString(s.reason) +
            "}");
  }
  w->Close();
  w->Close();
}

}  // namespace

std::string ResultToYaml(const CalibrationResult& result) {
  const Setup setup = result.setup;
  YamlWriter w;
  w.Comment(kHeader);
  w.Field("format", kResultFormat);
  w.Field("setup", SetupName(setup));
  w.Field("dataset",
          "{path: " + QuoteString(result.dataset_path) +
              ", sha256: " + QuoteString(result.dataset_sha256) + "}");
  if (result.updated_from.has_value()) {
    w.Comment("updated: the stored result below was the prior (its answer "
              "and covariance)");
    w.Field("updated_from",
            "{path: " + QuoteString(result.updated_from->first) +
                ", sha256: " + QuoteString(result.updated_from->second) + "}");
  }
  WriteClosedForms(result, &w);
  WriteRefined(result, &w);
  if (result.uncertainty.has_value()) WriteUncertainty(*result.uncertainty, &w);
  if (result.refined.has_value()) WriteUnobservableAndFixed(result, &w);
  if (result.noise.has_value()) WriteNoise(*result.noise, &w);
  if (result.intrinsics.has_value()) {
    const IntrinsicsInfo& i = *result.intrinsics;
    w.Field("intrinsics",
            "{source: " + QuoteString(i.source) +
                ", refined: " + (i.refined ? "true" : "false") +
                ", covariance_propagated: " +
                (i.covariance_propagated ? "true" : "false") +
                ", reason: " + QuoteString(i.reason) + "}");
  }
  WriteResiduals(result.residuals, &w);
  if (result.solver.has_value()) {
    w.Field("solver",
            "{iterations: " + std::to_string(result.solver->iterations) +
                ", termination: " + QuoteString(result.solver->termination) +
                ", seconds: " + FormatNumber(result.solver->seconds) + "}");
  }
  if (!result.exports.empty()) {
    w.Open("exports");
    for (const auto& [key, value] : result.exports) {
      w.Field(QuoteString(key), QuoteString(value));
    }
    w.Close();
  }
  internal::WriteWorkingPoints(result.points, &w);
  if (result.report.has_value()) {
    internal::WriteReportData("report", setup, *result.report, &w);
  }
  return w.Text();
}

bool WriteResult(const CalibrationResult& result,
                 const std::string& path,
                 std::string* error) {
  return WriteFileAtomically(path, ResultToYaml(result), error);
}

}  // namespace handeye
