// The answer of the QA report: the two transforms in the setup's frame
// names with their standard deviations, the ready-to-paste exports, and the
// closed forms against the refinement.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "io/report/internal/report_html_sections.h"
#include "io/report/internal/report_html_util.h"

namespace handeye {
namespace report_html {
namespace {

const ResultParameter* FindParameter(const CalibrationResult& result,
                                     const std::string& name) {
  if (!result.uncertainty.has_value()) return nullptr;
  for (const ResultParameter& p : result.uncertainty->parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string Sigma(const ResultParameter* p, const std::string& want_unit) {
  if (p == nullptr) return "—";
  std::string unit = p->unit;
  const double s = ToReportUnit(p->stddev, &unit);
  if (unit != want_unit) return "— (unit " + Escape(p->unit) + ")";
  return "±" + FormatInUnit(s, unit);
}

Eigen::Vector3d RotationVectorDeg(const Rigid3d& pose) {
  const Eigen::AngleAxisd aa(pose.rotation.normalized());
  return aa.axis() * aa.angle() * 180.0 / M_PI;
}

std::string TransformTable(const CalibrationResult& result,
                           const std::string& name,
                           const Rigid3d& pose) {
  static const char* kAxis[] = {"x", "y", "z"};
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < 3; ++i) {
    rows.push_back({std::string("translation ") + kAxis[i],
                    Mm(1000.0 * pose.translation[i]),
                    Sigma(FindParameter(result, name + ".t" + kAxis[i]), "mm"),
                    "mm"});
  }
  const Eigen::Vector3d rv = RotationVectorDeg(pose);
  for (int i = 0; i < 3; ++i) {
    rows.push_back({std::string("rotation vector ") + kAxis[i],
                    Deg(rv[i]),
                    Sigma(FindParameter(result, name + ".r" + kAxis[i]), "deg"),
                    "deg"});
  }
  rows.push_back({"rotation angle", Deg(rv.norm()), "", "deg"});
  return "<h3><code>" + Escape(name) + "</code></h3>\n" +
         Table({"component", "value", "σ", "unit"}, rows);
}

std::string Pre(const std::string& label, const std::string& text) {
  return "<div class=\"export\"><b>" + label + "</b>\n<pre>" + Escape(text) +
         "</pre></div>\n";
}

std::string MatrixText(const Rigid3d& pose) {
  const Eigen::Matrix4d m = pose.Matrix();
  std::string out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%s%13.9f", c ? " " : "", m(r, c));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

std::string PositionQuaternionText(const Rigid3d& pose) {
  const Eigen::Quaterniond q = pose.rotation.normalized();
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;  // w >= 0, as in the file
  const Eigen::Vector3d& t = pose.translation;
  return "t (m):       " + Full(t.x()) + " " + Full(t.y()) + " " + Full(t.z()) +
         "\nq (w x y z): " + Full(sign * q.w()) + " " + Full(sign * q.x()) +
         " " + Full(sign * q.y()) + " " + Full(sign * q.z()) + "\n";
}

// What each kind of export (StandardExports' key prefix) is, in words.
std::string ExportLabel(const std::string& kind) {
  if (kind == "matrix") {
    return "4×4 matrix as nested lists, row-major, metres (NumPy, YAML and "
           "JSON read it as is)";
  }
  if (kind == "position_quaternion") {
    return "position (metres) and orientation quaternion x y z w, as "
           "geometry_msgs/Pose lists them";
  }
  if (kind == "ros_static_transform_publisher") {
    return "ROS tf2_ros static_transform_publisher arguments (x y z qx qy qz "
           "qw parent child; metres)";
  }
  if (kind == "urdf_origin") {
    return "URDF joint origin (xyz in metres, rpy in radians: fixed-axis "
           "roll, pitch, yaw)";
  }
  return Escape(kind);
}

std::string ExportsFor(const CalibrationResult& result,
                       const std::string& name,
                       const Rigid3d& pose) {
  std::string out = "<h3><code>" + Escape(name) + "</code></h3>\n";
  out +=
      Pre("4×4 homogeneous matrix (translation in metres)", MatrixText(pose));
  std::map<std::string, std::string> exports;
  for (const auto& [key, text] : result.exports) {
    const size_t dot = key.rfind('.');
    if (dot != std::string::npos && key.substr(dot + 1) == name) {
      exports[key.substr(0, dot)] = text;
    }
  }
  const bool from_file = !exports.empty();
  if (!from_file) {
    for (const auto& [key, text] : StandardExports(
             result.setup, result.RobotSide(), result.WorldSide())) {
      const size_t dot = key.rfind('.');
      if (key.substr(dot + 1) == name) exports[key.substr(0, dot)] = text;
    }
  }
  if (exports.count("position_quaternion") == 0) {
    out += Pre("position (metres) and unit quaternion (Hamilton, w first)",
               PositionQuaternionText(pose));
  }
  // The known kinds in a fixed order, then any others.
  std::vector<std::string> order = {"matrix",
                                    "position_quaternion",
                                    "ros_static_transform_publisher",
                                    "urdf_origin"};
  for (const auto& entry : exports) {
    if (std::find(order.begin(), order.end(), entry.first) == order.end()) {
      order.push_back(entry.first);
    }
  }
  for (const std::string& kind : order) {
    const auto it = exports.find(kind);
    if (it != exports.end()) out += Pre(ExportLabel(kind), it->second);
  }
  if (!from_file) {
    out += "<p>(The result file carries no exports for <code>" + Escape(name) +
           "</code>; these are computed from the answer "
           "above.)</p>\n";
  }
  return out;
}

}  // namespace

double ToReportUnit(double value, std::string* unit) {
  if (*unit == "m") {
    *unit = "mm";
    return 1000.0 * value;
  }
  if (*unit == "rad") {
    *unit = "deg";
    return value * 180.0 / M_PI;
  }
  return value;
}

std::string PoseOnlyResidualText(const CalibrationResult& result) {
  PoseResidualRms rms;
  if (!PoseOnlyResidualRms(result.residuals.samples, &rms)) return "";
  char text[128];
  std::snprintf(text, sizeof(text), "RMS %.3f deg and %.2f mm over the %d "
                "used pairs", rms.rot_deg, rms.trans_mm, rms.used);
  return text;
}

std::string FormatInUnit(double value, const std::string& unit) {
  std::string u = unit;
  const double v = ToReportUnit(value, &u);
  if (u == "mm") return Mm(v);
  if (u == "deg") return Deg(v);
  if (u == "px") return Px(v);
  return General(v, 6);
}

std::string AnswerSection(const CalibrationResult& result) {
  std::string body;
  if (result.refined.has_value()) {
    body +=
        "<p>From the <b>refinement</b> (Ceres, on the reprojection error "
        "of every corner), seeded by the closed form <code>" +
        Escape(result.closed_form.method) + "</code>";
    if (result.solver.has_value()) {
      body += "; " + std::to_string(result.solver->iterations) +
              " iterations, " + Escape(result.solver->termination) + ", " +
              Fixed(result.solver->seconds, 2) + " s";
    }
    body += ".</p>\n";
  } else {
    body += "<p>From the <b>closed form</b> <code>" +
            Escape(result.closed_form.method) +
            "</code>: the refinement was off.</p>\n";
  }
  if (!result.uncertainty.has_value()) {
    body += NotAvailable("standard deviations: the result has no covariance");
  } else {
    // Pose-only data have no pixel component: their σ̂ are an angle and a
    // length.
    std::string sigmas;
    bool pixels = !result.noise.has_value();
    if (result.noise.has_value()) {
      for (const ResultNoiseComponent& c : result.noise->components) {
        pixels |= c.unit == "px";
        sigmas += (sigmas.empty() ? "" : ", ") + FormatInUnit(c.sigma, c.unit) +
                  " " + Escape(c.unit) + " (" + Escape(c.name) + ")";
      }
    }
    body += "<p>σ: one standard deviation, scaled by the measured residual "
            "(σ̂ = " +
            (pixels || sigmas.empty()
                 ? Px(result.uncertainty->sigma_px) + " px per image axis"
                 : sigmas) +
            "); rotation σ are about the transform's own axes.</p>\n";
  }
  body +=
      "<div class=\"two\"><div>\n" +
      TransformTable(result, RobotSideName(result.setup), result.RobotSide()) +
      "</div><div>\n" +
      TransformTable(result, WorldSideName(result.setup), result.WorldSide()) +
      "</div></div>\n";
  return Section("answer", "Answer", body);
}

std::string ExportsSection(const CalibrationResult& result) {
  std::string body =
      "<p>Ready to paste (select a block and copy). Same transforms as the "
      "answer, in metres.</p>\n";
  body += ExportsFor(result, RobotSideName(result.setup), result.RobotSide());
  body += ExportsFor(result, WorldSideName(result.setup), result.WorldSide());
  return Section("exports", "Exports", body);
}

std::string MethodsSection(const CalibrationResult& result) {
  const std::string robot_side = RobotSideName(result.setup);
  const std::string world_side = WorldSideName(result.setup);
  std::string body;
  if (!result.report.has_value() || result.report->methods.empty()) {
    body += NotAvailable(
        "residual and leave-one-out RMS per method: the "
        "result has no report section");
    std::vector<std::vector<std::string>> rows;
    std::vector<const ClosedFormSolution*> all = {&result.closed_form};
    for (const ClosedFormSolution& s : result.alternatives) all.push_back(&s);
    for (const ClosedFormSolution* s : all) {
      rows.push_back({"<code>" + Escape(s->method) + "</code>" +
                          (s == &result.closed_form ? " (seed)" : ""),
                      Escape(s->diagnostics.status),
                      Escape(s->diagnostics.message)});
    }
    body += Table({"method", "status", "message"}, rows);
    return Section("methods", "Closed forms and refinement", body);
  }
  const std::vector<MethodComparison>& methods = result.report->methods;
  bool truth = false;
  for (const MethodComparison& m : methods) truth |= m.has_truth_error;
  auto name_of = [&](const MethodComparison& m) {
    std::string name = "<code>" + Escape(m.method) + "</code>";
    if (m.method == result.closed_form.method) name += " (seed)";
    return name;
  };
  std::vector<std::vector<std::string>> rows;
  for (const MethodComparison& m : methods) {
    const bool pixels = PoseOnlyResidualText(result).empty();
    rows.push_back({name_of(m),
                    Escape(m.status),
                    m.ok && pixels ? Px(m.rms_px) : "—",
                    m.ok && m.loo_rms_px >= 0.0 ? Px(m.loo_rms_px) : "—",
                    Escape(m.message)});
  }
  body +=
      "<p>Each closed form solved on the same used views, and the "
      "refinement seeded by <code>" +
      Escape(result.closed_form.method) +
      "</code>. Residual RMS: per-corner reprojection error on the used "
      "views; leave-one-out RMS: the mean held-out RMS when each view is "
      "left out in turn (— where not computed" +
      std::string(PoseOnlyResidualText(result).empty()
                      ? ""
                      : "; pose-only samples have no reprojection: the "
                        "final fit's pose residual is " +
                            PoseOnlyResidualText(result)) +
      ").</p>\n";
  body += Table({"method",
                 "status",
                 "residual RMS (px)",
                 "leave-one-out RMS (px)",
                 "note"},
                rows,
                "methods");
  body += "<h3>Error against ground truth</h3>\n";
  if (!truth) {
    body += NotAvailable(
        "error against ground truth: the dataset has no "
        "ground truth");
  } else {
    std::vector<std::vector<std::string>> errors;
    for (const MethodComparison& m : methods) {
      const bool t = m.ok && m.has_truth_error;
      errors.push_back({name_of(m),
                        t ? Deg(m.robot_side_rotation_error_deg) : "—",
                        t ? Mm(m.robot_side_translation_error_mm) : "—",
                        t ? Deg(m.world_side_rotation_error_deg) : "—",
                        t ? Mm(m.world_side_translation_error_mm) : "—"});
    }
    body +=
        "<p>The rotation error in degrees and the translation error in "
        "millimetres of each transform against the dataset's ground "
        "truth.</p>\n";
    body += Table({"method",
                   "<code>" + robot_side + "</code> rotation (deg)",
                   "<code>" + robot_side + "</code> translation (mm)",
                   "<code>" + world_side + "</code> rotation (deg)",
                   "<code>" + world_side + "</code> translation (mm)"},
                  errors,
                  "methods");
  }
  return Section("methods", "Closed forms and refinement", body);
}

std::string NamedTransformTable(const CalibrationResult& result,
                                const std::string& name,
                                const Rigid3d& pose) {
  return TransformTable(result, name, pose);
}

std::string NamedTransformExports(const CalibrationResult& result,
                                  const std::string& name,
                                  const Rigid3d& pose) {
  return ExportsFor(result, name, pose);
}

}  // namespace report_html
}  // namespace handeye
